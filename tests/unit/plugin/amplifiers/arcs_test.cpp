// Arcs (DESIGN.md §3.4): the line-of-action nodes lie on the motion path; area within a few %.
#include <gtest/gtest.h>

#include <cmath>

#include "../scene_helpers.h"
#include "baked_motion.h"
#include "line_of_action.h"
#include "outline_measures.h"

namespace toonamp {
namespace {

// An 80 px square going round a circle of radius 150 (closed loop), 3 s.
ObjectDesc circling(bool follow) {
  ObjectDesc d;
  d.strokes = test::square({0.f, 0.f}, 80.f);
  std::vector<glm::vec2> p;
  for (int i = 0; i <= 64; ++i) {
    const float a = 2.f * test::kPi * float(i) / 64.f;
    p.push_back({150.f * std::sin(a), 150.f - 150.f * std::cos(a)});
  }
  d.motion = test::translation(p, 3.f);
  d.amplifiers.arcs.enabled = true;
  d.amplifiers.follow_through.enabled = follow;
  return d;
}

TEST(Arcs, LineOfActionNodesLieOnThePath) {
  for (bool follow : {false, true}) {
    World w;
    ObjectId id;
    ASSERT_TRUE(w.create_object(circling(follow), id).ok());
    const float rest = test::rest_area(w.lattice(id));
    float worst = 0.f, worst_area = 0.f, off_straight = 0.f;
    for (int k = 0; k < 360; ++k) {
      w.step(w.settings().fixed_dt);
      const auto line = w.line_of_action(id);
      const auto path = w.path(id);
      ASSERT_EQ(path.size(), 257u);
      for (glm::vec2 p : line) worst = std::max(worst, test::distance_to_polyline(p, path));
      worst_area = std::max(worst_area, std::fabs(test::area(w.lattice(id)) / rest - 1.f));
      // The row really bends: its middle is off the chord between its ends.
      const glm::vec2 a = line.front(), b = line.back(), m = line[line.size() / 2];
      off_straight = std::max(off_straight, std::fabs((b - a).x * (m - a).y - (b - a).y * (m - a).x) / glm::length(b - a));
    }
    EXPECT_LT(worst, 0.1f) << "follow=" << follow;  // the path polyline's own chord error is below this
    EXPECT_LT(worst_area, follow ? 0.06f : 0.03f) << "follow=" << follow;  // the lagging passive region breathes a little
    EXPECT_GT(off_straight, 3.f);
  }
}

TEST(Arcs, OffLeavesTheObjectRigid) {
  World w;
  ObjectDesc d = circling(false);
  d.amplifiers.arcs.enabled = false;
  ObjectId id;
  ASSERT_TRUE(w.create_object(d, id).ok());
  for (int k = 0; k < 100; ++k) w.step(w.settings().fixed_dt);
  const auto line = w.line_of_action(id);
  EXPECT_NEAR(line.back().y - line.front().y, 0.f, 1e-3f);  // still a straight, level row
}

TEST(Arcs, SwitchingMidRunKeepsTheLatticeValid) {
  World w;
  ObjectId id;
  ASSERT_TRUE(w.create_object(circling(true), id).ok());
  for (int k = 0; k < 200; ++k) {
    if (k % 37 == 0) {
      AmplifierSettings a = *w.amplifiers(id);
      a.arcs.enabled = !a.arcs.enabled;
      ASSERT_TRUE(w.set_amplifiers(id, a).ok());
    }
    w.step(1.f / 60.f);
    EXPECT_GT(test::min_ratio(w.lattice(id)), 0.f);
  }
}

// The rounding of a recorded path (round_corners), on a zigzag of 150° turns with 200 px legs.
// For an object whose lattice folds tighter than 9 px, rounded to 16 px (corners 12 radii apart):
// the curve bends no tighter than the radius (less what bringing it back to the path takes, a
// quarter at most), stays within 0.7 radii of the path, is a few % shorter (it cuts inside the
// corners) and runs on the path again between them. Rounded to 32 px (6 radii apart, the zigzag
// sample's comet) it still bends no tighter than the fold radius and stays within 0.7 radii. A
// path that turns no tighter than the fold radius over a column (the circle) is left exactly as
// it was.
struct Rounded {
  float tightest = 1e30f, stray = 0.f, length = 0.f, between = 0.f;
};

Rounded round_zigzag(float fold, float radius) {
  std::vector<glm::vec2> zig{{0.f, 0.f}};
  const glm::vec2 up{200.f * std::cos(1.309f), -200.f * std::sin(1.309f)}, down{up.x, -up.y};
  for (int k = 0; k < 5; ++k) zig.push_back(zig.back() + (k % 2 ? down : up));
  detail::BakedMotion b;
  EXPECT_TRUE(detail::bake_motion(test::translation(zig, 5.f), {0.f, 0.f}, b).ok());
  detail::round_corners(b, fold, radius, 8.f, b.rounded);
  EXPECT_TRUE(b.rounded.changed);
  Rounded r;
  const auto& c = b.rounded.curve;
  for (std::size_t k = 1; k + 1 < c.size(); ++k) {
    const float turn = test::turning(c[k - 1], c[k], c[k + 1]);
    if (turn > 1e-6f) r.tightest = std::min(r.tightest, 0.5f * (glm::length(c[k] - c[k - 1]) + glm::length(c[k + 1] - c[k])) / turn);
    const float off = test::distance_to_polyline(c[k], zig);
    r.stray = std::max(r.stray, off);
    r.length += glm::length(c[k] - c[k - 1]);
    const float u = float(k) / 256.f;
    if (std::fabs(u * 5.f - std::round(u * 5.f)) * 200.f > 90.f) r.between = std::max(r.between, off);
  }
  return r;
}

TEST(Arcs, ARecordedPathsCornersAreRounded) {
  const Rounded far = round_zigzag(9.f, 16.f);
  EXPECT_GT(far.tightest, 0.75f * 16.f);
  EXPECT_LT(far.stray, 0.7f * 16.f);
  EXPECT_GT(far.length, 0.95f * 1000.f);
  EXPECT_LT(far.length, 1000.f);
  EXPECT_LT(far.between, 0.15f * 16.f) << "back on the path between the corners";
  const Rounded close = round_zigzag(18.f, 32.f);
  EXPECT_GT(close.tightest, 18.f);
  EXPECT_LT(close.stray, 0.7f * 32.f);

  std::vector<glm::vec2> circle;
  for (int i = 0; i <= 64; ++i) circle.push_back({150.f * std::sin(2.f * test::kPi * float(i) / 64.f), 150.f * std::cos(2.f * test::kPi * float(i) / 64.f)});
  detail::BakedMotion round;
  ASSERT_TRUE(detail::bake_motion(test::translation(circle, 3.f), {0.f, 0.f}, round).ok());
  detail::round_corners(round, 18.f, 32.f, 8.f, round.rounded);
  EXPECT_FALSE(round.rounded.changed);
  for (int k = 0; k < 257; ++k)
    ASSERT_EQ(round.rounded.curve[std::size_t(k)], detail::centre_at(round, float(k) / 256.f)) << "sample " << k;
}

}  // namespace
}  // namespace toonamp
