#pragma once
// Time warp (docs/ARCHITECTURE.md; paper "IMPLEMENTATION", last paragraph): when arcs, slow-in/out
// and squash & stretch are all on, the back of the object (against the direction of motion)
// evaluates the motion at an earlier time than the front, so the back reaches a point of the path
// after the front does: a non-linear stretch that grows where the motion accelerates. This is the
// one documented combination of amplifiers (active()).
//
// The warp acts on the path arcs lays the line of action along: each point of the line is put
// where the path was when that part of the object lived there, so however sharply the path turns,
// the warped object stays on it.

#include <span>

#include <glm/vec2.hpp>

#include "toonamp/export.h"
#include "toonamp/path.h"

namespace toonamp TOONAMP_VISIBLE {

struct TimeWarpSettings {
  bool enabled = true;  // on by default: it takes effect only with the three amplifiers above
  float lag = 0.12f;    // seconds the back end trails the front, [0, 1]
  friend bool operator==(const TimeWarpSettings&, const TimeWarpSettings&) = default;
};

namespace time_warp {

// Whether the warp applies: enabled and arcs, slow-in/out and squash & stretch all on. O(1).
bool active(const TimeWarpSettings& settings, bool arcs, bool slow_in_out, bool squash_stretch);

// The warp along the line of action. A point σ px along the line from the centre (positive toward
// the front) sits b = (front − σ)·inv_length of the way back (clamped into [0, 1]: 0 at the front
// end, 1 at the back end) and lives lag·b seconds in the past, so it goes to arc offset
// σ + Δ(b), Δ(b) the centre's arc length from now to lag·b seconds ago (zero or negative).
// Δ is the quadratic through b = 0, ½, 1, kept monotone, so the warp only ever stretches the
// line and never folds it.
struct Retiming {
  float front = 0.f, inv_length = 0.f;
  float B = 0.f, C = 0.f;  // Δ(b) = b·(B + b·C)
  float operator()(float sigma) const {
    float b = (front - sigma) * inv_length;
    b = b < 0.f ? 0.f : (b > 1.f ? 1.f : b);
    return sigma + b * (B + b * C);
  }
};

// The retiming of a line of action that reaches half_length px ahead of the centre and behind it,
// over `path`; false when there is nothing to warp (no lag, no length, a path that does not
// answer finitely). Where the path turns sharply within that reach (the chords from the centre to
// the front and to the warped back more than 15° off the path's direction at the centre), the
// look back fades, to none at 60°: the object gathers itself into a sharp turn instead of being
// stretched round it. O(1): seven path queries.
bool retime(const TimeWarpSettings& settings, float half_length, const CentrePath& path, Retiming& out);

// `path` as the warped line of action sees it: at_arc(σ) is path.at_arc(retiming(σ)); the rest
// passes through. Arcs lays the line along this when the warp is on. Holds a reference to `path`.
class TOONAMP_API RetimedPath final : public CentrePath {
 public:
  RetimedPath(const CentrePath& path, const Retiming& retiming) : path_(path), retiming_(retiming) {}
  glm::vec2 at_arc(float sigma) const override { return path_.at_arc(retiming_(sigma)); }
  glm::vec2 at_time(float dt) const override { return path_.at_time(dt); }
  float arc_at_time(float dt) const override { return path_.arc_at_time(dt); }
  float arc_of(float sigma) const override { return path_.arc_of(retiming_(sigma)); }
  float min_radius() const override { return path_.min_radius(); }
  // One path query per point (the retimed offsets are not evenly spaced). O(out.size()).
  void along(int first, float step, std::span<glm::vec2> out) const override;

 private:
  const CentrePath& path_;
  Retiming retiming_;
};

}  // namespace time_warp
}  // namespace toonamp
