#pragma once
// The library's version, for tools that print it and files that record it.

namespace toonamp {

// "MAJOR.MINOR.PATCH" of the linked libtoonamp.
const char* version();

}  // namespace toonamp
