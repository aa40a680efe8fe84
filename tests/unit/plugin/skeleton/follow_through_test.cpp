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

// Chains run side by side (SIMD lanes, sorted by length): a chain's motion must not depend on
// which other chains share the state, how long they are, or where it lands among them.
TEST(FollowThrough, ChainsAreIndependentOfTheirNeighbours) {
  Skeleton s = tailed();  // joints 0..5: body and a 4-bone tail (1..5)
  const auto add_chain = [&](int bones, glm::vec3 at) {
    int parent = 0;
    std::vector<int> chain;
    for (int b = 0; b <= bones; ++b) {
      s.joints.push_back({"c", parent, b == 0 ? at : glm::vec3(0.f, -0.15f, 0.02f * b), glm::quat(1, 0, 0, 0), false});
      parent = s.size() - 1;
      chain.push_back(parent);
    }
    return chain;
  };
  std::vector<std::vector<int>> crowd;
  for (int c = 0; c < 6; ++c) crowd.push_back(add_chain(1 + (c * 5) % 7, glm::vec3(0.1f * c, 0.f, 0.f)));
  crowd.insert(crowd.begin() + 3, chain_between(s, 1, 5));
  FollowThrough alone = make_follow_through(s, {chain_between(s, 1, 5)});
  FollowThrough together = make_follow_through(s, crowd);
  for (int f = 0; f < 90; ++f) {
    const float t = f / 60.f;
    Pose a = rest_pose(s);
    a.translations[0] = glm::vec3(std::sin(3.f * t), 0.2f * t, std::cos(2.f * t));
    a.rotations[0] = glm::angleAxis(0.7f * std::sin(2.f * t), glm::normalize(glm::vec3(0.3f, 1.f, 0.2f)));
    Pose b = a;
    apply_follow_through(s, alone, 1.f / 60.f, a);
    apply_follow_through(s, together, 1.f / 60.f, b);
    for (int j = 1; j <= 4; ++j) {
      ASSERT_EQ(a.rotations[j], b.rotations[j]) << "frame " << f << ", joint " << j;
    }
    for (const std::vector<int>& chain : crowd)
      for (int j : chain) {
        ASSERT_TRUE(std::isfinite(b.rotations[j].w) && std::fabs(glm::length(b.rotations[j]) - 1.f) < 1e-4f);
      }
    if (f > 10) {
      EXPECT_NE(b.rotations[2], glm::quat(1, 0, 0, 0));  // the tail does move
    }
  }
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
