// The character's style and clip through the C API: a style learned in C plays bit for bit as the
// C++ Character with the same style learned in C++, with every stage on, placements, a teleport
// and a live amount; at amount 0 it is the clip as it was; it reads back and is kept after its
// handle is freed; changing only the amount allocates nothing; set_clip switches the clip as the
// C++ set_clip does; the legs the foot lock holds read back.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>

#include "../unit/plugin/support/counting_allocator.h"
#include "style_scenes.h"

namespace toonamp::c_test {
namespace {

// Every output of the C character equals the C++ one's, bit for bit.
void expect_same(const CCreature& c, const Character& cpp, int f) {
  std::vector<toonamp_mat4> model(kCreatureJoints), palette(kCreatureJoints);
  std::vector<toonamp_joint_transform> pose(kCreatureJoints);
  std::size_t n = 0;
  ASSERT_EQ(toonamp_character_read_model_matrices(c.character, model.data(), model.size(), &n), TOONAMP_OK);
  ASSERT_EQ(std::memcmp(model.data(), cpp.model_matrices().data(), n * sizeof(glm::mat4)), 0) << "model, frame " << f;
  std::vector<glm::mat4> want(kCreatureJoints);
  ASSERT_TRUE(cpp.skinning_palette(want).ok());
  ASSERT_EQ(toonamp_character_read_skinning_palette(c.character, palette.data(), palette.size(), &n), TOONAMP_OK);
  ASSERT_EQ(std::memcmp(palette.data(), want.data(), n * sizeof(glm::mat4)), 0) << "palette, frame " << f;
  ASSERT_EQ(toonamp_character_read_local_pose(c.character, pose.data(), pose.size(), &n), TOONAMP_OK);
  for (std::size_t j = 0; j < n; ++j) {
    const glm::quat& q = cpp.local_pose().rotations[j];
    ASSERT_EQ(std::memcmp(&pose[j].rotation, &q, sizeof q), 0) << "rotation, frame " << f << " joint " << j;
  }
  double t = -1.0;
  ASSERT_EQ(toonamp_character_time(c.character, &t), TOONAMP_OK);
  ASSERT_EQ(t, cpp.time()) << f;
}

// The angle (radians) between joint j's local rotations in two C characters now.
float turn_between(const toonamp_character* a, const toonamp_character* b, int j) {
  toonamp_joint_transform pa[kCreatureJoints], pb[kCreatureJoints];
  std::size_t n = 0;
  EXPECT_EQ(toonamp_character_read_local_pose(a, pa, kCreatureJoints, &n), TOONAMP_OK);
  EXPECT_EQ(toonamp_character_read_local_pose(b, pb, kCreatureJoints, &n), TOONAMP_OK);
  const toonamp_quat &p = pa[j].rotation, &q = pb[j].rotation;
  const float dot = std::fabs(p.x * q.x + p.y * q.y + p.z * q.z + p.w * q.w);
  return 2.f * std::acos(std::min(1.f, dot));
}

class CharacterStyle_ : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_NO_FATAL_FAILURE(build(d_, c_));
    swagger_ = std::make_unique<Swagger>(d_, c_.skeleton);
    ASSERT_NE(swagger_->clip, nullptr);
    style_ = learn_c_style(c_, *swagger_);
    ASSERT_NE(style_, nullptr);
    skeleton_ = cpp_skeleton(d_);
    walk_ = cpp_clip(d_, skeleton_);
    swagger_walk_ = cpp_swagger(d_, skeleton_);
    const std::vector<int32_t> given = creature_cycles();
    const std::vector<int> cycles(given.begin(), given.end());
    cpp_style_ = learn_cpp_style(skeleton_, walk_, swagger_walk_, cycles, cycles, 1.f);
  }
  void TearDown() override {
    toonamp_style_destroy(style_);
    swagger_.reset();
    destroy(c_);
  }
  // The creature's settings (every stage on) with the style at `amount`.
  toonamp_character_settings styled(float amount) const {
    toonamp_character_settings s = d_.settings;
    s.style = style_;
    s.style_amount = amount;
    return s;
  }
  CharacterSettings cpp_styled(float amount) const {
    CharacterSettings s = cpp_settings(d_, d_.settings);
    s.style = cpp_style_;
    s.style.amount = amount;
    return s;
  }

