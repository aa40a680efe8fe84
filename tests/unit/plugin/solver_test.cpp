// The shape-matching solver against analytic cases: the polar decomposition recovers a pure
// rotation exactly; a rigidly moved reference is reproduced; a big lattice's goals match a naive
// solve; a damped passive region decays.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "scene_helpers.h"

namespace toonamp {
namespace {

TEST(Solver, PolarDecompositionRecoversAPureRotation) {
  for (float a = -3.1f; a < 3.14f; a += 0.173f) {
    const float c = std::cos(a), s = std::sin(a);
    // A = R · S with S symmetric positive definite.
    const float s00 = 2.f, s01 = 0.3f, s11 = 0.7f;
    const glm::vec2 r = polar_rotation(c * s00 - s * s01, c * s01 - s * s11, s * s00 + c * s01, s * s01 + c * s11);
    EXPECT_NEAR(r.x, c, 1e-6f);
    EXPECT_NEAR(r.y, s, 1e-6f);
  }
  EXPECT_EQ(polar_rotation(0.f, 0.f, 0.f, 0.f), glm::vec2(1.f, 0.f));
  EXPECT_EQ(polar_rotation(1.f, 0.f, 0.f, -1.f), glm::vec2(1.f, 0.f));  // a reflection: no rotation
  const glm::vec2 big = polar_rotation(1e30f, -1e30f, 1e30f, 1e30f);
  EXPECT_TRUE(std::isfinite(big.x) && std::isfinite(big.y));
}

TEST(Solver, GoalsReproduceARigidMotionOfTheReference) {
  for (int w = 1; w <= kMaxRegionHalfWidth; ++w) {
    const LatticeGrid g = make_lattice_grid({100.f, 200.f}, {180.f, 250.f}, {.resolution = 10});
    const std::size_t n = std::size_t(g.node_count());
    std::vector<float> qx(n), qy(n), x(n), y(n), gx(n), gy(n);
    const Rigid2 t = about_pivot(0.9f, {140.f, 225.f}, {35.f, -12.f});
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const std::size_t k = std::size_t(g.index(i, j));
        const glm::vec2 q = g.rest(i, j) + glm::vec2(0.1f * float(j * j), 0.05f * float(i));  // any shape
        qx[k] = q.x, qy[k] = q.y;
        const glm::vec2 p = apply(t, q);
        x[k] = p.x, y[k] = p.y;
      }
    ShapeMatcher m;
    m.resize(g.nx, g.ny);
    m.goals(w, x, y, qx, qy, gx, gy);
    for (std::size_t k = 0; k < n; ++k) {
      EXPECT_NEAR(gx[k], x[k], 2e-3f) << "w=" << w << " node " << k;
      EXPECT_NEAR(gy[k], y[k], 2e-3f);
    }
  }
}

// The kernel against the maths done naively in double precision (each region's fit, each node's
// average of its regions' predictions) on lattices big enough for the chunked passes (> 128
// nodes), with a non-rigid shape: every chunk boundary and both lattice ends are checked.
TEST(Solver, GoalsOfABigLatticeMatchANaiveSolve) {
  for (const glm::vec2 size : {glm::vec2(400.f, 400.f), glm::vec2(400.f, 230.f)})
    for (int w = 1; w <= kMaxRegionHalfWidth; ++w) {
      const LatticeGrid g = make_lattice_grid({-50.f, 20.f}, size, {.resolution = 40});
      const std::size_t n = std::size_t(g.node_count());
      ASSERT_GT(n, 2 * 128u);
      std::vector<float> qx(n), qy(n), x(n), y(n), gx(n), gy(n);
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
          const std::size_t k = std::size_t(g.index(i, j));
          const glm::vec2 q = g.rest(i, j);
          qx[k] = q.x, qy[k] = q.y;
          x[k] = q.x + 6.f * std::sin(0.31f * float(j) + 0.1f * float(i)) + 0.02f * float(i * j);
          y[k] = q.y + 5.f * std::cos(0.23f * float(i)) - 0.03f * float(j * j);
        }
      ShapeMatcher m;
      m.resize(g.nx, g.ny);
      m.goals(w, x, y, qx, qy, gx, gy);
      // Each region's rotation (c, s) and translation t, so that its prediction of node k is R·q_k + t.
      std::vector<double> rc(n), rs(n), rtx(n), rty(n);
      const auto box = [&](int i, int j, auto&& f) {
        for (int b = std::max(j - w, 0); b <= std::min(j + w, g.ny - 1); ++b)
          for (int a = std::max(i - w, 0); a <= std::min(i + w, g.nx - 1); ++a) f(std::size_t(g.index(a, b)));
      };
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
          double cnt = 0, px = 0, py = 0, sx = 0, sy = 0;
          box(i, j, [&](std::size_t k) { cnt += 1, px += x[k], py += y[k], sx += qx[k], sy += qy[k]; });
          px /= cnt, py /= cnt, sx /= cnt, sy /= cnt;
          double a = 0, b = 0;
          box(i, j, [&](std::size_t k) {
            const double ux = x[k] - px, uy = y[k] - py, vx = qx[k] - sx, vy = qy[k] - sy;
            a += ux * vx + uy * vy, b += uy * vx - ux * vy;
          });
          const double r = std::sqrt(a * a + b * b);
          const std::size_t k = std::size_t(g.index(i, j));
          rc[k] = a / r, rs[k] = b / r;
          rtx[k] = px - (rc[k] * sx - rs[k] * sy), rty[k] = py - (rs[k] * sx + rc[k] * sy);
        }
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
          const std::size_t k = std::size_t(g.index(i, j));
          double cnt = 0, ex = 0, ey = 0;
          box(i, j, [&](std::size_t r) {
            cnt += 1;
            ex += rc[r] * qx[k] - rs[r] * qy[k] + rtx[r], ey += rs[r] * qx[k] + rc[r] * qy[k] + rty[r];
          });
          EXPECT_NEAR(gx[k], ex / cnt, 2e-3) << "w=" << w << " ny=" << g.ny << " node " << k;
          EXPECT_NEAR(gy[k], ey / cnt, 2e-3) << "w=" << w << " ny=" << g.ny << " node " << k;
        }
    }
}

