// The foot lock on a synthetic leg (no data): a crouched stance the lock must not straighten,
// a knee turned out of its plane, the blends in and out, and a planted foot it must leave be.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "toonamp/skeleton/foot_lock.h"

namespace toonamp {
namespace {

constexpr float kDegrees = 57.2957795f;
constexpr int kFrames = 60, kFirst = 10, kLast = 40;  // the foot is planted over [kFirst, kLast]

// A leg in metres: hips, hip, knee 0.45 m below, ankle 0.42 m below that, a toe in front.
Skeleton leg() {
  Skeleton s;
  s.joints.push_back({"Hips", -1, glm::vec3(0.f, 1.f, 0.f), glm::quat(1, 0, 0, 0), false});
  s.joints.push_back({"LeftUpLeg", 0, glm::vec3(0.1f, 0.f, 0.f), glm::quat(1, 0, 0, 0), false});
  s.joints.push_back({"LeftLeg", 1, glm::vec3(0.f, -0.45f, 0.f), glm::quat(1, 0, 0, 0), false});
  s.joints.push_back({"LeftFoot", 2, glm::vec3(0.f, -0.42f, 0.f), glm::quat(1, 0, 0, 0), false});
  s.joints.push_back({"LeftToeBase", 3, glm::vec3(0.f, -0.05f, 0.12f), glm::quat(1, 0, 0, 0), false});
  return s;
}

// A crouched stance: the thigh forward by `half` radians, the knee bent by twice that (so the
// source knee is bent 2 * half), the ankle under the hip and still over [kFirst, kLast]; before
// and after, the foot is lifted and swings fast.
Clip crouch(const Skeleton& s, float half) {
  Clip c;
  c.frame_time = 1.0 / 30.0;
  c.frame_count = kFrames;
  c.joint_count = s.size();
  const float height = (0.45f + 0.42f) * std::cos(half);
  for (int f = 0; f < kFrames; ++f) {
    const bool planted = f >= kFirst && f <= kLast;
    const float z = planted ? 0.f : 0.05f * static_cast<float>(f < kFirst ? f - kFirst : f - kLast);
    for (int j = 0; j < s.size(); ++j) {
      glm::vec3 t = s.joints[j].rest_offset;
      glm::quat q(1, 0, 0, 0);
      if (j == 0) t = glm::vec3(0.f, height + (planted ? 0.f : 0.25f), z);
      if (j == 1) q = glm::angleAxis(-half, glm::vec3(1, 0, 0));
      if (j == 2) q = glm::angleAxis(2.f * half, glm::vec3(1, 0, 0));
      if (j == 3) q = glm::angleAxis(-half, glm::vec3(1, 0, 0));
      c.rotations.push_back(q);
      c.translations.push_back(t);
    }
  }
  return c;
}

struct World {
  std::vector<glm::mat4> m;
  glm::vec3 at(int j) const { return position_of(m[static_cast<size_t>(j)]); }
};
World fk(const Skeleton& s, const Pose& p) {
  World w{std::vector<glm::mat4>(static_cast<size_t>(s.size()))};
  forward_kinematics(s, p, w.m);
  return w;
}
float bend_of(const World& w) {
  const glm::vec3 thigh = w.at(2) - w.at(1), shin = w.at(3) - w.at(2);
  return std::acos(std::clamp(glm::dot(glm::normalize(thigh), glm::normalize(shin)), -1.f, 1.f)) * kDegrees;
}
// The knee's direction off the hip-ankle line (unit).
glm::vec3 knee_direction(const World& w) {
  const glm::vec3 line = glm::normalize(w.at(3) - w.at(1)), thigh = w.at(2) - w.at(1);
  return glm::normalize(thigh - line * glm::dot(thigh, line));
}
float angle_between(const glm::quat& a, const glm::quat& b) {
  return 2.f * std::acos(std::min(1.f, std::fabs(glm::dot(a, b)))) * kDegrees;
}

// A source knee bent 42° on a planted foot; the pose given to the lock has the hips 12 cm higher
// (as an exaggerated bounce would), so the footprint is out of reach of the bent leg. The lock
// keeps the knee within bend_margin of its bend (the foot stays short), never a straight leg;
// with no margin to keep, the same lock straightens it.
TEST(FootLockKnee, NeverStraightensABentKnee) {
  const Skeleton s = leg();
  const Clip source = crouch(s, 21.f / kDegrees);
  const FootLock lock = prepare_foot_lock(s, source, find_legs(s));
  ASSERT_EQ(lock.feet.size(), 1u);
  ASSERT_EQ(lock.feet[0].contacts.size(), 1u);
  // The contact: the still frames, less an edge frame whose central difference sees the swing.
  EXPECT_NEAR(lock.feet[0].contacts[0].first, kFirst, 1);
  EXPECT_NEAR(lock.feet[0].contacts[0].last, kLast, 1);
  EXPECT_EQ(lock.feet[0].toe, 4) << "the toe is the joint below the ankle";
  EXPECT_FALSE(lock.feet[0].toe_contacts.empty());
  FootLock loose = lock;
  loose.settings.bend_margin = 180.f;
  FootLockState state = make_foot_lock_state(s);
  Pose pose = rest_pose(s);
  float least = 180.f, least_loose = 180.f, source_bend = 0.f;
  for (int f = kFirst + 1; f < kLast; ++f) {
    const double t = f * source.frame_time;
    sample(source, t, pose);
    source_bend = bend_of(fk(s, pose));
    pose.translations[0].y += 0.12f;
    Pose given = pose;
    apply_foot_lock(s, lock, t, pose, state);
    least = std::min(least, bend_of(fk(s, pose)));
    apply_foot_lock(s, loose, t, given, state);
    least_loose = std::min(least_loose, bend_of(fk(s, given)));
  }
  std::printf("  source knee %.1f°, locked at least %.1f° (no margin kept: %.1f°)\n", source_bend, least, least_loose);
  EXPECT_NEAR(source_bend, 42.f, 0.1f);
  EXPECT_GE(least, source_bend - lock.settings.bend_margin - 0.1f);
  EXPECT_LT(least_loose, 2.f);
}

// The pose given to the lock has the thigh turned 40° about the leg's line (the knee points out):
// over a contact the lock swings the knee back into the source knee's plane (within 10°), only
// partly in the blends, and not at all far from the contact.
TEST(FootLockKnee, BendsInTheSourceKneesPlane) {
  const Skeleton s = leg();
  const Clip source = crouch(s, 25.f / kDegrees);
  const FootLock lock = prepare_foot_lock(s, source, find_legs(s));
  ASSERT_EQ(lock.feet.size(), 1u);
  FootLockState state = make_foot_lock_state(s);
  Pose pose = rest_pose(s);
  const auto off_plane = [&](int f) {
    const double t = f * source.frame_time;
    sample(source, t, pose);
    const glm::vec3 want = knee_direction(fk(s, pose));
    pose.rotations[1] = glm::angleAxis(40.f / kDegrees, glm::vec3(0, 1, 0)) * pose.rotations[1];
    apply_foot_lock(s, lock, t, pose, state);
    return std::acos(std::clamp(glm::dot(knee_direction(fk(s, pose)), want), -1.f, 1.f)) * kDegrees;
  };
  float worst_inside = 0.f;
  for (int f = kFirst; f <= kLast; ++f) worst_inside = std::max(worst_inside, off_plane(f));
  const float ramp = off_plane(kLast + 2), far = off_plane(kFrames - 1);
  std::printf("  knee off the source's plane: in the contact at most %.1f°, in the blend %.1f°, far %.1f°\n",
              worst_inside, ramp, far);
  EXPECT_LT(worst_inside, 10.f);
  EXPECT_GT(ramp, worst_inside);
  EXPECT_LT(ramp, 40.f);
  EXPECT_NEAR(far, 40.f, 1.f);
}

// The pose given to the lock has the knee swept from 38° bent through straight to 12° bent
// backwards in the middle of the contact and back (as an exaggeration at a large C may), the
// hips 1 cm low,
// so the lock must bend it. The axis across thigh and shin flips where the knee is straight; the
// lock bends about the knee's own hinge (found from the source: the knee's X axis), so the knee
// stays a one-axis joint, is bent the source's way inside the contact, and takes no step more
// than 5° beyond the swept pose's.
TEST(FootLockKnee, KeepsItsHingeThroughStraight) {
  const Skeleton s = leg();
  const Clip source = crouch(s, 20.f / kDegrees);
  const FootLock lock = prepare_foot_lock(s, source, find_legs(s));
  ASSERT_EQ(lock.feet.size(), 1u);
  EXPECT_NEAR(std::fabs(lock.feet[0].hinge.x), 1.f, 1e-4f) << "the hinge is the knee's X axis";
  FootLockState state = make_foot_lock_state(s);
  Pose pose = rest_pose(s);
  constexpr int kMiddle = (kFirst + kLast) / 2;
  glm::quat previous(1, 0, 0, 0), previous_given(1, 0, 0, 0);
  float worst_step = 0.f, worst_side = 0.f, least_inside = 180.f;
  for (int f = 0; f < kFrames; ++f) {
    const double t = f * source.frame_time;
    sample(source, t, pose);
    const float sweep = std::min(38.f, -12.f + 50.f * std::fabs(static_cast<float>(f - kMiddle)) / 12.f) / kDegrees;
    pose.rotations[2] = glm::angleAxis(sweep, glm::vec3(1, 0, 0));
    pose.translations[0].y -= 0.01f;
    const glm::quat given = pose.rotations[2];
    apply_foot_lock(s, lock, t, pose, state);
    const glm::quat knee = pose.rotations[2];
    // The knee's turn off its X axis: the angle left after taking out the turn about X.
    const glm::quat about_x = glm::normalize(glm::quat(knee.w, knee.x, 0.f, 0.f));
    worst_side = std::max(worst_side, angle_between(knee, about_x));
    if (f > 0) worst_step = std::max(worst_step, angle_between(previous, knee) - angle_between(previous_given, given));
    if (f >= kFirst && f <= kLast) least_inside = std::min(least_inside, 2.f * std::atan2(knee.x, knee.w) * kDegrees *
                                                                                (lock.feet[0].hinge.x > 0.f ? 1.f : -1.f));
    previous = knee;
    previous_given = given;
  }
  std::printf("  knee swept through straight: off its hinge at most %.3f°, largest step beyond the pose's %.2f°, "
              "least bend in the contact %.1f°\n",
              worst_side, worst_step, least_inside);
  EXPECT_LT(worst_side, 0.5f);
  EXPECT_LT(worst_step, 5.f);
  EXPECT_GT(least_inside, 0.f) << "bent the source's way";
}

// From the contact on, the hips drift forward 3 mm a frame against the planted foot (an
// exaggeration's drift, 9 cm over the contact): the
// lock holds the ankle inside the contact, blends in before it and out after it (weights rise
// and fall monotonically through (0, 1)), and no ankle step or joint step is larger than the
// drifting pose's own by more than a small margin: nothing snaps.
TEST(FootLockBlend, BlendsInAndOutWithoutSnaps) {
  const Skeleton s = leg();
  const Clip source = crouch(s, 15.f / kDegrees);
  const FootLock lock = prepare_foot_lock(s, source, find_legs(s));
  ASSERT_EQ(lock.feet.size(), 1u);
  const LockedFoot& foot = lock.feet[0];
  const double dt = source.frame_time;
  float previous = 0.f;
  for (double t = (kFirst - 6) * dt; t <= kFirst * dt; t += 0.25 * dt) {
    const float w = lock_weight(lock, foot, t, nullptr);
    EXPECT_GE(w, previous);
    previous = w;
  }
  EXPECT_EQ(lock_weight(lock, foot, (kFirst - 6) * dt, nullptr), 0.f);
  EXPECT_GT(lock_weight(lock, foot, (kFirst - 2) * dt, nullptr), 0.f);
  EXPECT_LT(lock_weight(lock, foot, (kFirst - 2) * dt, nullptr), 1.f);
  EXPECT_EQ(lock_weight(lock, foot, (kLast - 1) * dt, nullptr), 1.f);
  EXPECT_GT(lock_weight(lock, foot, (kLast + 2) * dt, nullptr), 0.f);
  EXPECT_LT(lock_weight(lock, foot, (kLast + 2) * dt, nullptr), 1.f);

  FootLockState state = make_foot_lock_state(s);
  Pose pose = rest_pose(s);
  std::vector<glm::vec3> free_ankle, locked_ankle;
  std::vector<Pose> free_poses, locked_poses;
  for (int f = 0; f < kFrames; ++f) {
    sample(source, f * dt, pose);
    pose.translations[0].z += 0.003f * static_cast<float>(std::max(0, f - kFirst));
    free_poses.push_back(pose);
    free_ankle.push_back(fk(s, pose).at(3));
    apply_foot_lock(s, lock, f * dt, pose, state);
    locked_poses.push_back(pose);
    locked_ankle.push_back(fk(s, pose).at(3));
  }
  double held = 0.0, drift = 0.0;
  for (int f = kFirst + 1; f + 1 < kLast; ++f) {
    held += glm::length(glm::vec2(locked_ankle[f + 1].x - locked_ankle[f].x, locked_ankle[f + 1].z - locked_ankle[f].z));
    drift += glm::length(glm::vec2(free_ankle[f + 1].x - free_ankle[f].x, free_ankle[f + 1].z - free_ankle[f].z));
  }
  float free_step = 0.f, locked_step = 0.f, free_turn = 0.f, locked_turn = 0.f;
  for (int f = 0; f + 1 < kFrames; ++f) {
    free_step = std::max(free_step, glm::length(free_ankle[f + 1] - free_ankle[f]));
    locked_step = std::max(locked_step, glm::length(locked_ankle[f + 1] - locked_ankle[f]));
    for (int j = 1; j <= 3; ++j) {
      free_turn = std::max(free_turn, angle_between(free_poses[f].rotations[j], free_poses[f + 1].rotations[j]));
      locked_turn = std::max(locked_turn, angle_between(locked_poses[f].rotations[j], locked_poses[f + 1].rotations[j]));
    }
  }
  std::printf("  skate in the contact %.4f m (drifting %.4f m); largest ankle step %.3f m (drifting %.3f m); largest "
              "joint step %.1f° (drifting %.1f°)\n",
              held, drift, locked_step, free_step, locked_turn, free_turn);
  EXPECT_GT(drift, 0.08);
  EXPECT_LT(held, 0.02 * drift);
  EXPECT_LE(locked_step, free_step + 0.02f);
  EXPECT_LE(locked_turn, free_turn + 5.f);
}

// Where the source does not skate (the foot still on its footprint), the lock given the source
// itself does almost nothing: no joint turns by more than a degree (the most it does is in the
// blends, where the lifting foot is held back by at most hold_radius, weighted by the ramp).
TEST(FootLockBlend, LeavesAPlantedFootBe) {
  const Skeleton s = leg();
  const Clip source = crouch(s, 20.f / kDegrees);
  const FootLock lock = prepare_foot_lock(s, source, find_legs(s));
  FootLockState state = make_foot_lock_state(s);
  Pose pose = rest_pose(s), given = rest_pose(s);
  float worst = 0.f;
  for (int f = 0; f < kFrames; ++f) {
    sample(source, f * source.frame_time, pose);
    given = pose;
    apply_foot_lock(s, lock, f * source.frame_time, pose, state);
    for (int j = 0; j < s.size(); ++j) worst = std::max(worst, angle_between(pose.rotations[j], given.rotations[j]));
  }
  std::printf("  largest change of a joint by the lock on the source: %.4f°\n", worst);
  EXPECT_LT(worst, 1.f);
}

}  // namespace
}  // namespace toonamp
