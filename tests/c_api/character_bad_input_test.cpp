// Bad input through the skeletal C API returns an error code with a message naming what was wrong,
// never crashes, and never changes the character: each test makes bad calls on one character and
// none on its twin (the same creature, stepped the same), then checks that every output and
// setting of the two is still bit-identical, at once and over the next frames. Failed creations
// write nothing to their out pointer.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "style_scenes.h"

namespace toonamp::c_test {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

// Outputs, settings and placement: what a failed call must not touch.
std::uint64_t state(toonamp_character* c) {
  Hash h;
  h.u(hash_outputs(c));
  toonamp_character_settings s{};
  EXPECT_EQ(toonamp_character_get_settings(c, &s), TOONAMP_OK) << toonamp_last_error();
  h.f(s.exaggerate), h.u(s.mode), h.u(s.jump), h.f(s.time_shift), h.f(s.cartoon_filter), h.u(s.foot_lock);
  std::size_t style_channels = 0;
  if (s.style) {
    EXPECT_EQ(toonamp_style_channel_count(s.style, &style_channels), TOONAMP_OK);
  }
  h.u(s.style != nullptr), h.u(style_channels), h.f(s.style_amount);
  h.f(s.feet_together), h.u(s.leg_count), h.bytes(s.legs, s.leg_count * sizeof(toonamp_leg));
  h.u(s.spring_count), h.bytes(s.springs, s.spring_count * sizeof(toonamp_spring_chain));
  h.u(s.bone_squash_count), h.bytes(s.bone_squash, s.bone_squash_count * sizeof(int32_t));
  h.bytes(&s.squash, sizeof s.squash), h.u(s.wrap), h.f(s.speed), h.f(s.step), h.u(std::uint64_t(s.max_substeps));
  toonamp_placement p{};
  EXPECT_EQ(toonamp_character_get_placement(c, &p), TOONAMP_OK);
  h.bytes(&p, sizeof p);
  return h.h;
}

class CharacterBadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_NO_FATAL_FAILURE(build(d_, a_));
    ASSERT_NO_FATAL_FAILURE(build(d_, b_));
    for (; frame_ < 40; ++frame_) {  // mid-clip, the tail swinging
      ASSERT_NO_FATAL_FAILURE(frame(a_, frame_));
      ASSERT_NO_FATAL_FAILURE(frame(b_, frame_));
    }
  }
  void TearDown() override {
    destroy(a_);
    destroy(b_);
  }

  // `call` on character a_ must fail with `code`, its message holding every one of `words`.
  void expect_fails(toonamp_result code, const std::function<toonamp_result(toonamp_character*)>& call,
                    std::initializer_list<std::string> words) {
    const toonamp_result r = call(a_.character);
    EXPECT_EQ(r, code) << toonamp_result_name(r) << ": " << toonamp_last_error();
    const std::string message = toonamp_last_error();
    for (const std::string& w : words) EXPECT_NE(message.find(w), std::string::npos) << "'" << w << "' in: " << message;
  }

  // The settings with one change made by `change` (the arrays it points to are copies here).
  void expect_settings_refused(const std::function<void(toonamp_character_settings&)>& change,
                               std::initializer_list<std::string> words) {
    toonamp_character_settings s = d_.settings;
    change(s);
    expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT,
                 [&](toonamp_character* c) { return toonamp_character_set_settings(c, &s); }, words);
    // And creating a character with them fails the same way, writing nothing.
    toonamp_character* made = reinterpret_cast<toonamp_character*>(0x1);
    EXPECT_EQ(toonamp_character_create(a_.skeleton, a_.clip, &s, &made), TOONAMP_ERROR_INVALID_ARGUMENT);
    EXPECT_EQ(made, reinterpret_cast<toonamp_character*>(0x1));
  }

  void expect_unchanged() {
    ASSERT_EQ(state(a_.character), state(b_.character)) << "the failed call changed the character";
    for (int k = 0; k < 40; ++k, ++frame_) {
      ASSERT_NO_FATAL_FAILURE(frame(a_, frame_));
      ASSERT_NO_FATAL_FAILURE(frame(b_, frame_));
      ASSERT_EQ(hash_outputs(a_.character), hash_outputs(b_.character)) << "diverged " << k << " frames after";
    }
    ASSERT_EQ(state(a_.character), state(b_.character));
  }

  CreatureData d_;
  CCreature a_, b_;
  int frame_ = 0;
};

// --- NULL handles and pointers ----------------------------------------------------------------

