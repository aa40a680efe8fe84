#pragma once
// Time warp (docs/ARCHITECTURE.md; paper "IMPLEMENTATION", last paragraph): when arcs, slow-in/out
// and squash & stretch are all on, nodes at the back (against the direction of motion) evaluate
// the motion at an earlier time than the front, so the back reaches a path point after the front
// does — a non-linear stretch that grows where the motion accelerates. This is the one documented
// combination of amplifiers (active()).

#include <span>

#include <glm/vec2.hpp>

#include "toonamp/export.h"
#include "toonamp/lattice.h"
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

// Moves each target by where the centre was `lag·b` seconds ago minus where it is now, b ∈ [0,1]
// being how far back the node sits along unit `tangent` (0 at the front, 1 at the back) measured
// from the targets themselves (tx, ty: grid.node_count() values). The shift is evaluated at
// b = 0, ½, 1 and interpolated quadratically. The world runs this same per-node stage on the goal
// shape. O(nodes), no allocation.
void apply(const TimeWarpSettings& settings, const LatticeGrid& grid, glm::vec2 tangent,
           const CentrePath& path, std::span<float> tx, std::span<float> ty);

}  // namespace time_warp
}  // namespace toonamp
