#pragma once
// Two-bone inverse kinematics with a pole (knee / elbow direction): the limb reaches a target
// and bends towards the pole, bone lengths kept (docs/ARCHITECTURE.md, Foot lock).

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <span>

#include "toonamp/export.h"
#include "toonamp/skeleton/pose.h"
#include "toonamp/skeleton/skeleton.h"

namespace toonamp TOONAMP_VISIBLE {

// Three joints of a limb: upper (hip / shoulder), middle (knee / elbow) below it, end (ankle /
// wrist) below the middle. Intermediate joints between them are allowed.
struct Limb {
  int upper = -1, middle = -1, end = -1;
};

// The world-space rotations that bend a limb: apply `upper` about the upper joint, then
// `middle` about the (moved) middle joint.
struct TwoBoneRotations {
  glm::quat upper{1.f, 0.f, 0.f, 0.f};
  glm::quat middle{1.f, 0.f, 0.f, 0.f};
  bool reached = false;  // false when the target was out of reach (the limb points at it)
};

// Takes world positions of the three joints, a target for the end and a pole the middle
// should bend towards; returns the two world rotations. Reachable targets (between |l1 - l2|
// and l1 + l2) are met to float precision; others get the closest straight / folded limb.
// A pole on the target line falls back to the current bend direction. Costs a few dozen
// flops; no allocation.
TwoBoneRotations solve_two_bone_ik(const glm::vec3& upper, const glm::vec3& middle,
                                   const glm::vec3& end, const glm::vec3& target,
                                   const glm::vec3& pole);

// Takes a skeleton, a local pose, its world matrices (forward_kinematics of that pose), a limb,
// a target, a pole and a weight in [0,1]; changes the local rotations of limb.upper and
// limb.middle (and of limb.end, so the end keeps its world orientation when keep_end_rotation)
// so the end reaches the target blended by weight. `world` is not updated. Returns whether the
// target was reachable. Costs O(1) (a few quaternion products); no allocation.
bool apply_two_bone_ik(const Skeleton& skeleton, Pose& local, std::span<const glm::mat4> world,
                       const Limb& limb, const glm::vec3& target, const glm::vec3& pole,
                       float weight = 1.f, bool keep_end_rotation = true);

// The rotation part of a world matrix (scale removed).
glm::quat world_rotation(const glm::mat4& world);

}  // namespace toonamp
