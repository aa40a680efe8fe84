// The world's goal shape (goal_shape.h) runs each amplifier's own stage: its one pass over the
// nodes gives what the amplifiers' span functions (squash_stretch::apply,
// secondary_motion::apply) give run one after another on the rigid shape, value for value; the
// column stages (arcs, on its own or along the time warp's retimed path, and anticipation) give
// what arcs::apply and anticipation::shape give, up to the rounding of adding columns before or
// after expanding them.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "amplifiers/anticipation_stage.h"
#include "amplifiers/arcs_stage.h"
#include "goal_shape.h"
#include "toonamp/amplifiers/time_warp.h"

namespace toonamp {
namespace {

// A centre that moves along a parabola: at_time(dt) = c + dt·v + dt²·a (so the warp is curved).
class Parabola final : public CentrePath {
 public:
  glm::vec2 c{20.f, 10.f}, v{300.f, -40.f}, a{-900.f, 400.f};
  glm::vec2 at_arc(float sigma) const override { return c + sigma * glm::vec2(0.8f, 0.6f); }
  glm::vec2 at_time(float dt) const override { return c + dt * v + dt * dt * a; }
};

struct Goal {
  LatticeGrid grid;
  Rigid2 frame{0.7f, {35.f, -12.f}};
  std::vector<float> x, y;
  explicit Goal(int resolution, glm::vec2 size)
      : grid(make_lattice_grid({0.f, 0.f}, size, {.resolution = resolution})),
        x(std::size_t(grid.node_count()), 0.f),
        y(std::size_t(grid.node_count()), 0.f) {}
  // The world's pass: the rigid frame's columns (plus `extra` column stages), then `stages`.
  template <class Extra>
  void world(const detail::NodeStages& stages, Extra extra) {
    detail::GoalColumns g;
    detail::rigid_columns(grid, frame, g);
    extra(g);
    detail::fill_goal(grid, g, stages, x.data(), y.data());
  }
  void world(const detail::NodeStages& stages) {
    world(stages, [](detail::GoalColumns&) {});
  }
  // The rigid shape on its own, for the span functions to work on.
  void rigid() {
    detail::GoalColumns g;
    detail::rigid_columns(grid, frame, g);
    std::fill(x.begin(), x.end(), 0.f), std::fill(y.begin(), y.end(), 0.f);
    detail::add_columns_to(grid, g, x, y);
  }
};

void expect_same(const Goal& a, const Goal& b, float tolerance, const char* what) {
  ASSERT_EQ(a.x.size(), b.x.size());
  for (std::size_t i = 0; i < a.x.size(); ++i) {
    if (tolerance == 0.f) {
      ASSERT_EQ(a.x[i], b.x[i]) << what << ", node " << i;
      ASSERT_EQ(a.y[i], b.y[i]) << what << ", node " << i;
    } else {
      ASSERT_NEAR(a.x[i], b.x[i], tolerance) << what << ", node " << i;
      ASSERT_NEAR(a.y[i], b.y[i], tolerance) << what << ", node " << i;
    }
  }
}

// Small lattices take the row-by-row loop, larger ones the blocks of 16 nodes: both.
const std::pair<int, glm::vec2> kSizes[] = {{4, {40.f, 40.f}}, {12, {120.f, 70.f}}, {30, {90.f, 200.f}}};

TEST(GoalShape, ThePassRunsEachAmplifiersNodeStage) {
  const glm::vec2 tangent = glm::normalize(glm::vec2(0.8f, 0.6f));
  const Rigid2 lock{-0.4f, {7.f, 3.f}};
  for (const auto& [resolution, size] : kSizes) {
    for (int mask = 1; mask < 4; ++mask) {  // every combination of the two stages
      Goal fused(resolution, size), apart(resolution, size);
      apart.rigid();
      detail::NodeStages st;
      if (mask & 1) {
        const glm::vec2 centre = apply(fused.frame, fused.grid.centre());
        ASSERT_TRUE(st.squash = squash_stretch::make_stage(0.3f, centre, tangent, st.scale));
        squash_stretch::apply(0.3f, centre, tangent, apart.x, apart.y);
      }
      if (mask & 2) {
        st.lock = true, st.turn = secondary_motion::make_stage(lock);
        secondary_motion::apply(lock, apart.x, apart.y);
      }
      fused.world(st);
      expect_same(fused, apart, 0.f, "stages");
    }
  }
}

TEST(GoalShape, TheColumnStagesAreArcsAndAnticipations) {
  const glm::vec2 tangent = glm::normalize(glm::vec2(0.8f, 0.6f));
  const Parabola path;
  for (const auto& [resolution, size] : kSizes) {
    Goal fused(resolution, size), apart(resolution, size);
    const ArcsSettings arcs{.enabled = true, .strength = 0.8f};
    fused.world({}, [&](detail::GoalColumns& g) { arcs::add_columns(arcs, fused.grid, fused.frame, tangent, path, g); });
    apart.rigid();
    std::vector<float> scratch(std::size_t(4 * apart.grid.nx));
    arcs::apply(arcs, apart.grid, apart.frame, tangent, path, apart.x, apart.y, scratch);
    expect_same(fused, apart, 1e-3f, "arcs");

    // Along the time warp's retimed path, as the world lays it when the warp is on.
    time_warp::Retiming retiming;
    ASSERT_TRUE(time_warp::retime({}, float(fused.grid.nx / 2) * fused.grid.cell_size, path, retiming));
    const time_warp::RetimedPath warped(path, retiming);
    fused.world({}, [&](detail::GoalColumns& g) { arcs::add_columns(arcs, fused.grid, fused.frame, tangent, warped, g); });
    apart.rigid();
    arcs::apply(arcs, apart.grid, apart.frame, tangent, warped, apart.x, apart.y, scratch);
    expect_same(fused, apart, 1e-3f, "arcs along the warp");

    AnticipationSettings ant;
    ant.enabled = true;
    AnticipationContext ctx;
    anticipation::prepare(ant, fused.grid, ctx);
    fused.world({}, [&](detail::GoalColumns& g) { anticipation::add_columns(ant, ctx, fused.grid, fused.frame, 0.8f, g); });
    apart.rigid();
    anticipation::shape(ant, ctx, apart.grid, apart.frame, 0.8f, apart.x, apart.y);
    expect_same(fused, apart, 1e-3f, "anticipation");
    float moved = 0.f;  // (and they did move something)
    Goal still(resolution, size);
    still.rigid();
    for (std::size_t i = 0; i < still.x.size(); ++i) moved = std::max(moved, std::fabs(apart.x[i] - still.x[i]));
    EXPECT_GT(moved, 0.05f * still.grid.cell_size);
  }
}

}  // namespace
}  // namespace toonamp
