#pragma once
// CentrePath: what the path-following amplifiers (arcs, time warp) ask about the trajectory of
// an object's centre. The world answers from the baked recording or, for a driven object, from
// the recent history the game's transforms left.

#include <cmath>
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
  // How far along its path the centre is dt seconds from now: the arc length from where it is now
  // (negative: behind), so at_arc(arc_at_time(dt)) is at_time(dt). The world's paths answer from
  // their tables; this default measures the straight line to at_time(dt), which is exact on a
  // straight path and short of the arc on a curved one. O(1).
  virtual float arc_at_time(float dt) const {
    const glm::vec2 d = at_time(dt) - at_time(0.f);
    const float l = std::sqrt(d.x * d.x + d.y * d.y);
    return dt < 0.f ? -l : l;
  }
  // How straight the path runs from `behind` px behind the centre (negative) to `ahead` px ahead:
  // the cosine of the larger angle between its direction at the centre and the chords from the
  // centre to those two points (1 on a straight path, less where it turns within that reach).
  // Five path queries.
  float straightness(float behind, float ahead) const {
    const glm::vec2 centre = at_arc(0.f), front = at_arc(ahead) - centre, back = centre - at_arc(behind);
    const float step = 0.125f * (ahead - behind);
    const glm::vec2 dir = at_arc(step) - at_arc(-step);
    return std::min(cosine(front, dir), cosine(back, dir));
  }
  // The tightest radius at_arc's points turn by, px: where they round every sharper corner (the
  // world's recorded paths do, for arcs), that radius; 0 (this default) where they may turn
  // sharply anywhere. O(1).
  virtual float min_radius() const { return 0.f; }
  // How far along the path, from where the centre is now, the point at_arc(σ) lies: σ itself
  // for a path measured in arc length (this default); a view that re-spaces a path's points (the
  // time warp's, squash & stretch's) says where they fall on the path under it. O(1).
  virtual float arc_of(float sigma) const { return sigma; }
  // at_arc(float(first + k) · step) for k = 0 … out.size() − 1 (arcs asks one point per lattice
  // column: one call instead of one virtual call each).
  virtual void along(int first, float step, std::span<glm::vec2> out) const {
    for (std::size_t k = 0; k < out.size(); ++k) out[k] = at_arc(float(first + int(k)) * step);
  }

 private:
  static float cosine(glm::vec2 a, glm::vec2 b) {
    const float ab = std::sqrt((a.x * a.x + a.y * a.y) * (b.x * b.x + b.y * b.y));
    return ab > 1e-12f && std::isfinite(ab) ? (a.x * b.x + a.y * b.y) / ab : 1.f;
  }
};

}  // namespace toonamp
