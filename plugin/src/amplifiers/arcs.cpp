// Arcs: the line of action laid along the motion path (DESIGN.md §3.4, paper Fig. 16c).
#include "toonamp/amplifiers/arcs.h"

#include <algorithm>
#include <cmath>

#include "../line_of_action.h"
#include "../numeric.h"

namespace toonamp::arcs {

void mark_line_of_action(const LatticeGrid& grid, std::span<NodeRole> roles) {
  const int row = grid.line_of_action_row();
  for (int c = 0; c < grid.nx; ++c) roles[std::size_t(grid.index(c, row))] = NodeRole::kRigid;
}

void apply(const ArcsSettings& settings, const LatticeGrid& grid, const Rigid2& frame,
           glm::vec2 tangent, const CentrePath& path, std::span<float> tx, std::span<float> ty,
           std::span<float> scratch) {
  const float k = std::isfinite(settings.strength) ? std::clamp(settings.strength, 0.f, 1.f) : 0.f;
  if (k == 0.f || scratch.size() < std::size_t(2 * grid.nx)) return;
  // Which end of the row leads: the one the motion points to. Node order stays left to right, so
  // the object is never mirrored.
  const glm::vec2 row_dir = rotate(frame, glm::vec2(1.f, 0.f));
  const float lead = row_dir.x * tangent.x + row_dir.y * tangent.y >= 0.f ? 1.f : -1.f;
  auto* curve = reinterpret_cast<glm::vec2*>(scratch.data());
  const int mid = grid.nx / 2;
  for (int c = 0; c < grid.nx; ++c) {
    const float sigma = lead * float(c - mid) * grid.cell_size;
    glm::vec2 p = path.at_arc(sigma);
    if (!detail::finite(p)) p = apply(frame, grid.rest(c, grid.line_of_action_row()));
    curve[c] = p;
  }
  const std::span<const glm::vec2> line(curve, std::size_t(grid.nx));
  const glm::vec2 fallback = detail::safe_normalize(lead * tangent, row_dir);
  detail::tube_map(grid, line, 1.f, fallback, [&](int node, glm::vec2 q) {
    const int i = node % grid.nx, j = node / grid.nx;
    const glm::vec2 base = apply(frame, grid.rest(i, j));
    tx[std::size_t(node)] += k * (q.x - base.x);
    ty[std::size_t(node)] += k * (q.y - base.y);
  });
}

}  // namespace toonamp::arcs
