// Memory through the skeletal C API: the per-frame calls allocate nothing (placement, teleport,
// step, every reader, live changes of the clip's amplifiers, playback and the springs' and
// squash's numbers, and the failures a game may hit every frame), and when an allocation fails
// the call returns TOONAMP_ERROR_OUT_OF_MEMORY with a message, writing nothing and leaving the
// character as it was.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "../unit/plugin/support/counting_allocator.h"
#include "character_scenes.h"

namespace toonamp::c_test {
namespace {

TEST(CApiCharacterMemory, PerFrameCallsDoNotAllocate) {
  CreatureData d;
  CCreature c;
  ASSERT_NO_FATAL_FAILURE(build(d, c));
  for (int f = 0; f < 5; ++f) ASSERT_NO_FATAL_FAILURE(frame(c, f));
  std::vector<toonamp_mat4> m(kCreatureJoints), bound(3);
  std::vector<toonamp_joint_transform> pose(kCreatureJoints);
  std::vector<int32_t> parents(kCreatureJoints);
  const int32_t joints[3] = {kTail2, kHips, kRightToe};
  toonamp_mat4 inverse[3] = {};
  for (toonamp_mat4& x : inverse) x.m[0] = x.m[5] = x.m[10] = x.m[15] = 1.f;
  // The settings a game tweaks live: the clip's amplifiers and playback, and the springs' and
  // squash's numbers on the same joints (their chains and joints stay: those would rebuild).
  std::vector<toonamp_spring_chain> springs = d.springs;
  toonamp_character_settings live = d.settings;
  live.springs = springs.data();
  toonamp_character_settings read{};
  ASSERT_EQ(toonamp_character_get_settings(c.character, &read), TOONAMP_OK);  // sizes its storage
  std::size_t calls = 0, n = 0;
  double t = 0.0;
  const char* name = nullptr;
  int32_t index = 0;
  test::AllocationWindow window;
  for (int f = 5; f < 200; ++f) {
    if (f % 10 == 0) {
      live.exaggerate = 10.f + float(f % 40);
      live.cartoon_filter = 0.01f * float(f % 70);
      live.feet_together = 0.005f * float(f % 100);
      live.mode = f % 20 ? TOONAMP_EXAGGERATE_DETAIL_PRESERVING : TOONAMP_EXAGGERATE_PAPER;
      live.jump = f % 30 != 0;
      live.speed = 0.8f + 0.002f * float(f);
      live.wrap = f % 40 ? TOONAMP_WRAP_LOOP : TOONAMP_WRAP_CLAMP;
      springs[0].frequency = 1.f + 0.03f * float(f);
      springs[0].damping = 0.1f + 0.004f * float(f);
      springs[0].strength = 0.5f + 0.002f * float(f);
      springs[0].teleport_distance = 2.f + 0.01f * float(f);
      live.squash.strength = 0.02f + 0.0005f * float(f);
      live.squash.max_stretch = 1.2f + 0.003f * float(f);
      live.squash.frequency = 2.f + 0.02f * float(f);
      live.squash.damping = 0.2f + 0.003f * float(f);
      live.squash.teleport_speed = 100.f + float(f);
      calls += toonamp_character_set_settings(c.character, &live) == TOONAMP_OK;
      calls += toonamp_character_get_settings(c.character, &read) == TOONAMP_OK;
    }
    if (f == 100) calls += toonamp_character_teleport(c.character, teleport_target()) == TOONAMP_OK;
    else calls += toonamp_character_set_placement(c.character, creature_placement(f)) == TOONAMP_OK;
    calls += toonamp_character_step(c.character, creature_dt(f)) == TOONAMP_OK;
    calls += toonamp_character_read_local_pose(c.character, pose.data(), pose.size(), &n) == TOONAMP_OK;
    calls += toonamp_character_read_model_matrices(c.character, m.data(), m.size(), &n) == TOONAMP_OK;
    calls += toonamp_character_read_skinning_palette(c.character, m.data(), m.size(), &n) == TOONAMP_OK;
    calls += toonamp_character_read_bound_palette(c.character, joints, inverse, 3, bound.data(), 3, &n) == TOONAMP_OK;
    calls += toonamp_character_read_parents(c.character, parents.data(), parents.size(), &n) == TOONAMP_OK;
    calls += toonamp_character_time(c.character, &t) == TOONAMP_OK;
    calls += toonamp_character_duration(c.character, &t) == TOONAMP_OK;
    calls += toonamp_character_joint_count(c.character, &n) == TOONAMP_OK;
    calls += toonamp_character_joint_name(c.character, kHead, &name) == TOONAMP_OK;
    calls += toonamp_character_find_joint(c.character, "tail3", &index) == TOONAMP_OK;
    if (f % 50 == 0) calls += toonamp_character_reset(c.character) == TOONAMP_OK;
    // Failures a game may hit every frame report without allocating.
    if (toonamp_character_read_model_matrices(c.character, m.data(), 2, &n) != TOONAMP_ERROR_BUFFER_TOO_SMALL) ADD_FAILURE();
    if (toonamp_character_step(c.character, std::nanf("")) != TOONAMP_ERROR_INVALID_ARGUMENT) ADD_FAILURE();
    toonamp_placement bad = creature_placement(f);
    bad.rotation.w = 3.f;
    if (toonamp_character_set_placement(c.character, bad) != TOONAMP_ERROR_INVALID_ARGUMENT) ADD_FAILURE();
  }
  const std::size_t allocations = window.allocations();
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(calls, 195u * 12u + 2u * 19u + 3u);
  EXPECT_EQ(read.speed, live.speed) << "the live settings took";
  EXPECT_EQ(read.exaggerate, live.exaggerate);
  ASSERT_EQ(read.spring_count, 1u);
  EXPECT_EQ(read.springs[0].frequency, springs[0].frequency);
  EXPECT_EQ(read.springs[0].teleport_distance, springs[0].teleport_distance);
  EXPECT_EQ(read.squash.frequency, live.squash.frequency);
  EXPECT_EQ(read.squash.teleport_speed, live.squash.teleport_speed);
  destroy(c);
}

// A control: the window does see what allocates (a new time shift rebuilds its table).
TEST(CApiCharacterMemory, TheWindowSeesARebuild) {
  CreatureData d;
  CCreature c;
  ASSERT_NO_FATAL_FAILURE(build(d, c));
  toonamp_character_settings s = d.settings;
  s.time_shift = -0.2f;
  std::size_t allocations = 0;
  {
    test::AllocationWindow window;
    ASSERT_EQ(toonamp_character_set_settings(c.character, &s), TOONAMP_OK) << toonamp_last_error();
    allocations = window.allocations();
  }
  EXPECT_GT(allocations, 0u);
  destroy(c);
}

TEST(CApiCharacterMemory, OutOfMemoryIsAnErrorCodeAndChangesNothing) {
  CreatureData d;
  CCreature a, b;
  ASSERT_NO_FATAL_FAILURE(build(d, a));
  ASSERT_NO_FATAL_FAILURE(build(d, b));
  for (int f = 0; f < 20; ++f) {
    ASSERT_NO_FATAL_FAILURE(frame(a, f));
    ASSERT_NO_FATAL_FAILURE(frame(b, f));
  }
  // New chains and a new time shift: a rebuild, which must allocate.
  toonamp_character_settings s = d.settings;
  std::vector<toonamp_spring_chain> springs = d.springs;
  springs[0].tip = kTail3;
  s.springs = springs.data();
  s.time_shift = 0.5f;
  toonamp_skeleton* skeleton = reinterpret_cast<toonamp_skeleton*>(0x1);
  toonamp_clip* clip = reinterpret_cast<toonamp_clip*>(0x1);
  toonamp_character* character = reinterpret_cast<toonamp_character*>(0x1);
  toonamp_result made_skeleton, made_clip, made_character, set;
  std::size_t refused = 0;
  {
    test::FailAllocations refuse;
    made_skeleton = toonamp_skeleton_create(d.joints.data(), d.joints.size(), &skeleton);
    made_clip = toonamp_clip_create(a.skeleton, &d.clip, &clip);
    made_character = toonamp_character_create(a.skeleton, a.clip, &d.settings, &character);
    set = toonamp_character_set_settings(a.character, &s);
    refused = refuse.refused();
  }
  EXPECT_GE(refused, 4u);
  EXPECT_EQ(made_skeleton, TOONAMP_ERROR_OUT_OF_MEMORY);
  EXPECT_EQ(made_clip, TOONAMP_ERROR_OUT_OF_MEMORY);
  EXPECT_EQ(made_character, TOONAMP_ERROR_OUT_OF_MEMORY);
  EXPECT_EQ(set, TOONAMP_ERROR_OUT_OF_MEMORY);
  EXPECT_EQ(std::string(toonamp_last_error()), "toonamp_character_set_settings: out of memory");
  EXPECT_EQ(skeleton, reinterpret_cast<toonamp_skeleton*>(0x1));
  EXPECT_EQ(clip, reinterpret_cast<toonamp_clip*>(0x1));
  EXPECT_EQ(character, reinterpret_cast<toonamp_character*>(0x1));
  // The character is its twin still, and keeps working.
  for (int f = 20; f < 90; ++f) {
    ASSERT_NO_FATAL_FAILURE(frame(a, f));
    ASSERT_NO_FATAL_FAILURE(frame(b, f));
    ASSERT_EQ(hash_outputs(a.character), hash_outputs(b.character)) << "frame " << f;
  }
  ASSERT_EQ(toonamp_character_set_settings(a.character, &s), TOONAMP_OK) << toonamp_last_error();
  destroy(a);
  destroy(b);
}

}  // namespace
}  // namespace toonamp::c_test