  CreatureData d_;
  CCreature c_;
  std::unique_ptr<Swagger> swagger_;
  toonamp_style* style_ = nullptr;
  Skeleton skeleton_;
  Clip walk_, swagger_walk_;
  CharacterStyle cpp_style_;
};

// The style learned the swagger: the spine's peaks and troughs each move out by (gain - 1) times
// its 0.12 rad swing, the head's both move up by its raise.
TEST_F(CharacterStyle_, TheStyleLearnedInCIsTheOneLearnedInCpp) {
  std::size_t n = 0;
  ASSERT_EQ(toonamp_style_joint_count(style_, &n), TOONAMP_OK);
  EXPECT_EQ(n, std::size_t(kCreatureJoints));
  ASSERT_EQ(toonamp_style_channel_count(style_, &n), TOONAMP_OK);
  // Three rotations on every joint but the End Site.
  EXPECT_EQ(n, std::size_t(3 * (kCreatureJoints - 1)));
  const int spine_x = 6 + 3 * (kSpine - 1) + 1;  // ZXY: X is each joint's second channel
  const int head_x = 6 + 3 * (kHead - 1) + 1;
  const StyleCoefficients& k = cpp_style_.coefficients;
  const float spine_out = (kSpineGain - 1.f) * 0.12f * 180.f / 3.14159265f;
  EXPECT_NEAR(k.maximum_shift[spine_x], spine_out, 0.05f);
  EXPECT_NEAR(k.minimum_shift[spine_x], -spine_out, 0.05f);
  EXPECT_NEAR(k.maximum_shift[head_x], kHeadRaise * 180.f / 3.14159265f, 0.3f);
  EXPECT_NEAR(k.minimum_shift[head_x], kHeadRaise * 180.f / 3.14159265f, 0.3f);
}

// With every stage on, a placement every frame, a teleport and a hitch, the C character with the
// C-learned style is the C++ Character with the C++-learned one, bit for bit; the amount changes
// live in both. (The cycles found from a foot's landings: character_style_io_test.cpp, on a BVH
// walk whose feet plant.)
TEST_F(CharacterStyle_, CAndCppGiveTheSamePoseWithTheStyle) {
  toonamp_character_settings s = styled(0.8f);
  ASSERT_EQ(toonamp_character_set_settings(c_.character, &s), TOONAMP_OK) << toonamp_last_error();
  ASSERT_EQ(toonamp_character_reset(c_.character), TOONAMP_OK);
  Character cpp;
  ASSERT_TRUE(Character::create(skeleton_, walk_, cpp_styled(0.8f), cpp).ok());
  ASSERT_NO_FATAL_FAILURE(expect_same(c_, cpp, -1));
  for (int f = 0; f < 200; ++f) {
    if (f == 90) {
      s.style_amount = -0.5f;
      ASSERT_EQ(toonamp_character_set_settings(c_.character, &s), TOONAMP_OK) << toonamp_last_error();
      ASSERT_TRUE(cpp.set_settings(cpp_styled(-0.5f)).ok());
    }
    ASSERT_NO_FATAL_FAILURE(frame(c_, f));
    ASSERT_NO_FATAL_FAILURE(frame(cpp, f));
    ASSERT_NO_FATAL_FAILURE(expect_same(c_, cpp, f));
  }
}