TEST_F(CharacterBadInput, ANullCharacterIsRefusedByEveryCall) {
  toonamp_character_settings s = toonamp_default_character_settings();
  toonamp_placement p = toonamp_default_placement();
  toonamp_mat4 m[2];
  toonamp_joint_transform pose[2];
  int32_t i32[2] = {0, 0};
  const char* name = nullptr;
  std::size_t n = 0;
  double t = 0.0;
  const std::vector<std::pair<const char*, std::function<toonamp_result()>>> calls = {
      {"set_settings", [&] { return toonamp_character_set_settings(nullptr, &s); }},
      {"get_settings", [&] { return toonamp_character_get_settings(nullptr, &s); }},
      {"set_placement", [&] { return toonamp_character_set_placement(nullptr, p); }},
      {"teleport", [&] { return toonamp_character_teleport(nullptr, p); }},
      {"get_placement", [&] { return toonamp_character_get_placement(nullptr, &p); }},
      {"reset", [&] { return toonamp_character_reset(nullptr); }},
      {"step", [&] { return toonamp_character_step(nullptr, 0.01f); }},
      {"time", [&] { return toonamp_character_time(nullptr, &t); }},
      {"duration", [&] { return toonamp_character_duration(nullptr, &t); }},
      {"joint_count", [&] { return toonamp_character_joint_count(nullptr, &n); }},
      {"read_parents", [&] { return toonamp_character_read_parents(nullptr, i32, 2, &n); }},
      {"joint_name", [&] { return toonamp_character_joint_name(nullptr, 0, &name); }},
      {"find_joint", [&] { return toonamp_character_find_joint(nullptr, "hips", i32); }},
      {"read_local_pose", [&] { return toonamp_character_read_local_pose(nullptr, pose, 2, &n); }},
      {"read_model_matrices", [&] { return toonamp_character_read_model_matrices(nullptr, m, 2, &n); }},
      {"read_skinning_palette", [&] { return toonamp_character_read_skinning_palette(nullptr, m, 2, &n); }},
      {"read_bound_palette", [&] { return toonamp_character_read_bound_palette(nullptr, i32, m, 1, m + 1, 1, &n); }},
      {"set_clip", [&] { return toonamp_character_set_clip(nullptr, a_.clip); }},
      {"read_legs", [&] { return toonamp_character_read_legs(nullptr, nullptr, 0, &n); }},
  };
  for (const auto& [fn, call] : calls) {
    n = 12345;
    EXPECT_EQ(call(), TOONAMP_ERROR_INVALID_ARGUMENT) << fn;
    const std::string message = toonamp_last_error();
    EXPECT_NE(message.find(std::string("toonamp_character_") + fn + ": character is NULL"), std::string::npos) << message;
    EXPECT_EQ(n, 12345u) << fn << " wrote its count on failure";
  }
  toonamp_character_destroy(nullptr);  // allowed: nothing
  toonamp_skeleton_destroy(nullptr);
  toonamp_clip_destroy(nullptr);
  expect_unchanged();
}

