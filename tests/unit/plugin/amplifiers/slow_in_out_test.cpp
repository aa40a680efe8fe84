// Slow-in / slow-out (DESIGN.md §3.1): speed at the ends < 30 % of peak with the default bell,
// loop period exact, tapped slow points, switching mid-run without a jump.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "../scene_helpers.h"

namespace toonamp {
namespace {

struct Scene {
  World world;
  ObjectId id;
};

// A 60 px square moving 400 px to the right, 2 s loop (then it starts over).
void make(Scene& r, bool slow) {
  ObjectDesc d;
  d.strokes = test::square({0.f, 0.f}, 60.f);
  std::vector<glm::vec2> p;
  for (int i = 0; i <= 16; ++i) p.push_back({25.f * float(i), 0.f});
  d.motion = test::translation(p, 2.f);
  d.amplifiers.slow_in_out.enabled = slow;
  ASSERT_TRUE(r.world.create_object(d, r.id).ok());
}

// Speed of the lattice centroid along the path, one value per internal step over one loop.
std::vector<std::pair<float, float>> speeds(Scene& r) {
  const float h = r.world.settings().fixed_dt;
  std::vector<std::pair<float, float>> out;  // (u, speed)
  glm::vec2 prev = test::centroid(r.world.lattice(r.id));
  float prev_u = 0.f;
  for (int k = 0; k < 240; ++k) {
    r.world.step(h);
    const glm::vec2 c = test::centroid(r.world.lattice(r.id));
    const float u = r.world.path_parameter(r.id);
    if (u >= prev_u) out.push_back({u, glm::length(c - prev) / h});  // not the jump back to the start
    prev = c;
    prev_u = u;
  }
  return out;
}

TEST(SlowInOut, SpeedAtTheEndsBelow30PercentOfPeak) {
  Scene r;
  make(r, true);
  const auto s = speeds(r);
  float peak = 0.f;
  for (auto [u, v] : s) peak = std::max(peak, v);
  ASSERT_GT(peak, 100.f);
  int near_ends = 0;
  for (auto [u, v] : s)
    if (u < 0.03f || u > 0.97f) {  // the path's two ends
      EXPECT_LT(v, 0.3f * peak) << "u=" << u;
      ++near_ends;
    }
  EXPECT_GT(near_ends, 4);
  // Without the amplifier the recording's even pace shows no such dip.
  Scene plain;
  make(plain, false);
  const auto p = speeds(plain);
  float lo = 1e9f, hi = 0.f;
  for (std::size_t k = 2; k + 2 < p.size(); ++k)
    lo = std::min(lo, p[k].second), hi = std::max(hi, p[k].second);
  EXPECT_GT(lo, 0.9f * hi);
}

TEST(SlowInOut, LoopPeriodIsExact) {
  for (bool slow : {false, true}) {
    Scene r;
    make(r, slow);
    const float h = r.world.settings().fixed_dt;
    for (int k = 0; k < 73; ++k) r.world.step(h);
    const float u = r.world.path_parameter(r.id);
    const glm::vec2 c = test::centroid(r.world.lattice(r.id));
    for (int k = 0; k < 240; ++k) r.world.step(h);  // exactly one 2 s period later
    EXPECT_NEAR(r.world.path_parameter(r.id), u, 1e-5f);
    EXPECT_NEAR(glm::length(test::centroid(r.world.lattice(r.id)) - c), 0.f, 1e-2f);
    EXPECT_GT(glm::length(test::centroid(r.world.lattice(r.id)) - glm::vec2(0.f)), 1.f);
  }
}

TEST(SlowInOut, TimingTableIsMonotoneAndEndsExact) {
  SlowInOutSettings s;
  s.enabled = true;
  const TimingTable t = slow_in_out::bake(s);
  EXPECT_EQ(t.u_of_tau.front(), 0.f);
  EXPECT_EQ(t.u_of_tau.back(), 1.f);
  for (std::size_t i = 1; i < t.u_of_tau.size(); ++i) {
    EXPECT_GE(t.u_of_tau[i], t.u_of_tau[i - 1]);
    EXPECT_GE(t.tau_of_u[i], t.tau_of_u[i - 1]);
  }
  // Round trip u → τ → u.
  for (float u : {0.1f, 0.3f, 0.5f, 0.8f}) EXPECT_NEAR(t.u_at(t.tau_at(u)), u, 2e-3f);
}

TEST(SlowInOut, TappedSlowPointDipsTheSpeed) {
  SlowInOutSettings s;
  s.enabled = true;
  s.profile = Profile::flat(1.f);
  const float before = slow_in_out::speed(s, 0.4f);
  s.slow_points.push_back({0.4f, 0.8f, 0.05f});
  EXPECT_NEAR(slow_in_out::speed(s, 0.4f), 0.2f * before, 1e-3f);
  EXPECT_NEAR(slow_in_out::speed(s, 0.8f), before, 1e-3f);
  // In the world: the object spends longer around the slow point.
  const TimingTable flat = slow_in_out::bake(SlowInOutSettings{.enabled = true, .profile = Profile::flat(1.f)});
  const TimingTable dip = slow_in_out::bake(s);
  EXPECT_GT(dip.tau_at(0.45f) - dip.tau_at(0.35f), 2.f * (flat.tau_at(0.45f) - flat.tau_at(0.35f)));
}

TEST(SlowInOut, SwitchingMidRunKeepsThePathPosition) {
  Scene r;
  make(r, false);
  const float h = r.world.settings().fixed_dt;
  for (int k = 0; k < 50; ++k) r.world.step(h);
  const float u = r.world.path_parameter(r.id);
  AmplifierSettings a = *r.world.amplifiers(r.id);
  a.slow_in_out.enabled = true;
  ASSERT_TRUE(r.world.set_amplifiers(r.id, a).ok());
  r.world.step(h);
  // One step moves at most the peak speed's worth: no jump.
  EXPECT_NEAR(r.world.path_parameter(r.id), u, 0.02f);
  EXPECT_GT(r.world.path_parameter(r.id), u);
  a.slow_in_out.enabled = false;
  const float u2 = r.world.path_parameter(r.id);
  ASSERT_TRUE(r.world.set_amplifiers(r.id, a).ok());
  r.world.step(h);
  EXPECT_NEAR(r.world.path_parameter(r.id), u2, 0.02f);
}

}  // namespace
}  // namespace toonamp
