// The Character in paper mode on a synthetic clip (no data needed): it reads the clip's Euler
// channels, its own when given them, else the usual Z X Y ones. At C = 0 it gives the source
// back; at C = 10 no joint turns by more than C (its channels' moves together scaled back to
// C), and each still turns by about C at its farthest.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

#include "toonamp/character.h"
#include "toonamp/skeleton/channels.h"
#include "toonamp/skeleton/rotation.h"

#include "extreme_moves.h"

namespace toonamp {
namespace {

constexpr float kTwoPi = 2.f * std::numbers::pi_v<float>;

using test::degrees_between;

// A hip turning about all three axes (swings of 30, 25 and 20 degrees) over a knee bending
// 5..85 degrees about a tilted axis (no Euler axis), wobbling 0.6 degrees off it; as a BVH
// stores it (hip: positions and Z X Y rotations; knee: Z X Y rotations).
struct Source {
  std::shared_ptr<const Skeleton> skeleton;
  std::shared_ptr<const ChannelCurves> curves;
  std::shared_ptr<const Clip> clip;
};

Source make_source(const glm::vec3& knee_axis) {
  auto skeleton = std::make_shared<Skeleton>();
  skeleton->joints.push_back({"hip", -1, glm::vec3(0.f), glm::quat(1, 0, 0, 0), false});
  skeleton->joints.push_back({"knee", 0, glm::vec3(0, -1, 0), glm::quat(1, 0, 0, 0), false});
  Clip clip;
  clip.frame_time = 1.0 / 60.0;
  clip.frame_count = 360;
  clip.joint_count = 2;
  const glm::vec3 side = glm::normalize(glm::cross(knee_axis, glm::vec3(0, 0, 1)));
  for (int f = 0; f < clip.frame_count; ++f) {
    const float t = float(f);
    const glm::quat hip = glm::angleAxis(glm::radians(30.f * std::sin(kTwoPi * t / 120.f)), glm::vec3(0, 0, 1)) *
                          glm::angleAxis(glm::radians(25.f * std::sin(kTwoPi * t / 75.f + 1.f)), glm::vec3(1, 0, 0)) *
                          glm::angleAxis(glm::radians(20.f * std::sin(kTwoPi * t / 50.f)), glm::vec3(0, 1, 0));
    clip.rotations.push_back(hip);
    const float bend = 45.f + 40.f * std::sin(kTwoPi * t / 90.f);
    const float wobble = 0.6f * std::sin(kTwoPi * t / 7.f);
    clip.rotations.push_back(from_rotation_vector(glm::radians(bend * knee_axis + wobble * side)));
    clip.translations.push_back(glm::vec3(0.f, 1.f, 0.f));
    clip.translations.push_back(glm::vec3(0, -1, 0));
  }
  Source s;
  auto curves = std::make_shared<ChannelCurves>(to_channel_curves(*skeleton, clip, {root_channels(), joint_channels()}));
  s.clip = std::make_shared<const Clip>(to_clip(*skeleton, *curves));
  s.skeleton = std::move(skeleton);
  s.curves = std::move(curves);
  return s;
}

std::vector<Pose> poses_at(Character& character, float C) {
  CharacterSettings settings = character.settings();
  settings.exaggerate = C;
  EXPECT_TRUE(character.set_settings(settings).ok());
  const Clip& clip = character.clip();
  std::vector<Pose> out;
  for (int f = 0; f < clip.frame_count; ++f) {
    Pose pose = rest_pose(character.skeleton());
    character.amplified_pose_at(f * clip.frame_time, pose);
    out.push_back(std::move(pose));
  }
  return out;
}

TEST(CharacterPaperMode, EulerChannelsWithHingeAndTotalTurnLimit) {
  const glm::vec3 axis = glm::normalize(glm::vec3(0.8f, 0.5f, 0.3f));
  const Source s = make_source(axis);
  CharacterSettings settings;
  settings.mode = ExaggerateMode::paper;
  for (bool own_curves : {true, false}) {
    Character character;
    ASSERT_TRUE(Character::create(s.skeleton, s.clip, own_curves ? s.curves : nullptr, settings, character).ok());
    const std::vector<Pose> zero = poses_at(character, 0.f);
    double worst_zero = 0.0;
    for (int f = 0; f < s.clip->frame_count; ++f)
      for (int j = 0; j < 2; ++j)
        worst_zero = std::max(worst_zero, degrees_between(zero[f].rotations[j], s.clip->rotation(f, j)));
    EXPECT_LE(worst_zero, 1.0);

    const float C = 10.f;
    const std::vector<Pose> amplified = poses_at(character, C);
    double hip_most = 0.0, knee_most = 0.0, knee_off_axis = 0.0;
    for (int f = 0; f < s.clip->frame_count; ++f) {
      hip_most = std::max(hip_most, degrees_between(amplified[f].rotations[0], zero[f].rotations[0]));
      // The knee's change, in its own frame, and its part off the hinge axis (printed: paper
      // mode moves its Euler channels, which a tilted axis does not line up with).
      const glm::vec3 change =
          glm::degrees(rotation_vector(glm::conjugate(zero[f].rotations[1]) * amplified[f].rotations[1]));
      knee_most = std::max(knee_most, double(glm::length(change)));
      knee_off_axis = std::max(knee_off_axis, double(glm::length(change - glm::dot(change, axis) * axis)));
    }
    std::printf("  %s curves: C = 0 within %.3f deg; C = %.0f: hip's largest turn %.3f, knee's %.3f (off its axis "
                "%.4f)\n",
                own_curves ? "own" : "Z X Y", worst_zero, C, hip_most, knee_most, knee_off_axis);
    // The hip's three channels each move by up to C at their extremes; together they would turn
    // it by up to C * sqrt 3: scaled back to C, and still about C at its farthest.
    EXPECT_LE(hip_most, C + 0.05);
    EXPECT_GE(hip_most, 0.8 * C);
    EXPECT_LE(knee_most, C + 0.05);
    EXPECT_GE(knee_most, 0.9 * C);
  }
}

}  // namespace
}  // namespace toonamp
