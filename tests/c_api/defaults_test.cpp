// The toonamp_default_*() functions give the C++ API's defaults, field for field and bit for bit
// (the bell profile included), and the defaults pass the C API's own checks.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <thread>

#include "scenes.h"

namespace toonamp::c_test {
namespace {

void expect_profile(const toonamp_profile& c, const Profile& p, const char* what) {
  ASSERT_EQ(c.knot_count, p.knots.size()) << what;
  for (std::size_t k = 0; k < p.knots.size(); ++k) {
    EXPECT_EQ(std::memcmp(&c.knots[k].u, &p.knots[k].u, sizeof(float)), 0) << what << " knot " << k;
    EXPECT_EQ(std::memcmp(&c.knots[k].value, &p.knots[k].value, sizeof(float)), 0) << what << " knot " << k;
  }
}

TEST(CApiDefaults, TheBellIsProfileBellBitForBit) {
  expect_profile(toonamp_profile_bell(), Profile::bell(), "bell");
  EXPECT_EQ(toonamp_profile_bell().knots, toonamp_profile_bell().knots) << "static storage";
}

TEST(CApiDefaults, WorldLatticeSolverMotionSpriteStrokeMatchCpp) {
  const toonamp_world_settings w = toonamp_default_world_settings();
  EXPECT_EQ(w.fixed_dt, WorldSettings{}.fixed_dt);
  EXPECT_EQ(w.max_substeps, WorldSettings{}.max_substeps);
  const toonamp_lattice_settings l = toonamp_default_lattice_settings();
  EXPECT_EQ(l.resolution, LatticeSettings{}.resolution);
  EXPECT_EQ(l.cell_size, LatticeSettings{}.cell_size);
  EXPECT_EQ(l.margin, LatticeSettings{}.margin);
  const toonamp_solver_settings s = toonamp_default_solver_settings();
  const SolverSettings cs;
  EXPECT_EQ(s.region_half_width, cs.region_half_width);
  EXPECT_EQ(s.damping, cs.damping);
  EXPECT_EQ(s.inversion_guard, cs.inversion_guard);
  EXPECT_EQ(s.max_speed, cs.max_speed);
  const toonamp_motion m = toonamp_default_motion();
  EXPECT_EQ(int(m.kind), int(Motion{}.kind));
  EXPECT_EQ(m.translation, nullptr);
  EXPECT_EQ(m.translation_count, 0u);
  EXPECT_EQ(m.rotation, nullptr);
  EXPECT_EQ(m.rotation_count, 0u);
  EXPECT_EQ(m.pivot.x, Motion{}.pivot.x);
  EXPECT_EQ(m.pivot.y, Motion{}.pivot.y);
  EXPECT_EQ(m.period, Motion{}.period);
  const toonamp_sprite_desc sp = toonamp_default_sprite_desc();
  EXPECT_EQ(sp.columns, SpriteDesc{}.columns);
  EXPECT_EQ(sp.rows, SpriteDesc{}.rows);
  EXPECT_EQ(sp.min.x, SpriteDesc{}.min.x);
  EXPECT_EQ(sp.max.y, SpriteDesc{}.max.y);
  const toonamp_stroke_point p = toonamp_default_stroke_point();
  EXPECT_EQ(p.width, StrokePoint{}.width);
  EXPECT_EQ(p.position.x, 0.f);
  const toonamp_stroke st = toonamp_default_stroke();
  EXPECT_EQ(st.points, nullptr);
  EXPECT_EQ(st.point_count, 0u);
  EXPECT_EQ(st.color.r, Color{}.r);
  EXPECT_EQ(st.color.g, Color{}.g);
  EXPECT_EQ(st.color.b, Color{}.b);
  EXPECT_EQ(st.color.a, Color{}.a);
}

TEST(CApiDefaults, EveryAmplifierMatchesCpp) {
  const toonamp_amplifier_settings a = toonamp_default_amplifier_settings();
  const AmplifierSettings b;
  EXPECT_EQ(a.slow_in_out.enabled, b.slow_in_out.enabled);
  expect_profile(a.slow_in_out.profile, b.slow_in_out.profile, "slow_in_out.profile");
  EXPECT_EQ(a.slow_in_out.min_speed, b.slow_in_out.min_speed);
  EXPECT_EQ(a.slow_in_out.slow_point_count, b.slow_in_out.slow_points.size());
  EXPECT_EQ(a.slow_in_out.control_point, b.slow_in_out.control_point);
  EXPECT_EQ(a.squash_stretch.enabled, b.squash_stretch.enabled);
  EXPECT_EQ(a.squash_stretch.strength, b.squash_stretch.strength);
  expect_profile(a.squash_stretch.profile, b.squash_stretch.profile, "squash_stretch.profile");
  EXPECT_EQ(a.squash_stretch.driven_full_speed, b.squash_stretch.driven_full_speed);
  EXPECT_EQ(a.follow_through.enabled, b.follow_through.enabled);
  EXPECT_EQ(a.follow_through.strength, b.follow_through.strength);
  EXPECT_EQ(a.arcs.enabled, b.arcs.enabled);
  EXPECT_EQ(a.arcs.strength, b.arcs.strength);
  EXPECT_EQ(a.secondary_motion.enabled, b.secondary_motion.enabled);
  EXPECT_EQ(a.anticipation.enabled, b.anticipation.enabled);
  EXPECT_EQ(a.anticipation.strength, b.anticipation.strength);
  EXPECT_EQ(a.anticipation.distance, b.anticipation.distance);
  EXPECT_EQ(a.anticipation.angle, b.anticipation.angle);
  EXPECT_EQ(a.anticipation.lead, b.anticipation.lead);
  EXPECT_EQ(a.anticipation.pose_count, b.anticipation.pose.size());
  EXPECT_EQ(a.staging.enabled, b.staging.enabled);
  EXPECT_EQ(a.staging.threshold, b.staging.threshold);
  EXPECT_EQ(a.staging.density, b.staging.density);
  EXPECT_EQ(a.staging.length, b.staging.length);
  EXPECT_EQ(a.staging.width, b.staging.width);
  EXPECT_EQ(a.staging.jitter, b.staging.jitter);
  EXPECT_EQ(a.staging.seed, b.staging.seed);
  EXPECT_EQ(a.time_warp.enabled, b.time_warp.enabled);
  EXPECT_EQ(a.time_warp.lag, b.time_warp.lag);
  // Each amplifier's own default function is the same as its part of the whole.
  EXPECT_EQ(toonamp_default_staging_settings().density, a.staging.density);
  EXPECT_EQ(toonamp_default_anticipation_settings().lead, a.anticipation.lead);
  EXPECT_EQ(toonamp_default_object_desc().amplifiers.squash_stretch.profile.knots, toonamp_profile_bell().knots);
}

// A default object is valid, and a default object in C behaves as a default object in C++.
TEST(CApiDefaults, TheDefaultObjectIsValidAndBehavesAsCpps) {
  toonamp_world* w = nullptr;
  ASSERT_EQ(toonamp_world_create(nullptr, &w), TOONAMP_OK) << toonamp_last_error();
  const toonamp_object_desc d = toonamp_default_object_desc();
  toonamp_object_id id{};
  ASSERT_EQ(toonamp_world_create_object(w, &d, &id), TOONAMP_OK) << toonamp_last_error();
  EXPECT_NE(id.generation, 0u);
  toonamp_lattice_grid g{};
  ASSERT_EQ(toonamp_world_get_lattice(w, id, &g), TOONAMP_OK);
  World cpp;
  ObjectId cid;
  ASSERT_TRUE(cpp.create_object(ObjectDesc{}, cid).ok());
  EXPECT_EQ(g.nx, cpp.lattice(cid).grid.nx);
  EXPECT_EQ(g.ny, cpp.lattice(cid).grid.ny);
  EXPECT_EQ(g.nx, 3);
  toonamp_world_settings s{};
  ASSERT_EQ(toonamp_world_get_settings(w, &s), TOONAMP_OK);
  EXPECT_EQ(s.fixed_dt, cpp.settings().fixed_dt);
  toonamp_world_destroy(w);
  toonamp_world_destroy(nullptr);  // allowed, does nothing
}

TEST(CApiDefaults, VersionAndResultNames) {
  EXPECT_STREQ(toonamp_version(), TOONAMP_VERSION_STRING);
  EXPECT_EQ(std::to_string(TOONAMP_VERSION_MAJOR) + "." + std::to_string(TOONAMP_VERSION_MINOR) + "." +
                std::to_string(TOONAMP_VERSION_PATCH),
            std::string(toonamp_version()));
  EXPECT_STREQ(toonamp_result_name(TOONAMP_OK), "TOONAMP_OK");
  EXPECT_STREQ(toonamp_result_name(TOONAMP_ERROR_CYCLE), "TOONAMP_ERROR_CYCLE");
  EXPECT_STREQ(toonamp_result_name(TOONAMP_ERROR_OUT_OF_MEMORY), "TOONAMP_ERROR_OUT_OF_MEMORY");
  EXPECT_STREQ(toonamp_result_name(toonamp_result(77)), "unknown toonamp_result");
}

// The error text belongs to the thread that failed.
TEST(CApiDefaults, TheLastErrorIsPerThread) {
  ASSERT_EQ(toonamp_world_step(nullptr, 0.f), TOONAMP_ERROR_INVALID_ARGUMENT);
  const std::string mine = toonamp_last_error();
  EXPECT_NE(mine.find("toonamp_world_step: world is NULL"), std::string::npos) << mine;
  std::string theirs, theirs_before;
  std::thread t([&] {
    theirs_before = toonamp_last_error();
    toonamp_world* w = nullptr;
    toonamp_world_settings s = toonamp_default_world_settings();
    s.max_substeps = 0;
    (void)toonamp_world_create(&s, &w);
    theirs = toonamp_last_error();
  });
  t.join();
  EXPECT_EQ(theirs_before, "");
  EXPECT_NE(theirs.find("settings.max_substeps = 0 is out of range [1, 1000]"), std::string::npos) << theirs;
  EXPECT_EQ(std::string(toonamp_last_error()), mine);
}

}  // namespace
}  // namespace toonamp::c_test
