// The springs' stability bound (max_stable_frequency, stable_spring) against the integrator
// itself: a follow-through bone and a bone squash, kicked once and left to ring, die down just
// below the bound and grow just above it; and a lightly damped chain swings as a finer step
// would have it.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "toonamp/skeleton/follow_through.h"

namespace toonamp {
namespace {

constexpr float kStep = 1.f / 120.f;

// A root with a four-bone tail hanging back (-Z) and an End Site.
Skeleton tail() {
  Skeleton s;
  s.joints.push_back({"Root", -1, {0.f, 1.f, 0.f}, glm::quat(1, 0, 0, 0), false});
  for (int i = 0; i < 4; ++i) s.joints.push_back({"Tail" + std::to_string(i), s.size() - 1, {0.f, 0.f, -0.2f}, glm::quat(1, 0, 0, 0), false});
  s.joints.push_back({"Tail_End", s.size() - 1, {0.f, 0.f, -0.2f}, glm::quat(1, 0, 0, 0), true});
  return s;
}

// The formula is the root of (h w)^2 + 4 zeta h w = 4, and stable_spring is its strict side.
TEST(SpringStability, TheBoundIsTheRootOfTheCondition) {
  for (const double zeta : {0.0, 0.35, 1.0, 2.0, 50.0}) {
    const double f = max_stable_frequency(zeta, kStep);
    const double hw = kStep * 2.0 * std::numbers::pi * f;
    EXPECT_NEAR(hw * hw + 4.0 * zeta * hw, 4.0, 1e-10) << zeta;
    EXPECT_TRUE(stable_spring(f * (1.0 - 1e-9), zeta, kStep));
    EXPECT_FALSE(stable_spring(f * (1.0 + 1e-9), zeta, kStep));
  }
  EXPECT_NEAR(max_stable_frequency(0.0, kStep), 1.0 / (std::numbers::pi * kStep), 1e-9);  // h w < 2 undamped
  EXPECT_NEAR(max_stable_frequency(0.35, kStep), 27.100, 1e-3);
  EXPECT_NEAR(max_stable_frequency(2.0, kStep), 9.017, 1e-3);
}

// The largest |simulated tip - animated tip| of a one-bone chain (the tail's last bone) in each
// second of 10 s after the root is nudged 1e-4 sideways for one step (small enough that it rings
// in its linear range); [0] is the first three steps only.
std::vector<double> bone_ringing(float frequency, float damping) {
  const Skeleton s = tail();
  ChainFollowThroughSettings settings;
  settings.frequency = frequency;
  settings.damping = damping;
  settings.step = kStep;
  settings.max_steps = 1;
  FollowThrough chain = make_follow_through(s, {{4, 5}}, settings);
  std::vector<glm::mat4> animated(6), simulated(6);
  std::vector<double> worst(11, 0.0);
  for (int k = 0; k < 1200; ++k) {
    Pose pose = rest_pose(s);
    if (k == 1) pose.translations[0].x = 1e-4f;
    forward_kinematics(s, pose, animated);
    apply_follow_through(s, chain, k == 0 ? 0.f : kStep, pose);
    forward_kinematics(s, pose, simulated);
    const double off = glm::length(position_of(simulated[5]) - position_of(animated[5]));
    const size_t at = k < 4 ? 0 : 1 + static_cast<size_t>(k / 120);
    worst[at] = std::max(worst[at], off);
  }
  return worst;
}

// The largest |stretch - 1| of a bone squash in each second of 10 s after one step of speed;
// [0] is the first three steps only.
std::vector<double> squash_ringing(float frequency, float damping) {
  const Skeleton s = tail();
  BoneSquashSettings settings;
  settings.frequency = frequency;
  settings.damping = damping;
  settings.step = kStep;
  settings.max_stretch = 1000.f;  // no clamp in the way of the growth
  const int bone[1] = {1};
  BoneSquash squash = make_bone_squash(s, bone, settings);
  std::vector<double> worst(11, 0.0);
  for (int k = 0; k < 1200; ++k) {
    Pose pose = rest_pose(s);
    if (k == 1) pose.translations[0].x = 1e-4f;
    apply_bone_squash(s, squash, k == 0 ? 0.f : kStep, pose);
    const size_t at = k < 4 ? 0 : 1 + static_cast<size_t>(k / 120);
    worst[at] = std::max(worst[at], std::fabs(double(squash.stretch[0]) - 1.0));
  }
  return worst;
}

TEST(SpringStability, BelowTheBoundARingingDiesAboveItGrows) {
  for (const float zeta : {0.1f, 0.35f, 1.f, 2.f}) {
    const float bound = static_cast<float>(max_stable_frequency(zeta, kStep));
    for (const auto& [name, ringing] : {std::pair{"bone", &bone_ringing}, std::pair{"squash", &squash_ringing}}) {
      const std::vector<double> below = ringing(0.99f * bound, zeta), above = ringing(1.01f * bound, zeta);
      ASSERT_GT(below[0], 0.0) << name << ": the kick must move it";
      // One per cent below, the ringing has died down by the last second; one per cent above,
      // it has grown a hundredfold (each step it flips about its target, a little wider) until
      // the bone's sphere or the stretch's clamp holds it.
      EXPECT_LT(below[10], 1e-3 * below[0]) << name << " zeta " << zeta;
      EXPECT_GT(above[10], 100.0 * above[0]) << name << " zeta " << zeta;
    }
  }
}

// The tip's largest speed over the last two of 10 s, over the animated tip's, for the tail
// swinging behind a walking, turning root at 18 Hz and damping 0.02, at a step of `step`.
double flail(float step) {
  const Skeleton s = tail();
  ChainFollowThroughSettings settings;
  settings.frequency = 18.f;
  settings.damping = 0.02f;
  settings.step = step;
  settings.max_steps = 1;
  FollowThrough chain = make_follow_through(s, {{1, 2, 3, 4, 5}}, settings);
  std::vector<glm::mat4> animated(6), simulated(6);
  double simulated_speed = 0.0, animated_speed = 0.0;
  glm::vec3 last(0.f), last_animated(0.f);
  const int steps = static_cast<int>(std::lround(10.0 / step));
  for (int k = 0; k < steps; ++k) {
    const float t = static_cast<float>(k) * step;
    Pose pose = rest_pose(s);
    pose.translations[0] = {0.3f * std::sin(2.f * std::numbers::pi_v<float> * 1.3f * t), 1.f, 0.f};
    pose.rotations[0] = glm::angleAxis(0.5f * std::sin(2.f * std::numbers::pi_v<float> * 0.9f * t), glm::vec3(0, 1, 0));
    forward_kinematics(s, pose, animated);
    apply_follow_through(s, chain, k == 0 ? 0.f : step, pose);
    forward_kinematics(s, pose, simulated);
    const glm::vec3 tip = position_of(simulated[5]), animated_tip = position_of(animated[5]);
    if (t >= 8.f) {
      simulated_speed = std::max(simulated_speed, double(glm::length(tip - last)) / step);
      animated_speed = std::max(animated_speed, double(glm::length(animated_tip - last_animated)) / step);
    }
    last = tip;
    last_animated = animated_tip;
  }
  return simulated_speed / animated_speed;
}

// Well inside the bound (18 Hz is half of it at damping 0.02), a lightly damped chain at 1/120 s
// swings as at 1/960 s. Before the fit took the velocity along each bone away, it piled up
// there and fed the swing: 8.2 times the animated tip's speed at 1/120 s, 1.0 at 1/960 s.
TEST(SpringStability, ALightlyDampedChainSwingsAsAFinerStepWould) {
  const double coarse = flail(1.f / 120.f), fine = flail(1.f / 960.f);
  EXPECT_LT(coarse, 1.5);
  EXPECT_NEAR(coarse, fine, 0.25 * fine);
}

}  // namespace
}  // namespace toonamp
