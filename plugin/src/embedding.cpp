// Embedding stroke points and sprite vertices in the lattice (bilinear, DESIGN.md §2).
// Before any #include (see simd.h): hot loops vectorised at any build type.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("O3", "no-trapping-math")
#endif

#include "toonamp/embedding.h"

#include <algorithm>
#include <cmath>

namespace toonamp {

void embed_points(const LatticeGrid& g, std::span<const glm::vec2> points, Embedding& out) {
  const std::size_t n = points.size();
  out.cell.resize(n);
  out.fx.resize(n);
  out.fy.resize(n);
  const float inv_h = 1.f / g.cell_size;
  const float max_i = float(g.nx - 2), max_j = float(g.ny - 2);
  for (std::size_t k = 0; k < n; ++k) {
    glm::vec2 p = points[k];
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) p = g.centre();
    const float gx = std::clamp((p.x - g.origin.x) * inv_h, 0.f, max_i + 1.f);
    const float gy = std::clamp((p.y - g.origin.y) * inv_h, 0.f, max_j + 1.f);
    const float ci = std::min(std::floor(gx), max_i), cj = std::min(std::floor(gy), max_j);
    out.cell[k] = std::uint32_t(cj) * std::uint32_t(g.nx - 1) + std::uint32_t(ci);
    out.fx[k] = gx - ci;
    out.fy[k] = gy - cj;
  }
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

void deform_points(const Embedding& e, std::span<const float> coeffs, std::span<glm::vec2> out) {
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
