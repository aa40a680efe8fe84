#pragma once
// Slow-in / slow-out (docs/ARCHITECTURE.md; paper "Slow-in and slow-out", Fig. 8, 15): the velocity
// along the path follows a profile (default bell), so the object eases out of the start and into
// the end; the loop period does not change. Tapping the path adds extra slow points. Timing
// only: no deformation.

#include <memory_resource>
#include <vector>

#include "toonamp/export.h"
#include "toonamp/motion.h"
#include "toonamp/profile.h"

namespace toonamp TOONAMP_VISIBLE {

// An extra velocity dip tapped on the path at parameter u.
struct SlowPoint {
  float u = 0.5f;       // where on the path (arc-length parameter)
  float depth = 0.8f;   // how much speed is lost at the dip's centre, [0,1]
  float width = 0.05f;  // half-width of the dip in u
  friend bool operator==(const SlowPoint&, const SlowPoint&) = default;
};

struct SlowInOutSettings {
  bool enabled = false;
  Profile profile = Profile::bell();   // relative speed along the path at u
  float min_speed = 0.08f;             // floor of the speed, as a fraction of the peak (so the
                                       // ends are slow but not stuck)
  std::pmr::vector<SlowPoint> slow_points;  // extra dips tapped on the path
  float control_point = 0.5f;          // u of the yellow control point shown on path and profile
  friend bool operator==(const SlowInOutSettings&, const SlowInOutSettings&) = default;
};

namespace slow_in_out {

// Relative speed (> 0) at u: max(min_speed, profile(u)) times the slow-point dips. O(knots + dips).
float speed(const SlowInOutSettings& settings, float u);

// The timing stage's table: τ(u) = ∫₀ᵘ du'/speed / ∫₀¹ du'/speed and its inverse, so one loop
// takes exactly one period whatever the profile. O(TimingTable::kSamples · (knots + dips)),
// no allocation.
TimingTable bake(const SlowInOutSettings& settings);

}  // namespace slow_in_out
}  // namespace toonamp
