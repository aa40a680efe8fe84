// Secondary motion (docs/ARCHITECTURE.md, Secondary motion): a child locked to its parent's nearest
// node (position and orientation) through a three-level chain; cycles refused with a clear error.
#include <gtest/gtest.h>

#include <cmath>

#include "../scene_helpers.h"

namespace toonamp {
namespace {

struct Chain {
  World w;
  ObjectId a, b, c;
};

void make_chain(Chain& ch, bool child_follow) {
  ObjectDesc pa;
  pa.strokes = test::square({0.f, 0.f}, 100.f);
  pa.motion = test::rotation({0.f, 0.8f, 0.f, -0.8f, 0.f}, {-50.f, 0.f}, 2.f);
  ASSERT_TRUE(ch.w.create_object(pa, ch.a).ok());
  ObjectDesc pb;
  pb.strokes = test::square({70.f, 0.f}, 40.f);
  pb.amplifiers.secondary_motion.enabled = true;
  pb.amplifiers.follow_through.enabled = child_follow;
  ASSERT_TRUE(ch.w.create_object(pb, ch.b).ok());
  ObjectDesc pc;
  pc.strokes = test::square({100.f, 0.f}, 20.f);
  pc.amplifiers.secondary_motion.enabled = true;
  pc.amplifiers.follow_through.enabled = child_follow;
  ASSERT_TRUE(ch.w.create_object(pc, ch.c).ok());
  ASSERT_TRUE(ch.w.set_parent(ch.b, ch.a).ok());
  ASSERT_TRUE(ch.w.set_parent(ch.c, ch.b).ok());
}

// The largest distance between the child's lattice and its rest lattice carried by the parent
// node nearest the child's centre.
float lock_error(const World& w, ObjectId parent, ObjectId child) {
  const LatticeView p = w.lattice(parent), c = w.lattice(child);
  const int node = secondary_motion::nearest_node(p.grid, c.grid.centre());
  const Rigid2 lock = secondary_motion::node_frame(p.grid, p.x, p.y, node);
  float worst = 0.f;
  for (std::size_t i = 0; i < c.x.size(); ++i)
    worst = std::max(worst, glm::length(glm::vec2(c.x[i], c.y[i]) - apply(lock, {c.rest_x[i], c.rest_y[i]})));
  return worst;
}

TEST(SecondaryMotion, ChildrenStayOnTheirParentsNearestNodeThroughAThreeLevelChain) {
  Chain ch;
  make_chain(ch, false);
  float moved = 0.f, turned = 0.f;
  for (int k = 0; k < 240; ++k) {
    ch.w.step(ch.w.settings().fixed_dt);  // dt = fixed step: outputs are the internal state
    EXPECT_LT(lock_error(ch.w, ch.a, ch.b), 1e-2f) << "step " << k;
    EXPECT_LT(lock_error(ch.w, ch.b, ch.c), 1e-2f) << "step " << k;
    const LatticeView c = ch.w.lattice(ch.c);
    moved = std::max(moved, glm::length(test::centroid(c) - c.grid.centre()));
    const auto line = ch.w.line_of_action(ch.c);
    turned = std::max(turned, std::fabs(std::atan2(line.back().y - line.front().y, line.back().x - line.front().x)));
  }
  EXPECT_GT(moved, 50.f);   // the grandchild is carried along the parent's swing
  EXPECT_GT(turned, 0.6f);  // and turned with it (the parent swings ±0.8 rad)
}

TEST(SecondaryMotion, FollowThroughAddsHierarchicalLag) {
  Chain rigid, loose;
  make_chain(rigid, false);
  make_chain(loose, true);
  float diff = 0.f;
  for (int k = 0; k < 240; ++k) {
    rigid.w.step(1.f / 120.f);
    loose.w.step(1.f / 120.f);
    diff = std::max(diff, glm::length(test::centroid(rigid.w.lattice(rigid.c)) - test::centroid(loose.w.lattice(loose.c))));
    EXPECT_GT(test::min_ratio(loose.w.lattice(loose.c)), 0.f);
  }
  EXPECT_GT(diff, 2.f);
}

TEST(SecondaryMotion, CyclesAreRefusedWithAClearError) {
  Chain ch;
  make_chain(ch, false);
  const Status s = ch.w.set_parent(ch.a, ch.c);
  EXPECT_EQ(s.code(), StatusCode::kCycle);
  EXPECT_NE(s.message().find("cycle"), std::string::npos) << s.message();
  EXPECT_EQ(ch.w.set_parent(ch.a, ch.a).code(), StatusCode::kCycle);
  EXPECT_EQ(ch.w.set_parent(ch.b, ch.c).code(), StatusCode::kCycle);
  // Nothing changed: still a chain a ← b ← c, stepping in order.
  const auto order = ch.w.objects();
  ASSERT_EQ(order.size(), 3u);
  EXPECT_EQ(order[0], ch.a);
  EXPECT_EQ(order[2], ch.c);
  // Re-linking without a cycle is fine; unlinking too.
  EXPECT_TRUE(ch.w.set_parent(ch.c, ch.a).ok());
  EXPECT_TRUE(ch.w.clear_parent(ch.c).ok());
  EXPECT_TRUE(ch.w.set_parent(ch.a, ch.c).ok());  // now legal: c is no longer below a
}

TEST(SecondaryMotion, NodeFrameOfARigidlyMovedLattice) {
  const LatticeGrid g = make_lattice_grid({0.f, 0.f}, {50.f, 50.f}, {.resolution = 5});
  std::vector<float> x, y;
  const Rigid2 t = about_pivot(0.7f, {10.f, 5.f}, {3.f, -4.f});
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const glm::vec2 p = apply(t, g.rest(i, j));
      x.push_back(p.x), y.push_back(p.y);
    }
  for (int node : {0, g.index(3, 2), g.node_count() - 1}) {
    const Rigid2 f = secondary_motion::node_frame(g, x, y, node);
    EXPECT_NEAR(f.angle, 0.7f, 1e-5f);
    const glm::vec2 q = apply(f, {7.f, 9.f}), e = apply(t, {7.f, 9.f});
    EXPECT_NEAR(glm::length(q - e), 0.f, 1e-3f);
  }
}

}  // namespace
}  // namespace toonamp
