#include "toonamp/version.h"

namespace toonamp {

const char* version() { return TOONAMP_VERSION_STRING; }

}  // namespace toonamp