// At amount 0 the style leaves the clip as it was, bit for bit; at 1 the head is raised by the
// learned turn and the spine swings further.
TEST_F(CharacterStyle_, AmountZeroGivesTheClipBackAndOneTheStyle) {
  CCreature plain, zero;
  ASSERT_NO_FATAL_FAILURE(build(d_, plain));
  const toonamp_character_settings s0 = styled(0.f);
  ASSERT_EQ(toonamp_character_create(c_.skeleton, c_.clip, &s0, &zero.character), TOONAMP_OK) << toonamp_last_error();
  for (int f = 0; f < 150; ++f) {
    ASSERT_NO_FATAL_FAILURE(frame(plain, f));
    ASSERT_NO_FATAL_FAILURE(frame(zero, f));
    ASSERT_EQ(hash_outputs(plain.character), hash_outputs(zero.character)) << "frame " << f;
  }
  // C = 0 and nothing else on: the head's turn is the learned raise, the spine's up to its
  // swing's (gain - 1) (the creature's spine swings 0.12 rad).
  toonamp_character_settings only = toonamp_default_character_settings();
  only.exaggerate = 0.f;
  toonamp_character *bare = nullptr, *swaggering = nullptr;
  ASSERT_EQ(toonamp_character_create(c_.skeleton, c_.clip, &only, &bare), TOONAMP_OK);
  only.style = style_;
  only.style_amount = 1.f;
  ASSERT_EQ(toonamp_character_create(c_.skeleton, c_.clip, &only, &swaggering), TOONAMP_OK) << toonamp_last_error();
  float head = 0.f, spine = 0.f;
  for (int f = 0; f < 60; ++f) {
    ASSERT_EQ(toonamp_character_step(bare, 1.f / 30.f), TOONAMP_OK);
    ASSERT_EQ(toonamp_character_step(swaggering, 1.f / 30.f), TOONAMP_OK);
    head = std::max(head, turn_between(bare, swaggering, kHead));
    spine = std::max(spine, turn_between(bare, swaggering, kSpine));
  }
  EXPECT_NEAR(head, kHeadRaise, 0.02f);
  EXPECT_GT(spine, 0.9f * (kSpineGain - 1.f) * 0.12f);
  EXPECT_LT(spine, 1.1f * (kSpineGain - 1.f) * 0.12f);
  toonamp_character_destroy(bare);
  toonamp_character_destroy(swaggering);
  destroy(zero);
  destroy(plain);
}

// get_settings gives the style back (the character's own handle) with its amount; passed back it
// changes nothing; the handle the game made may be freed at once; a new amount allocates nothing.
TEST_F(CharacterStyle_, TheStyleReadsBackAndOutlivesItsHandle) {
  CCreature twin;
  ASSERT_NO_FATAL_FAILURE(build(d_, twin));
  toonamp_style* mine = learn_c_style(c_, *swagger_);
  toonamp_character_settings s = styled(0.7f);
  s.style = mine;
  ASSERT_EQ(toonamp_character_set_settings(c_.character, &s), TOONAMP_OK) << toonamp_last_error();
  s.style = style_;
  ASSERT_EQ(toonamp_character_set_settings(twin.character, &s), TOONAMP_OK) << toonamp_last_error();
  toonamp_style_destroy(mine);  // the character keeps what it was given

  toonamp_character_settings read{};
  ASSERT_EQ(toonamp_character_get_settings(c_.character, &read), TOONAMP_OK);
  ASSERT_NE(read.style, nullptr);
  EXPECT_EQ(read.style_amount, 0.7f);
  std::size_t n = 0;
  ASSERT_EQ(toonamp_style_channel_count(read.style, &n), TOONAMP_OK);
  EXPECT_EQ(n, std::size_t(3 * (kCreatureJoints - 1)));
  ASSERT_EQ(toonamp_character_set_settings(c_.character, &read), TOONAMP_OK) << "its own style passed back";
  for (int f = 0; f < 60; ++f) {
    ASSERT_NO_FATAL_FAILURE(frame(c_, f));
    ASSERT_NO_FATAL_FAILURE(frame(twin, f));
    ASSERT_EQ(hash_outputs(c_.character), hash_outputs(twin.character)) << "frame " << f;
  }
  {
    test::AllocationWindow window;
    for (int k = 0; k < 20; ++k) {
      read.style_amount = 0.05f * float(k);
      ASSERT_EQ(toonamp_character_set_settings(c_.character, &read), TOONAMP_OK);
      ASSERT_EQ(toonamp_character_get_settings(c_.character, &read), TOONAMP_OK);
      ASSERT_EQ(toonamp_character_step(c_.character, 1.f / 60.f), TOONAMP_OK);
    }
    EXPECT_EQ(window.allocations(), 0u) << "a new amount is live";
  }
  // No style: get_settings says so.
  read.style = nullptr;
  ASSERT_EQ(toonamp_character_set_settings(c_.character, &read), TOONAMP_OK);
  ASSERT_EQ(toonamp_character_get_settings(c_.character, &read), TOONAMP_OK);
  EXPECT_EQ(read.style, nullptr);
  EXPECT_EQ(read.style_amount, 0.05f * 19.f);
  destroy(twin);
}

