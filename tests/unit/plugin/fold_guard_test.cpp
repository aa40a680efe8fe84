// The goal-shape guard's one-pass estimate (inversion_guard.h) against doing what it replaces:
// blending toward the rest shape at each halving and counting thin cells.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "inversion_guard.h"
#include "toonamp/lattice.h"

namespace {

using namespace toonamp;

struct Case {
  LatticeGrid grid;
  std::vector<float> valid, rx, ry, tx, ty;  // rest shape turned by `angle` and moved; targets
  float c = 1.f, s = 0.f;
};

// A lattice bent and pinched at random, some of it folded; the rest shape carried by a rigid frame.
Case random_case(std::mt19937& rng) {
  std::uniform_int_distribution<int> cells(2, 20);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  Case k;
  const float size = 50.f + 150.f * (u(rng) + 1.f);
  k.grid = make_lattice_grid({0.f, 0.f}, {size, size * (0.5f + 0.5f * (u(rng) + 1.f))},
                             {.resolution = cells(rng), .margin = 0.f});
  const LatticeGrid& g = k.grid;
  const float angle = 3.f * u(rng);
  k.c = std::cos(angle), k.s = std::sin(angle);
  const float ox = 500.f * u(rng), oy = 500.f * u(rng);
  const float bend = 2.f * u(rng), pinch = 1.5f * u(rng), noise = g.cell_size * 0.6f * (u(rng) + 1.f);
  const std::size_t n = std::size_t(g.node_count());
  k.valid.assign(n, 0.f), k.rx.resize(n), k.ry.resize(n), k.tx.resize(n), k.ty.resize(n);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const std::size_t at = std::size_t(g.index(i, j));
      if (i + 1 < g.nx && j + 1 < g.ny) k.valid[at] = 1.f;
      const glm::vec2 p = g.rest(i, j);
      k.rx[at] = p.x, k.ry[at] = p.y;
      // In the rest frame: a bend (rows curl about a circle), a pinch toward the middle row, noise.
      const float fx = p.x / size - 0.5f, fy = p.y / size - 0.5f;
      const float qx = p.x + bend * size * fy * fy * std::sin(3.f * fx) + noise * u(rng);
      const float qy = p.y * (1.f - pinch * std::cos(4.f * fx)) + noise * u(rng);
      k.tx[at] = k.c * qx - k.s * qy + ox, k.ty[at] = k.s * qx + k.c * qy + oy;
      k.rx[at] = k.c * p.x - k.s * p.y + ox, k.ry[at] = k.s * p.x + k.c * p.y + oy;
    }
  return k;
}

// Thin cells of the blend toward rest at λ = 2^−h (h = 0: the targets themselves).
int thin_at(const Case& k, int h, float min_ratio) {
  const std::size_t n = k.tx.size();
  std::vector<float> x(n), y(n);
  const float lambda = std::ldexp(1.f, -h);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = k.rx[i] + lambda * (k.tx[i] - k.rx[i]);
    y[i] = k.ry[i] + lambda * (k.ty[i] - k.ry[i]);
  }
  return detail::count_thin_cells(k.grid, x.data(), y.data(), k.valid.data(), min_ratio);
}

// The first λ = 2^−h whose blend has no thin cell, by blending and counting.
int brute_force(const Case& k, float min_ratio) {
  for (int h = 0; h < detail::kBlendsEstimated; ++h)
    if (thin_at(k, h, min_ratio) == 0) return h;
  return detail::kBlendsEstimated;
}

TEST(FoldGuard, OnePassEstimateFindsTheBlendThatBlendingAndCountingFinds) {
  std::mt19937 rng(7);
  int agree = 0, folded = 0, sure = 0;
  constexpr int kCases = 3000;
  for (int t = 0; t < kCases; ++t) {
    const Case k = random_case(rng);
    bool is_sure = false;
    const int estimate =
        detail::first_unfolded_blend(k.grid, k.c, k.s, k.tx.data(), k.ty.data(), k.valid.data(), 0.05f, is_sure);
    const int brute = brute_force(k, 0.05f);
    folded += detail::count_thin_cells(k.grid, k.tx.data(), k.ty.data(), k.valid.data(), 0.05f) > 0;
    agree += estimate == brute;
    if (is_sure) {
      ++sure;
      // "Sure" must never be wrong: the blend at that halving really has no thin cell.
      ASSERT_EQ(thin_at(k, estimate, 0.05f), 0) << "case " << t;
    }
  }
  EXPECT_GT(folded, kCases / 4);  // the cases exercise the guard
  EXPECT_GT(sure, kCases / 4);
  EXPECT_GE(agree, kCases * 999 / 1000) << "the estimate differs from blending and counting too often";
}

