#pragma once
// The library's version: the headers' (TOONAMP_VERSION_MAJOR/MINOR/PATCH, at compile time) and
// the linked library's (version(), at run time), for tools that print it and files that record it.

#include "toonamp/export.h"
#include "toonamp/version_config.h"

namespace toonamp TOONAMP_VISIBLE {

// "MAJOR.MINOR.PATCH" of the linked libtoonamp. O(1).
const char* version();

}  // namespace toonamp
