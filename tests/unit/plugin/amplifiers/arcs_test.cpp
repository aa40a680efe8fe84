// Arcs (DESIGN.md §3.4): the line-of-action nodes lie on the motion path; area within a few %.
#include <gtest/gtest.h>

#include <cmath>

#include "../scene_helpers.h"

namespace toonamp {
namespace {

float distance_to_polyline(glm::vec2 p, std::span<const glm::vec2> line) {
  float best = 1e30f;
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const glm::vec2 a = line[i], d = line[i + 1] - a;
    const float t = glm::dot(d, d) > 0.f ? std::clamp(glm::dot(p - a, d) / glm::dot(d, d), 0.f, 1.f) : 0.f;
    best = std::min(best, glm::length(p - (a + t * d)));
  }
  return best;
}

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
      for (glm::vec2 p : line) worst = std::max(worst, distance_to_polyline(p, path));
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

}  // namespace
}  // namespace toonamp