TEST_F(CharacterBadInput, NullHandlesAndOutPointersOfTheSkeletonAndClip) {
  toonamp_skeleton* skeleton = reinterpret_cast<toonamp_skeleton*>(0x1);
  toonamp_clip* clip = reinterpret_cast<toonamp_clip*>(0x1);
  toonamp_character* character = reinterpret_cast<toonamp_character*>(0x1);
  std::size_t n = 7;
  toonamp_joint_desc j{};
  int32_t index = 3;
  toonamp_clip_info info{};
  EXPECT_EQ(toonamp_skeleton_create(d_.joints.data(), d_.joints.size(), nullptr), TOONAMP_ERROR_INVALID_ARGUMENT);
  EXPECT_STREQ(toonamp_last_error(), "toonamp_skeleton_create: out is NULL");
  EXPECT_EQ(toonamp_skeleton_create(nullptr, 3, &skeleton), TOONAMP_ERROR_INVALID_ARGUMENT);
  EXPECT_STREQ(toonamp_last_error(), "toonamp_skeleton_create: joints is NULL but its count is 3");
  EXPECT_EQ(toonamp_skeleton_joint_count(nullptr, &n), TOONAMP_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(toonamp_skeleton_joint_count(a_.skeleton, nullptr), TOONAMP_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(toonamp_skeleton_get_joint(nullptr, 0, &j), TOONAMP_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(toonamp_skeleton_get_joint(a_.skeleton, 15, &j), TOONAMP_ERROR_INVALID_ARGUMENT);
  EXPECT_STREQ(toonamp_last_error(), "toonamp_skeleton_get_joint: joint = 15 but the skeleton has 15 joints");
  EXPECT_EQ(toonamp_skeleton_find_joint(a_.skeleton, nullptr, &index), TOONAMP_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(toonamp_clip_create(nullptr, &d_.clip, &clip), TOONAMP_ERROR_INVALID_ARGUMENT);
  EXPECT_STREQ(toonamp_last_error(), "toonamp_clip_create: skeleton is NULL");
  EXPECT_EQ(toonamp_clip_create(a_.skeleton, nullptr, &clip), TOONAMP_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(toonamp_clip_get_info(nullptr, &info), TOONAMP_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(toonamp_character_create(nullptr, a_.clip, nullptr, &character), TOONAMP_ERROR_INVALID_ARGUMENT);
  EXPECT_STREQ(toonamp_last_error(), "toonamp_character_create: skeleton is NULL");
  EXPECT_EQ(toonamp_character_create(a_.skeleton, nullptr, nullptr, &character), TOONAMP_ERROR_INVALID_ARGUMENT);
  EXPECT_STREQ(toonamp_last_error(), "toonamp_character_create: clip is NULL");
  EXPECT_EQ(toonamp_character_create(a_.skeleton, a_.clip, nullptr, nullptr), TOONAMP_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(skeleton, reinterpret_cast<toonamp_skeleton*>(0x1));
  EXPECT_EQ(clip, reinterpret_cast<toonamp_clip*>(0x1));
  EXPECT_EQ(character, reinterpret_cast<toonamp_character*>(0x1));
  EXPECT_EQ(n, 7u);
  EXPECT_EQ(index, 3);
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [](toonamp_character* c) { return toonamp_character_set_settings(c, nullptr); },
               {"toonamp_character_set_settings: settings is NULL"});
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [](toonamp_character* c) { return toonamp_character_get_settings(c, nullptr); },
               {"out is NULL"});
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [](toonamp_character* c) { return toonamp_character_time(c, nullptr); },
               {"out is NULL"});
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [](toonamp_character* c) { return toonamp_character_joint_count(c, nullptr); },
               {"count is NULL"});
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT,
               [](toonamp_character* c) { return toonamp_character_read_model_matrices(c, nullptr, 4, nullptr); },
               {"matrices is NULL but its capacity is 4"});
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT,
               [](toonamp_character* c) { return toonamp_character_read_skinning_palette(c, nullptr, 15, nullptr); },
               {"palette is NULL but its capacity is 15"});
  expect_unchanged();
}

// --- NaN and infinity ---------------------------------------------------------------------------

TEST_F(CharacterBadInput, NaNAndInfinityAreRefused) {
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [](toonamp_character* c) { return toonamp_character_step(c, kNaN); },
               {"toonamp_character_step: dt = nan is not finite"});
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [](toonamp_character* c) { return toonamp_character_step(c, kInf); },
               {"dt = inf is not finite"});
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [](toonamp_character* c) { return toonamp_character_step(c, -0.01f); },
               {"dt = -0.00999999978 is out of range"});
  toonamp_placement p = creature_placement(3);
  p.position.y = kNaN;
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](toonamp_character* c) { return toonamp_character_set_placement(c, p); },
               {"placement.position.y = nan is not finite"});
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](toonamp_character* c) { return toonamp_character_teleport(c, p); },
               {"toonamp_character_teleport: placement.position.y"});
  p = creature_placement(3);
  p.rotation.w = kInf;
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](toonamp_character* c) { return toonamp_character_set_placement(c, p); },
               {"placement.rotation", "is not finite"});
  expect_settings_refused([](toonamp_character_settings& s) { s.exaggerate = kNaN; }, {"settings->exaggerate = nan is not finite"});
  expect_settings_refused([](toonamp_character_settings& s) { s.cartoon_filter = -kInf; }, {"settings->cartoon_filter = -inf"});
  expect_settings_refused([](toonamp_character_settings& s) { s.speed = kNaN; }, {"settings->speed"});
  expect_settings_refused([](toonamp_character_settings& s) { s.squash.frequency = kInf; }, {"settings->squash.frequency = inf"});
  std::vector<toonamp_spring_chain> springs;
  expect_settings_refused(
      [&](toonamp_character_settings& s) {
        springs.assign(s.springs, s.springs + s.spring_count);
        springs[0].damping = kNaN;
        s.springs = springs.data();
      },
      {"settings->springs[0].damping = nan is not finite"});
  // A bound palette's inverse bind matrices.
  int32_t joints[2] = {kHips, kHead};
  toonamp_mat4 inverse[2] = {};
  inverse[1].m[7] = kNaN;
  toonamp_mat4 out[2];
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT,
               [&](toonamp_character* c) { return toonamp_character_read_bound_palette(c, joints, inverse, 2, out, 2, nullptr); },
               {"inverse_bind[1] is not finite"});
  expect_unchanged();
}

// --- out of range ---------------------------------------------------------------------------------

TEST_F(CharacterBadInput, OutOfRangeSettingsAreRefusedNotClamped) {
  expect_settings_refused([](toonamp_character_settings& s) { s.exaggerate = 361.f; },
                          {"settings->exaggerate = 361 is out of range [-360, 360]"});
  expect_settings_refused([](toonamp_character_settings& s) { s.time_shift = 0.95f; }, {"settings->time_shift = 0.949999988"});
  expect_settings_refused([](toonamp_character_settings& s) { s.feet_together = 1.5f; }, {"settings->feet_together = 1.5"});
  expect_settings_refused([](toonamp_character_settings& s) { s.speed = -200.f; }, {"settings->speed = -200"});
  expect_settings_refused([](toonamp_character_settings& s) { s.step = 0.2f; }, {"settings->step"});
  expect_settings_refused([](toonamp_character_settings& s) { s.max_substeps = 0; }, {"settings->max_substeps = 0"});
  expect_settings_refused([](toonamp_character_settings& s) { s.mode = toonamp_exaggerate_mode(7); }, {"settings->mode = 7"});
  expect_settings_refused([](toonamp_character_settings& s) { s.wrap = toonamp_wrap(-1); }, {"settings->wrap = -1"});
  expect_settings_refused([](toonamp_character_settings& s) { s.squash.max_stretch = 0.5f; }, {"settings->squash.max_stretch = 0.5"});
  expect_settings_refused(
      [](toonamp_character_settings& s) {
        const unsigned char two = 2;
        std::memcpy(&s.foot_lock, &two, 1);  // a bool as an FFI may hand it
      },
      {"settings->foot_lock = 2 is out of range [0, 1]"});
  expect_unchanged();
}

