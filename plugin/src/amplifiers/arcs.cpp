// Arcs: the line of action laid along the motion path (paper Fig. 16c).

#include "toonamp/amplifiers/arcs.h"

#include "arcs_stage.h"

#include <algorithm>
#include <cmath>

#include "../line_of_action.h"
#include "../numeric.h"
#include "../simd.h"

namespace toonamp::arcs {

// How tight the line of action may bend, in half heights of the lattice: at one its innermost row
// would close up to a point; the rest is room for a polygon of columns laid along an arc. And
// how tightly a recorded path's corners are rounded when it has one: more generously, because an
// outline bent as tight as that creases at its cells' edges (at twice it creases no more than on
// the snake sample's path).
constexpr float kFoldRadius = 1.15f;
constexpr float kBendRadius = 2.0f;

bool bends(const ArcsSettings& settings) { return std::isfinite(settings.strength) && settings.strength > 0.f; }

float fold_radius(const LatticeGrid& grid) { return kFoldRadius * float(grid.ny / 2) * grid.cell_size; }
float bend_radius(const LatticeGrid& grid) { return kBendRadius * float(grid.ny / 2) * grid.cell_size; }

void prepare_path(const LatticeGrid& grid, detail::BakedMotion& motion) {
  if (motion.rounded.radius == bend_radius(grid)) return;
  detail::round_corners(motion, fold_radius(grid), bend_radius(grid), grid.cell_size, motion.rounded);
  if (!motion.rounded.changed) motion.rounded.curve.clear(), motion.rounded.curve.shrink_to_fit();
}

void mark_line_of_action(const LatticeGrid& grid, std::span<NodeRole> roles) {
  const int row = grid.line_of_action_row();
  for (int c = 0; c < grid.nx; ++c) roles[std::size_t(grid.index(c, row))] = NodeRole::kRigid;
}

TOONAMP_HOT void add_columns(const ArcsSettings& settings, const LatticeGrid& grid, const Rigid2& frame, glm::vec2 tangent,
                 const CentrePath& path, detail::GoalColumns& g, float thickness) {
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
  // A corner the object is too thick to follow (paper Fig. 21b: on a zigzag the outline crumples)
  // is rounded: the line bends no tighter than fold_radius (times the thickness). A recorded path
  // comes rounded already (min_radius); a driven one is rounded here, from the centre out.
  const float thick = std::isfinite(thickness) ? std::clamp(thickness, 0.25f, 4.f) : 1.f;
  const float h = thick * grid.cell_size, radius = thick * fold_radius(grid);
  if (path.min_radius() < radius && detail::bends_too_sharply(std::span(curve, std::size_t(grid.nx)), radius)) {
    float arc[kMaxLatticeSide];
    for (int c = 0; c < grid.nx; ++c) arc[c] = path.arc_of(float(c - mid) * lead * grid.cell_size);
    detail::limit_bend(std::span(curve, std::size_t(grid.nx)), std::span(arc, std::size_t(grid.nx)), mid, radius);
  }
  const std::span<const glm::vec2> line(curve, std::size_t(grid.nx));
  const glm::vec2 fallback = detail::safe_normalize(lead * tangent, row_dir);
  // Each node: its column's path point plus its rest distance from the line of action (times
  // `thickness`) along the normal; the targets move by strength · (that − the rigid frame's
  // place). Per column a line: at the line of action k·(path point − rigid place), one row down
  // k·(h·normal − rigid row step).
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
    const float stepx = h * -uy[c] - down.x, stepy = h * ux[c] - down.y;
    g.px[c] += k * at.x, g.py[c] += k * at.y;
    g.qx[c] += k * stepx, g.qy[c] += k * stepy;
  }
}

void apply(const ArcsSettings& settings, const LatticeGrid& grid, const Rigid2& frame, glm::vec2 tangent,
           const CentrePath& path, std::span<float> tx, std::span<float> ty, std::span<float> scratch, float thickness) {
  const float k = std::isfinite(settings.strength) ? std::clamp(settings.strength, 0.f, 1.f) : 0.f;
  if (k == 0.f || scratch.size() < std::size_t(4 * grid.nx)) return;
  detail::GoalColumns g;
  g.clear(grid.nx);
  add_columns(settings, grid, frame, tangent, path, g, thickness);
  detail::add_columns_to(grid, g, tx, ty);
}

}  // namespace toonamp::arcs
