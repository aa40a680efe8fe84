// Character's style: the stylised walk learned from a neutral / stylised pair, applied live
// (CharacterSettings::style).

#include <gtest/gtest.h>

#include "character_fixtures.h"
#include "support/counting_allocator.h"
#include "toonamp/character.h"
#include "toonamp/skeleton/style.h"

namespace toonamp {
namespace {

using namespace test_character;

// The walker's channels as a BVH lists them: the root's six, three rotations per joint, none on
// the End Site.
std::vector<JointChannels> walker_layout(const Skeleton& s) {
  std::vector<JointChannels> layout;
  for (const Joint& j : s.joints) layout.push_back(j.end_site ? JointChannels{} : j.parent < 0 ? root_channels() : joint_channels());
  return layout;
}

constexpr float kSpineGain = 1.6f, kHeadBias = 12.f;  // degrees

// A style learned from the walker's walk and a stylised copy of it: the spine's X swing 1.6 times
// as big about its mean, the head's X rotation 12 degrees further. One cycle a second at 30 fps.
struct LearnedStyle {
  std::vector<JointChannels> layout;
  ChannelCurves neutral;
  StyleCoefficients coefficients;
  int spine_x = -1, head_x = -1;  // their X rotation channels

  explicit LearnedStyle(const Skeleton& s, const Clip& walk) : layout(walker_layout(s)) {
    neutral = to_channel_curves(s, walk, layout);
    ChannelCurves stylised = neutral;
    const auto x_channel = [&](const char* joint) {
      const int j = s.find(joint);
      for (int k = 0; k < layout[j].count; ++k)
        if (layout[j].channels[k] == Channel::x_rotation) return neutral.first_channel[j] + k;
      return -1;
    };
    spine_x = x_channel("Spine");
    head_x = x_channel("Head");
    double mean = 0.0;
    for (int f = 0; f < neutral.frame_count; ++f) mean += neutral.value(f, spine_x);
    mean /= neutral.frame_count;
    for (int f = 0; f < neutral.frame_count; ++f) {
      const float x = neutral.value(f, spine_x);
      stylised.value(f, spine_x) = static_cast<float>(mean + kSpineGain * (x - mean));
      stylised.value(f, head_x) += kHeadBias;
    }
    const std::vector<int> cycles = {0, 30, 60};
    EXPECT_TRUE(learn_style(neutral, cycles, stylised, cycles, coefficients).ok());
  }
  CharacterStyle style(float amount) const { return {coefficients, layout, amount}; }
};

// The style is learned as built: the spine's peaks and troughs move out by (gain - 1) times their
// distance from its mean, the head's both move by its bias.
TEST(CharacterStyle, TheFixtureLearnsTheStyleItWasGiven) {
  const Skeleton s = tailed_walker();
  const LearnedStyle learned(s, swinging(s));
  const ChannelCurves& n = learned.neutral;
  double mean = 0.0, top = -1e9, bottom = 1e9;
  for (int f = 0; f <= 60; ++f) {  // the two cycles learned
    const float x = n.value(f, learned.spine_x);
    top = std::max<double>(top, x);
    bottom = std::min<double>(bottom, x);
  }
  for (int f = 0; f < n.frame_count; ++f) mean += n.value(f, learned.spine_x);
  mean /= n.frame_count;
  const StyleCoefficients& k = learned.coefficients;
  EXPECT_GT(top - bottom, 10.0) << "the spine swings";
  EXPECT_NEAR(k.maximum_shift[learned.spine_x], (kSpineGain - 1.f) * (top - mean), 0.05f);
  EXPECT_NEAR(k.minimum_shift[learned.spine_x], (kSpineGain - 1.f) * (bottom - mean), 0.05f);
  EXPECT_NEAR(k.maximum_shift[learned.head_x], kHeadBias, 0.01f);
  EXPECT_NEAR(k.minimum_shift[learned.head_x], kHeadBias, 0.01f);
}

// At C = 0 the Character with the style plays the clip the style's own apply_style bakes, at any
// amount, and the amount changes live without allocating.
TEST(CharacterStyle, TheStyleChangesThePoseByItsAmount) {
  const Skeleton s = tailed_walker();
  const Clip walk = swinging(s);
  const LearnedStyle learned(s, walk);
  CharacterSettings settings = plain(0.f);
  settings.style = learned.style(1.f);
  Character styled = make(s, walk, settings), plain_walk = make(s, walk, plain(0.f));
  const int spine = s.find("Spine"), head = s.find("Head");

  for (const float amount : {1.f, 0.5f, -0.4f}) {
    settings.style.amount = amount;
    test::AllocationWindow window;
    ASSERT_TRUE(styled.set_settings(settings).ok());
    EXPECT_EQ(window.allocations(), 0u) << "a new amount is live";
    ChannelCurves baked;
    ASSERT_TRUE(apply_style(learned.neutral, learned.coefficients, baked, amount).ok());
    const Clip truth = to_clip(s, baked);
    Pose expected = rest_pose(s);
    float worst = 0.f, head_turn = 0.f, spine_turn = 0.f;
    // At the clip's keys: between them the style's curves lerp Euler angles and the baked clip
    // slerps quaternions (0.02 degrees apart at amount 1 on this walk).
    for (int f = 0; f < 38; ++f) {  // 1.25 s: through the spine's extremes
      styled.step(1.f / 30.f);
      plain_walk.step(1.f / 30.f);
      sample(truth, styled.time(), expected);
      for (int j = 0; j < s.size(); ++j)
        worst = std::max(worst, angle_between(styled.local_pose().rotations[j], expected.rotations[j]));
      head_turn = std::max(head_turn, angle_between(styled.local_pose().rotations[head], plain_walk.local_pose().rotations[head]));
      spine_turn = std::max(spine_turn, angle_between(styled.local_pose().rotations[spine], plain_walk.local_pose().rotations[spine]));
    }
    // The layer reads the clip in the style's channels and the exaggeration in rotation vectors:
    // they agree to float rounding (measured 2e-7 rad).
    EXPECT_LT(worst, 1e-5f) << "amount " << amount;
    // The head turns by the learned shift times the amount, the spine by up to its swing's
    // (gain - 1) times the amount (the walker's spine swings 0.35 rad about X).
    EXPECT_NEAR(head_turn * 180.f / kPi, kHeadBias * std::fabs(amount), 0.2f) << "amount " << amount;
    EXPECT_GT(spine_turn, 0.9f * (kSpineGain - 1.f) * 0.35f * std::fabs(amount)) << "amount " << amount;
  }
}

// With C on, the style is its own layer: the exaggerated pose with the style's turn of each joint
// on top, so C and the amount stay separate handles.
TEST(CharacterStyle, TheStyleIsALayerOnTheExaggeration) {
  const Skeleton s = tailed_walker();
  const Clip walk = swinging(s);
  const LearnedStyle learned(s, walk);
  CharacterSettings settings = plain(25.f);
  settings.style = learned.style(0.8f);
  Character styled = make(s, walk, settings), exaggerated = make(s, walk, plain(25.f));
  ExaggeratedClip style;
  ASSERT_TRUE(prepare_style(s, learned.neutral, learned.coefficients, style).ok());
  Pose before = rest_pose(s), after = rest_pose(s);
  for (int f = 0; f < 60; ++f) {
    styled.step(1.f / 30.f);
    exaggerated.step(1.f / 30.f);
    sample(style, 0.f, styled.time(), before);
    sample(style, 0.8f, styled.time(), after);
    for (int j = 0; j < s.size(); ++j) {
      const glm::quat expected =
          glm::normalize(exaggerated.local_pose().rotations[j] * (glm::inverse(before.rotations[j]) * after.rotations[j]));
      ASSERT_EQ(styled.local_pose().rotations[j], expected) << "frame " << f << " joint " << j;
    }
  }
}

// No style (the default) and a style at amount 0 leave the clip as it was, bit for bit, with
// every other amplifier on.
TEST(CharacterStyle, TheDefaultLeavesTheClipAsItWas) {
  const Skeleton s = tailed_walker();
  const Clip walk = swinging(s);
  CharacterSettings settings = plain(20.f);
  settings.springs = {tail_chain()};
  settings.cartoon_filter = 1.5f;
  settings.foot_lock = true;
  EXPECT_TRUE(settings.style.coefficients.maximum_shift.empty());
  CharacterSettings zero = settings;
  zero.style = LearnedStyle(s, walk).style(0.f);
  Character by_default = make(s, walk, settings), at_zero = make(s, walk, zero);
  for (int f = 0; f < 150; ++f) {
    by_default.step(1.f / 60.f);
    at_zero.step(1.f / 60.f);
    for (int j = 0; j < s.size(); ++j) ASSERT_EQ(by_default.model_matrices()[j], at_zero.model_matrices()[j]) << f;
  }
  // And at C = 0 with nothing else on, the default plays the clip itself.
  Character clip_only = make(s, walk, plain(0.f));
  Pose reference = rest_pose(s);
  float worst = 0.f;
  for (int f = 0; f < 60; ++f) {
    clip_only.step(1.f / 30.f);
    sample(walk, clip_only.time(), reference);
    for (int j = 0; j < s.size(); ++j)
      worst = std::max(worst, angle_between(clip_only.local_pose().rotations[j], reference.rotations[j]));
  }
  EXPECT_LT(worst, 1e-5f);
}

// A style learned for another layout is refused, naming the field, and changes nothing; a new
// style on a live Character is built and committed in one go.
TEST(CharacterStyle, AStyleThatDoesNotFitIsRefused) {
  const Skeleton s = tailed_walker();
  const Clip walk = swinging(s);
  const LearnedStyle learned(s, walk);
  Character ch = make(s, walk, plain(10.f)), twin = make(s, walk, plain(10.f));
  CharacterSettings bad = plain(10.f);
  bad.style = learned.style(1.f);
  bad.style.layout.pop_back();
  Status st = ch.set_settings(bad);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("style.layout"), std::string::npos) << st.message();
  bad.style = learned.style(1.f);
  bad.style.coefficients.maximum_shift.pop_back();
  st = ch.set_settings(bad);
  EXPECT_NE(st.message().find("style.coefficients"), std::string::npos) << st.message();
  EXPECT_FALSE(Character::create(s, walk, bad, ch).ok());
  bad.style = learned.style(std::nanf(""));
  EXPECT_NE(ch.set_settings(bad).message().find("style.amount"), std::string::npos);
  for (int f = 0; f < 20; ++f) {
    ch.step(1.f / 60.f);
    twin.step(1.f / 60.f);
    for (int j = 0; j < s.size(); ++j) ASSERT_EQ(ch.model_matrices()[j], twin.model_matrices()[j]);
  }
  CharacterSettings good = plain(10.f);
  good.style = learned.style(1.f);
  ASSERT_TRUE(ch.set_settings(good).ok());
  ch.step(1.f / 60.f);
  twin.step(1.f / 60.f);
  EXPECT_GT(angle_between(ch.local_pose().rotations[s.find("Head")], twin.local_pose().rotations[s.find("Head")]), 0.1f);
}

}  // namespace
}  // namespace toonamp
