// Arcs: the line of action laid along the motion path (paper Fig. 16c).

#include "toonamp/amplifiers/arcs.h"

#include "arcs_stage.h"

#include <algorithm>
#include <cmath>

#include "../line_of_action.h"
#include "../numeric.h"
#include "../simd.h"

namespace toonamp::arcs {

void mark_line_of_action(const LatticeGrid& grid, std::span<NodeRole> roles) {
  const int row = grid.line_of_action_row();
  for (int c = 0; c < grid.nx; ++c) roles[std::size_t(grid.index(c, row))] = NodeRole::kRigid;
}

TOONAMP_HOT void add_columns(const ArcsSettings& settings, const LatticeGrid& grid, const Rigid2& frame, glm::vec2 tangent,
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
  // Tangents by central differences (curve_tangent's common case, in a loop that vectorises);
  // curve_tangent itself where that difference collapses.
  const int nx = grid.nx;
  float ux[kMaxLatticeSide], uy[kMaxLatticeSide];
  bool collapsed = nx < 2;
  for (int c = 0; c < nx; ++c) {
    const int a = c > 0 ? c - 1 : 0, b = c + 1 < nx ? c + 1 : nx - 1;
    const float dx = curve[b].x - curve[a].x, dy = curve[b].y - curve[a].y;
    const float l2 = dx * dx + dy * dy;
    const bool ok = l2 > 1e-20f && l2 < 3.4e38f;
    const float r = std::sqrt(ok ? l2 : 1.f);
    ux[c] = ok ? dx / r : 0.f;
    uy[c] = ok ? dy / r : 0.f;
    collapsed = collapsed || !ok;
  }
  if (collapsed)
    for (int c = 0; c < nx; ++c)
      if (ux[c] == 0.f && uy[c] == 0.f) {
        const glm::vec2 t = detail::curve_tangent(line, c, fallback);
        ux[c] = t.x, uy[c] = t.y;
      }
  for (int c = 0; c < nx; ++c) {
    const glm::vec2 at = curve[c] - place(grid.rest(c, row));
    const float stepx = grid.cell_size * -uy[c] - down.x, stepy = grid.cell_size * ux[c] - down.y;
    g.px[c] += k * at.x, g.py[c] += k * at.y;
    g.qx[c] += k * stepx, g.qy[c] += k * stepy;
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