TEST_F(CharacterBadInput, JointsThatAreNotTheSkeletonsOrDoNotSuitTheirUseAreRefused) {
  std::vector<toonamp_spring_chain> springs;
  std::vector<int32_t> squash;
  std::vector<toonamp_leg> legs;
  const auto spring = [&](int32_t base, int32_t tip) {
    return [&, base, tip](toonamp_character_settings& s) {
      toonamp_spring_chain chain = toonamp_default_spring_chain();
      chain.base = base, chain.tip = tip;
      springs = {chain};
      s.springs = springs.data();
      s.spring_count = 1;
    };
  };
  expect_settings_refused(spring(99, -1), {"settings->springs[0].base = 99 is out of range [0, 14]"});
  expect_settings_refused(spring(kTail1, -2), {"settings->springs[0].tip = -2 is out of range [-1, 14]"});
  expect_settings_refused(spring(kHips, -1), {"springs[0].base", "is the root 'hips'"});
  expect_settings_refused(spring(kTail2, kHead), {"springs[0].tip", "'head' is not below the base 'tail2'"});
  expect_settings_refused(
      [&](toonamp_character_settings& s) {
        toonamp_spring_chain a = toonamp_default_spring_chain(), b = a;
        a.base = kTail1, b.base = kTail2;
        springs = {a, b};
        s.springs = springs.data();
        s.spring_count = 2;
      },
      {"springs[1]", "turns 'tail2', which an earlier chain turns too"});
  expect_settings_refused(
      [&](toonamp_character_settings& s) {
        squash = {kSpine, kTailEnd};
        s.bone_squash = squash.data();
        s.bone_squash_count = 2;
      },
      {"bone_squash[1]", "'tail_end', which has no bone to squash"});
  expect_settings_refused(
      [&](toonamp_character_settings& s) {
        squash = {int32_t(kCreatureJoints)};
        s.bone_squash = squash.data();
        s.bone_squash_count = 1;
      },
      {"settings->bone_squash[0] = 15 is out of range [0, 14]"});
  expect_settings_refused(
      [&](toonamp_character_settings& s) {
        legs = {{kLeftHip, kLeftKnee, kLeftAnkle}, {kRightHip, kLeftKnee, kRightAnkle}};
        s.legs = legs.data();
      },
      {"legs[1].knee", "'l_knee' is not below the hip 'r_hip'"});
  expect_settings_refused(
      [&](toonamp_character_settings& s) {
        s.springs = nullptr;
        s.spring_count = 2;
      },
      {"settings->springs is NULL but its count is 2"});
  expect_unchanged();
}

TEST_F(CharacterBadInput, PlacementsThatAreNotRotationsAreRefused) {
  toonamp_placement p = creature_placement(2);
  p.rotation = {0.f, 0.f, 0.f, 0.f};
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](toonamp_character* c) { return toonamp_character_set_placement(c, p); },
               {"placement.rotation = (0, 0, 0, 0) is not a unit quaternion (length 0"});
  p.rotation = {0.f, 0.6f, 0.f, 0.9f};  // length 1.08
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](toonamp_character* c) { return toonamp_character_teleport(c, p); },
               {"is not a unit quaternion"});
  p = creature_placement(2);
  p.position.x = 2e6f;
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](toonamp_character* c) { return toonamp_character_set_placement(c, p); },
               {"placement.position.x = 2000000 is out of range [-1000000, 1000000]"});
  expect_unchanged();
}

// --- wrong array sizes ----------------------------------------------------------------------------

