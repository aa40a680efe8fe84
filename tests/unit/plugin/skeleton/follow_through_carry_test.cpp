// Carrying the pose amplifiers' state across a rigid move (a teleport, a loop seam), and a
// Character taking new spring and squash parameters on the same chains without allocating.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "../support/counting_allocator.h"
#include "toonamp/character.h"
#include "toonamp/skeleton/follow_through.h"

namespace toonamp {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

// A body with a 3-bone tail along -X and an arm along +Y (a bone on a local axis, for squash).
Skeleton tailed_body() {
  Skeleton s;
  s.joints.push_back({"body", -1, glm::vec3(0.f), glm::quat(1, 0, 0, 0), false});
  int parent = 0;
  for (int i = 0; i < 3; ++i) {
    s.joints.push_back({"tail" + std::to_string(i), parent, glm::vec3(-0.3f, 0, 0), glm::quat(1, 0, 0, 0), false});
    parent = s.size() - 1;
  }
  s.joints.push_back({"tail_end", parent, glm::vec3(-0.3f, 0, 0), glm::quat(1, 0, 0, 0), true});
  s.joints.push_back({"arm", 0, glm::vec3(0.f, 0.2f, 0.f), glm::quat(1, 0, 0, 0), false});
  s.joints.push_back({"hand", s.size() - 1, glm::vec3(0.f, 0.5f, 0.f), glm::quat(1, 0, 0, 0), false});
  return s;
}

// The body's animation at time t: a wobbling run along +Z, turning a little (the chains swing).
void animate(float t, Pose& pose) {
  pose.translations[0] = {0.3f * std::sin(3.f * t), 0.1f * std::sin(7.f * t), 1.5f * t};
  pose.rotations[0] = glm::angleAxis(0.4f * std::sin(2.f * t), glm::vec3(0, 1, 0));
  pose.rotations[5] = glm::angleAxis(0.8f * std::sin(5.f * t), glm::vec3(0, 0, 1));
}

// The same pose moved rigidly: the root put through x -> rotation * x + translation.
void move_root(const glm::quat& rotation, const glm::vec3& translation, Pose& pose) {
  pose.rotations[0] = glm::normalize(rotation * pose.rotations[0]);
  pose.translations[0] = rotation * pose.translations[0] + translation;
}

float angle_between(const glm::quat& a, const glm::quat& b) {
  const glm::quat d = glm::inverse(glm::normalize(a)) * glm::normalize(b);
  return 2.f * std::atan2(glm::length(glm::vec3(d.x, d.y, d.z)), std::fabs(d.w));
}

// A teleport 40 units away and a quarter turn, mid-swing: the carried springs go on exactly as
// the springs that never moved (their local rotations agree), while springs that are not carried
// restart at rest (the teleport test) and lose the swing.
TEST(FollowThroughCarry, ATeleportedChainSwingsOnAsIfItHadNotMoved) {
  const Skeleton s = tailed_body();
  const std::vector<std::vector<int>> chains = {chain_between(s, 1, 4)};
  FollowThrough still = make_follow_through(s, chains), carried = still, dropped = still;
  const glm::quat turn = glm::angleAxis(0.5f * kPi, glm::vec3(0, 1, 0));
  const glm::vec3 jump(40.f, 0.f, -25.f);
  float worst = 0.f, swing = 0.f, lost = 0.f;
  for (int f = 0; f < 240; ++f) {
    const float t = static_cast<float>(f) / 60.f;
    if (f == 90) carry(carried, turn, jump);  // the game teleports these two
    Pose a = rest_pose(s), b = rest_pose(s), c = rest_pose(s);
    animate(t, a);
    animate(t, b);
    animate(t, c);
    if (f >= 90) move_root(turn, jump, b), move_root(turn, jump, c);
    apply_follow_through(s, still, 1.f / 60.f, a);
    apply_follow_through(s, carried, 1.f / 60.f, b);
    apply_follow_through(s, dropped, 1.f / 60.f, c);
    for (int j = 1; j <= 3; ++j) {
      worst = std::max(worst, angle_between(a.rotations[j], b.rotations[j]));
      if (f == 90) lost = std::max(lost, angle_between(a.rotations[j], c.rotations[j]));
      if (f > 30) swing = std::max(swing, angle_between(a.rotations[j], glm::quat(1, 0, 0, 0)));
    }
  }
  EXPECT_GT(swing, 0.1f);  // the tail does swing
  EXPECT_GT(lost, 0.02f);  // without carry the teleport restarts it: the swing is lost
  EXPECT_LT(worst, 2e-4f) << "the carried chain swings differently";
}

TEST(FollowThroughCarry, ACarriedBoneSquashKeepsItsStretch) {
  const Skeleton s = tailed_body();
  const int arm[] = {5};
  BoneSquashSettings settings;
  settings.strength = 0.2f;
  BoneSquash still = make_bone_squash(s, arm, settings), carried = still, dropped = still;
  const glm::quat turn = glm::angleAxis(-0.3f * kPi, glm::vec3(0, 1, 0));
  const glm::vec3 jump(0.f, 0.f, 300.f);  // far past teleport_speed in one frame
  float worst = 0.f, stretched = 0.f, dropped_at_jump = 1.f;
  for (int f = 0; f < 200; ++f) {
    const float t = static_cast<float>(f) / 60.f;
    if (f == 80) carry(carried, turn, jump);
    Pose a = rest_pose(s), b = rest_pose(s), c = rest_pose(s);
    animate(t, a);
    animate(t, b);
    animate(t, c);
    if (f >= 80) move_root(turn, jump, b), move_root(turn, jump, c);
    apply_bone_squash(s, still, 1.f / 60.f, a);
    apply_bone_squash(s, carried, 1.f / 60.f, b);
    apply_bone_squash(s, dropped, 1.f / 60.f, c);
    worst = std::max(worst, std::fabs(still.stretch[0] - carried.stretch[0]));
    stretched = std::max(stretched, still.stretch[0]);
    if (f == 80) dropped_at_jump = dropped.stretch[0];
  }
  EXPECT_GT(stretched, 1.05f);  // the moving arm stretches
  EXPECT_EQ(dropped_at_jump, 1.f);  // without carry the jump reads as a teleport: reset to 1
  EXPECT_LT(worst, 1e-4f) << "the carried squash stretches differently";
}

// A Character whose springs and squash get new stiffness, damping and strength every frame, on
// the same chains: no allocation, and the new numbers act (the tail swings unlike a twin's).
TEST(FollowThroughCarry, NewSpringParametersOnTheSameChainsDoNotAllocate) {
  const Skeleton s = tailed_body();
  Clip clip;
  clip.frame_time = 1.0 / 30.0;
  clip.frame_count = 61;
  clip.joint_count = s.size();
  for (int f = 0; f < clip.frame_count; ++f) {
    Pose p = rest_pose(s);
    animate(static_cast<float>(f) / 30.f, p);
    p.translations[0].z = 0.f;  // in place: a loop
    clip.rotations.insert(clip.rotations.end(), p.rotations.begin(), p.rotations.end());
    clip.translations.insert(clip.translations.end(), p.translations.begin(), p.translations.end());
  }
  CharacterSettings settings;
  settings.exaggerate = 10.f;
  SpringChain tail, second;
  tail.base = "tail0";
  tail.tip = "tail1";
  second.base = "tail2";
  settings.springs = {tail, second};  // two chains, grouped as one (equal parameters)
  settings.bone_squash = {"arm"};
  Character live, twin;
  ASSERT_TRUE(Character::create(s, clip, settings, live).ok());
  ASSERT_TRUE(Character::create(s, clip, settings, twin).ok());
  CharacterSettings next = settings;
  float differs = 0.f;
  test::AllocationWindow window;
  for (int f = 0; f < 300; ++f) {
    const float k = static_cast<float>(f % 50) / 50.f;
    for (SpringChain& c : next.springs) {
      c.spring.frequency = 1.f + 4.f * k;
      c.spring.damping = 0.1f + 0.8f * k;
      c.spring.strength = 0.5f + 0.5f * k;
    }
    next.squash.strength = 0.05f + 0.2f * k;
    next.squash.damping = 0.2f + 0.5f * k;
    if (!live.set_settings(next).ok()) ADD_FAILURE();
    live.step(1.f / 60.f);
    twin.step(1.f / 60.f);
    for (int j = 1; j <= 3; ++j)
      differs = std::max(differs, angle_between(live.local_pose().rotations[j], twin.local_pose().rotations[j]));
  }
  EXPECT_EQ(window.allocations(), 0u);
  EXPECT_GT(differs, 0.01f) << "the new parameters did not reach the springs";
}

}  // namespace
}  // namespace toonamp
