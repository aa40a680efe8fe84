#include "toonamp/version.h"

namespace toonamp {

const char* version() { return "0.1.0"; }

}  // namespace toonamp