// set_clip through C is the C++ set_clip: the new clip from its start, at once, the springs going
// on; the placement kept.
TEST_F(CharacterStyle_, SetClipSwitchesTheClipAsCppDoes) {
  Character cpp;
  ASSERT_TRUE(Character::create(skeleton_, walk_, cpp_settings(d_, d_.settings), cpp).ok());
  for (int f = 0; f < 150; ++f) {
    if (f == 50) {
      ASSERT_EQ(toonamp_character_set_clip(c_.character, swagger_->clip), TOONAMP_OK) << toonamp_last_error();
      ASSERT_TRUE(cpp.set_clip(swagger_walk_).ok());
      double t = -1.0;
      ASSERT_EQ(toonamp_character_time(c_.character, &t), TOONAMP_OK);
      EXPECT_EQ(t, 0.0);
      ASSERT_NO_FATAL_FAILURE(expect_same(c_, cpp, f));
    }
    if (f == 110) {  // and back
      ASSERT_EQ(toonamp_character_set_clip(c_.character, c_.clip), TOONAMP_OK) << toonamp_last_error();
      ASSERT_TRUE(cpp.set_clip(walk_).ok());
    }
    ASSERT_NO_FATAL_FAILURE(frame(c_, f));
    ASSERT_NO_FATAL_FAILURE(frame(cpp, f));
    ASSERT_NO_FATAL_FAILURE(expect_same(c_, cpp, f));
  }
  // The swagger's clip plays: its head is raised against a character still on the walk.
  CCreature walker;
  ASSERT_NO_FATAL_FAILURE(build(d_, walker));
  ASSERT_EQ(toonamp_character_set_clip(c_.character, swagger_->clip), TOONAMP_OK);
  swagger_.reset();  // its handle freed: the character keeps the clip
  ASSERT_EQ(toonamp_character_reset(c_.character), TOONAMP_OK);
  float head = 0.f;
  for (int f = 0; f < 30; ++f) {
    ASSERT_EQ(toonamp_character_step(c_.character, 1.f / 30.f), TOONAMP_OK);
    ASSERT_EQ(toonamp_character_step(walker.character, 1.f / 30.f), TOONAMP_OK);
    head = std::max(head, turn_between(c_.character, walker.character, kHead));
  }
  EXPECT_GT(head, 0.5f * kHeadRaise) << "the new clip plays";
  destroy(walker);
}

