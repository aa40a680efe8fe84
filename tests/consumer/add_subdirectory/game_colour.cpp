// The game's own code, compiled with toonamp::toonamp linked: GLM's colour swizzles must still be
// there (toonamp's GLM_FORCE_XYZW_ONLY stays private to toonamp's sources).
#include <glm/vec4.hpp>
#include <toonamp/toonamp.h>

float game_red(const glm::vec4& colour) { return colour.r; }
