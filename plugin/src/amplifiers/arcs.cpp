// Arcs: the line of action laid along the motion path (DESIGN.md §3.4, paper Fig. 16c).
// Before any #include (see simd.h): hot loops vectorised at any build type.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("O3", "no-trapping-math")
#endif

#include "toonamp/amplifiers/arcs.h"

#include "../goal_shape.h"

#include <algorithm>
#include <cmath>

#include "../line_of_action.h"
#include "../numeric.h"

namespace toonamp::arcs {

void mark_line_of_action(const LatticeGrid& grid, std::span<NodeRole> roles) {
  const int row = grid.line_of_action_row();
  for (int c = 0; c < grid.nx; ++c) roles[std::size_t(grid.index(c, row))] = NodeRole::kRigid;
}

void add_columns(const ArcsSettings& settings, const LatticeGrid& grid, const Rigid2& frame, glm::vec2 tangent,
                 const CentrePath& path, detail::GoalColumns& g) {
  const float k = std::isfinite(settings.strength) ? std::clamp(settings.strength, 0.f, 1.f) : 0.f;
  if (k == 0.f) return;
  // Which end of the row leads: the one the motion points to. Node order stays left to right, so
  // the object is never mirrored.
  const glm::vec2 row_dir = rotate(frame, glm::vec2(1.f, 0.f));
  const float lead = row_dir.x * tangent.x + row_dir.y * tangent.y >= 0.f ? 1.f : -1.f;
  // The line of action laid on the path: one point per column.
  const int mid = grid.nx / 2, row = grid.line_of_action_row();
  glm::vec2 curve[kMaxLatticeSide];
  path.along(-mid, lead * grid.cell_size, std::span(curve, std::size_t(grid.nx)));
  for (int c = 0; c < grid.nx; ++c)
    if (!detail::finite(curve[c])) curve[c] = apply(frame, grid.rest(c, row));
  const std::span<const glm::vec2> line(curve, std::size_t(grid.nx));
  const glm::vec2 fallback = detail::safe_normalize(lead * tangent, row_dir);
  // Each node: its column's path point plus its rest distance from the line of action along the
  // normal; the targets move by strength · (that − the rigid frame's place). Per column a line:
  // at the line of action k·(path point − rigid place), one row down k·(h·normal − rigid row step).
  const detail::Transform place(frame);
  const glm::vec2 down = place.rotate({0.f, grid.cell_size});
  for (int c = 0; c < grid.nx; ++c) {
    // curve_tangent's common case inline (the central difference); it handles the rest.
    const glm::vec2 d = curve[c + 1 < grid.nx ? c + 1 : c] - curve[c > 0 ? c - 1 : 0];
    const float l2 = d.x * d.x + d.y * d.y;
    const glm::vec2 t = grid.nx >= 2 && l2 > 1e-20f && l2 < 3.4e38f ? d / std::sqrt(l2)
                                                                      : detail::curve_tangent(line, c, fallback);
    const glm::vec2 at = curve[c] - place(grid.rest(c, row));
    const glm::vec2 step = grid.cell_size * glm::vec2(-t.y, t.x) - down;
    g.px[c] += k * at.x, g.py[c] += k * at.y;
    g.qx[c] += k * step.x, g.qy[c] += k * step.y;
  }
}

void apply(const ArcsSettings& settings, const LatticeGrid& grid, const Rigid2& frame, glm::vec2 tangent,
           const CentrePath& path, std::span<float> tx, std::span<float> ty, std::span<float> scratch) {
  const float k = std::isfinite(settings.strength) ? std::clamp(settings.strength, 0.f, 1.f) : 0.f;
  if (k == 0.f || scratch.size() < std::size_t(4 * grid.nx)) return;
  detail::GoalColumns g;
  g.clear(grid.nx);
  add_columns(settings, grid, frame, tangent, path, g);
  detail::add_columns_to(grid, g, tx, ty);
}

}  // namespace toonamp::arcs