// The legs the foot lock holds read back: the named ones, or those found from the topology.
TEST_F(CharacterStyle_, TheLegsReadBack) {
  toonamp_leg legs[2] = {};
  std::size_t n = 0;
  ASSERT_EQ(toonamp_character_read_legs(c_.character, legs, 2, &n), TOONAMP_OK) << toonamp_last_error();
  ASSERT_EQ(n, 2u);
  EXPECT_EQ(legs[1].hip, kRightHip);
  EXPECT_EQ(legs[1].knee, kRightKnee);
  EXPECT_EQ(legs[1].ankle, kRightAnkle);
  toonamp_character_settings s = d_.settings;
  s.legs = nullptr;
  s.leg_count = 0;
  ASSERT_EQ(toonamp_character_set_settings(c_.character, &s), TOONAMP_OK) << toonamp_last_error();
  const std::vector<Limb> found = find_legs_from_topology(skeleton_, &walk_);
  ASSERT_EQ(toonamp_character_read_legs(c_.character, nullptr, 0, &n), TOONAMP_ERROR_BUFFER_TOO_SMALL);
  ASSERT_EQ(n, found.size());
  ASSERT_EQ(toonamp_character_read_legs(c_.character, legs, 2, &n), TOONAMP_OK);
  for (std::size_t l = 0; l < n; ++l) {
    EXPECT_EQ(legs[l].hip, found[l].upper);
    EXPECT_EQ(legs[l].knee, found[l].middle);
    EXPECT_EQ(legs[l].ankle, found[l].end);
  }
}

// Out of memory while learning a style, taking a new one or switching clips: an error code with a
// message, nothing written, and the character as it was (its twin still).
TEST_F(CharacterStyle_, OutOfMemoryIsAnErrorCodeAndChangesNothing) {
  CCreature twin;
  ASSERT_NO_FATAL_FAILURE(build(d_, twin));
  for (int f = 0; f < 20; ++f) {
    ASSERT_NO_FATAL_FAILURE(frame(c_, f));
    ASSERT_NO_FATAL_FAILURE(frame(twin, f));
  }
  const std::vector<int32_t> cycles = creature_cycles();
  toonamp_style_learn_settings ls = toonamp_default_style_learn_settings();
  ls.neutral_cycles = ls.stylised_cycles = cycles.data();
  ls.neutral_cycle_count = ls.stylised_cycle_count = cycles.size();
  const toonamp_character_settings s = styled(1.f);
  toonamp_style* learned = reinterpret_cast<toonamp_style*>(0x1);
  toonamp_result learn, set, switched;
  char set_message[128] = "", switch_message[128] = "";  // copied without allocating
  std::size_t refused = 0;
  {
    test::FailAllocations refuse;
    learn = toonamp_style_learn(c_.skeleton, c_.clip, swagger_->clip, &ls, &learned);
    set = toonamp_character_set_settings(c_.character, &s);
    std::snprintf(set_message, sizeof set_message, "%s", toonamp_last_error());
    switched = toonamp_character_set_clip(c_.character, swagger_->clip);
    std::snprintf(switch_message, sizeof switch_message, "%s", toonamp_last_error());
    refused = refuse.refused();
  }
  EXPECT_GE(refused, 3u);
  EXPECT_EQ(learn, TOONAMP_ERROR_OUT_OF_MEMORY);
  EXPECT_EQ(learned, reinterpret_cast<toonamp_style*>(0x1));
  EXPECT_EQ(set, TOONAMP_ERROR_OUT_OF_MEMORY);
  EXPECT_STREQ(set_message, "toonamp_character_set_settings: out of memory");
  EXPECT_EQ(switched, TOONAMP_ERROR_OUT_OF_MEMORY);
  EXPECT_STREQ(switch_message, "toonamp_character_set_clip: out of memory");
  toonamp_character_settings read{};
  ASSERT_EQ(toonamp_character_get_settings(c_.character, &read), TOONAMP_OK);
  EXPECT_EQ(read.style, nullptr) << "the style the failed call brought was not taken";
  for (int f = 20; f < 80; ++f) {
    ASSERT_NO_FATAL_FAILURE(frame(c_, f));
    ASSERT_NO_FATAL_FAILURE(frame(twin, f));
    ASSERT_EQ(hash_outputs(c_.character), hash_outputs(twin.character)) << "frame " << f;
  }
  destroy(twin);
}

}  // namespace
}  // namespace toonamp::c_test
