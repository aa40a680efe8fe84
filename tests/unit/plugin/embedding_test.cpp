// Embedding: the rest pose is reproduced; any affine map of the lattice maps the points exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <glm/geometric.hpp>

#include "toonamp/embedding.h"

namespace toonamp {
namespace {

TEST(Embedding, RestAndAffineDeformationsAreExact) {
  const LatticeGrid g = make_lattice_grid({0.f, 0.f}, {90.f, 50.f}, {.resolution = 9});
  std::vector<glm::vec2> pts;
  for (int i = 0; i < 200; ++i) pts.push_back({float(i % 20) * 4.6f, float(i / 20) * 5.1f});
  pts.push_back({-1000.f, 0.f});  // outside: clamped onto the lattice
  pts.push_back({NAN, 1.f});      // not finite: the centre
  Embedding e;
  embed_points(g, pts, e);
  ASSERT_EQ(e.size(), pts.size());
  std::vector<float> x, y;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) x.push_back(g.rest(i, j).x), y.push_back(g.rest(i, j).y);
  std::vector<float> coeffs(std::size_t(g.cell_count()) * 8);
  std::vector<glm::vec2> out(pts.size());
  bilinear_coefficients(g, x, y, coeffs);
  deform_points(e, coeffs, out);
  for (std::size_t i = 0; i < 200; ++i) EXPECT_NEAR(glm::length(out[i] - pts[i]), 0.f, 1e-3f);
  EXPECT_NEAR(out[200].x, g.origin.x, 1e-3f);
  EXPECT_NEAR(glm::length(out[201] - g.centre()), 0.f, 1e-3f);
  // Affine: p' = M p + t.
  const float m00 = 1.2f, m01 = 0.3f, m10 = -0.4f, m11 = 0.9f;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const float a = x[k], b = y[k];
    x[k] = m00 * a + m01 * b + 7.f;
    y[k] = m10 * a + m11 * b - 3.f;
  }
  bilinear_coefficients(g, x, y, coeffs);
  deform_points(e, coeffs, out);
  for (std::size_t i = 0; i < 200; ++i) {
    EXPECT_NEAR(out[i].x, m00 * pts[i].x + m01 * pts[i].y + 7.f, 2e-3f);
    EXPECT_NEAR(out[i].y, m10 * pts[i].x + m11 * pts[i].y - 3.f, 2e-3f);
  }
}

}  // namespace
}  // namespace toonamp
