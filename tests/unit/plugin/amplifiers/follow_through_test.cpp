// Follow-through (docs/ARCHITECTURE.md, Follow-through): the passive region lags when motion
// starts, overshoots when it stops, settles; rigid nodes follow exactly; stationary nodes stay; no
// inverted cell.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "../scene_helpers.h"

namespace toonamp {
namespace {

// A 120×40 bar: moves 150 px right in 0.5 s, holds still for 1.5 s (2 s loop).
ObjectDesc bar() {
  ObjectDesc d;
  for (int k = 0; k <= 4; ++k) {
    Stroke s;
    for (int i = 0; i <= 12; ++i) s.points.push_back({{-60.f + 10.f * float(i), -20.f + 10.f * float(k)}, 2.f});
    d.strokes.push_back(s);
  }
  d.motion.kind = MotionKind::kTranslation;
  for (int i = 0; i <= 10; ++i) d.motion.translation.push_back({0.05f * float(i), {15.f * float(i), 0.f}});
  d.motion.translation.push_back({2.f, {150.f, 0.f}});
  d.amplifiers.follow_through.enabled = true;
  return d;
}

// Nodes of the left-most two columns.
std::vector<glm::vec2> left_edge(const LatticeGrid& g) {
  const float x = g.origin.x + 1.5f * g.cell_size;
  return {{g.origin.x - 1.f, g.origin.y - 1.f}, {x, g.origin.y - 1.f}, {x, 1e4f}, {g.origin.x - 1.f, 1e4f}};
}

TEST(FollowThrough, PassiveRegionLagsOvershootsAndSettles) {
  World w;
  ObjectId id;
  ASSERT_TRUE(w.create_object(bar(), id).ok());
  const LatticeGrid g = w.lattice(id).grid;
  ASSERT_TRUE(w.paint_roles(id, left_edge(g), NodeRole::kRigid).ok());
  const int row = g.line_of_action_row();
  const glm::vec2 tip0 = test::node(w.lattice(id), g.nx - 1, row);
  const glm::vec2 root0 = test::node(w.lattice(id), 0, row);
  float max_lag = 0.f, max_over = 0.f, worst_ratio = 1.f;
  const float h = w.settings().fixed_dt;
  for (int k = 1; k <= 228; ++k) {  // 1.9 s
    w.step(h);
    const LatticeView v = w.lattice(id);
    const float root = test::node(v, 0, row).x - root0.x;
    const float tip = test::node(v, g.nx - 1, row).x - tip0.x;
    if (k <= 60) max_lag = std::max(max_lag, root - tip);
    else max_over = std::max(max_over, tip - root);
    worst_ratio = std::min(worst_ratio, test::min_ratio(v));
  }
  EXPECT_GT(max_lag, 10.f) << "the passive tip should trail the rigid root while moving";
  EXPECT_GT(max_over, 8.f) << "the tip should overshoot when the motion stops";
  const LatticeView v = w.lattice(id);
  EXPECT_NEAR(test::node(v, g.nx - 1, row).x - tip0.x, 150.f, 0.5f) << "settled by 1.9 s";
  EXPECT_GT(worst_ratio, 0.f);
}

TEST(FollowThrough, RigidNodesFollowExactly) {
  World w;
  ObjectId id;
  ASSERT_TRUE(w.create_object(bar(), id).ok());
  const LatticeGrid g = w.lattice(id).grid;
  ASSERT_TRUE(w.paint_roles(id, left_edge(g), NodeRole::kRigid).ok());
  const float h = w.settings().fixed_dt;
  for (int k = 1; k <= 120; ++k) {
    w.step(h);
    const LatticeView v = w.lattice(id);
    // The recorded path: 300 px/s for 0.5 s, then still.
    const float t = std::min(float(k) * h, 0.5f);
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < 2; ++i) {
        const std::size_t n = std::size_t(g.index(i, j));
        ASSERT_EQ(v.roles[n], NodeRole::kRigid);
        EXPECT_NEAR(v.x[n], v.rest_x[n] + 300.f * t, 2e-3f) << "step " << k;
        EXPECT_NEAR(v.y[n], v.rest_y[n], 2e-3f);
      }
  }
}

TEST(FollowThrough, StationaryNodesStayAndNothingInverts) {
  // A pendulum-like strip: the top row stationary, a rigid band in the middle rotates; the rest is
  // passive (paper Fig. 12f-g).
  World w;
  ObjectDesc d;
  d.strokes = test::square({0.f, 0.f}, 80.f);
  d.motion = test::rotation({0.f, 0.5f, 0.f, -0.5f, 0.f}, {0.f, 0.f}, 2.f);
  d.amplifiers.follow_through.enabled = true;
  ObjectId id;
  ASSERT_TRUE(w.create_object(d, id).ok());
  const LatticeGrid g = w.lattice(id).grid;
  const float top = g.origin.y + 0.5f * g.cell_size;
  ASSERT_TRUE(w.paint_roles(id, std::vector<glm::vec2>{{-1e4f, -1e4f}, {1e4f, -1e4f}, {1e4f, top}, {-1e4f, top}},
                            NodeRole::kStationary).ok());
  const float band = 0.6f * g.cell_size;
  ASSERT_TRUE(w.paint_roles(id, std::vector<glm::vec2>{{-1e4f, -band}, {1e4f, -band}, {1e4f, band}, {-1e4f, band}},
                            NodeRole::kRigid).ok());
  float worst = 1.f, moved = 0.f;
  for (int k = 0; k < 480; ++k) {
    w.step(1.f / 60.f);
    const LatticeView v = w.lattice(id);
    for (int i = 0; i < g.nx; ++i) {
      const std::size_t n = std::size_t(g.index(i, 0));
      ASSERT_EQ(v.roles[n], NodeRole::kStationary);
      EXPECT_EQ(v.x[n], v.rest_x[n]);
      EXPECT_EQ(v.y[n], v.rest_y[n]);
    }
    const glm::vec2 bottom = test::node(v, g.nx / 2, g.ny - 1);
    moved = std::max(moved, glm::length(bottom - glm::vec2(v.rest_x[std::size_t(g.index(g.nx / 2, g.ny - 1))],
                                                           v.rest_y[std::size_t(g.index(g.nx / 2, g.ny - 1))])));
    worst = std::min(worst, test::min_ratio(v));
    ASSERT_TRUE(test::all_finite(v));
  }
  EXPECT_GT(moved, 5.f) << "the passive bottom swings";
  EXPECT_GT(worst, 0.f) << "no inverted cell";
}

// A soft body around a rigid core that turns back at full speed (400 px/s, no easing: a rider on
// a cart that reverses, a jelly that lands) closes the cells beside the core in two or three
// steps. The inversion guard must see that coming and stiffen them in time: no cell ever needs
// the world's lattice guard (which snaps nodes to their targets), at the default stiffness and at
// a soft one. (Before the guard looked ahead and damped that motion: 43 and 33 guard events.)
TEST(FollowThrough, AnAbruptTurnBackNeedsNoLatticeGuard) {
  for (const float strength : {0.4f, 0.1f}) {
    World w;
    ObjectDesc d;
    for (int k = 0; k <= 8; ++k) {
      Stroke s;
      for (int i = 0; i <= 12; ++i) s.points.push_back({{-60.f + 10.f * float(i), -40.f + 10.f * float(k)}, 2.f});
      d.strokes.push_back(s);
    }
    d.lattice.resolution = 12;
    d.motion.kind = MotionKind::kTranslation;
    d.motion.translation = {{0.f, {0.f, 0.f}}, {0.5f, {200.f, 0.f}}, {1.f, {0.f, 0.f}}};
    d.amplifiers.follow_through.enabled = true;
    d.amplifiers.follow_through.strength = strength;
    ObjectId id;
    ASSERT_TRUE(w.create_object(d, id).ok());
    const LatticeGrid g = w.lattice(id).grid;
    const float band = 0.6f * g.cell_size, cx = g.centre().x;
    ASSERT_TRUE(w.paint_roles(id, std::vector<glm::vec2>{{cx - band, -1e4f}, {cx + band, -1e4f}, {cx + band, 1e4f},
                                                         {cx - band, 1e4f}},
                              NodeRole::kRigid).ok());
    float worst = 1.f, swing = 0.f;
    const int tip = g.index(0, g.line_of_action_row()), core = g.index(g.nx / 2, g.line_of_action_row());
    for (int k = 0; k < 480; ++k) {  // four turns back
      w.step(1.f / 120.f);
      const LatticeView v = w.lattice(id);
      worst = std::min(worst, test::min_ratio(v));
      const float offset = v.x[std::size_t(tip)] - v.x[std::size_t(core)] - (v.rest_x[std::size_t(tip)] - v.rest_x[std::size_t(core)]);
      swing = std::max(swing, std::fabs(offset));
    }
    EXPECT_EQ(w.stats().guard_events, 0u) << "strength " << strength;
    EXPECT_GT(worst, kMinCellAreaRatio) << "strength " << strength;
    EXPECT_GT(swing, 0.5f * g.cell_size) << "the soft sides still swing (strength " << strength << ")";
  }
}

// The benchmark's stress scene in small: 80 px objects with every amplifier on, on a path that
// turns tighter than they are thick, so cells close faster than the inversion guard stiffens
// them. The lattice guard must repair them locally, never by snapping a whole lattice to its goal
// shape (a pop of the whole object). Over these 300 steps the guard that sent nodes to their
// targets in 8 rounds snapped 9 times, one that went part of the way in all of its 8 rounds 28
// times. Arcs rounds the path to the objects' thickness, so the goal shape itself never folds.
TEST(FollowThrough, SmallObjectsOnATightPathAreRepairedWithoutSnapping) {
  World w;
  for (int k = 0; k < 100; ++k) {
    ObjectDesc d;
    const glm::vec2 c{float(k % 10) * 90.f, float(k / 10) * 90.f};
    for (int r = 0; r <= 6; ++r) {
      Stroke s;
      for (int i = 0; i <= 16; ++i) s.points.push_back({c + glm::vec2(-40.f + 5.f * float(i), -40.f + 80.f * float(r) / 6.f), 3.f});
      d.strokes.push_back(s);
    }
    d.lattice.resolution = 8;
    d.lattice.margin = 0.f;
    d.motion.kind = MotionKind::kTranslation;
    for (int i = 0; i <= 32; ++i) {
      const float t = float(i) / 32.f;
      d.motion.translation.push_back({2.f * t, c + glm::vec2(300.f * t, 60.f * std::sin(6.28318f * t + float(k)))});
    }
    AmplifierSettings& a = d.amplifiers;
    a.slow_in_out.enabled = a.squash_stretch.enabled = a.follow_through.enabled = a.arcs.enabled = true;
    a.secondary_motion.enabled = a.anticipation.enabled = a.staging.enabled = a.time_warp.enabled = true;
    ObjectId id;
    ASSERT_TRUE(w.create_object(d, id).ok());
  }
  for (int k = 0; k < 300; ++k) w.step(w.settings().fixed_dt);
  const StepStats s = w.stats();
  EXPECT_GT(s.lattice_repairs, 100u) << "the scene exercises the lattice guard";
  EXPECT_EQ(s.lattice_snaps, 0u);
  EXPECT_EQ(s.goal_blends, 0u) << "arcs lays the line along the path rounded to the objects' thickness";
  EXPECT_EQ(s.guard_events, s.goal_blends + s.lattice_repairs);
}

// An open loop (a path that does not end where it starts) jumps back to its start; the lattice is
// carried along, so at a steady speed the jump must not disturb the passive region: its shape
// changes across the wrap no more than between any two steps before it.
TEST(FollowThrough, AnOpenLoopsJumpBackDoesNotKickThePassiveRegion) {
  ObjectDesc d = bar();
  d.motion = test::translation({{0.f, 0.f}, {400.f, 0.f}}, 1.f);  // 400 px/s, 1 s, open
  World w;
  ObjectId id;
  ASSERT_TRUE(w.create_object(d, id).ok());
  const float h = w.settings().fixed_dt;
  const auto shape = [&] {  // the nodes relative to the middle one
    const LatticeView v = w.lattice(id);
    const std::size_t mid = std::size_t(v.grid.index(v.grid.nx / 2, v.grid.ny / 2));
    std::vector<glm::vec2> s;
    for (std::size_t i = 0; i < v.x.size(); ++i) s.push_back({v.x[i] - v.x[mid], v.y[i] - v.y[mid]});
    return s;
  };
  const int steps_per_loop = int(std::lround(1.f / h));
  std::vector<glm::vec2> last;
  float steady = 0.f, wrap = 0.f;
  for (int k = 1; k <= 2 * steps_per_loop; ++k) {
    w.step(h);
    const std::vector<glm::vec2> now = shape();
    if (!last.empty() && k > steps_per_loop / 2) {
      float change = 0.f;
      for (std::size_t i = 0; i < now.size(); ++i) change = std::max(change, glm::length(now[i] - last[i]));
      const int in_loop = k % steps_per_loop;
      if (in_loop >= 0 && in_loop <= 3) wrap = std::max(wrap, change);  // the wrap and just after
      else if (k < steps_per_loop) steady = std::max(steady, change);
    }
    last = now;
  }
  EXPECT_LT(wrap, steady + 0.5f) << "the jump back kicked the passive nodes (steady " << steady << " px/step)";
}

// The inversion guard's state kept from one step to the next (the count of thin cells, the
// stiffness or the areas the last step wrote) gives the same bits as computing it afresh from the
// positions: while cells grow thin at a constant threshold, while they stay thin, and after the
// threshold changes. The targets squash the lattice to 40 % of its width over 20 steps.
TEST(FollowThrough, KeptGuardStateMatchesAFreshOne) {
  for (const int resolution : {6, 20}) {  // one chunk of the solver's passes, and several
    const LatticeGrid g = make_lattice_grid({0.f, 0.f}, {100.f, 100.f}, {.resolution = resolution, .margin = 0.f});
    const std::size_t n = std::size_t(g.node_count());
    std::vector<float> rx(n), ry(n), tx(n), ty(n);
    std::vector<NodeRole> roles(n, NodeRole::kPassive);
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const std::size_t k = std::size_t(g.index(i, j));
        rx[k] = g.rest(i, j).x, ry[k] = g.rest(i, j).y;
        if (i == 0) roles[k] = NodeRole::kRigid;
      }
    struct State {
      std::vector<float> x, y, vx, vy;
      FollowThroughContext ctx;
    };
    State a{rx, ry, std::vector<float>(n, 0.f), std::vector<float>(n, 0.f), {}};
    a.ctx.resize(g);
    const FollowThroughSettings settings{.enabled = true, .strength = 0.3f};
    const auto step = [&](State& s, float guard) {
      SolverSettings solver;
      solver.inversion_guard = guard;
      return follow_through::step(settings, solver, g, 100.f, 1.f / 120.f,
                                  LatticeNodes{s.x, s.y, s.vx, s.vy, tx, ty, rx, ry, roles}, s.ctx);
    };
    const auto same = [](const State& p, const State& q) {
      return p.x == q.x && p.y == q.y && p.vx == q.vx && p.vy == q.vy;  // no NaN: == is bitwise here
    };
    int stiffened = 0;
    for (int k = 0; k < 60; ++k) {
      const float squash = 1.f - 0.6f * std::min(float(k) / 20.f, 1.f);
      for (std::size_t i = 0; i < n; ++i) tx[i] = squash * rx[i] + 0.5f * float(k), ty[i] = ry[i];
      const float guard = k < 30 ? 0.6f : std::array{0.9f, 0.3f, 0.6f, 0.f}[std::size_t(k / 4 % 4)];
      State fresh = a, soft = a;
      follow_through::nodes_moved(fresh.ctx);  // as after the world's guard moved the nodes
      const int bad = step(a, guard);
      ASSERT_EQ(step(fresh, guard), bad) << "resolution " << resolution << " step " << k;
      ASSERT_TRUE(same(a, fresh)) << "resolution " << resolution << " step " << k << " guard " << guard;
      step(soft, 0.f);
      stiffened += !same(a, soft);
    }
    EXPECT_GE(stiffened, 10) << "the guard should have stiffened many steps (resolution " << resolution << ")";
    EXPECT_LE(stiffened, 50) << "and not all of them";
  }
}