TEST(Solver, GoalsPullADisplacedNodeBack) {
  const LatticeGrid g = make_lattice_grid({0.f, 0.f}, {60.f, 60.f}, {.resolution = 6});
  const std::size_t n = std::size_t(g.node_count());
  std::vector<float> qx(n), qy(n), gx(n), gy(n);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const std::size_t k = std::size_t(g.index(i, j));
      qx[k] = g.rest(i, j).x, qy[k] = g.rest(i, j).y;
    }
  std::vector<float> x = qx, y = qy;
  const std::size_t c = std::size_t(g.index(g.nx / 2, g.ny / 2));
  x[c] += 5.f;
  ShapeMatcher m;
  m.resize(g.nx, g.ny);
  m.goals(1, x, y, qx, qy, gx, gy);
  EXPECT_LT(gx[c], x[c] - 2.f);  // the goal is back toward rest
  EXPECT_GT(gx[c], qx[c]);       // but the region average keeps some of it
}

TEST(Solver, DampedPassiveRegionDecays) {
  // A still object whose passive nodes start displaced: the amplitude decays to nothing.
  World w;
  ObjectDesc d;
  d.strokes = test::square({0.f, 0.f}, 100.f);
  d.amplifiers.follow_through.enabled = true;
  d.motion = test::translation({{0.f, 0.f}, {0.f, 0.f}}, 1.f);
  ObjectId id;
  ASSERT_TRUE(w.create_object(d, id).ok());
  // Kick it: a fast motion that stops dead, then watch the passive corner.
  ObjectDesc kick = d;
  kick.motion.translation = {{0.f, {0.f, 0.f}}, {0.1f, {40.f, 0.f}}, {4.f, {40.f, 0.f}}};
  ObjectId k;
  ASSERT_TRUE(w.create_object(kick, k).ok());
  const LatticeGrid g = w.lattice(k).grid;
  const std::size_t corner = std::size_t(g.index(g.nx - 1, 0));
  std::vector<float> amp;
  for (int s = 0; s < 360; ++s) {
    w.step(1.f / 120.f);
    const LatticeView v = w.lattice(k);
    if (s >= 12) amp.push_back(std::fabs(v.x[corner] - (v.rest_x[corner] + 40.f)));
  }
  float first = 0.f, last = 0.f;
  for (std::size_t i = 0; i < 60; ++i) first = std::max(first, amp[i]);
  for (std::size_t i = amp.size() - 60; i < amp.size(); ++i) last = std::max(last, amp[i]);
  EXPECT_GT(first, 1.f);
  EXPECT_LT(last, 0.02f * first);
  // The still object never moved.
  const LatticeView still = w.lattice(id);
  for (std::size_t i = 0; i < still.x.size(); ++i) EXPECT_NEAR(still.x[i], still.rest_x[i], 1e-3f);
}

}  // namespace
}  // namespace toonamp
