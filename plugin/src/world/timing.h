#pragma once
// Internal: the timing stage of a recorded motion: loop phase τ → (anticipation) → (slow-in/out or
// the recording's own timing) → arc-length parameter u, and back.

#include <algorithm>
#include <cmath>

#include "object.h"

namespace toonamp::detail {

struct Timing {
  float u = 0.f, pull = 0.f;
};

// Where the object is on its path at loop phase `tau`, and anticipation's pull there. O(1).
inline Timing timing_at(const Object& o, float tau) {
  const anticipation::Phase p = anticipation::timing(o.amps.anticipation, tau);
  return {o.timing().u_at(p.tau_action), o.amps.anticipation.enabled ? p.pull : 0.f};
}

// The inverse, for switching settings without a jump: the phase at which the path is at u. O(1).
inline double phase_for(const Object& o, float u) {
  const float tau_action = o.timing().tau_at(u);
  const AnticipationSettings& a = o.amps.anticipation;
  const float lead = a.enabled && std::isfinite(a.lead) ? std::clamp(a.lead, 0.f, 0.9f) : 0.f;
  return std::min(double(lead) + double(tau_action) * (1.0 - double(lead)), 1.0 - 1e-9);
}

}  // namespace toonamp::detail
