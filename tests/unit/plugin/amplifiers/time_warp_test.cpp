// Time warp (docs/ARCHITECTURE.md, Time warp): with arcs, slow-in/out and squash & stretch on, the
// back of the object reaches a path point later than the front — later than the stretch alone
// explains — and the warped line of action stays on the path however it turns.
#include <gtest/gtest.h>

#include <cmath>

#include "../scene_helpers.h"
#include "outline_measures.h"

namespace toonamp {
namespace {

// Seconds between the front and the back of the line of action each getting 150 px from rest.
float back_delay(bool warp, bool arcs = true) {
  World w;
  ObjectDesc d;
  d.strokes = test::square({0.f, 0.f}, 60.f);
  d.motion = test::translation({{0.f, 0.f}, {200.f, 0.f}, {400.f, 0.f}}, 2.f);
  d.amplifiers.slow_in_out.enabled = true;
  d.amplifiers.squash_stretch.enabled = true;
  d.amplifiers.arcs.enabled = arcs;
  d.amplifiers.time_warp.enabled = warp;
  ObjectId id;
  EXPECT_TRUE(w.create_object(d, id).ok());
  const LatticeView v0 = w.lattice(id);
  const int row = v0.grid.line_of_action_row();
  const float front0 = test::node(v0, v0.grid.nx - 1, row).x, back0 = test::node(v0, 0, row).x;
  float t_front = -1.f, t_back = -1.f;
  for (int k = 1; k < 230; ++k) {
    w.step(1.f / 120.f);
    const LatticeView v = w.lattice(id);
    if (t_front < 0.f && test::node(v, v.grid.nx - 1, row).x - front0 >= 150.f) t_front = float(k) / 120.f;
    if (t_back < 0.f && test::node(v, 0, row).x - back0 >= 150.f) t_back = float(k) / 120.f;
  }
  EXPECT_GT(t_front, 0.f);
  EXPECT_GT(t_back, 0.f);
  return t_back - t_front;
}

TEST(TimeWarp, TheBackReachesAPathPointLaterThanTheFront) {
  const float plain = back_delay(false), warped = back_delay(true);
  EXPECT_GE(plain, 0.f);
  EXPECT_GT(warped, plain + 0.05f) << "plain " << plain << " warped " << warped;
}

TEST(TimeWarp, OnlyWithArcsSlowInOutAndSquashTogether) {
  EXPECT_TRUE(time_warp::active({}, true, true, true));
  EXPECT_FALSE(time_warp::active({}, false, true, true));
  EXPECT_FALSE(time_warp::active({}, true, false, true));
  EXPECT_FALSE(time_warp::active({}, true, true, false));
  EXPECT_FALSE(time_warp::active({.enabled = false}, true, true, true));
  EXPECT_NEAR(back_delay(true, false), back_delay(false, false), 1e-6f);
}

// An 80 px square going round a circle of radius 150 at up to 1 100 px/s (the bell's peak), the
// warp looking 0.12 s back: its back lies 130 px behind, a third of the way round. The warp
// puts it where the path was then, so the line of action stays on the circle; moving the nodes
// by where the centre was instead (a chord) threw it 0.82 sizes off.
TEST(TimeWarp, TheWarpedLineOfActionStaysOnACurvedPath) {
  ObjectDesc d;
  d.strokes = test::square({0.f, 0.f}, 80.f);
  std::vector<glm::vec2> p;
  for (int i = 0; i <= 64; ++i) {
    const float a = 2.f * test::kPi * float(i) / 64.f;
    p.push_back({150.f * std::sin(a), 150.f - 150.f * std::cos(a)});
  }
  d.motion = test::translation(p, 2.f);
  d.amplifiers.arcs.enabled = d.amplifiers.slow_in_out.enabled = d.amplifiers.squash_stretch.enabled = true;
  World w;
  ObjectId id;
  ASSERT_TRUE(w.create_object(d, id).ok());
  const float rest = test::rest_area(w.lattice(id));
  float stray = 0.f, longest = 0.f, area = 0.f;
  for (int k = 0; k < 480; ++k) {
    w.step(w.settings().fixed_dt);
    stray = std::max(stray, test::line_of_action_stray(w, id));
    const auto line = w.line_of_action(id);
    float length = 0.f;
    for (std::size_t i = 1; i < line.size(); ++i) length += glm::length(line[i] - line[i - 1]);
    longest = std::max(longest, length);
    area = std::max(area, test::area(w.lattice(id)) / rest);
  }
  EXPECT_LT(stray, 0.01f) << "on the circle to within 1 % of the object's size";
  EXPECT_GT(longest, 1.8f * 90.f) << "the warp and the stretch did lengthen the line a lot";
  EXPECT_LT(area, 2.2f) << "(the warp stretches without thinning; squash & stretch keeps its own share of area)";
}

// The warp only ever stretches the line of action: each point goes no further forward than the
// one ahead of it, even when the centre stops suddenly (half the look back covering almost all of
// the way), and a path that turns sharply within the object's reach takes the look back away.
TEST(TimeWarp, TheRetimingIsMonotoneAndFadesAtSharpTurns) {
  struct Line final : CentrePath {  // a straight path whose centre has slowed: arc = f(dt)
    float sudden = 0.f;             // 0: steady, 1: stopped just now
    glm::vec2 at_arc(float s) const override { return {s, 0.f}; }
    glm::vec2 at_time(float dt) const override { return {arc_at_time(dt), 0.f}; }
    float arc_at_time(float dt) const override { return dt >= 0.f ? 0.f : 300.f * dt * (1.f - sudden * (1.f + dt / 0.12f)); }
  };
  for (const float sudden : {0.f, 0.5f, 1.f}) {
    Line line;
    line.sudden = sudden;
    time_warp::Retiming r;
    ASSERT_TRUE(time_warp::retime({}, 60.f, line, r));
    EXPECT_NEAR(r(60.f), 60.f, 1e-4f) << "the front lives now";
    EXPECT_LT(r(-60.f), -60.f - 0.5f * 300.f * 0.12f * (1.f - sudden)) << "the back lives in the past";
    for (float s = -60.f; s < 60.f; s += 1.f) EXPECT_LT(r(s), r(s + 1.f) - 0.999f) << "sudden " << sudden << " at " << s;
  }
  struct Corner final : CentrePath {  // a 150° corner 20 px ahead
    glm::vec2 at_arc(float s) const override {
      return s < 20.f ? glm::vec2(s, 0.f) : glm::vec2(20.f, 0.f) + (s - 20.f) * glm::vec2(-0.866f, 0.5f);
    }
    glm::vec2 at_time(float dt) const override { return at_arc(300.f * dt); }
    float arc_at_time(float dt) const override { return 300.f * dt; }
  };
  time_warp::Retiming r;
  ASSERT_TRUE(time_warp::retime({}, 60.f, Corner(), r));
  EXPECT_NEAR(r(-60.f), -60.f, 1e-4f) << "no look back round a sharp corner";
}

}  // namespace
}  // namespace toonamp
