// Time warp: the back of the object lives a little in the past. This is the one
// place that looks at other amplifiers' switches, as the paper prescribes: it applies only when
// arcs, slow-in/out and squash & stretch are all on.

#include "toonamp/amplifiers/time_warp.h"

#include "../simd.h"
#include "time_warp_stage.h"

#include <algorithm>
#include <cmath>

namespace toonamp::time_warp {

TOONAMP_HOT bool active(const TimeWarpSettings& settings, bool arcs, bool slow_in_out, bool squash_stretch) {
  return settings.enabled && arcs && slow_in_out && squash_stretch;
}

TOONAMP_HOT bool make_stage(const TimeWarpSettings& settings, glm::vec2 tangent, const CentrePath& path, float lo, float hi,
                NodeStage& out) {
  const float lag = std::isfinite(settings.lag) ? std::clamp(settings.lag, 0.f, 1.f) : 0.f;
  if (lag == 0.f || !(hi - lo > 1e-6f) || !std::isfinite(hi - lo)) return false;
  // The shift s(b) = centre(now − lag·b) − centre(now) is smooth: a quadratic through b = 0, ½, 1
  // keeps its non-linearity (the slow-in/out acceleration) at a few flops per node.
  const glm::vec2 now = path.at_time(0.f);
  const glm::vec2 mid = path.at_time(-0.5f * lag) - now, end = path.at_time(-lag) - now;
  if (!std::isfinite(mid.x + mid.y + end.x + end.y)) return false;
  out.tangent = tangent;
  out.B = 4.f * mid - end;
  out.C = 2.f * end - 4.f * mid;
  out.hi = hi;
  out.inv = 1.f / (hi - lo);
  return true;
}

void apply(const TimeWarpSettings& settings, const LatticeGrid& grid, glm::vec2 tangent, const CentrePath& path,
           std::span<float> tx, std::span<float> ty) {
  const std::size_t n = tx.size();
  if (n != std::size_t(grid.node_count())) return;
  // How far back a node sits: its projection on the tangent between the extremes, which a lattice
  // (a bent, stretched disc) reaches on its boundary.
  float lo = 1e30f, hi = -1e30f;
  const auto scan = [&](int i, int j) {
    const std::size_t k = std::size_t(grid.index(i, j));
    const float a = tx[k] * tangent.x + ty[k] * tangent.y;
    lo = std::min(lo, a);
    hi = std::max(hi, a);
  };
  for (int i = 0; i < grid.nx; ++i) scan(i, 0), scan(i, grid.ny - 1);
  for (int j = 0; j < grid.ny; ++j) scan(0, j), scan(grid.nx - 1, j);
  NodeStage warp;
  if (!make_stage(settings, tangent, path, lo, hi, warp)) return;
  for (std::size_t i = 0; i < n; ++i) warp(tx[i], ty[i]);
}

}  // namespace toonamp::time_warp