TEST_F(CharacterBadInput, ArraysTooSmallWriteOnlyTheSize) {
  std::vector<toonamp_mat4> m(kCreatureJoints);
  for (toonamp_mat4& x : m) x.m[0] = -7.f;
  std::vector<toonamp_joint_transform> pose(kCreatureJoints);
  pose[0].scale.x = -7.f;
  std::vector<int32_t> parents(kCreatureJoints, 99);
  std::size_t n = 0;
  EXPECT_EQ(toonamp_character_read_model_matrices(a_.character, m.data(), 14, &n), TOONAMP_ERROR_BUFFER_TOO_SMALL);
  EXPECT_STREQ(toonamp_last_error(), "toonamp_character_read_model_matrices: matrices holds 14 elements but the output has 15");
  EXPECT_EQ(n, 15u);
  EXPECT_EQ(toonamp_character_read_skinning_palette(a_.character, m.data(), 3, &n), TOONAMP_ERROR_BUFFER_TOO_SMALL);
  EXPECT_EQ(toonamp_character_read_local_pose(a_.character, pose.data(), 0, &n), TOONAMP_ERROR_BUFFER_TOO_SMALL);
  EXPECT_EQ(n, 15u);
  EXPECT_EQ(toonamp_character_read_parents(a_.character, parents.data(), 1, nullptr), TOONAMP_ERROR_BUFFER_TOO_SMALL);
  int32_t joints[3] = {kHips, kHead, kTail3};
  toonamp_mat4 inverse[3] = {};
  EXPECT_EQ(toonamp_character_read_bound_palette(a_.character, joints, inverse, 3, m.data(), 2, &n),
            TOONAMP_ERROR_BUFFER_TOO_SMALL);
  EXPECT_EQ(n, 3u);
  for (const toonamp_mat4& x : m) EXPECT_EQ(x.m[0], -7.f) << "a failed reader wrote into the array";
  EXPECT_EQ(pose[0].scale.x, -7.f);
  EXPECT_EQ(parents[0], 99);
  // A size query: NULL with capacity 0.
  EXPECT_EQ(toonamp_character_read_model_matrices(a_.character, nullptr, 0, &n), TOONAMP_ERROR_BUFFER_TOO_SMALL);
  EXPECT_EQ(n, 15u);
  // A bound palette naming a joint the character has not.
  joints[1] = 15;
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT,
               [&](toonamp_character* c) { return toonamp_character_read_bound_palette(c, joints, inverse, 3, m.data(), 3, &n); },
               {"joints[1] = 15 is not a joint of the character (it has 15)"});
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT,
               [&](toonamp_character* c) { return toonamp_character_read_bound_palette(c, nullptr, inverse, 3, m.data(), 3, &n); },
               {"joints is NULL but its count is 3"});
  const char* name = "unchanged";
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](toonamp_character* c) { return toonamp_character_joint_name(c, 15, &name); },
               {"joint = 15 but the character has 15 joints"});
  EXPECT_STREQ(name, "unchanged");
  expect_unchanged();
}

// --- skeletons and clips that are not right -------------------------------------------------------

