// Character refuses springs that its own fixed step would integrate into growing motion
// (follow_through.h, max_stable_frequency), and plays the stiffest one it accepts without growth.

#include <gtest/gtest.h>

#include <cmath>

#include "character_fixtures.h"
#include "toonamp/character.h"

namespace toonamp {
namespace {

using namespace test_character;

// The largest float frequency the Character accepts at this damping and step, found by walking
// float by float from the bound.
float largest_accepted(const CharacterSettings& base, float damping, bool squash) {
  const Skeleton s = tailed_walker();
  Character ch = make(s, swinging(s), base);
  const auto accepted = [&](float f) {
    CharacterSettings next = base;
    (squash ? next.squash.frequency : next.springs[0].spring.frequency) = f;
    (squash ? next.squash.damping : next.springs[0].spring.damping) = damping;
    return ch.set_settings(next).ok();
  };
  float f = static_cast<float>(max_stable_frequency(damping, base.step));
  for (int tries = 0; tries < 64 && !accepted(f); ++tries) f = std::nextafter(f, 0.f);
  for (int tries = 0; tries < 64 && accepted(std::nextafter(f, 1e9f)); ++tries) f = std::nextafter(f, 1e9f);
  EXPECT_TRUE(accepted(f)) << "nothing near the bound was accepted";
  return f;
}

CharacterSettings with_tail_and_squash() {
  CharacterSettings settings = plain(15.f);
  settings.springs = {tail_chain()};
  settings.bone_squash = {"Spine"};
  return settings;
}

TEST(CharacterSpringLimit, JustAboveTheBoundIsRefusedNamingTheLargestStable) {
  for (const float step : {1.f / 120.f, 1.f / 60.f}) {
    for (const float damping : {0.f, 0.35f, 1.f, 2.f}) {
      CharacterSettings base = with_tail_and_squash();
      base.step = step;
      for (const bool squash : {false, true}) {
        const float f = largest_accepted(base, damping, squash);
        // Within a few float steps of the bound: the check is the bound, no stricter.
        EXPECT_NEAR(f, max_stable_frequency(damping, step), 1e-5 * f) << "damping " << damping;
        const Skeleton s = tailed_walker();
        Character ch = make(s, swinging(s), base);
        CharacterSettings next = base;
        (squash ? next.squash.frequency : next.springs[0].spring.frequency) = std::nextafter(f, 1e9f);
        (squash ? next.squash.damping : next.springs[0].spring.damping) = damping;
        const Status st = ch.set_settings(next);
        EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
        EXPECT_NE(st.message().find(squash ? "squash.frequency" : "springs[0].spring.frequency"), std::string::npos)
            << st.message();
        if (!squash) {
          EXPECT_NE(st.message().find("'Tail0'"), std::string::npos) << st.message();
        }
        EXPECT_NE(st.message().find("largest stable frequency"), std::string::npos) << st.message();
        EXPECT_FALSE(Character::create(s, swinging(s), next, ch).ok());
      }
    }
  }
  // The message's number, rounded down, is itself accepted.
  const Skeleton s = tailed_walker();
  Character ch = make(s, swinging(s), with_tail_and_squash());
  CharacterSettings next = with_tail_and_squash();
  next.springs[0].spring.frequency = 30.f;  // damping 0.35 at 1/120 s: 27.100 Hz at most
  const Status st = ch.set_settings(next);
  EXPECT_NE(st.message().find("is 30 Hz (the chain from 'Tail0'): at damping 0.35"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("the largest stable frequency there is 27.1 Hz"), std::string::npos) << st.message();
  next.springs[0].spring.frequency = 27.1f;
  EXPECT_TRUE(ch.set_settings(next).ok());
  // A longer step lowers the bound: the default spring (2.5 Hz) is unstable at 0.1 s.
  next = with_tail_and_squash();
  next.step = 0.1f;
  EXPECT_NE(ch.set_settings(next).message().find("springs[0].spring.frequency"), std::string::npos);
}

// The stiffest one-bone spring (the tail's last bone) and squash the Character accepts, kicked by
// a 1e-4 nudge of the placement and left to ring on a still clip for 10 s: neither grows (at the
// bound a spring neither dies down nor grows; one per cent above, it grows 6 % a step).
TEST(CharacterSpringLimit, TheLargestAcceptedFrequencyStaysBoundedOverTenSeconds) {
  const Skeleton s = tailed_walker();
  const Clip still = make_clip(s, 61, 30.0, [](double, Pose&) {});
  const int bone = s.find("Tail3"), spine = s.find("Spine");
  for (const float damping : {0.f, 0.35f, 1.f, 2.f}) {
    CharacterSettings settings = plain(0.f);
    SpringChain last_bone;
    last_bone.base = "Tail3";
    settings.springs = {last_bone};
    settings.bone_squash = {"Spine"};
    settings.springs[0].spring.damping = settings.squash.damping = damping;
    settings.squash.strength = 1.f;
    settings.springs[0].spring.frequency = largest_accepted(settings, damping, false);
    settings.squash.frequency = largest_accepted(settings, damping, true);
    Character ch = make(s, still, settings);
    std::vector<double> turn(10, 0.0), stretch(10, 0.0);
    for (int f = 0; f < 1200; ++f) {  // at the internal step
      if (f == 1) {
        ASSERT_TRUE(ch.set_placement({{1e-4f, 0.f, 0.f}}).ok());
      }
      ch.step(1.f / 120.f);
      const size_t second = static_cast<size_t>(f / 120);
      turn[second] = std::max(turn[second], double(angle_between(ch.local_pose().rotations[bone], glm::quat(1, 0, 0, 0))));
      stretch[second] = std::max(stretch[second], std::fabs(double(ch.local_pose().scales[spine].y) - 1.0));
    }
    ASSERT_GT(turn[0], 0.0) << "the kick must swing the bone";
    ASSERT_GT(stretch[0], 0.0) << "the kick must stretch the spine";
    for (size_t k = 1; k < 10; ++k) {
      EXPECT_LE(turn[k], 1.05 * turn[0]) << "damping " << damping << ", second " << k;
      EXPECT_LE(stretch[k], 1.05 * stretch[0]) << "damping " << damping << ", second " << k;
    }
  }
}

// With the whole four-bone tail at its largest accepted frequency on the walk, 10 s of running
// back and forth stay finite. (Near the bound a chain's bones, springs all alike, drive each
// other: it buzzes at the step's rate, so tools keep well below it.)
TEST(CharacterSpringLimit, AWholeTailAtTheBoundStaysFinite) {
  const Skeleton s = tailed_walker();
  const Clip clip = swinging(s);
  CharacterSettings settings = with_tail_and_squash();
  settings.springs[0].spring.frequency = largest_accepted(settings, 0.35f, false);
  Character ch = make(s, clip, settings);
  for (int f = 0; f < 1200; ++f) {
    ASSERT_TRUE(ch.set_placement({{2.f * std::sin(1.3f * static_cast<float>(f) / 120.f), 0.f, 0.f}}).ok());
    ch.step(1.f / 120.f);
    for (const glm::mat4& m : ch.model_matrices())
      for (int c = 0; c < 4; ++c) ASSERT_TRUE(std::isfinite(m[c].x + m[c].y + m[c].z + m[c].w)) << "frame " << f;
  }
}

}  // namespace
}  // namespace toonamp
