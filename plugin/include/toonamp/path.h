#pragma once
// CentrePath: what the path-following amplifiers (arcs, time warp) ask about the trajectory of
// an object's centre. The world answers from the baked recording or, for a driven object, from
// the recent history the game's transforms left.

#include <cstddef>
#include <span>

#include <glm/vec2.hpp>

#include "toonamp/export.h"

namespace toonamp TOONAMP_VISIBLE {

class CentrePath {
 public:
  virtual ~CentrePath() = default;
  // Where the centre is σ canvas pixels along its path from where it is now (negative: where it
  // was, positive: where it will be; past the ends the path continues along its end tangent).
  // O(1) for a recording; O(history) worst case for a driven object.
  virtual glm::vec2 at_arc(float sigma) const = 0;
  // Where the centre is dt seconds from now (negative: earlier). O(1).
  virtual glm::vec2 at_time(float dt) const = 0;
  // at_arc(float(first + k) · step) for k = 0 … out.size() − 1 (arcs asks one point per lattice
  // column: one call instead of one virtual call each).
  virtual void along(int first, float step, std::span<glm::vec2> out) const {
    for (std::size_t k = 0; k < out.size(); ++k) out[k] = at_arc(float(first + int(k)) * step);
  }
};

}  // namespace toonamp
