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

// ---------------------------------------------------------------------------------------------
// Internal fast path for the per-step inversion checks (see lattice_kernels.h).
#include "lattice_kernels.h"
#include "simd.h"

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC push_options
#pragma GCC optimize("O3", "no-trapping-math")
#endif

namespace toonamp::detail {

TOONAMP_CLONES int count_thin_cells(const LatticeGrid& g, const float* __restrict x, const float* __restrict y,
                     const float* __restrict valid, float min_ratio) {
  const std::size_t n = std::size_t(g.node_count()), nx = std::size_t(g.nx);
  const float limit = min_ratio * g.cell_size * g.cell_size;
  int thin = 0;
  for (std::size_t i = 0; i + nx + 1 < n; ++i) {
    const float a = 0.5f * ((x[i + nx + 1] - x[i]) * (y[i + nx] - y[i + 1]) -
                            (y[i + nx + 1] - y[i]) * (x[i + nx] - x[i + 1]));
    // NaN compares false: counted as thin.
    thin += (valid[i] > 0.f && !(a > limit)) ? 1 : 0;
  }
  return thin;
}

TOONAMP_CLONES int first_unfolded_blend(const LatticeGrid& g, float c, float s, const float* __restrict x,
                                           const float* __restrict y, const float* __restrict valid,
                                           float min_ratio, bool& sure) {
  sure = false;
  const std::size_t n = std::size_t(g.node_count()), nx = std::size_t(g.nx);
  if (n <= nx + 1) return 0;
  const std::size_t cells = n - nx - 1;
  const float h = g.cell_size, rest = h * h;
  const float c0 = rest - min_ratio * rest;  // the area's margin at λ = 0
  // The rest cell's diagonals (h, h) and (−h, h), turned.
  const float d1bx = h * (c - s), d1by = h * (s + c), d2bx = -h * (c + s), d2by = h * (c - s);
  // The smallest margin at each λ, over 16 lanes of cells (a plain `m = min(m, v)` reduction does
  // not vectorise without fast-math).
  float m[kBlendsEstimated][16];
  for (auto& row : m)
    for (float& v : row) v = 1e30f;
  const auto margins = [&](std::size_t i, float* out) __attribute__((always_inline)) {
    // area(λ) − limit = c0 + λ·(a1 + λ·a2), with e the diagonals' change from rest to the targets.
    const float d1ex = (x[i + nx + 1] - x[i]) - d1bx, d1ey = (y[i + nx + 1] - y[i]) - d1by;
    const float d2ex = (x[i + nx] - x[i + 1]) - d2bx, d2ey = (y[i + nx] - y[i + 1]) - d2by;
    float a1 = 0.5f * ((d1bx * d2ey - d1by * d2ex) + (d1ex * d2by - d1ey * d2bx));
    float a2 = 0.5f * (d1ex * d2ey - d1ey * d2ex);
    // Once per cell rather than per λ: a cell that is no cell always passes (its margin stays
    // c0), a NaN always fails.
    const bool ok = valid[i] > 0.f, nan = !(a1 == a1) || !(a2 == a2);
    a1 = ok ? (nan ? -1e30f : a1) : 0.f;
    a2 = ok && !nan ? a2 : 0.f;
    float lambda = 2.f;
    for (int k = 0; k < kBlendsEstimated; ++k) {
      lambda *= 0.5f;  // 1, ½, ¼, …
      out[k] = c0 + lambda * (a1 + lambda * a2);
    }
  };
  std::size_t i = 0;
  for (; i + 16 <= cells; i += 16) {
    TOONAMP_IVDEP for (int l = 0; l < 16; ++l) {
      float q[kBlendsEstimated];
      margins(i + std::size_t(l), q);
      for (int k = 0; k < kBlendsEstimated; ++k) m[k][l] = q[k] < m[k][l] ? q[k] : m[k][l];
    }
  }
  for (; i < cells; ++i) {
    float q[kBlendsEstimated];
    margins(i, q);
    for (int k = 0; k < kBlendsEstimated; ++k) m[k][0] = q[k] < m[k][0] ? q[k] : m[k][0];
  }
  for (int k = 0; k < kBlendsEstimated; ++k) {
    float least = 1e30f;
    for (float v : m[k]) least = v < least ? v : least;
    if (least > 0.f) {
      sure = least > 0.01f * rest;
      return k;
    }
  }
  return kBlendsEstimated;
}

// Part of the way first, not to the targets: that popped the landing jelly's squash (sample
// `sprite`) back by nearly two cells in one step. Every cell judged on the positions as they
// came, then every node moved by the most its cells ask: cell by cell in order, a node shared by
// two thin cells went where the first one sent it, so a mirrored lattice came out lopsided. To
// the targets, in order (each cell sees what the one before moved), for what that does not
// repair: a goal that jumps (arcs turning the row round) thins cells faster than part of the way
// can follow. The areas come from one vectorised pass; only thin cells, and the cells after one
// whose nodes moved, are looked at again. (Objects of the frame benchmark repair ~30 lattices a
// frame, some in 10 or more rounds.)
TOONAMP_CLONES int release_thin_cells(const LatticeGrid& g, Release how, float limit, float want,
                                       const float* __restrict valid, const float* __restrict kind,
                                       const float* __restrict tx, const float* __restrict ty, float* __restrict x,
                                       float* __restrict y, float* __restrict vx, float* __restrict vy,
                                       float* __restrict scratch) {
  const std::size_t nx = std::size_t(g.nx), n = std::size_t(g.node_count());
  if (n <= nx + 1) return 0;
  const std::size_t cells = n - nx - 1;
  float* __restrict ar = scratch;      // per cell: its area, or −1 to look again
  float* __restrict t = scratch + n;   // per node: how far it moves (part of the way)
  int thin = 0;
  TOONAMP_IVDEP for (std::size_t i = 0; i < cells; ++i) {
    const float a = 0.5f * ((x[i + nx + 1] - x[i]) * (y[i + nx] - y[i + 1]) -
                            (y[i + nx + 1] - y[i]) * (x[i + nx] - x[i + 1]));
    const float v = valid[i] > 0.f ? (a == a ? a : -1.f) : 1e30f;  // (a NaN area is thin)
    ar[i] = v;
    thin += v > limit ? 0 : 1;
  }
  if (thin == 0) return 0;
  const auto area = [&](const std::size_t* k, float f) {  // the free corners moved by f toward their targets
    float px[4], py[4];
    for (int c = 0; c < 4; ++c) {
      const float m = kind[k[c]] == 0.f ? f : 0.f;
      px[c] = x[k[c]] + m * (tx[k[c]] - x[k[c]]);
      py[c] = y[k[c]] + m * (ty[k[c]] - y[k[c]]);
    }
    return 0.5f * ((px[3] - px[0]) * (py[2] - py[1]) - (py[3] - py[0]) * (px[2] - px[1]));
  };
  if (how == Release::kToTargets) {
    for (std::size_t i = 0; i < cells; ++i) {
      if (ar[i] > limit) continue;
      const std::size_t k[4] = {i, i + 1, i + nx, i + nx + 1};
      if (ar[i] < 0.f && area(k, 0.f) > limit) continue;  // looked at again: fine after all
      for (std::size_t c : k)
        if (kind[c] == 0.f) x[c] = tx[c], y[c] = ty[c], vx[c] = vy[c] = 0.f;
      for (std::size_t c : {i + 1, i + nx - 1, i + nx, i + nx + 1})  // the later cells on those nodes
        if (c < cells && ar[c] < 1e30f) ar[c] = -1.f;
    }
    return thin;
  }
  std::fill(t, t + n, 0.f);
  for (std::size_t i = 0; i < cells; ++i) {
    if (ar[i] > limit) continue;
    const std::size_t k[4] = {i, i + 1, i + nx, i + nx + 1};
    float f = 1.f;
    for (int s = 1; s < 16; ++s)
      if (area(k, float(s) / 16.f) >= want) {
        f = float(s) / 16.f;
        break;
      }
    for (std::size_t c : k) t[c] = std::max(t[c], f);
  }
  for (std::size_t c = 0; c < n; ++c) {
    if (kind[c] != 0.f || t[c] == 0.f) continue;
    if (t[c] < 1.f) {
      x[c] += t[c] * (tx[c] - x[c]), y[c] += t[c] * (ty[c] - y[c]);
      vx[c] *= 1.f - t[c], vy[c] *= 1.f - t[c];
    } else {  // (exactly, so that a NaN node comes back)
      x[c] = tx[c], y[c] = ty[c], vx[c] = vy[c] = 0.f;
    }
  }
  return thin;
}

}  // namespace toonamp::detail

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC pop_options
#endif
