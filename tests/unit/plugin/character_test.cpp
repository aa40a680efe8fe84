// Character: the skeletal runtime a game steps every frame (toonamp/character.h).

#include "toonamp/character.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <numbers>

#include "character_fixtures.h"
#include "support/counting_allocator.h"
#include "toonamp/skeleton/cartoon_filter.h"
#include "toonamp/skeleton/foot_lock.h"
#include "toonamp/skeleton/jump.h"
#include "toonamp/skeleton/time_shift.h"

namespace toonamp {
namespace {

using namespace test_character;

TEST(Character, AtZeroEveryAmplifierReturnsTheClip) {
  const Skeleton s = tailed_walker();
  const Clip clip = swinging(s);
  CharacterSettings settings = plain(0.f);
  SpringChain tail = tail_chain();
  tail.spring.strength = 0.f;  // the springs at zero too
  settings.springs = {tail};
  settings.bone_squash = {"LeftUpLeg", "LeftLeg", "Spine"};
  settings.squash.strength = 0.f;
  Character ch = make(s, clip, settings);
  Pose reference = rest_pose(s);
  float worst = 0.f, worst_offset = 0.f;
  for (int f = 0; f < 200; ++f) {  // 3.3 s: across the loop seam
    ch.step(1.f / 60.f);
    sample(clip, ch.time(), reference);
    const Pose& pose = ch.local_pose();
    for (int j = 0; j < s.size(); ++j) {
      worst = std::max(worst, angle_between(pose.rotations[j], reference.rotations[j]));
      worst_offset = std::max(worst_offset, glm::length(pose.translations[j] - reference.translations[j]));
      worst_offset = std::max(worst_offset, glm::length(pose.scales[j] - glm::vec3(1.f)));
    }
  }
  EXPECT_LT(worst * 180.f / kPi, 0.5f);
  EXPECT_LT(worst_offset, 1e-5f);
  EXPECT_NEAR(ch.time(), std::fmod(200.0 / 60.0, 2.0), 1e-5);
}

TEST(Character, ExaggerationIsThePreparedClipAtTheSameTime) {
  const Skeleton s = tailed_walker();
  const Clip clip = swinging(s);
  for (const ExaggerateMode mode : {ExaggerateMode::paper, ExaggerateMode::detail_preserving}) {
    CharacterSettings settings = plain(30.f);
    settings.mode = mode;
    Character ch = make(s, clip, settings);
    ExaggerateSettings es;
    es.mode = mode;
    // Paper mode reads the clip's Euler channels: a clip without a file's, in Z X Y channels.
    std::vector<JointChannels> layout;
    for (const Joint& j : s.joints) layout.push_back(j.end_site ? JointChannels{} : joint_channels());
    const ChannelCurves curves = to_channel_curves(s, clip, layout);
    if (mode == ExaggerateMode::paper) es.space = RotationSpace::euler_channels;
    const ExaggeratedClip prepared = prepare_exaggeration(s, clip, &curves, es);
    Pose reference = rest_pose(s), original = rest_pose(s);
    float moved = 0.f;
    for (int f = 0; f < 90; ++f) {
      ch.step(1.f / 45.f);
      sample(prepared, 30.f, ch.time(), reference);
      for (int j = 0; j < s.size(); ++j) {
        ASSERT_EQ(ch.local_pose().rotations[j], reference.rotations[j]) << "frame " << f << " joint " << j;
        ASSERT_EQ(ch.local_pose().translations[j], reference.translations[j]);
      }
      sample(clip, ch.time(), original);
      for (int j = 0; j < s.size(); ++j) moved = std::max(moved, angle_between(reference.rotations[j], original.rotations[j]));
    }
    EXPECT_GT(moved * 180.f / kPi, 3.f) << "C = 30 must change the clip for the comparison to mean anything";
  }
}

// The pipeline's stages in the documented order, built here from the skeleton primitives.
struct ReferencePipeline {
  ExaggeratedClip exaggerated, cartoon;
  JumpExaggeration jump;
  float units_per_degree;
  FootLock lock;
  FootLockState state;
  TimeShift shift;
  Pose original, filtered;

