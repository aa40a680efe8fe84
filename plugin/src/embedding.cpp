// Embedding stroke points and sprite vertices in the lattice, bilinear (docs/ARCHITECTURE.md).

#include "toonamp/embedding.h"

#include "simd.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace toonamp {

namespace {

// Branch-free (so it vectorises): grid coordinates clamped onto the lattice, a non-finite point at
// the centre.
TOONAMP_CLONES void embed_kernel(const float* __restrict px, std::size_t n, float ox, float oy, float inv_h,
                                 float max_i, float max_j, float mid_i, float mid_j, std::int32_t cw,
                                 std::int32_t* __restrict cell, float* __restrict fx, float* __restrict fy) {
  for (std::size_t k = 0; k < n; ++k) {
    float gx = (px[2 * k] - ox) * inv_h, gy = (px[2 * k + 1] - oy) * inv_h;
    const bool ok = std::fabs(gx) + std::fabs(gy) < 1e30f;  // false for NaN and inf
    gx = ok ? gx : mid_i;
    gy = ok ? gy : mid_j;
    gx = gx < 0.f ? 0.f : (gx > max_i + 1.f ? max_i + 1.f : gx);
    gy = gy < 0.f ? 0.f : (gy > max_j + 1.f ? max_j + 1.f : gy);
    float ci = float(std::int32_t(gx)), cj = float(std::int32_t(gy));  // gx ≥ 0: truncation is floor
    ci = ci > max_i ? max_i : ci;
    cj = cj > max_j ? max_j : cj;
    cell[k] = std::int32_t(cj) * cw + std::int32_t(ci);
    fx[k] = gx - ci;
    fy[k] = gy - cj;
  }
}

}  // namespace

void embed_points(const LatticeGrid& g, std::span<const glm::vec2> points, Embedding& out) {
  const std::size_t n = points.size();
  out.cell.resize(n);
  out.fx.resize(n);
  out.fy.resize(n);
  static_assert(sizeof(glm::vec2) == 2 * sizeof(float) && sizeof(std::uint32_t) == sizeof(std::int32_t));
  embed_kernel(reinterpret_cast<const float*>(points.data()), n, g.origin.x, g.origin.y, 1.f / g.cell_size,
               float(g.nx - 2), float(g.ny - 2), float(g.nx / 2), float(g.ny / 2), g.nx - 1,
               reinterpret_cast<std::int32_t*>(out.cell.data()), out.fx.data(), out.fy.data());
}

void bilinear_coefficients(const LatticeGrid& g, std::span<const float> x, std::span<const float> y,
                           std::span<float> coeffs) {
  const int cw = g.nx - 1;
  for (int j = 0; j + 1 < g.ny; ++j) {
    const float* x0 = x.data() + std::size_t(j) * std::size_t(g.nx);
    const float* y0 = y.data() + std::size_t(j) * std::size_t(g.nx);
    const float* x1 = x0 + g.nx;
    const float* y1 = y0 + g.nx;
    float* c = coeffs.data() + std::size_t(j) * std::size_t(cw) * 8;
    for (int i = 0; i < cw; ++i, c += 8) {
      c[0] = x0[i];
      c[1] = y0[i];
      c[2] = x0[i + 1] - x0[i];
      c[3] = y0[i + 1] - y0[i];
      c[4] = x1[i] - x0[i];
      c[5] = y1[i] - y0[i];
      c[6] = (x1[i + 1] - x1[i]) - (x0[i + 1] - x0[i]);
      c[7] = (y1[i + 1] - y1[i]) - (y0[i + 1] - y0[i]);
    }
  }
}

std::pmr::vector<std::uint32_t> used_cells(const Embedding& e, std::pmr::memory_resource* memory) {
  std::pmr::vector<std::uint32_t> c(e.cell.begin(), e.cell.end(), memory);
  std::sort(c.begin(), c.end());
  c.erase(std::unique(c.begin(), c.end()), c.end());
  return c;
}

void bilinear_coefficients(const LatticeGrid& g, std::span<const float> x, std::span<const float> y,
                           std::span<const std::uint32_t> cells, std::span<float> coeffs) {
  const std::uint32_t cw = std::uint32_t(g.nx - 1);
  // The cells come sorted (used_cells), so most lie in the row of the one before: a division only
  // when the row changes (one per cell cost more than the coefficients themselves).
  std::uint32_t row = 0, row_start = 0;
  for (const std::uint32_t cell : cells) {
    if (cell < row_start || cell - row_start >= cw) row = cell / cw, row_start = row * cw;
    const std::size_t i = cell - row_start, j = row;
    const std::size_t a = j * std::size_t(g.nx) + i, b = a + 1, c = a + std::size_t(g.nx), d = c + 1;
    float* k = coeffs.data() + std::size_t(cell) * 8;
    k[0] = x[a];
    k[1] = y[a];
    k[2] = x[b] - x[a];
    k[3] = y[b] - y[a];
    k[4] = x[c] - x[a];
    k[5] = y[c] - y[a];
    k[6] = (x[d] - x[c]) - (x[b] - x[a]);
    k[7] = (y[d] - y[c]) - (y[b] - y[a]);
  }
}

TOONAMP_CLONES void deform_points(const Embedding& e, std::span<const float> coeffs, std::span<glm::vec2> out) {
  const std::size_t n = e.size();
  const std::uint32_t* cell = e.cell.data();
  const float* fx = e.fx.data();
  const float* fy = e.fy.data();
  const float* k = coeffs.data();
  glm::vec2* o = out.data();
  for (std::size_t p = 0; p < n; ++p) {
    const float* c = k + std::size_t(cell[p]) * 8;
    const float u = fx[p], v = fy[p];
    // a + u·b + v·(c + u·d): the bilinear blend of the cell's four nodes.
    o[p].x = c[0] + u * c[2] + v * (c[4] + u * c[6]);
    o[p].y = c[1] + u * c[3] + v * (c[5] + u * c[7]);
  }
}

}  // namespace toonamp