TEST(FollowThrough, WithoutRigidPaintTheCentreAnchors) {
  // The anchor reaches an eighth of the cells either side of the centre (at least one): the same
  // share of the object at any resolution.
  for (const auto& [resolution, side] : {std::pair{6, 3}, std::pair{8, 3}, std::pair{12, 5}, std::pair{16, 5},
                                         std::pair{24, 7}, std::pair{40, 11}}) {
    LatticeSettings ls;
    ls.resolution = resolution;
    ls.margin = 0.f;
    const LatticeGrid g = make_lattice_grid({0.f, 0.f}, {10.f, 10.f}, ls);
    std::vector<NodeRole> roles(std::size_t(g.node_count()), NodeRole::kPassive);
    follow_through::ensure_anchor(g, roles);
    EXPECT_EQ(std::count(roles.begin(), roles.end(), NodeRole::kRigid), side * side) << resolution << " cells";
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const bool inside = std::abs(i - g.nx / 2) <= side / 2 && std::abs(j - g.ny / 2) <= side / 2;
        EXPECT_EQ(roles[std::size_t(g.index(i, j))] == NodeRole::kRigid, inside) << resolution << ": " << i << "," << j;
      }
  }
  LatticeGrid g = make_lattice_grid({0.f, 0.f}, {10.f, 10.f}, {});
  std::vector<NodeRole> roles(std::size_t(g.node_count()), NodeRole::kPassive);
  roles.assign(roles.size(), NodeRole::kPassive);
  roles[0] = NodeRole::kRigid;
  follow_through::ensure_anchor(g, roles);
  EXPECT_EQ(std::count(roles.begin(), roles.end(), NodeRole::kRigid), 1);
}

}  // namespace
}  // namespace toonamp
