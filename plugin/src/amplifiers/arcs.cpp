// Arcs: the line of action laid along the motion path (DESIGN.md §3.4, paper Fig. 16c).
// Before any #include (see simd.h): hot loops vectorised at any build type.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("O3", "no-trapping-math")
#endif

#include "toonamp/amplifiers/arcs.h"

#include "../simd.h"

#include <algorithm>
#include <cmath>

#include "../line_of_action.h"
#include "../numeric.h"

namespace toonamp::arcs {

void mark_line_of_action(const LatticeGrid& grid, std::span<NodeRole> roles) {
  const int row = grid.line_of_action_row();
  for (int c = 0; c < grid.nx; ++c) roles[std::size_t(grid.index(c, row))] = NodeRole::kRigid;
}

TOONAMP_CLONES void apply(const ArcsSettings& settings, const LatticeGrid& grid, const Rigid2& frame,
           glm::vec2 tangent, const CentrePath& path, std::span<float> tx, std::span<float> ty,
           std::span<float> scratch) {
  const float k = std::isfinite(settings.strength) ? std::clamp(settings.strength, 0.f, 1.f) : 0.f;
  if (k == 0.f || scratch.size() < std::size_t(4 * grid.nx)) return;
  // Which end of the row leads: the one the motion points to. Node order stays left to right, so
  // the object is never mirrored.
  const glm::vec2 row_dir = rotate(frame, glm::vec2(1.f, 0.f));
  const float lead = row_dir.x * tangent.x + row_dir.y * tangent.y >= 0.f ? 1.f : -1.f;
  // The line of action laid on the path: one point and normal per column (scratch: 4·nx floats).
  const std::size_t nx = std::size_t(grid.nx);
  float* cx = scratch.data();
  float* cy = cx + nx;
  float* nxs = cy + nx;
  float* nys = nxs + nx;
  const int mid = grid.nx / 2, row = grid.line_of_action_row();
  glm::vec2 curve[kMaxLatticeSide];
  for (int c = 0; c < grid.nx; ++c) {
    glm::vec2 p = path.at_arc(lead * float(c - mid) * grid.cell_size);
    if (!detail::finite(p)) p = apply(frame, grid.rest(c, row));
    curve[c] = p;
  }
  const std::span<const glm::vec2> line(curve, nx);
  const glm::vec2 fallback = detail::safe_normalize(lead * tangent, row_dir);
  for (std::size_t c = 0; c < nx; ++c) {
    const glm::vec2 t = detail::curve_tangent(line, int(c), fallback);
    cx[c] = curve[c].x, cy[c] = curve[c].y, nxs[c] = -t.y, nys[c] = t.x;
  }
  // Each node: its column's path point plus its rest distance from the line of action along the
  // normal; the targets move by strength · (that − the rigid frame's place). Rows outer, columns
  // inner: flat loops.
  const detail::Transform place(frame);
  const glm::vec2 ex = place.rotate({grid.cell_size, 0.f}), ey = place.rotate({0.f, grid.cell_size});
  const glm::vec2 origin = place(grid.origin);
  for (int j = 0; j < grid.ny; ++j) {
    const float d = float(j - row) * grid.cell_size;
    const glm::vec2 row0 = origin + float(j) * ey;
    float* __restrict x = tx.data() + std::size_t(j) * nx;
    float* __restrict y = ty.data() + std::size_t(j) * nx;
    // An int column index: a size_t → float conversion has no AVX2 instruction (scalar loop).
    for (int c = 0; c < int(nx); ++c) {
      const float bx = row0.x + float(c) * ex.x, by = row0.y + float(c) * ex.y;
      x[c] += k * (cx[c] + d * nxs[c] - bx);
      y[c] += k * (cy[c] + d * nys[c] - by);
    }
  }
}

}  // namespace toonamp::arcs
