// The C API adds nothing and loses nothing: the same scene through toonamp_c.h and through the
// C++ World gives bit-identical outputs on every frame (a hash over every output of every object:
// lattice, strokes, sprite mesh, line of action, trails), and the settings read back through C
// are the ones the C++ side holds.
#include <gtest/gtest.h>

#include "scenes.h"

namespace toonamp::c_test {
namespace {

constexpr int kFrames = 240;

TEST(CApiIdentity, CAndCppGiveTheSameBitsEveryFrame) {
  SceneData d;
  CScene c;
  CppScene cpp;
  ASSERT_NO_FATAL_FAILURE(build(d, c));
  ASSERT_NO_FATAL_FAILURE(build(d, cpp));
  EXPECT_EQ(hash_scene(c), hash_scene(cpp)) << "at rest";
  Hash all_c, all_cpp;
  std::size_t trail_frames = 0;
  for (int f = 0; f < kFrames; ++f) {
    ASSERT_NO_FATAL_FAILURE(frame(c, f));
    ASSERT_NO_FATAL_FAILURE(frame(cpp, f));
    const std::uint64_t hc = hash_scene(c), hcpp = hash_scene(cpp);
    ASSERT_EQ(hc, hcpp) << "frame " << f;
    all_c.u(hc), all_cpp.u(hcpp);
    trail_frames += !cpp.world.trails(cpp.ball).empty();
  }
  EXPECT_EQ(all_c.h, all_cpp.h);
  // The scene exercised what it claims: trails showed, the guard counters agree too.
  EXPECT_GT(trail_frames, 20u);
  toonamp_step_stats stats{};
  ASSERT_EQ(toonamp_world_get_stats(c.world, &stats), TOONAMP_OK);
  EXPECT_EQ(stats.internal_steps, cpp.world.stats().internal_steps);
  EXPECT_EQ(stats.dropped_steps, cpp.world.stats().dropped_steps);
  EXPECT_EQ(stats.guard_events, cpp.world.stats().guard_events);
  EXPECT_GT(stats.dropped_steps, 0u) << "the 0.4 s spikes run past max_substeps";
  double t = 0.0;
  ASSERT_EQ(toonamp_world_time(c.world, &t), TOONAMP_OK);
  EXPECT_EQ(t, cpp.world.time());
  toonamp_world_destroy(c.world);
}

// Changing settings mid-run through C and through C++ keeps the two runs identical.
TEST(CApiIdentity, LiveSettingChangesMatchToo) {
  SceneData d;
  CScene c;
  CppScene cpp;
  ASSERT_NO_FATAL_FAILURE(build(d, c));
  ASSERT_NO_FATAL_FAILURE(build(d, cpp));
  for (int f = 0; f < 120; ++f) {
    if (f == 40) {
      toonamp_amplifier_settings a{};
      ASSERT_EQ(toonamp_world_get_amplifiers(c.world, c.box, &a), TOONAMP_OK) << toonamp_last_error();
      a.time_warp.lag = 0.3f;
      a.squash_stretch.strength = -0.8f;
      a.follow_through.strength = 0.15f;
      ASSERT_EQ(toonamp_world_set_amplifiers(c.world, c.box, &a), TOONAMP_OK) << toonamp_last_error();
      AmplifierSettings b = *cpp.world.amplifiers(cpp.box);
      b.time_warp.lag = 0.3f;
      b.squash_stretch.strength = -0.8f;
      b.follow_through.strength = 0.15f;
      ASSERT_TRUE(cpp.world.set_amplifiers(cpp.box, b).ok());

      toonamp_solver_settings s = toonamp_default_solver_settings();
      s.region_half_width = 3;
      s.max_speed = 20.f;
      ASSERT_EQ(toonamp_world_set_solver(c.world, c.ball, &s), TOONAMP_OK) << toonamp_last_error();
      SolverSettings t;
      t.region_half_width = 3;
      t.max_speed = 20.f;
      ASSERT_TRUE(cpp.world.set_solver(cpp.ball, t).ok());
    }
    if (f == 80) {
      toonamp_rotation_sample r[2] = {{0.f, 0.f}, {1.f, 1.2f}};
      toonamp_motion m = toonamp_default_motion();
      m.kind = TOONAMP_MOTION_ROTATION;
      m.rotation = r;
      m.rotation_count = 2;
      m.pivot = {0.f, 10.f};
      ASSERT_EQ(toonamp_world_set_motion(c.world, c.pendulum, &m), TOONAMP_OK) << toonamp_last_error();
      Motion n;
      n.kind = MotionKind::kRotation;
      n.rotation = {{0.f, 0.f}, {1.f, 1.2f}};
      n.pivot = {0.f, 10.f};
      ASSERT_TRUE(cpp.world.set_motion(cpp.pendulum, n).ok());
      std::vector<std::uint8_t> roles(std::size_t(cpp.world.lattice(cpp.box).grid.node_count()), TOONAMP_NODE_PASSIVE);
      roles[0] = TOONAMP_NODE_STATIONARY;
      ASSERT_EQ(toonamp_world_set_roles(c.world, c.box, roles.data(), roles.size()), TOONAMP_OK) << toonamp_last_error();
      std::vector<NodeRole> cpp_roles(roles.size(), NodeRole::kPassive);
      cpp_roles[0] = NodeRole::kStationary;
      ASSERT_TRUE(cpp.world.set_roles(cpp.box, cpp_roles).ok());
    }
    ASSERT_NO_FATAL_FAILURE(frame(c, f));
    ASSERT_NO_FATAL_FAILURE(frame(cpp, f));
    ASSERT_EQ(hash_scene(c), hash_scene(cpp)) << "frame " << f;
  }
  toonamp_world_destroy(c.world);
}

// What get_amplifiers hands back is exactly what the C++ side holds, arrays included, and it can
// go straight back in.
TEST(CApiIdentity, AmplifiersReadBackAsTheCppSideHoldsThem) {
  SceneData d;
  CScene c;
  CppScene cpp;
  ASSERT_NO_FATAL_FAILURE(build(d, c));
  ASSERT_NO_FATAL_FAILURE(build(d, cpp));
  for (auto [cid, id] : {std::pair{c.ball, cpp.ball}, std::pair{c.box, cpp.box}}) {
    toonamp_amplifier_settings a{};
    ASSERT_EQ(toonamp_world_get_amplifiers(c.world, cid, &a), TOONAMP_OK) << toonamp_last_error();
    const AmplifierSettings& b = *cpp.world.amplifiers(id);
    ASSERT_EQ(a.squash_stretch.profile.knot_count, b.squash_stretch.profile.knots.size());
    for (std::size_t k = 0; k < b.squash_stretch.profile.knots.size(); ++k) {
      EXPECT_EQ(a.squash_stretch.profile.knots[k].u, b.squash_stretch.profile.knots[k].u);
      EXPECT_EQ(a.squash_stretch.profile.knots[k].value, b.squash_stretch.profile.knots[k].value);
    }
    ASSERT_EQ(a.slow_in_out.slow_point_count, b.slow_in_out.slow_points.size());
    ASSERT_EQ(a.anticipation.pose_count, b.anticipation.pose.size());
    for (std::size_t k = 0; k < b.anticipation.pose.size(); ++k) {
      EXPECT_EQ(a.anticipation.pose[k].x, b.anticipation.pose[k].x);
      EXPECT_EQ(a.anticipation.pose[k].y, b.anticipation.pose[k].y);
    }
    EXPECT_EQ(a.arcs.strength, b.arcs.strength);
    EXPECT_EQ(a.staging.seed, b.staging.seed);
    EXPECT_EQ(a.staging.threshold, b.staging.threshold);
    // Set back as read: the C++ side holds the same settings as before.
    const AmplifierSettings before = b;
    ASSERT_EQ(toonamp_world_set_amplifiers(c.world, cid, &a), TOONAMP_OK) << toonamp_last_error();
    ASSERT_EQ(toonamp_world_get_amplifiers(c.world, cid, &a), TOONAMP_OK);
    ASSERT_TRUE(cpp.world.set_amplifiers(id, before).ok());
  }
  for (int f = 0; f < 60; ++f) {
    ASSERT_NO_FATAL_FAILURE(frame(c, f));
    ASSERT_NO_FATAL_FAILURE(frame(cpp, f));
  }
  EXPECT_EQ(hash_scene(c), hash_scene(cpp));
  toonamp_world_destroy(c.world);
}

}  // namespace
}  // namespace toonamp::c_test
