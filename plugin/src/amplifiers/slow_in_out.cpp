// Slow-in / slow-out: the timing stage (docs/ARCHITECTURE.md). Speed along the path is the profile;
// integrating 1/speed over u gives the time each part of the path takes, normalised to one period.
#include "toonamp/amplifiers/slow_in_out.h"

#include <algorithm>
#include <cmath>

#include "../baked_motion.h"

namespace toonamp::slow_in_out {

float speed(const SlowInOutSettings& settings, float u) {
  const float floor_speed =
      std::isfinite(settings.min_speed) ? std::clamp(settings.min_speed, 0.01f, 1.f) : 0.08f;
  float v = std::max(floor_speed, settings.profile.evaluate(u));
  for (const SlowPoint& p : settings.slow_points) {
    if (!std::isfinite(p.u) || !std::isfinite(p.depth) || !std::isfinite(p.width)) continue;
    const float w = std::max(p.width, 1e-3f);
    const float d = (u - p.u) / w;
    v *= 1.f - std::clamp(p.depth, 0.f, 1.f) * std::exp(-d * d);
  }
  return std::max(v, floor_speed);
}

TimingTable bake(const SlowInOutSettings& settings) {
  TimingTable t;
  constexpr int K = TimingTable::kSamples;
  constexpr int kSub = 4;  // trapezoid sub-steps per table interval
  t.tau_of_u[0] = 0.f;
  double acc = 0.0;
  float prev = 1.f / speed(settings, 0.f);
  for (int k = 1; k < K; ++k) {
    for (int s = 1; s <= kSub; ++s) {
      const float u = (float(k - 1) + float(s) / kSub) / float(K - 1);
      const float cur = 1.f / speed(settings, u);
      acc += 0.5 * double(prev + cur) / double((K - 1) * kSub);
      prev = cur;
    }
    t.tau_of_u[std::size_t(k)] = float(acc);
  }
  for (int k = 1; k < K; ++k) t.tau_of_u[std::size_t(k)] = float(double(t.tau_of_u[std::size_t(k)]) / acc);
  t.tau_of_u[K - 1] = 1.f;
  detail::invert_monotone(t.tau_of_u, t.u_of_tau);
  return t;
}

}  // namespace toonamp::slow_in_out
