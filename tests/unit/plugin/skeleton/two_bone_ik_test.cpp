#include "toonamp/skeleton/two_bone_ik.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "toonamp/skeleton/foot_lock.h"

namespace toonamp {
namespace {

// A leg in metres: hip at 1 m, knee 0.45 m below, ankle 0.42 m below that, knee slightly bent.
Skeleton leg() {
  Skeleton s;
  s.joints.push_back({"Hips", -1, glm::vec3(0.f, 1.f, 0.f), glm::quat(1, 0, 0, 0), false});
  s.joints.push_back({"LeftUpLeg", 0, glm::vec3(0.1f, 0.f, 0.f), glm::quat(1, 0, 0, 0), false});
  s.joints.push_back({"LeftLeg", 1, glm::vec3(0.f, -0.45f, 0.02f), glm::quat(1, 0, 0, 0), false});
  s.joints.push_back({"LeftFoot", 2, glm::vec3(0.f, -0.42f, -0.02f), glm::quat(1, 0, 0, 0), false});
  s.joints.push_back({"LeftToeBase", 3, glm::vec3(0.f, -0.05f, 0.1f), glm::quat(1, 0, 0, 0), false});
  return s;
}

TEST(TwoBoneIk, ReachesReachableTargetsWithinAMillimetre) {
  const Skeleton s = leg();
  const Limb limb{1, 2, 3};
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  std::vector<glm::mat4> world(s.joints.size());
  int tried = 0;
  for (int i = 0; i < 2000 && tried < 500; ++i) {
    const glm::vec3 hip(0.1f, 1.f, 0.f);
    const glm::vec3 target = hip + 0.87f * glm::vec3(u(rng), u(rng), u(rng));
    const float d = glm::length(target - hip);
    if (d > 0.86f || d < 0.05f) continue;  // reachable: between |l1 - l2| and l1 + l2
    ++tried;
    Pose pose = rest_pose(s);
    pose.rotations[1] = glm::angleAxis(u(rng), glm::normalize(glm::vec3(u(rng), u(rng), u(rng))));
    forward_kinematics(s, pose, world);
    const glm::vec3 knee = position_of(world[2]);
    const glm::vec3 pole = knee + glm::vec3(0.f, 0.f, 1.f);
    EXPECT_TRUE(apply_two_bone_ik(s, pose, world, limb, target, pole));
    forward_kinematics(s, pose, world);
    EXPECT_LT(glm::length(position_of(world[3]) - target), 1e-3f) << "target " << i;
    // Bone lengths are kept (rotations only).
    EXPECT_NEAR(glm::length(position_of(world[2]) - position_of(world[1])),
                glm::length(s.joints[2].rest_offset), 1e-5f);
  }
  EXPECT_GE(tried, 400);
}

TEST(TwoBoneIk, KneeBendsTowardsThePole) {
  const glm::vec3 a(0.f, 1.f, 0.f), b(0.f, 0.55f, 0.f), c(0.f, 0.13f, 0.f);
  const glm::vec3 target(0.f, 0.4f, 0.f);
  for (float side : {1.f, -1.f}) {
    const TwoBoneRotations r = solve_two_bone_ik(a, b, c, target, glm::vec3(0.f, 0.5f, side));
    const glm::vec3 new_knee = a + r.upper * (b - a);
    EXPECT_GT(new_knee.z * side, 0.1f);
    EXPECT_NEAR(new_knee.x, 0.f, 1e-5f);
    EXPECT_TRUE(r.reached);
  }
}

// With the hinge given, bends are signed about it: a limb bent 6° backwards (its knee behind
// the hip-ankle line) reaching a target that needs a 40° bend bends 40° the usual way, about
// that hinge only, and meets the target; limits are signed too, so one that allows no more than
// 10° leaves it short at 10°, and a blend of the solve by half turns the knee halfway.
TEST(TwoBoneIk, SignedBendsAboutAGivenHinge) {
  const glm::vec3 hinge(1.f, 0.f, 0.f);  // the usual bend brings the shin towards -z (behind)
  const glm::vec3 a(0.f, 1.f, 0.f), b = a + glm::vec3(0.f, -0.45f, 0.f);
  const float back = 6.f / 57.2957795f;
  const glm::vec3 c = b + glm::angleAxis(-back, hinge) * glm::vec3(0.f, -0.42f, 0.f);
  const auto bend_of = [&](const TwoBoneRotations& r) {
    const glm::vec3 thigh = r.upper * (b - a), shin = r.middle * (r.upper * (c - b));
    const glm::vec3 axis = r.upper * hinge;
    return std::atan2(glm::dot(glm::cross(thigh, shin), axis), glm::dot(thigh, shin)) * 57.2957795f;
  };
  const auto end_of = [&](const TwoBoneRotations& r) { return a + r.upper * (b - a) + r.middle * (r.upper * (c - b)); };
  const float l1 = 0.45f, l2 = 0.42f, want = 40.f / 57.2957795f;
  const float d = std::sqrt(l1 * l1 + l2 * l2 + 2.f * l1 * l2 * std::cos(want));
  const glm::vec3 target = a + glm::normalize(glm::vec3(0.f, -1.f, 0.2f)) * d;
  TwoBoneLimits limits;
  limits.hinge = hinge;
  limits.min_bend = -back;
  limits.pole_weight = 0.f;
  TwoBoneRotations r = solve_two_bone_ik(a, b, c, target, b, limits);
  EXPECT_TRUE(r.reached);
  EXPECT_NEAR(bend_of(r), 40.f, 0.01f);
  EXPECT_LT(glm::length(end_of(r) - target), 1e-5f);
  // The knee turned about the hinge only: the hinge, carried by the limb's swing, is unmoved by it.
  EXPECT_LT(glm::length(glm::conjugate(r.upper) * r.middle * r.upper * hinge - hinge), 1e-5f);
  EXPECT_NEAR(bend_of(blend(r, 0.5f)), 0.5f * (-6.f + 40.f), 0.01f) << "halfway from -6° to 40°";
  limits.max_bend = 10.f / 57.2957795f;
  r = solve_two_bone_ik(a, b, c, target, b, limits);
  EXPECT_FALSE(r.reached);
  EXPECT_NEAR(bend_of(r), 10.f, 0.01f);
}

TEST(TwoBoneIk, UnreachableTargetStraightensTowardsIt) {
  const glm::vec3 a(0.f), b(0.f, -1.f, 0.f), c(0.f, -2.f, 0.f);
  const glm::vec3 target(5.f, 0.f, 0.f);
  const TwoBoneRotations r = solve_two_bone_ik(a, b, c, target, glm::vec3(0.f, -1.f, 1.f));
  EXPECT_FALSE(r.reached);
  const glm::vec3 knee = a + r.upper * (b - a);
  const glm::vec3 end = knee + r.middle * (r.upper * (c - b));
  EXPECT_NEAR(end.x, 2.f, 1e-3f);
  EXPECT_TRUE(std::isfinite(end.y) && std::isfinite(end.z));
  // A degenerate target (at the hip) gives finite rotations too.
  const TwoBoneRotations z = solve_two_bone_ik(a, b, c, a, a);
  EXPECT_TRUE(std::isfinite(z.upper.w) && std::isfinite(z.middle.w));
}

TEST(FootLock, FindsLegsByName) {
  const std::vector<Limb> legs = find_legs(leg());
  ASSERT_EQ(legs.size(), 1u);
  EXPECT_EQ(legs[0].upper, 1);
  EXPECT_EQ(legs[0].middle, 2);
  EXPECT_EQ(legs[0].end, 3);
}

// The hips slide forward while the foot stays planted (frames 10..40) in the clip the lock is
// prepared from; the lock is given a pose whose hips slide on faster (an exaggeration's drift):
// it keeps the ankle on its footprint; outside the contact nothing changes.
TEST(FootLock, HoldsThePlantedFoot) {
  const Skeleton s = leg();
  Clip clip;
  clip.frame_time = 1.0 / 30.0;
  clip.frame_count = 60;
  clip.joint_count = s.size();
  float z = 0.f;
  for (int f = 0; f < 60; ++f) {
    const bool swing = f < 10 || f > 40;
    z += swing ? 0.03f : 0.f;  // still in the contact, a fast swing outside
    for (int j = 0; j < s.size(); ++j) {
      glm::vec3 t = s.joints[j].rest_offset;
      glm::quat q(1, 0, 0, 0);
      if (j == 0) t.z = z;
      if (j == 0 && swing) t.y = 1.f + 0.3f;  // foot lifted outside the contact
      clip.rotations.push_back(q);
      clip.translations.push_back(t);
    }
  }
  const std::vector<Limb> legs = find_legs(s);
  const FootLock lock = prepare_foot_lock(s, clip, legs);
  ASSERT_EQ(lock.feet.size(), 1u);
  ASSERT_EQ(lock.feet[0].contacts.size(), 1u);
  EXPECT_NEAR(lock.feet[0].contacts[0].first, 10, 1);
  EXPECT_NEAR(lock.feet[0].contacts[0].last, 40, 1);
  EXPECT_EQ(lock.up, glm::vec3(0.f, 1.f, 0.f));
  Clip drifting = clip, locked = clip;
  FootLockState state = make_foot_lock_state(s);
  Pose pose = rest_pose(s);
  for (int f = 0; f < 60; ++f) {
    drifting.translation(f, 0).z += 0.004f * static_cast<float>(std::clamp(f - 10, 0, 30));
    sample(drifting, f * clip.frame_time, pose);
    apply_foot_lock(s, lock, f * clip.frame_time, pose, state);
    for (int j = 0; j < s.size(); ++j) locked.rotation(f, j) = pose.rotations[j];
    locked.translation(f, 0) = pose.translations[0];
  }
  const double before = foot_skate(s, drifting, lock);
  const double after = foot_skate(s, locked, lock);
  EXPECT_GT(before, 0.1);
  EXPECT_LT(after, 0.01 * before);
  EXPECT_LT(foot_skate(s, clip, lock), 1e-6);
  EXPECT_EQ(lock_weight(lock, lock.feet[0], 25 * clip.frame_time, nullptr), 1.f);
  EXPECT_EQ(lock_weight(lock, lock.feet[0], 0.0, nullptr), 0.f);
  const float ramp = lock_weight(lock, lock.feet[0], 8 * clip.frame_time, nullptr);
  EXPECT_GT(ramp, 0.f);
  EXPECT_LT(ramp, 1.f);
}

// A source foot that slides slowly (12 cm/s, under speed_tolerance) through its contact: the
// lock moves it at most hold_radius of the leg from the source, so the slide stays (the lock
// does no harm to a slide the source means); with a wide radius the lock holds it.
TEST(FootLock, FollowsASlideTheSourceMeans) {
  const Skeleton s = leg();
  Clip clip;
  clip.frame_time = 1.0 / 30.0;
  clip.frame_count = 60;
  clip.joint_count = s.size();
  float z = 0.f;
  for (int f = 0; f < 60; ++f) {
    const bool swing = f < 10 || f > 40;
    z += swing ? 0.03f : 0.004f;
    for (int j = 0; j < s.size(); ++j) {
      glm::vec3 t = s.joints[j].rest_offset;
      if (j == 0) t.z = z;
      if (j == 0 && swing) t.y = 1.f + 0.3f;
      clip.rotations.push_back(glm::quat(1, 0, 0, 0));
      clip.translations.push_back(t);
    }
  }
  FootLock lock = prepare_foot_lock(s, clip, find_legs(s));
  ASSERT_EQ(lock.feet.size(), 1u);
  const auto locked_skate = [&] {
    Clip locked = clip;
    FootLockState state = make_foot_lock_state(s);
    Pose pose = rest_pose(s);
    for (int f = 0; f < 60; ++f) {
      sample(clip, f * clip.frame_time, pose);
      apply_foot_lock(s, lock, f * clip.frame_time, pose, state);
      for (int j = 0; j < s.size(); ++j) locked.rotation(f, j) = pose.rotations[j];
    }
    return foot_skate(s, locked, lock);
  };
  const double slide = foot_skate(s, clip, lock);
  const double kept = locked_skate();
  lock.settings.hold_radius = 1.f;
  const double held = locked_skate();
  std::printf("  source slide %.3f m: locked %.3f m, with a wide hold radius %.4f m\n", slide, kept, held);
  EXPECT_GT(slide, 0.1);
  EXPECT_GT(kept, 0.7 * slide);
  EXPECT_LT(held, 0.01 * slide);
}

}  // namespace
}  // namespace toonamp