  ReferencePipeline(const Skeleton& s, const Clip& c, float time_shift, float feet_together) {
    exaggerated = prepare_exaggeration(s, c, nullptr);
    cartoon = prepare_cartoon_filter(s, c);
    jump = prepare_jump(s, c);
    units_per_degree = std::max(std::abs(jump.height.median), 1e-3f) / 90.f;
    lock = prepare_foot_lock(s, c, find_legs(s));
    lock.settings.feet_together = feet_together;
    state = make_foot_lock_state(s);
    TimeShiftSettings ts;
    ts.amount = time_shift;
    shift = prepare_time_shift(s, c, ts);
    original = filtered = rest_pose(s);
  }
  void pose_at(const Skeleton& s, double t, float C, float A, bool foot_lock, Pose& pose) {
    const double src = source_time(shift, t);
    sample(exaggerated, C, src, pose);
    apply_jump(jump, C * units_per_degree, src, pose);
    sample(cartoon, 0.f, src, original);
    sample(cartoon, A, src, filtered);
    for (int j = 0; j < pose.size(); ++j) {
      pose.rotations[j] = glm::normalize(pose.rotations[j] * (glm::inverse(original.rotations[j]) * filtered.rotations[j]));
      pose.translations[j] += filtered.translations[j] - original.translations[j];
    }
    if (foot_lock) apply_foot_lock(s, lock, src, pose, state);
  }
};

TEST(Character, PipelineIsTimeShiftExaggerationJumpFilterFootLock) {
  const Skeleton s = tailed_walker();
  const Clip clip = swinging(s);
  CharacterSettings settings = plain(25.f);
  settings.jump = true;
  settings.time_shift = 0.4f;
  settings.cartoon_filter = 2.f;
  settings.foot_lock = true;
  settings.feet_together = 0.3f;
  Character ch = make(s, clip, settings);
  ASSERT_EQ(ch.legs().size(), 2u);
  ASSERT_TRUE(ch.can_jump());
  ReferencePipeline ref(s, clip, 0.4f, 0.3f);
  Pose expected = rest_pose(s), unlocked = rest_pose(s), at = rest_pose(s);
  float lock_effect = 0.f;
  for (int f = 0; f < 150; ++f) {
    ch.step(1.f / 50.f);
    ref.pose_at(s, ch.time(), 25.f, 2.f, true, expected);
    for (int j = 0; j < s.size(); ++j) {
      ASSERT_LT(angle_between(ch.local_pose().rotations[j], expected.rotations[j]), 1e-5f) << "frame " << f << " joint " << j;
      ASSERT_LT(glm::length(ch.local_pose().translations[j] - expected.translations[j]), 1e-6f);
    }
    // amplified_pose_at gives the same at any time, and leaves step's outputs alone.
    ch.amplified_pose_at(ch.time(), at);
    for (int j = 0; j < s.size(); ++j) ASSERT_EQ(at.rotations[j], ch.local_pose().rotations[j]);
    ref.pose_at(s, ch.time(), 25.f, 2.f, false, unlocked);
    for (int j = 0; j < s.size(); ++j) lock_effect = std::max(lock_effect, angle_between(unlocked.rotations[j], expected.rotations[j]));
  }
  EXPECT_GT(lock_effect, 0.01f) << "the foot lock must act for the comparison to mean anything";
  EXPECT_NEAR(ch.duration(), clip.duration(), 1e-9);  // the time shift keeps the duration
}

// Per update, the tail tip's sideways (X) offset from where the animation puts it.
std::vector<float> tail_lag(float fps, float seconds, const CharacterSettings& settings) {
  const Skeleton s = tailed_walker();
  const Clip clip = slide_and_stop(s);
  Character ch = make(s, clip, settings);
  const int tip = s.find("Tail_End");
  Pose animated = rest_pose(s);
  std::vector<float> lag;
  const int frames = static_cast<int>(std::lround(seconds * fps));
  for (int f = 0; f < frames; ++f) {
    ch.step(1.f / fps);
    ch.amplified_pose_at(ch.time(), animated);
    lag.push_back(position_of(ch.model_matrices()[tip]).x - model_position(s, animated, tip).x);
  }
  return lag;
}

TEST(Character, SpringTailLagsOvershootsAndSettles) {
  CharacterSettings settings = plain(0.f);
  settings.wrap = Wrap::clamp;
  settings.springs = {tail_chain()};
  const std::vector<float> lag = tail_lag(60.f, 4.f, settings);
  EXPECT_LT(lag[50], -0.05f);  // moving +X: the tip trails behind
  float overshoot = 0.f;
  for (size_t f = 60; f < 120; ++f) overshoot = std::max(overshoot, lag[f]);
  EXPECT_GT(overshoot, 0.02f);  // after the stop it swings past
  EXPECT_LT(std::fabs(lag.back()), 2e-3f);  // and settles
}

// Per frame at the sampled times (every 1/6 s, where 30, 60, 144 and 240 Hz all have a frame):
// the tail tip's model position and the squashed thigh's scale.
struct Sampled {
  std::vector<glm::vec3> tip;
  std::vector<glm::vec3> scale;
};

Sampled run_at(int fps, const CharacterSettings& settings, float seconds) {
  const Skeleton s = tailed_walker();
  const Clip clip = swinging(s);
  Character ch = make(s, clip, settings);
  const int tip = s.find("Tail_End"), thigh = s.find("LeftUpLeg");
  Sampled out;
  const int frames = static_cast<int>(std::lround(seconds * fps));
  for (int f = 1; f <= frames; ++f) {
    // The game walks the character along +X, turning it about Y.
    const float t = static_cast<float>(f) / static_cast<float>(fps);
    EXPECT_TRUE(ch.set_placement({{1.5f * t, 0.f, 0.f}, glm::angleAxis(0.5f * t, glm::vec3(0, 1, 0))}).ok());
    ch.step(1.f / static_cast<float>(fps));
    if (f % (fps / 6) == 0) {
      out.tip.push_back(position_of(ch.model_matrices()[tip]));
      out.scale.push_back(ch.local_pose().scales[thigh]);
    }
  }
  return out;
}

TEST(Character, SpringsAndBoneSquashDoNotDependOnTheFrameRate) {
  CharacterSettings settings = plain(20.f);
  settings.springs = {tail_chain()};
  settings.bone_squash = {"LeftUpLeg"};
  settings.squash.strength = 0.2f;
  const Sampled a = run_at(30, settings, 3.f), b = run_at(60, settings, 3.f), c = run_at(144, settings, 3.f),
                d = run_at(240, settings, 3.f);
  ASSERT_EQ(a.tip.size(), 18u);
  float tip = 0.f, scale = 0.f, swing = 0.f, stretch = 0.f;
  for (size_t i = 0; i < a.tip.size(); ++i) {
    for (const Sampled* other : {&a, &c, &d}) {
      tip = std::max(tip, glm::length(other->tip[i] - b.tip[i]));
      scale = std::max(scale, glm::length(other->scale[i] - b.scale[i]));
    }
    swing = std::max(swing, std::fabs(b.tip[i].x));
    stretch = std::max(stretch, std::fabs(b.scale[i].x - 1.f));
  }
  EXPECT_GT(swing, 0.05f) << "the tail must swing for the comparison to mean anything";
  EXPECT_GT(stretch, 0.01f) << "the thigh must stretch for the comparison to mean anything";
  // Measured 2.2e-6 and 2.6e-6: the internal steps fall at the same times at every frame rate.
  EXPECT_LT(tip, 1e-4f) << "tip positions differ across 30/60/144/240 Hz (swing " << swing << ")";
  EXPECT_LT(scale, 1e-4f) << "squash scales differ across frame rates (stretch " << stretch << ")";
  std::printf("frame-rate spread: tip %.2g of swing %.2g, scale %.2g of stretch %.2g\n", tip, swing, scale, stretch);
}

TEST(Character, TeleportCarriesTheSpringsAndAJumpRestartsThem) {
  const Skeleton s = tailed_walker();
  const Clip clip = swinging(s);
  CharacterSettings settings = plain(10.f);
  settings.springs = {tail_chain()};
  const int tip = s.find("Tail_End");
  Character moved = make(s, clip, settings), teleported = make(s, clip, settings), jumped = make(s, clip, settings);
  Pose animated = rest_pose(s);
  float after_teleport = 0.f, after_jump = 0.f, swing = 0.f;
  for (int f = 1; f <= 120; ++f) {
    const float x = 2.f * f / 60.f;  // running sideways: the tail streams
    const glm::vec3 far(1000.f, 0.f, -500.f);
    ASSERT_TRUE(moved.set_placement({{x, 0.f, 0.f}}).ok());
    const glm::vec3 at = glm::vec3(x, 0.f, 0.f) + (f > 60 ? far : glm::vec3(0.f));
    ASSERT_TRUE(teleported.set_placement({at}).ok());
    if (f == 60) {  // this frame's move, then the jump
      ASSERT_TRUE(teleported.teleport({at + far}).ok());
    }
    ASSERT_TRUE(jumped.set_placement({f == 60 ? at + far : at}).ok());
    for (Character* c : {&moved, &teleported, &jumped}) c->step(1.f / 60.f);
    const glm::vec3 m = position_of(moved.model_matrices()[tip]);
    if (f >= 60) {
      after_teleport = std::max(after_teleport, glm::length(position_of(teleported.model_matrices()[tip]) - m));
      moved.amplified_pose_at(moved.time(), animated);
      swing = std::max(swing, glm::length(m - model_position(s, animated, tip)));
    }
    if (f == 60) {  // the plain jump restarted the tail at rest on the animation
      jumped.amplified_pose_at(jumped.time(), animated);
      after_jump = glm::length(position_of(jumped.model_matrices()[tip]) - model_position(s, animated, tip));
    }
  }
  EXPECT_GT(swing, 0.05f);              // the running tail swings...
  EXPECT_LT(after_teleport, 2e-3f);     // ...and the teleported one swings the same (float at 1000 units)
  EXPECT_LT(after_jump, 1e-4f);         // a jump without teleport: at rest, no whip
  EXPECT_EQ(teleported.placement().position, glm::vec3(2.f * 120 / 60.f, 0.f, 0.f) + glm::vec3(1000.f, 0.f, -500.f));
}

// Looping a clip that walks sideways, the body jumps back at the seam: the springs must carry on
// as they would on one longer clip of the same walk, without swinging or restarting.
TEST(Character, TheLoopSeamDoesNotSwingTheSprings) {
  const Skeleton s = tailed_walker();
  const auto walk = [](double t, Pose& p) { p.translations[0] = {static_cast<float>(t), 1.f, 0.f}; };
  const Clip loop = make_clip(s, 61, 30.0, walk);     // 2 s, 2 units sideways, looped
  const Clip longer = make_clip(s, 181, 30.0, walk);  // the same walk for 6 s
  CharacterSettings settings = plain(0.f);
  settings.springs = {tail_chain()};
  Character looped = make(s, loop, settings);
  settings.wrap = Wrap::clamp;
  Character straight = make(s, longer, settings);
  const int tip = s.find("Tail_End");
  Pose animated = rest_pose(s);
  const auto lag = [&](Character& ch) {  // the tip minus where the animation puts it
    ch.amplified_pose_at(ch.time(), animated);
    return position_of(ch.model_matrices()[tip]) - model_position(s, animated, tip);
  };
  float worst = 0.f, streaming = 0.f;
  int seams = 0;
  double last = 0.0;
  for (int f = 0; f < 350; ++f) {
    looped.step(1.f / 60.f);
    straight.step(1.f / 60.f);
    seams += looped.time() < last;
    last = looped.time();
    const glm::vec3 a = lag(looped), b = lag(straight);
    worst = std::max(worst, glm::length(a - b));
    streaming = std::max(streaming, -b.x);
  }
  EXPECT_EQ(seams, 2);
  EXPECT_GT(streaming, 0.05f);  // the tail streams behind the walk
  // Measured 5e-6; without carrying the springs across the seam: 0.14.
  EXPECT_LT(worst, 1e-4f) << "the looped tail differs from the straight one";
}

TEST(Character, StepAndLiveSettingsDoNotAllocate) {
  const Skeleton s = tailed_walker();
  const Clip clip = swinging(s);
  CharacterSettings settings = plain(15.f);
  settings.springs = {tail_chain()};
  settings.bone_squash = {"LeftUpLeg", "RightUpLeg"};
  settings.foot_lock = true;
  settings.cartoon_filter = 1.f;
  settings.time_shift = 0.3f;
  Character ch = make(s, clip, settings);
  SkinBinding binding;
  binding.joints = {0, 1, 2, 3};
  binding.inverse_bind.assign(4, glm::mat4(1.f));
  std::vector<glm::mat4> palette(4), rest_palette(static_cast<size_t>(s.size()));
  CharacterSettings live = settings;
  std::vector<float> dts;  // a game's uneven frames
  for (int f = 0; f < 400; ++f) dts.push_back((f % 7 == 0 ? 1.f / 25.f : 1.f / 90.f) + 1e-4f * static_cast<float>(f % 5));

  test::AllocationWindow window;
  for (int f = 0; f < 400; ++f) {
    live.exaggerate = 10.f + 0.05f * static_cast<float>(f);
    live.mode = f % 100 < 50 ? ExaggerateMode::detail_preserving : ExaggerateMode::paper;
    live.cartoon_filter = 1.f + 0.01f * static_cast<float>(f % 50);
    live.foot_lock = f % 30 < 20;
    live.feet_together = 0.002f * static_cast<float>(f % 100);
    live.jump = f % 60 < 30;
    live.speed = f < 200 ? 1.f : 1.25f;
    if (!ch.set_settings(live).ok()) ADD_FAILURE();
    if (!ch.set_placement({{0.01f * static_cast<float>(f), 0.f, 0.f}}).ok()) ADD_FAILURE();
    if (f == 150 && !ch.teleport({{50.f, 0.f, 0.f}}).ok()) ADD_FAILURE();
    ch.step(dts[static_cast<size_t>(f)]);
    if (f == 300) ch.step(0.5f);  // a hitch
    if (!ch.skinning_palette(binding, palette).ok() || !ch.skinning_palette(rest_palette).ok()) ADD_FAILURE();
    if (f == 350) ch.reset();
  }
  EXPECT_EQ(window.allocations(), 0u);
}

TEST(Character, BadInputGivesAStatusAndChangesNothing) {
  const Skeleton s = tailed_walker();
  const Clip clip = swinging(s);
  CharacterSettings settings = plain(20.f);
  settings.springs = {tail_chain()};
  Character ch = make(s, clip, settings), twin = make(s, clip, settings);
  for (Character* c : {&ch, &twin}) c->step(0.3f);
  const auto same_as_twin = [&] {
    if (ch.time() != twin.time() || ch.settings().exaggerate != twin.settings().exaggerate) return false;
    for (size_t j = 0; j < ch.model_matrices().size(); ++j)
      if (ch.model_matrices()[j] != twin.model_matrices()[j]) return false;
    return true;
  };

  // A clip that does not fit the skeleton: create fails and leaves `ch` as it was.
  Clip short_clip = clip;
  short_clip.joint_count = s.size() - 1;
  Status st = Character::create(s, short_clip, settings, ch);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("does not fit the skeleton"), std::string::npos) << st.message();
  Clip one_key = make_clip(s, 1, 30.0, [](double, Pose&) {});
  st = Character::create(s, one_key, settings, ch);
  EXPECT_NE(st.message().find("at least 2"), std::string::npos) << st.message();
  Character empty;
  EXPECT_FALSE(Character::create(s, short_clip, settings, empty).ok());
  EXPECT_FALSE(empty.valid());
  empty.step(0.1f);  // an empty character does nothing, and says so where it can fail
  EXPECT_TRUE(empty.model_matrices().empty());
  EXPECT_FALSE(empty.set_settings(settings).ok());

