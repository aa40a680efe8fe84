// The lattice: sizing the grid, painting roles, cell areas.
#include "toonamp/lattice.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace toonamp {
namespace {

int even_cells(float extent, float h) {
  int c = int(std::ceil(extent / h - 1e-4f));
  c = std::max(c, 2);
  if (c % 2) ++c;
  return c;
}

glm::vec2 finite_or_zero(glm::vec2 p) {
  return {std::isfinite(p.x) ? p.x : 0.f, std::isfinite(p.y) ? p.y : 0.f};
}

}  // namespace

LatticeGrid make_lattice_grid(glm::vec2 lo, glm::vec2 hi, const LatticeSettings& settings) {
  lo = finite_or_zero(lo);
  hi = finite_or_zero(hi);
  const glm::vec2 a = glm::min(lo, hi), b = glm::max(lo, hi);
  const glm::vec2 size = b - a;
  const float longer = std::max({size.x, size.y, 1.f});
  float h = settings.cell_size > 0.f && std::isfinite(settings.cell_size)
                ? settings.cell_size
                : longer / float(std::clamp(settings.resolution, 2, kMaxLatticeSide - 1));
  h = std::max(h, 1e-3f * longer);
  // Far from the origin a float resolves less: keep cells thousands of ulps wide.
  const glm::vec2 mid = 0.5f * (a + b);
  h = std::max(h, 1e-4f * std::max(std::fabs(mid.x), std::fabs(mid.y)));
  const float margin_cells =
      std::isfinite(settings.margin) ? std::clamp(settings.margin, 0.f, 8.f) : 0.5f;
  LatticeGrid g;
  for (int attempt = 0; attempt < 64; ++attempt) {
    const float m = margin_cells * h;
    const int cx = even_cells(size.x + 2.f * m, h), cy = even_cells(size.y + 2.f * m, h);
    if (std::max(cx, cy) + 1 <= kMaxLatticeSide) {
      g.nx = cx + 1;
      g.ny = cy + 1;
      break;
    }
    h *= float(std::max(cx, cy) + 2) / float(kMaxLatticeSide - 1);
  }
  if (g.nx == 0) g.nx = g.ny = kMaxLatticeSide;  // unreachable: the loop always converges
  g.cell_size = h;
  const glm::vec2 centre = 0.5f * (a + b);
  g.origin = centre - h * glm::vec2(float(g.nx / 2), float(g.ny / 2));
  return g;
}

Status paint_roles(const LatticeGrid& grid, std::span<const glm::vec2> polygon, NodeRole role,
                   std::span<NodeRole> roles) {
  if (polygon.size() < 3)
    return {StatusCode::kInvalidArgument, "paint_roles: the polygon needs at least 3 points, got " +
                                              std::to_string(polygon.size())};
  for (std::size_t i = 0; i < polygon.size(); ++i)
    if (!std::isfinite(polygon[i].x) || !std::isfinite(polygon[i].y))
      return {StatusCode::kInvalidArgument, "paint_roles: polygon point " + std::to_string(i) + " is not finite"};
  if (roles.size() != std::size_t(grid.node_count()))
    return {StatusCode::kInvalidArgument, "paint_roles: roles span does not match the lattice"};
  // A node on the outline counts as inside: the crossing rule alone takes a left edge and leaves a
  // right one, so a box drawn through a column of nodes on each side painted one of them only
  // (the sprite sample's rigid base: its jelly squashed lopsided).
  const float on_edge = 1e-3f * grid.cell_size;
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i < grid.nx; ++i) {
      const glm::vec2 p = grid.rest(i, j);
      bool inside = false;
      for (std::size_t a = 0, b = polygon.size() - 1; a < polygon.size(); b = a++) {
        const glm::vec2 pa = polygon[a], pb = polygon[b];
        if ((pa.y > p.y) != (pb.y > p.y) &&
            p.x < (pb.x - pa.x) * (p.y - pa.y) / (pb.y - pa.y) + pa.x)
          inside = !inside;
        if (p.x < std::min(pa.x, pb.x) - on_edge || p.x > std::max(pa.x, pb.x) + on_edge ||
            p.y < std::min(pa.y, pb.y) - on_edge || p.y > std::max(pa.y, pb.y) + on_edge)
          continue;  // (far from this edge: the common case, without a division)
        const glm::vec2 e = pb - pa;
        const float len2 = glm::dot(e, e);
        const float s = len2 > 0.f ? std::clamp(glm::dot(p - pa, e) / len2, 0.f, 1.f) : 0.f;
        if (glm::length(p - (pa + s * e)) <= on_edge) {
          inside = true;
          break;
        }
      }
      if (inside) roles[std::size_t(grid.index(i, j))] = role;
    }
  return {};
}

Status paint_roles(const LatticeGrid& grid, const RoleMask& mask, NodeRole role,
                   std::span<NodeRole> roles) {
  if (mask.width < 0 || mask.height < 0 ||
      mask.pixels.size() != std::size_t(mask.width) * std::size_t(mask.height))
    return {StatusCode::kInvalidArgument, "paint_roles: mask is " + std::to_string(mask.width) + "x" +
                                              std::to_string(mask.height) + " but has " +
                                              std::to_string(mask.pixels.size()) + " pixels"};
  if (!(mask.pixel_size > 0.f) || !std::isfinite(mask.pixel_size) || !std::isfinite(mask.origin.x) ||
      !std::isfinite(mask.origin.y))
    return {StatusCode::kInvalidArgument, "paint_roles: mask pixel_size must be > 0 and origin finite"};
  if (roles.size() != std::size_t(grid.node_count()))
    return {StatusCode::kInvalidArgument, "paint_roles: roles span does not match the lattice"};
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i < grid.nx; ++i) {
      const glm::vec2 q = (grid.rest(i, j) - mask.origin) / mask.pixel_size;
      const float fx = std::floor(q.x), fy = std::floor(q.y);
      if (fx < 0.f || fy < 0.f || fx >= float(mask.width) || fy >= float(mask.height)) continue;
      if (mask.pixels[std::size_t(fy) * std::size_t(mask.width) + std::size_t(fx)])
        roles[std::size_t(grid.index(i, j))] = role;
    }
  return {};
}

float cell_area(const LatticeGrid& g, std::span<const float> x, std::span<const float> y, int i,
                int j) {
  const std::size_t a = std::size_t(g.index(i, j)), b = a + 1, c = a + std::size_t(g.nx), d = c + 1;
  // Half the cross product of the diagonals (a→d) × (b→c) = the quad's signed area.
  return 0.5f * ((x[d] - x[a]) * (y[c] - y[b]) - (y[d] - y[a]) * (x[c] - x[b]));
}

float min_cell_area_ratio(const LatticeGrid& g, std::span<const float> x, std::span<const float> y) {
  const float rest = g.cell_size * g.cell_size;
  float m = 1e30f;
  for (int j = 0; j + 1 < g.ny; ++j)
    for (int i = 0; i + 1 < g.nx; ++i) {
      const float a = cell_area(g, x, y, i, j) / rest;
      if (!std::isfinite(a)) return -1.f;
      m = std::min(m, a);
    }
  return m;
}

float lattice_area(const LatticeGrid& g, std::span<const float> x, std::span<const float> y) {
  double s = 0.0;
  for (int j = 0; j + 1 < g.ny; ++j)
    for (int i = 0; i + 1 < g.nx; ++i) s += double(cell_area(g, x, y, i, j));
  return float(s);
}

}  // namespace toonamp
