// Secondary motion: the child locked to its parent's nearest lattice node
// (paper "IMPLEMENTATION": "the global transformation of the child object is determined by the
// position and orientation of that grid point in the parent grid").

#include "toonamp/amplifiers/secondary_motion.h"

#include "../simd.h"
#include "secondary_motion_stage.h"

#include <algorithm>
#include <cmath>

#include "toonamp/solver.h"

namespace toonamp::secondary_motion {

int nearest_node(const LatticeGrid& grid, glm::vec2 point) {
  const glm::vec2 g = (point - grid.origin) / grid.cell_size;
  const int i = std::isfinite(g.x) ? std::clamp(int(std::lround(g.x)), 0, grid.nx - 1) : grid.nx / 2;
  const int j = std::isfinite(g.y) ? std::clamp(int(std::lround(g.y)), 0, grid.ny - 1) : grid.ny / 2;
  return grid.index(i, j);
}

TOONAMP_HOT Rigid2 node_frame(const LatticeGrid& grid, std::span<const float> x, std::span<const float> y, int node) {
  const int i = node % grid.nx, j = node / grid.nx;
  const int i0 = std::max(i - 1, 0), i1 = std::min(i + 1, grid.nx - 1);
  const int j0 = std::max(j - 1, 0), j1 = std::min(j + 1, grid.ny - 1);
  // Local deformation gradient from the neighbours' differences; its polar rotation is the
  // node's orientation.
  const auto at = [&](int a, int b) {
    const std::size_t k = std::size_t(grid.index(a, b));
    return glm::vec2(x[k], y[k]);
  };
  const glm::vec2 ex = (at(i1, j) - at(i0, j)) / (float(i1 - i0) * grid.cell_size);
  const glm::vec2 ey = (at(i, j1) - at(i, j0)) / (float(j1 - j0) * grid.cell_size);
  const glm::vec2 r = polar_rotation(ex.x, ey.x, ex.y, ey.y);
  const float angle = std::atan2(r.y, r.x);
  const glm::vec2 now = at(i, j);
  const glm::vec2 rest = grid.rest(i, j);
  const Rigid2 spin{angle, {0.f, 0.f}};
  Rigid2 f{angle, now - rotate(spin, rest)};
  if (!std::isfinite(f.angle) || !std::isfinite(f.translation.x) || !std::isfinite(f.translation.y))
    f = {};
  return f;
}

TOONAMP_CLONES void apply(const Rigid2& lock, std::span<float> tx, std::span<float> ty) {
  const NodeStage turn = make_stage(lock);
  for (std::size_t i = 0; i < tx.size(); ++i) turn(tx[i], ty[i]);
}

}  // namespace toonamp::secondary_motion