TEST_F(CharacterBadInput, AClipThatDoesNotFitItsSkeletonIsRefused) {
  // A three-joint chain and a clip for it.
  std::vector<toonamp_joint_desc> chain(d_.joints.begin(), d_.joints.begin() + 3);
  toonamp_skeleton* small = nullptr;
  ASSERT_EQ(toonamp_skeleton_create(chain.data(), chain.size(), &small), TOONAMP_OK) << toonamp_last_error();
  std::vector<toonamp_quat> rotations(2 * 3, toonamp_quat{0.f, 0.f, 0.f, 1.f});
  toonamp_clip_desc desc = toonamp_default_clip_desc();
  desc.frame_count = 2;
  desc.joint_count = 3;
  desc.rotations = rotations.data();
  toonamp_clip* small_clip = nullptr;
  ASSERT_EQ(toonamp_clip_create(small, &desc, &small_clip), TOONAMP_OK) << toonamp_last_error();

  // The creature's clip on the small skeleton, and the small clip on the creature.
  toonamp_clip* clip = reinterpret_cast<toonamp_clip*>(0x1);
  EXPECT_EQ(toonamp_clip_create(small, &d_.clip, &clip), TOONAMP_ERROR_INVALID_ARGUMENT);
  EXPECT_STREQ(toonamp_last_error(),
               "toonamp_clip_create: desc->joint_count = 15 but the skeleton has 3 joints: the clip does not fit it");
  EXPECT_EQ(clip, reinterpret_cast<toonamp_clip*>(0x1));
  toonamp_character* made = reinterpret_cast<toonamp_character*>(0x1);
  EXPECT_EQ(toonamp_character_create(a_.skeleton, small_clip, nullptr, &made), TOONAMP_ERROR_INVALID_ARGUMENT);
  EXPECT_STREQ(toonamp_last_error(),
               "toonamp_character_create: the clip has 3 joints but the skeleton has 15: the clip does not fit it");
  EXPECT_EQ(toonamp_character_create(small, a_.clip, nullptr, &made), TOONAMP_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(made, reinterpret_cast<toonamp_character*>(0x1));
  // It does fit its own.
  ASSERT_EQ(toonamp_character_create(small, small_clip, nullptr, &made), TOONAMP_OK) << toonamp_last_error();
  toonamp_character_destroy(made);
  toonamp_clip_destroy(small_clip);
  toonamp_skeleton_destroy(small);
  expect_unchanged();
}

TEST_F(CharacterBadInput, BadSkeletonsAreRefusedNamingTheJoint) {
  const auto refused = [&](const std::function<void(std::vector<toonamp_joint_desc>&)>& change, const char* words) {
    std::vector<toonamp_joint_desc> joints = d_.joints;
    change(joints);
    toonamp_skeleton* s = reinterpret_cast<toonamp_skeleton*>(0x1);
    EXPECT_EQ(toonamp_skeleton_create(joints.data(), joints.size(), &s), TOONAMP_ERROR_INVALID_ARGUMENT) << words;
    EXPECT_NE(std::string(toonamp_last_error()).find(words), std::string::npos) << toonamp_last_error();
    EXPECT_EQ(s, reinterpret_cast<toonamp_skeleton*>(0x1));
  };
  refused([](auto& j) { j[4].parent = 9; }, "joints[4].parent = 9 is out of range [-1, 3]");
  refused([](auto& j) { j[2].parent = 2; }, "joints[2].parent = 2 is out of range [-1, 1]");
  refused([](auto& j) { j[0].parent = -2; }, "joints[0].parent = -2 is out of range [-1, -1]");
  refused([](auto& j) { j[6].rest_offset.z = kNaN; }, "joints[6].rest_offset.z = nan is not finite");
  refused([](auto& j) { j[3].rest_rotation = {0.f, 0.f, 0.f, 2.f}; }, "joints[3].rest_rotation = (0, 0, 0, 2) is not a unit quaternion");
  refused([](auto& j) { j[5].rest_scale = {1.f, 0.f, 1.f}; }, "joints[5].rest_scale.y = 0 is out of range");
  refused([](auto& j) { j.clear(); }, "joint_count = 0 is out of range [1, 65536]");
  refused([](auto& j) {
    const unsigned char seven = 7;
    std::memcpy(&j[1].end_site, &seven, 1);
  }, "joints[1].end_site = 7 is out of range [0, 1]");
  expect_unchanged();
}

TEST_F(CharacterBadInput, BadClipsAreRefusedNamingTheKey) {
  const auto refused = [&](const std::function<void(toonamp_clip_desc&, std::vector<toonamp_quat>&, std::vector<toonamp_vec3>&)>& change,
                           const char* words) {
    toonamp_clip_desc desc = d_.clip;
    std::vector<toonamp_quat> rotations = d_.rotations;
    std::vector<toonamp_vec3> vectors(rotations.size(), toonamp_vec3{0.f, 0.f, 0.f});
    desc.rotations = rotations.data();
    change(desc, rotations, vectors);
    toonamp_clip* c = reinterpret_cast<toonamp_clip*>(0x1);
    EXPECT_EQ(toonamp_clip_create(a_.skeleton, &desc, &c), TOONAMP_ERROR_INVALID_ARGUMENT) << words;
    EXPECT_NE(std::string(toonamp_last_error()).find(words), std::string::npos) << toonamp_last_error();
    EXPECT_EQ(c, reinterpret_cast<toonamp_clip*>(0x1));
  };
  refused([](auto& d, auto&, auto&) { d.frame_count = 1; }, "desc->frame_count = 1 is out of range [2, 268435456]");
  refused([](auto& d, auto&, auto&) { d.frame_time = 0.0; }, "desc->frame_time = 0 is out of range [0.0001, 10]");
  refused([](auto& d, auto&, auto&) { d.frame_time = std::nan(""); }, "desc->frame_time = nan is not finite");
  refused([](auto& d, auto&, auto&) { d.joint_count = 14; }, "desc->joint_count = 14 but the skeleton has 15 joints");
  refused([](auto& d, auto&, auto&) { d.rotations = nullptr; }, "desc->rotations is NULL");
  refused([](auto&, auto& r, auto&) { r[17 * 15 + 4].y = kNaN; }, "desc->rotations[259]");
  refused([](auto&, auto& r, auto&) { r[20] = {0.5f, 0.5f, 0.5f, 0.6f}; }, "desc->rotations[20] = (0.5, 0.5, 0.5, 0.600000024) is not a unit quaternion");
  refused([](auto& d, auto&, auto& v) { d.translations = v.data(); }, "desc->translations and desc->root_translations are both set");
  refused([](auto& d, auto&, auto& v) {
    d.root_translations = nullptr;
    v[33].x = 3e6f;
    d.translations = v.data();
  }, "desc->translations[33].x = 3000000 is out of range");
  refused([](auto& d, auto&, auto& v) {
    for (auto& s : v) s = {1.f, 1.f, 1.f};
    v[7].z = -kInf;
    d.scales = v.data();
  }, "desc->scales[7].z = -inf is not finite");
  expect_unchanged();
}

// --- styles and clips that do not fit -------------------------------------------------------------

// A three-joint chain (the creature's first three joints) and a still clip of it.
struct SmallCreature {
  toonamp_skeleton* skeleton = nullptr;
  toonamp_clip* clip = nullptr;
  explicit SmallCreature(const CreatureData& d) {
    std::vector<toonamp_joint_desc> chain(d.joints.begin(), d.joints.begin() + 3);
    EXPECT_EQ(toonamp_skeleton_create(chain.data(), chain.size(), &skeleton), TOONAMP_OK) << toonamp_last_error();
    std::vector<toonamp_quat> rotations(4 * 3, toonamp_quat{0.f, 0.f, 0.f, 1.f});
    toonamp_clip_desc desc = toonamp_default_clip_desc();
    desc.frame_count = 4;
    desc.joint_count = 3;
    desc.rotations = rotations.data();
    EXPECT_EQ(toonamp_clip_create(skeleton, &desc, &clip), TOONAMP_OK) << toonamp_last_error();
  }
  ~SmallCreature() {
    toonamp_clip_destroy(clip);
    toonamp_skeleton_destroy(skeleton);
  }
};

// A style learned on `joints` (the creature's, changed) from the creature's walk to itself.
toonamp_style* style_on(const std::vector<toonamp_joint_desc>& joints, const CreatureData& d) {
  toonamp_skeleton* skeleton = nullptr;
  toonamp_clip* clip = nullptr;
  toonamp_style* style = nullptr;
  EXPECT_EQ(toonamp_skeleton_create(joints.data(), joints.size(), &skeleton), TOONAMP_OK) << toonamp_last_error();
  EXPECT_EQ(toonamp_clip_create(skeleton, &d.clip, &clip), TOONAMP_OK) << toonamp_last_error();
  const std::vector<int32_t> cycles = creature_cycles();
  toonamp_style_learn_settings s = toonamp_default_style_learn_settings();
  s.neutral_cycles = s.stylised_cycles = cycles.data();
  s.neutral_cycle_count = s.stylised_cycle_count = cycles.size();
  EXPECT_EQ(toonamp_style_learn(skeleton, clip, clip, &s, &style), TOONAMP_OK) << toonamp_last_error();
  toonamp_clip_destroy(clip);
  toonamp_skeleton_destroy(skeleton);
  return style;
}

TEST_F(CharacterBadInput, AStyleOfAnotherSkeletonOrABadAmountIsRefused) {
  expect_settings_refused([](toonamp_character_settings& s) { s.style_amount = kNaN; },
                          {"settings->style_amount = nan is not finite"});
  expect_settings_refused([](toonamp_character_settings& s) { s.style_amount = 11.f; },
                          {"settings->style_amount = 11 is out of range [-10, 10]"});
  const SmallCreature small(d_);
  const std::vector<int32_t> cycles = {0, 3};
  toonamp_style_learn_settings ls = toonamp_default_style_learn_settings();
  ls.neutral_cycles = ls.stylised_cycles = cycles.data();
  ls.neutral_cycle_count = ls.stylised_cycle_count = cycles.size();
  toonamp_style* three = nullptr;
  ASSERT_EQ(toonamp_style_learn(small.skeleton, small.clip, small.clip, &ls, &three), TOONAMP_OK) << toonamp_last_error();
  expect_settings_refused([&](toonamp_character_settings& s) { s.style = three; },
                          {"settings->style was learned on a skeleton of 3 joints; the character's has 15"});
  std::vector<toonamp_joint_desc> joints = d_.joints;
  joints[kTail1].parent = kSpine;
  toonamp_style* moved_tail = style_on(joints, d_);
  expect_settings_refused([&](toonamp_character_settings& s) { s.style = moved_tail; },
                          {"settings->style was learned on a skeleton of another shape: joint 3 ('tail1') has parent 1 "
                           "there, parent 0 here"});
  joints = d_.joints;
  joints[kTailEnd].end_site = false;
  toonamp_style* no_end_site = style_on(joints, d_);
  expect_settings_refused([&](toonamp_character_settings& s) { s.style = no_end_site; },
                          {"joint 6 ('tail_end') has parent 5 there, parent 5 (an End Site) here"});
  toonamp_style_destroy(three);
  toonamp_style_destroy(moved_tail);
  toonamp_style_destroy(no_end_site);
  expect_unchanged();
}

TEST_F(CharacterBadInput, LearningAStyleRefusesBadInputWritingNothing) {
  const Swagger swagger(d_, a_.skeleton);
  const SmallCreature small(d_);
  const std::vector<int32_t> cycles = creature_cycles();
  const auto refused = [&](const std::function<toonamp_result(toonamp_style**)>& call, const char* words) {
    toonamp_style* out = reinterpret_cast<toonamp_style*>(0x1);
    EXPECT_EQ(call(&out), TOONAMP_ERROR_INVALID_ARGUMENT) << words;
    EXPECT_NE(std::string(toonamp_last_error()).find(words), std::string::npos) << toonamp_last_error();
    EXPECT_EQ(out, reinterpret_cast<toonamp_style*>(0x1)) << words;
  };
  const auto with = [&](const std::function<void(toonamp_style_learn_settings&)>& change) {
    return [&, change](toonamp_style** out) {
      toonamp_style_learn_settings s = toonamp_default_style_learn_settings();
      s.neutral_cycles = s.stylised_cycles = cycles.data();
      s.neutral_cycle_count = s.stylised_cycle_count = cycles.size();
      change(s);
      return toonamp_style_learn(a_.skeleton, a_.clip, swagger.clip, &s, out);
    };
  };
  refused([&](toonamp_style** out) { return toonamp_style_learn(nullptr, a_.clip, swagger.clip, nullptr, out); },
          "toonamp_style_learn: skeleton is NULL");
  refused([&](toonamp_style** out) { return toonamp_style_learn(a_.skeleton, nullptr, swagger.clip, nullptr, out); },
          "toonamp_style_learn: neutral is NULL");
  refused([&](toonamp_style** out) { return toonamp_style_learn(a_.skeleton, a_.clip, nullptr, nullptr, out); },
          "toonamp_style_learn: stylised is NULL");
  EXPECT_EQ(toonamp_style_learn(a_.skeleton, a_.clip, swagger.clip, nullptr, nullptr), TOONAMP_ERROR_INVALID_ARGUMENT);
  EXPECT_STREQ(toonamp_last_error(), "toonamp_style_learn: out is NULL");
  refused([&](toonamp_style** out) { return toonamp_style_learn(a_.skeleton, small.clip, swagger.clip, nullptr, out); },
          "toonamp_style_learn: the neutral clip has 3 joints but the skeleton has 15: the neutral clip does not fit it");
  refused([&](toonamp_style** out) { return toonamp_style_learn(a_.skeleton, a_.clip, small.clip, nullptr, out); },
          "toonamp_style_learn: the stylised clip has 3 joints but the skeleton has 15");
  refused([&](toonamp_style** out) { return toonamp_style_learn(small.skeleton, small.clip, a_.clip, nullptr, out); },
          "the stylised clip has 15 joints but the skeleton has 3");
  refused(with([](auto& s) { s.neutral_cycle_count = 1; }),
          "settings->neutral_cycle_count = 1: give at least two cycle starts (one whole cycle), or none");
  const std::vector<int32_t> backwards = {0, 30, 20}, beyond = {0, 61}, negative = {-1, 30};
  refused(with([&](auto& s) { s.neutral_cycles = backwards.data(), s.neutral_cycle_count = 3; }),
          "settings->neutral_cycles[2] = 20 does not come after settings->neutral_cycles[1] = 30");
  refused(with([&](auto& s) { s.stylised_cycles = beyond.data(), s.stylised_cycle_count = 2; }),
          "settings->stylised_cycles[1] = 61 is out of range [0, 60]");
  refused(with([&](auto& s) { s.stylised_cycles = negative.data(); s.stylised_cycle_count = 2; }),
          "settings->stylised_cycles[0] = -1 is out of range [0, 60]");
  refused(with([](auto& s) { s.neutral_cycles = nullptr; }), "settings->neutral_cycles is NULL but its count is 3");
  refused(with([](auto& s) { s.leg = {kLeftHip, kRightKnee, kRightAnkle}; }),
          "settings->leg.knee = 12 is not below settings->leg.hip = 7");
  refused(with([](auto& s) { s.leg = {kLeftHip, kLeftKnee, 99}; }), "settings->leg.ankle = 99 is out of range [0, 14]");
  refused(with([](auto& s) { s.leg = {-1, -1, kLeftAnkle}; }), "settings->leg.hip = -1 is out of range [0, 14]");
  // The creature's feet slide (its hips glide on as its legs swing): no landings to find cycles on.
  refused([&](toonamp_style** out) { return toonamp_style_learn(a_.skeleton, a_.clip, swagger.clip, nullptr, out); },
          "the neutral clip's foot (joint 9 'l_ankle') lands 0 times: finding its cycles needs two landings; give "
          "settings->neutral_cycles");
  refused(with([](auto& s) { s.stylised_cycles = nullptr, s.stylised_cycle_count = 0; }),
          "the stylised clip's foot (joint 9 'l_ankle') lands 0 times");
  // The handle's readers.
  std::size_t n = 5;
  EXPECT_EQ(toonamp_style_channel_count(nullptr, &n), TOONAMP_ERROR_INVALID_ARGUMENT);
  EXPECT_STREQ(toonamp_last_error(), "toonamp_style_channel_count: style is NULL");
  EXPECT_EQ(toonamp_style_joint_count(nullptr, &n), TOONAMP_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(n, 5u);
  toonamp_style_destroy(nullptr);  // allowed: nothing
  expect_unchanged();
}

TEST_F(CharacterBadInput, SetClipRefusesAClipThatDoesNotFit) {
  const SmallCreature small(d_);
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](toonamp_character* c) { return toonamp_character_set_clip(c, small.clip); },
               {"toonamp_character_set_clip: the clip has 3 joints but the skeleton has 15: the clip does not fit it"});
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [](toonamp_character* c) { return toonamp_character_set_clip(c, nullptr); },
               {"toonamp_character_set_clip: clip is NULL"});
  toonamp_leg legs[1] = {{7, 7, 7}};
  std::size_t n = 0;
  expect_fails(TOONAMP_ERROR_BUFFER_TOO_SMALL,
               [&](toonamp_character* c) { return toonamp_character_read_legs(c, legs, 1, &n); },
               {"toonamp_character_read_legs: legs holds 1 elements but the output has 2"});
  EXPECT_EQ(legs[0].hip, 7) << "a failed reader wrote into the array";
  expect_unchanged();
}

}  // namespace
}  // namespace toonamp::c_test
