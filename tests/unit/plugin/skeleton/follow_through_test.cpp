// Pose amplifiers on skeletons: spring follow-through on a chain, bone squash & stretch.

#include "toonamp/skeleton/follow_through.h"

#include <gtest/gtest.h>

#include <cmath>

namespace toonamp {
namespace {

// A body with a 4-bone tail hanging along -X.
Skeleton tailed() {
  Skeleton s;
  s.joints.push_back({"body", -1, glm::vec3(0.f), glm::quat(1, 0, 0, 0), false});
  int parent = 0;
  for (int i = 0; i < 4; ++i) {
    s.joints.push_back({"tail" + std::to_string(i), parent, glm::vec3(i == 0 ? -0.2f : -0.25f, 0, 0),
                        glm::quat(1, 0, 0, 0), false});
    parent = static_cast<int>(s.joints.size()) - 1;
  }
  s.joints.push_back({"tail_End", parent, glm::vec3(-0.25f, 0, 0), glm::quat(1, 0, 0, 0), true});
  return s;
}

// The body slides along +Z at 1 m/s for the first second, then stops; returns, per update, the
// sideways (Z) offset of the tail tip from where the animation puts it.
std::vector<float> run(float fps, float seconds, ChainFollowThroughSettings settings = {}) {
  const Skeleton s = tailed();
  FollowThrough ft = make_follow_through(s, {chain_between(s, 1, 5)}, settings);
  std::vector<float> lag;
  std::vector<glm::mat4> world(s.joints.size());
  const int frames = static_cast<int>(std::lround(seconds * fps));
  for (int f = 0; f <= frames; ++f) {
    const float t = f / fps;
    Pose pose = rest_pose(s);
    pose.translations[0].z = std::min(t, 1.f);
    apply_follow_through(s, ft, 1.f / fps, pose);
    forward_kinematics(s, pose, world);
    lag.push_back(position_of(world[5]).z - pose.translations[0].z);
    for (const glm::quat& q : pose.rotations) EXPECT_TRUE(std::isfinite(q.w));
  }
  return lag;
}

TEST(FollowThrough, LagsOvershootsAndSettles) {
  const std::vector<float> lag = run(60.f, 4.f);
  // While moving (+Z), the tip trails behind (negative Z offset).
  EXPECT_LT(lag[50], -0.05f);
  // After the stop it swings past the body (positive offset: overshoot)...
  float overshoot = 0.f;
  for (size_t f = 60; f < 120; ++f) overshoot = std::max(overshoot, lag[f]);
  EXPECT_GT(overshoot, 0.02f);
  // ...and settles.
  EXPECT_LT(std::fabs(lag.back()), 2e-3f);
}

TEST(FollowThrough, FrameRateIndependent) {
  const std::vector<float> a = run(30.f, 2.f), b = run(60.f, 2.f), c = run(144.f, 2.f);
  for (int i = 0; i <= 60; i += 6) {
    const float t = i / 30.f;
    const float vb = b[static_cast<size_t>(std::lround(t * 60.f))];
    const float vc = c[static_cast<size_t>(std::lround(t * 144.f))];
    EXPECT_NEAR(a[i], vb, 0.02f) << "t " << t;
    EXPECT_NEAR(vc, vb, 0.02f) << "t " << t;
  }
}

TEST(FollowThrough, TeleportResetsInsteadOfWhipping) {
  const Skeleton s = tailed();
  FollowThrough ft = make_follow_through(s, {chain_between(s, 1, 5)});
  std::vector<glm::mat4> world(s.joints.size());
  Pose pose = rest_pose(s);
  for (int f = 0; f < 10; ++f) apply_follow_through(s, ft, 1.f / 60.f, pose = rest_pose(s));
  pose = rest_pose(s);
  pose.translations[0] = glm::vec3(100.f, 0.f, 50.f);  // teleport
  apply_follow_through(s, ft, 1.f / 60.f, pose);
  forward_kinematics(s, pose, world);
  EXPECT_NEAR(glm::length(position_of(world[5]) - glm::vec3(100.f - 1.2f, 0.f, 50.f)), 0.f, 1e-4f);
  // An explicit reset does the same.
  reset(ft);
  apply_follow_through(s, ft, 1.f / 60.f, pose = rest_pose(s));
  forward_kinematics(s, pose, world);
  EXPECT_NEAR(position_of(world[5]).x, -1.2f, 1e-4f);
}

TEST(FollowThrough, ZeroStrengthIsTheAnimation) {
  ChainFollowThroughSettings off;
  off.strength = 0.f;
  const std::vector<float> lag = run(60.f, 1.5f, off);
  for (float v : lag) EXPECT_NEAR(v, 0.f, 1e-5f);
}

TEST(BoneSquash, StretchesWithSpeedSquashesOnStopKeepsVolume) {
  Skeleton s;
  s.joints.push_back({"root", -1, glm::vec3(0.f), glm::quat(1, 0, 0, 0), false});
  s.joints.push_back({"arm", 0, glm::vec3(0.f), glm::quat(1, 0, 0, 0), false});
  s.joints.push_back({"hand", 1, glm::vec3(0.f, 0.5f, 0.f), glm::quat(1, 0, 0, 0), false});
  const int bones[] = {1};
  BoneSquash sq = make_bone_squash(s, bones);
  ASSERT_EQ(sq.axis[0], 1);
  float most = 1.f, least = 1.f;
  for (int f = 0; f < 240; ++f) {
    Pose pose = rest_pose(s);
    const float t = f / 60.f;
    pose.translations[0].x = 3.f * std::min(t, 1.f);  // 6 bone lengths per second, then a stop
    apply_bone_squash(s, sq, 1.f / 60.f, pose);
    const glm::vec3 k = pose.scales[1];
    EXPECT_NEAR(k.x * k.y * k.z, 1.f, 1e-4f) << f;  // volume kept
    if (t < 1.f) most = std::max(most, k.y);
    else least = std::min(least, k.y);
  }
  EXPECT_GT(most, 1.15f);   // stretched while moving
  EXPECT_LT(least, 0.97f);  // squashed after the sudden stop
  EXPECT_NEAR(sq.stretch[0], 1.f, 0.01f);  // settled
}

}  // namespace
}  // namespace toonamp