TEST(FoldGuard, NaNTargetsNeverPassTheEstimate) {
  std::mt19937 rng(3);
  Case k = random_case(rng);
  k.tx[k.tx.size() / 2] = std::nanf("");
  bool sure = true;
  EXPECT_EQ(detail::first_unfolded_blend(k.grid, k.c, k.s, k.tx.data(), k.ty.data(), k.valid.data(), 0.05f, sure),
            detail::kBlendsEstimated);
  EXPECT_FALSE(sure);
}

// A 4×4-cell lattice at rest, every node fixed (kinematic) until a test frees some: the lattice
// guard's repair (release_thin_cells) and what it reads.
struct Repair {
  LatticeGrid g = make_lattice_grid({0.f, 0.f}, {40.f, 40.f}, {.resolution = 4, .margin = 0.f});
  std::size_t n = std::size_t(g.node_count());
  std::vector<float> tx = std::vector<float>(n), ty = std::vector<float>(n), fixed = std::vector<float>(n, 1.f),
                     vx = std::vector<float>(n, 0.f), vy = std::vector<float>(n, 0.f),
                     scratch = std::vector<float>(2 * n), valid = std::vector<float>(n, 0.f), x, y;
  float h = g.cell_size, limit = 0.02f * h * h, want = 0.035f * h * h;
  Repair() {
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const glm::vec2 r = g.rest(i, j);
        tx[std::size_t(g.index(i, j))] = r.x, ty[std::size_t(g.index(i, j))] = r.y;
        if (i + 1 < g.nx && j + 1 < g.ny) valid[std::size_t(g.index(i, j))] = 1.f;
      }
    x = tx, y = ty;
  }
  void release() {
    detail::release_thin_cells(g, detail::Release::kPartOfTheWay, limit, want, valid.data(), fixed.data(), tx.data(),
                               ty.data(), x.data(), y.data(), vx.data(), vy.data(), scratch.data());
  }
  float cell_area(int i, int j) const {
    const std::size_t a = std::size_t(g.index(i, j)), b = a + 1, c = a + std::size_t(g.nx), d = c + 1;
    return 0.5f * ((x[d] - x[a]) * (y[c] - y[b]) - (y[d] - y[a]) * (x[c] - x[b]));
  }
  void expect_no_thin_cell() const {
    for (int j = 0; j + 1 < g.ny; ++j)
      for (int i = 0; i + 1 < g.nx; ++i) EXPECT_GT(cell_area(i, j), limit) << "cell " << i << ", " << j;
  }
};

// The lattice guard's local repair, on a cell squashed flat the way the landing jelly's are (a
// free node driven down past its rigid neighbours): the free nodes go only part of the way back,
// the cell comes out above the limit, and a NaN node still comes back to its target.
TEST(FoldGuard, AThinCellsFreeNodesMoveOnlyPartOfTheWayBack) {
  Repair r;
  const std::size_t free = std::size_t(r.g.index(2, 2));  // the middle node, the only free one
  r.fixed[free] = 0.f;
  r.x[free] += 0.99f * r.h, r.y[free] += 0.99f * r.h;  // toward the far corner of its cell: 1 % of its area left
  r.vx[free] = 400.f, r.vy[free] = 500.f;
  ASSERT_LE(r.cell_area(2, 2), r.limit) << "the case is a thin cell";
  const float d0 = std::hypot(r.x[free] - r.tx[free], r.y[free] - r.ty[free]);
  r.release();
  r.expect_no_thin_cell();
  const float left = std::hypot(r.x[free] - r.tx[free], r.y[free] - r.ty[free]) / d0;
  EXPECT_GT(left, 0.5f) << "the node keeps most of its squash (all the way back pops it)";
  EXPECT_LT(left, 1.f);
  EXPECT_LT(std::fabs(r.vy[free]), 500.f) << "and loses some of its velocity";
  for (std::size_t k = 0; k < r.n; ++k)
    if (k != free) {
      EXPECT_TRUE(r.x[k] == r.tx[k] && r.y[k] == r.ty[k]) << "kinematic node " << k << " moved";
    }

  r.x[free] = std::nanf("");
  r.release();
  EXPECT_EQ(r.x[free], r.tx[free]);
  EXPECT_EQ(r.y[free], r.ty[free]);
  EXPECT_EQ(r.vx[free], 0.f);
}

