// The lattice: sizing (odd node counts, square cells, degenerate boxes), painting, areas.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "toonamp/lattice.h"

namespace toonamp {
namespace {

TEST(Lattice, GridCoversTheBoxWithSquareCellsAndOddCounts) {
  const LatticeGrid g = make_lattice_grid({10.f, 20.f}, {110.f, 60.f}, {.resolution = 10});
  EXPECT_EQ(g.nx % 2, 1);
  EXPECT_EQ(g.ny % 2, 1);
  EXPECT_FLOAT_EQ(g.cell_size, 10.f);
  EXPECT_LE(g.origin.x, 10.f - 0.5f * g.cell_size + 1e-4f);
  EXPECT_GE(g.rest(g.nx - 1, g.ny - 1).x, 110.f + 0.5f * g.cell_size - 1e-4f);
  EXPECT_GE(g.rest(g.nx - 1, g.ny - 1).y, 60.f);
  EXPECT_NEAR(g.centre().x, 60.f, 1e-4f);
  EXPECT_NEAR(g.centre().y, 40.f, 1e-4f);
  const LatticeGrid c = make_lattice_grid({0.f, 0.f}, {100.f, 100.f}, {.cell_size = 25.f, .margin = 0.f});
  EXPECT_FLOAT_EQ(c.cell_size, 25.f);
  EXPECT_EQ(c.nx, 5);
}

TEST(Lattice, DegenerateBoxesStillGetAGrid) {
  for (auto [lo, hi] : {std::pair{glm::vec2(5.f, 5.f), glm::vec2(5.f, 5.f)},
                        std::pair{glm::vec2(0.f, 0.f), glm::vec2(100.f, 0.f)},
                        std::pair{glm::vec2(NAN, 0.f), glm::vec2(1.f, INFINITY)},
                        std::pair{glm::vec2(10.f, 10.f), glm::vec2(-10.f, -10.f)}}) {
    const LatticeGrid g = make_lattice_grid(lo, hi, {});
    EXPECT_GE(g.nx, 3);
    EXPECT_GE(g.ny, 3);
    EXPECT_GT(g.cell_size, 0.f);
    EXPECT_TRUE(std::isfinite(g.origin.x) && std::isfinite(g.origin.y));
  }
  const LatticeGrid huge = make_lattice_grid({0.f, 0.f}, {1e5f, 10.f}, {.cell_size = 1.f});
  EXPECT_LE(huge.nx, kMaxLatticeSide);
}

// A box drawn through nodes (its sides on the node columns 1 and 3, its top on row 1) paints the
// nodes on its outline too, on every side alike: the crossing rule alone painted the left side and
// not the right, and the sprite sample's jelly, standing on such a base, squashed lopsided.
TEST(Lattice, APolygonPaintsTheNodesOnItsOutlineOnEverySide) {
  const LatticeGrid g = make_lattice_grid({0.f, 0.f}, {40.f, 40.f}, {.resolution = 4, .margin = 0.f});
  ASSERT_EQ(g.nx, 5);
  std::vector<NodeRole> roles(std::size_t(g.node_count()), NodeRole::kPassive);
  const float h = g.cell_size;
  const glm::vec2 o = g.origin;
  ASSERT_TRUE(paint_roles(g, std::vector<glm::vec2>{o + h * glm::vec2(1.f, 1.f), o + h * glm::vec2(3.f, 1.f),
                                                    o + h * glm::vec2(3.f, 3.5f), o + h * glm::vec2(1.f, 3.5f)},
                          NodeRole::kRigid, roles).ok());
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      EXPECT_EQ(roles[std::size_t(g.index(i, j))], i >= 1 && i <= 3 && j >= 1 && j <= 3 ? NodeRole::kRigid
                                                                                        : NodeRole::kPassive)
          << "node " << i << ", " << j;
}

TEST(Lattice, PaintingWithAPolygonAndAMask) {
  const LatticeGrid g = make_lattice_grid({0.f, 0.f}, {40.f, 40.f}, {.resolution = 4, .margin = 0.f});
  ASSERT_EQ(g.nx, 5);
  std::vector<NodeRole> roles(std::size_t(g.node_count()), NodeRole::kPassive);
  // The left column (x = 0) only.
  ASSERT_TRUE(paint_roles(g, std::vector<glm::vec2>{{-1.f, -1.f}, {5.f, -1.f}, {5.f, 41.f}, {-1.f, 41.f}},
                          NodeRole::kRigid, roles).ok());
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      EXPECT_EQ(roles[std::size_t(g.index(i, j))], i == 0 ? NodeRole::kRigid : NodeRole::kPassive);
  // A 2×1 mask of 20 px pixels: the right pixel covers x ∈ [20, 40).
  const std::vector<std::uint8_t> px{0, 1};
  ASSERT_TRUE(paint_roles(g, RoleMask{2, 1, px, {0.f, 0.f}, 20.f}, NodeRole::kStationary, roles).ok());
  EXPECT_EQ(roles[std::size_t(g.index(2, 0))], NodeRole::kStationary);
  EXPECT_EQ(roles[std::size_t(g.index(3, 0))], NodeRole::kStationary);
  EXPECT_EQ(roles[std::size_t(g.index(1, 0))], NodeRole::kPassive);
  EXPECT_EQ(roles[std::size_t(g.index(2, 1))], NodeRole::kStationary);  // y = 10 is inside [0, 20)
  EXPECT_EQ(roles[std::size_t(g.index(2, 2))], NodeRole::kPassive);
  EXPECT_EQ(paint_roles(g, RoleMask{3, 1, px, {0.f, 0.f}, 20.f}, NodeRole::kRigid, roles).code(),
            StatusCode::kInvalidArgument);
}

TEST(Lattice, AreasAndInversion) {
  const LatticeGrid g = make_lattice_grid({0.f, 0.f}, {20.f, 20.f}, {.resolution = 2, .margin = 0.f});
  std::vector<float> x, y;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) x.push_back(g.rest(i, j).x), y.push_back(g.rest(i, j).y);
  EXPECT_FLOAT_EQ(lattice_area(g, x, y), 400.f);
  EXPECT_FLOAT_EQ(min_cell_area_ratio(g, x, y), 1.f);
  // Fold the top-right corner over the centre.
  x[std::size_t(g.index(2, 0))] = -5.f;
  EXPECT_LT(min_cell_area_ratio(g, x, y), 0.f);
  x[0] = NAN;
  EXPECT_LT(min_cell_area_ratio(g, x, y), 0.f);
}

}  // namespace
}  // namespace toonamp