  // Settings: NaN C, an unknown spring joint, a chain starting at the root, a leaf to squash,
  // a knee that is not below its hip, an out-of-range spring.
  CharacterSettings bad = settings;
  bad.exaggerate = std::nanf("");
  st = ch.set_settings(bad);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("exaggerate"), std::string::npos) << st.message();
  EXPECT_FALSE(Character::create(s, clip, bad, ch).ok());
  bad = settings;
  bad.springs[0].base = "Tale";
  st = ch.set_settings(bad);
  EXPECT_NE(st.message().find("springs[0].base"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("'Tale'"), std::string::npos) << st.message();
  bad.springs[0].base = "Hips";
  EXPECT_NE(ch.set_settings(bad).message().find("root"), std::string::npos);
  bad.springs[0].base = JointRef(99);
  EXPECT_NE(ch.set_settings(bad).message().find("99"), std::string::npos);
  bad = settings;
  bad.springs[0].tip = "Head";
  EXPECT_NE(ch.set_settings(bad).message().find("not below"), std::string::npos);
  bad = settings;
  bad.bone_squash = {"Head"};
  EXPECT_NE(ch.set_settings(bad).message().find("no bone"), std::string::npos);
  bad = settings;
  bad.legs = {{"LeftUpLeg", "RightLeg", "RightFoot"}};
  EXPECT_NE(ch.set_settings(bad).message().find("legs[0].knee"), std::string::npos);
  bad = settings;
  bad.springs[0].spring.damping = -1.f;
  EXPECT_NE(ch.set_settings(bad).message().find("springs[0].spring.damping"), std::string::npos);
  bad = settings;
  bad.step = 0.f;
  EXPECT_FALSE(ch.set_settings(bad).ok());

  // Placements: NaN and a zero rotation.
  EXPECT_FALSE(ch.teleport({{std::nanf(""), 0.f, 0.f}}).ok());
  EXPECT_FALSE(ch.set_placement({{0.f, 0.f, 0.f}, glm::quat(0.f, 0.f, 0.f, 0.f)}).ok());
  EXPECT_EQ(ch.placement().position, glm::vec3(0.f));
  // Palettes: too small a buffer, a joint outside the skeleton.
  std::vector<glm::mat4> small(3);
  EXPECT_FALSE(ch.skinning_palette(small).ok());
  SkinBinding binding;
  binding.joints = {0, 99};
  binding.inverse_bind.assign(2, glm::mat4(1.f));
  EXPECT_NE(ch.skinning_palette(binding, small).message().find("99"), std::string::npos);

  EXPECT_TRUE(same_as_twin());
  for (Character* c : {&ch, &twin}) c->step(0.25f);
  EXPECT_TRUE(same_as_twin()) << "a refused call changed the character";
}

std::uint64_t hash(std::span<const glm::mat4> matrices, std::uint64_t h) {
  for (const glm::mat4& m : matrices) {
    unsigned char bytes[sizeof(glm::mat4)];
    std::memcpy(bytes, &m, sizeof bytes);
    for (unsigned char b : bytes) h = (h ^ b) * 1099511628211ull;  // FNV-1a
  }
  return h;
}

TEST(Character, SameInputsGiveTheSameBits) {
  const Skeleton s = tailed_walker();
  const Clip clip = swinging(s);
  CharacterSettings settings = plain(25.f);
  settings.springs = {tail_chain()};
  settings.bone_squash = {"LeftUpLeg", "Spine"};
  settings.foot_lock = true;
  settings.jump = true;
  const auto run = [&] {
    Character ch = make(s, clip, settings);
    std::uint64_t h = 1469598103934665603ull, state = 12345;
    for (int f = 0; f < 500; ++f) {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      const float dt = 1.f / 200.f + static_cast<float>(state >> 40) / static_cast<float>(1ull << 24) * (1.f / 20.f);
      EXPECT_TRUE(ch.set_placement({{0.02f * static_cast<float>(f), 0.f, 0.f}}).ok());
      ch.step(dt);
      h = hash(ch.model_matrices(), h);
    }
    return h;
  };
  EXPECT_EQ(run(), run());
}

TEST(Character, ResetPlaysFromTheStartWithTheSpringsAtRest) {
  const Skeleton s = tailed_walker();
  const Clip clip = swinging(s);
  CharacterSettings settings = plain(15.f);
  settings.springs = {tail_chain()};
  settings.bone_squash = {"LeftUpLeg"};
  Character ch = make(s, clip, settings), fresh = make(s, clip, settings);
  for (int f = 0; f < 77; ++f) ch.step(1.f / 60.f);
  ch.reset();
  EXPECT_EQ(ch.time(), 0.0);
  for (int f = 0; f < 30; ++f) {
    for (size_t j = 0; j < ch.model_matrices().size(); ++j) ASSERT_EQ(ch.model_matrices()[j], fresh.model_matrices()[j]);
    ch.step(1.f / 60.f);
    fresh.step(1.f / 60.f);
  }
}

TEST(Character, SettingsChangeLiveAndTheClipKeepsItsTime) {
  const Skeleton s = tailed_walker();
  const Clip clip = swinging(s);
  Character ch = make(s, clip, plain(0.f));
  for (int f = 0; f < 30; ++f) ch.step(1.f / 60.f);
  const double t = ch.time();
  CharacterSettings next = plain(40.f);
  next.time_shift = -0.5f;  // rebuilds the table
  next.speed = 2.f;
  next.springs = {tail_chain()};  // builds the springs, at rest
  ASSERT_TRUE(ch.set_settings(next).ok());
  ch.step(0.f);
  EXPECT_NEAR(ch.time(), t, 1e-9);
  ch.step(0.1f);
  EXPECT_NEAR(ch.time(), t + 0.2, 1e-6);  // at twice the speed
  ReferencePipeline ref(s, clip, -0.5f, 0.f);
  Pose expected = rest_pose(s);
  sample(ref.exaggerated, 40.f, source_time(ref.shift, ch.time()), expected);
  EXPECT_LT(angle_between(ch.local_pose().rotations[s.find("Spine")], expected.rotations[s.find("Spine")]), 1e-5f);
}

TEST(Character, PalettesAreTheModelMatricesTimesTheBinding) {
  const Skeleton s = tailed_walker();
  const Clip clip = swinging(s);
  Character ch = make(s, clip, plain(10.f));
  // The rest palette undoes the rest pose: palette times rest model matrix is the model matrix.
  std::vector<glm::mat4> rest_palette(static_cast<size_t>(s.size()));
  ch.step(0.4f);
  ASSERT_TRUE(ch.skinning_palette(rest_palette).ok());
  std::vector<glm::mat4> rest(static_cast<size_t>(s.size()));
  forward_kinematics(s, rest_pose(s), rest);
  for (int j = 0; j < s.size(); ++j) {
    const glm::mat4 back = rest_palette[j] * rest[j];
    for (int c = 0; c < 4; ++c) EXPECT_LT(glm::length(back[c] - ch.model_matrices()[j][c]), 1e-5f);
  }
  SkinBinding binding;
  binding.joints = {3, 7, 12};
  for (int j : binding.joints) binding.inverse_bind.push_back(glm::inverse(rest[j]));
  std::vector<glm::mat4> palette(3), expected(3);
  ASSERT_TRUE(ch.skinning_palette(binding, palette).ok());
  skin_matrices(ch.model_matrices(), binding, expected);
  EXPECT_EQ(palette, expected);
  EXPECT_EQ(palette[1], rest_palette[7]);
}

// A figure whose joints are named without foot or ankle (Y or Z up): its legs come from its shape.
Skeleton unnamed_figure(bool z_up) {
  Skeleton s;
  const auto v = [z_up](float x, float y, float z) { return z_up ? glm::vec3(x, -z, y) : glm::vec3(x, y, z); };
  const auto add = [&](const char* name, int parent, glm::vec3 offset) {
    s.joints.push_back({name, parent, offset, glm::quat(1, 0, 0, 0), false});
    return s.size() - 1;
  };
  const int pelvis = add("pelvis", -1, v(0.f, 0.9f, 0.f));
  const int chest = add("chest", pelvis, v(0.f, 0.3f, 0.f));
  const int neck = add("neck", chest, v(0.f, 0.2f, 0.f));
  add("skull", neck, v(0.f, 0.15f, 0.f));
  for (const float side : {1.f, -1.f}) {  // arms held out: they reach a side, not the floor
    const int a = add("arm_a", chest, v(0.15f * side, 0.15f, 0.f));
    const int b = add("arm_b", a, v(0.3f * side, 0.f, 0.f));
    add("arm_c", b, v(0.25f * side, 0.f, 0.f));
  }
  for (const float side : {1.f, -1.f}) {
    const int a = add(side > 0 ? "l_a" : "r_a", pelvis, v(0.1f * side, -0.05f, 0.f));
    const int b = add(side > 0 ? "l_b" : "r_b", a, v(0.f, -0.42f, 0.02f));
    const int c = add(side > 0 ? "l_c" : "r_c", b, v(0.f, -0.4f, -0.02f));
    add(side > 0 ? "l_d" : "r_d", c, v(0.f, -0.03f, 0.12f));
  }
  return s;
}

TEST(Character, LegsComeFromTheSkeletonsShape) {
  for (const bool z_up : {false, true}) {
    const Skeleton s = unnamed_figure(z_up);
    ASSERT_TRUE(find_legs(s).empty());
    const Clip stand = make_clip(s, 30, 30.0, [&](double t, Pose& p) {
      p.rotations[s.find("l_a")] = glm::angleAxis(0.3f * std::sin(6.f * static_cast<float>(t)), glm::vec3(1, 0, 0));
    });
    const std::vector<Limb> legs = find_legs_from_topology(s);
    ASSERT_EQ(legs.size(), 2u) << (z_up ? "Z up" : "Y up");
    EXPECT_EQ(legs[0].upper, s.find("l_a"));
    EXPECT_EQ(legs[0].middle, s.find("l_b"));
    EXPECT_EQ(legs[0].end, s.find("l_c"));  // the ankle, above the toe
    EXPECT_EQ(legs[1].end, s.find("r_c"));
    CharacterSettings settings = plain(0.f);
    settings.foot_lock = true;
    Character ch = make(s, stand, settings);
    ASSERT_EQ(ch.legs().size(), 2u);
    EXPECT_EQ(ch.legs()[1].upper, s.find("r_a"));
  }
  // A quadruped whose hind legs have two joints named foot (as the glTF sample fox): the names
  // give two overlapping "legs" per hind leg and none in front; the shape gives the four legs.
  Skeleton fox;
  const auto add = [&](const char* name, int parent, glm::vec3 offset) {
    fox.joints.push_back({name, parent, offset, glm::quat(1, 0, 0, 0), false});
    return fox.size() - 1;
  };
  const int hip = add("hip", -1, {0.f, 0.45f, 0.f});
  const int chest = add("spine", hip, {0.f, 0.02f, 0.5f});  // the body runs along +Z
  add("head", add("neck", chest, {0.f, 0.1f, 0.2f}), {0.f, 0.05f, 0.15f});
  add("tail_c", add("tail_b", add("tail_a", hip, {0.f, 0.05f, -0.1f}), {0.f, 0.f, -0.2f}), {0.f, 0.f, -0.2f});
  for (const float side : {1.f, -1.f}) {
    add("paw", add("fore_arm", add("upper_arm", chest, {0.07f * side, -0.05f, 0.f}), {0.f, -0.2f, 0.f}), {0.f, -0.19f, 0.f});
    const int leg = add("leg01", hip, {0.07f * side, -0.03f, 0.f});
    add("Foot02", add("Foot01", add("leg02", leg, {0.f, -0.15f, 0.05f}), {0.f, -0.14f, -0.06f}), {0.f, -0.12f, 0.01f});
  }
  EXPECT_EQ(find_legs(fox).size(), 4u);  // two per hind leg
  const Clip trot = make_clip(fox, 30, 30.0, [&](double t, Pose& p) {
    for (int j = 0; j < fox.size(); ++j)
      if (fox.joints[j].name == "upper_arm" || fox.joints[j].name == "leg01")
        p.rotations[j] = glm::angleAxis(0.4f * std::sin(6.f * static_cast<float>(t) + j), glm::vec3(1, 0, 0));
  });
  Character walker = make(fox, trot, plain(0.f));
  ASSERT_EQ(walker.legs().size(), 4u);
  std::vector<int> used(static_cast<size_t>(fox.size()), 0);
  for (const Limb& leg : walker.legs()) {
    const std::string end = fox.joints[leg.end].name;
    EXPECT_TRUE(end == "paw" || end == "Foot02") << end;
    for (int j : {leg.upper, leg.middle, leg.end}) EXPECT_EQ(++used[j], 1) << "legs share " << fox.joints[j].name;
  }

  // Named legs win over both searches.
  const Skeleton s = unnamed_figure(false);
  CharacterSettings settings = plain(0.f);
  settings.legs = {{"l_a", "l_b", "l_c"}};
  const Clip still = make_clip(s, 2, 30.0, [](double, Pose&) {});
  Character ch = make(s, still, settings);
  ASSERT_EQ(ch.legs().size(), 1u);
  EXPECT_EQ(ch.legs()[0].end, s.find("l_c"));
}

}  // namespace
}  // namespace toonamp