// Thin cells side by side that share free nodes: the repair must not depend on which cell comes
// first, or a mirrored lattice comes out lopsided (cell by cell in order, the first cell's nodes
// moved and the second cell, no longer thin, kept its other node where it was).
TEST(FoldGuard, TheRepairOfThinCellsKeepsAMirroredLatticeMirrored) {
  Repair r;
  for (int i = 1; i <= 3; ++i) {  // the middle row's inner nodes pushed almost onto the row below
    const std::size_t k = std::size_t(r.g.index(i, 2));
    r.fixed[k] = 0.f, r.y[k] += 0.99f * r.h, r.vy[k] = 300.f;
  }
  r.release();
  const float cx = r.g.centre().x;
  for (int j = 0; j < r.g.ny; ++j)
    for (int i = 0; i < r.g.nx; ++i) {
      const std::size_t a = std::size_t(r.g.index(i, j)), b = std::size_t(r.g.index(r.g.nx - 1 - i, j));
      EXPECT_NEAR(r.x[a] - cx, cx - r.x[b], 1e-4f) << "node " << i << ", " << j;
      EXPECT_NEAR(r.y[a], r.y[b], 1e-4f) << "node " << i << ", " << j;
    }
  r.expect_no_thin_cell();
}

// The guards the world calls (inversion_guard.h), on the same lattice: a goal folded by a column
// pushed past its neighbour is bent back until no cell is thinner than kMinTargetRatio, and the
// next step, with nothing folded, leaves it be.
TEST(InversionGuard, AFoldedGoalIsBentBackTowardRest) {
  Repair r;
  for (int j = 0; j < r.g.ny; ++j) r.tx[std::size_t(r.g.index(2, j))] += 1.5f * r.h;  // column 2 past column 3
  ASSERT_GT(detail::count_thin_cells(r.g, r.tx.data(), r.ty.data(), r.valid.data(), detail::kMinTargetRatio), 0);
  std::vector<float> rx = r.x, ry = r.y;  // the rest shape (the lattice starts at rest)
  const detail::GuardedLattice l{r.g, r.valid.data(), rx, ry, r.tx, r.ty, r.x, r.y, r.vx, r.vy};
  bool folded = false;
  EXPECT_EQ(detail::guard_goal_shape(l, Rigid2{}, folded), detail::GuardAction::kBlended);
  EXPECT_TRUE(folded);
  EXPECT_EQ(detail::count_thin_cells(r.g, r.tx.data(), r.ty.data(), r.valid.data(), detail::kMinTargetRatio), 0);
  const float kept = r.tx[std::size_t(r.g.index(2, 0))] - rx[std::size_t(r.g.index(2, 0))];
  EXPECT_GT(kept, 0.1f * r.h) << "some of the bend stays";
  EXPECT_LT(kept, 1.5f * r.h);
  const std::vector<float> blended = r.tx;
  EXPECT_EQ(detail::guard_goal_shape(l, Rigid2{}, folded), detail::GuardAction::kNone);
  EXPECT_FALSE(folded);
  EXPECT_EQ(r.tx, blended);
}

// A cell the dynamics inverted: with a free node the guard repairs it locally (the other nodes
// stay); with every node fixed it cannot, and the whole lattice takes its goal shape, at rest.
TEST(InversionGuard, AnInvertedCellIsRepairedOrTheLatticeSnaps) {
  for (const bool free_node : {true, false}) {
    Repair r;
    const std::size_t k = std::size_t(r.g.index(2, 2));
    if (free_node) r.fixed[k] = 0.f;
    r.y[k] += 2.5f * r.h, r.vy[k] = 400.f;  // far past the row below: two cells inverted
    ASSERT_GT(detail::count_thin_cells(r.g, r.x.data(), r.y.data(), r.valid.data(), kMinCellAreaRatio), 0);
    std::vector<float> rx = r.tx, ry = r.ty;
    const detail::GuardedLattice l{r.g, r.valid.data(), rx, ry, r.tx, r.ty, r.x, r.y, r.vx, r.vy};
    EXPECT_EQ(detail::guard_lattice(l, Rigid2{}, r.fixed.data(), r.scratch),
              free_node ? detail::GuardAction::kRepaired : detail::GuardAction::kSnapped);
    r.expect_no_thin_cell();
    if (!free_node) {
      EXPECT_EQ(r.vy[k], 0.f);
    }
    for (std::size_t j = 0; j < r.n; ++j)
      if (j != k) {
        EXPECT_TRUE(r.x[j] == r.tx[j] && r.y[j] == r.ty[j]) << "node " << j << " moved";
      }
    EXPECT_EQ(detail::guard_lattice(l, Rigid2{}, r.fixed.data(), r.scratch), detail::GuardAction::kNone);
  }
}

}  // namespace
