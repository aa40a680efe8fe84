// Time warp: the back of the object lives a little in the past (DESIGN.md §3.8). This is the one
// place that looks at other amplifiers' switches, as the paper prescribes: it applies only when
// arcs, slow-in/out and squash & stretch are all on.
#include "toonamp/amplifiers/time_warp.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace toonamp::time_warp {

bool active(const TimeWarpSettings& settings, bool arcs, bool slow_in_out, bool squash_stretch) {
  return settings.enabled && arcs && slow_in_out && squash_stretch;
}

void apply(const TimeWarpSettings& settings, glm::vec2 tangent, const CentrePath& path,
           std::span<float> tx, std::span<float> ty) {
  const float lag = std::isfinite(settings.lag) ? std::clamp(settings.lag, 0.f, 1.f) : 0.f;
  const std::size_t n = tx.size();
  if (lag == 0.f || n == 0) return;
  float lo = 1e30f, hi = -1e30f;
  for (std::size_t i = 0; i < n; ++i) {
    const float a = tx[i] * tangent.x + ty[i] * tangent.y;
    lo = std::min(lo, a);
    hi = std::max(hi, a);
  }
  if (!(hi - lo > 1e-6f) || !std::isfinite(hi - lo)) return;
  // The warp is smooth in b, so sample the centre's past at a few b and interpolate per node.
  constexpr int kSamples = 17;
  std::array<glm::vec2, kSamples> shift{};
  const glm::vec2 now = path.at_time(0.f);
  for (int k = 0; k < kSamples; ++k) {
    const glm::vec2 then = path.at_time(-lag * float(k) / float(kSamples - 1));
    shift[std::size_t(k)] = std::isfinite(then.x) && std::isfinite(then.y) ? then - now : glm::vec2(0.f);
  }
  const float inv = float(kSamples - 1) / (hi - lo);
  for (std::size_t i = 0; i < n; ++i) {
    const float b = (hi - (tx[i] * tangent.x + ty[i] * tangent.y)) * inv;  // 0 front .. K−1 back
    const float f = std::clamp(b, 0.f, float(kSamples - 1));
    const int k = std::min(int(f), kSamples - 2);
    const float w = f - float(k);
    const glm::vec2 d = shift[std::size_t(k)] + w * (shift[std::size_t(k) + 1] - shift[std::size_t(k)]);
    tx[i] += d.x;
    ty[i] += d.y;
  }
}

}  // namespace toonamp::time_warp
