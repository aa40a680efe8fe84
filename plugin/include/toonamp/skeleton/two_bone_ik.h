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

// How a solve may change the limb.
struct TwoBoneLimits {
  // The bend of the middle joint is kept within [min_bend, max_bend], radians from straight
  // (0 and pi: it may straighten or fold fully). A target the bend cannot span within them is
  // left short (or overshot), the limb pointing at it.
  float min_bend = 0.f;
  float max_bend = 3.14159265f;
  // How far the limb turns about the upper-to-target line towards the pole: 1 all the way into
  // the pole's plane, 0 not at all (the bend plane then moves only as much as reaching needs).
  float pole_weight = 1.f;
  // The middle joint's hinge in world space (the axis its bend turns about, pointing so that
  // its usual bend is positive), or zero to take it from the bones. With a hinge, bends are
  // signed (a knee bent backwards past straight is negative) and min_bend / max_bend are signed
  // too, so a limb passing through straight keeps one hinge instead of the bones' cross product,
  // which flips there; the solve bends the usual way, within the limits.
  glm::vec3 hinge{0.f};
};

// Takes world positions of the three joints, a target for the end, a pole the middle should
// bend towards and limits; returns the two world rotations. The middle joint turns only about
// its own hinge (limits.hinge, across the thigh; without one, the axis across the two bones or,
// for a straight limb, the one that bends it towards the pole), so a knee stays a hinge; then the whole limb swings about the upper joint
// onto the target and turns about that line towards the pole by pole_weight. Reachable targets
// (between |l1 - l2| and l1 + l2, and spanned by a bend within the limits) are met to float precision;
// others get the closest limb. A pole on the target line keeps the current bend plane. Costs a
// few dozen flops; no allocation.
TwoBoneRotations solve_two_bone_ik(const glm::vec3& upper, const glm::vec3& middle,
                                   const glm::vec3& end, const glm::vec3& target,
                                   const glm::vec3& pole, const TwoBoneLimits& limits = {});

// Takes a solve and a weight in [0, 1]; returns the solve's turns scaled by the weight (the
// upper turn and the middle's turn about its hinge each slerped from none), so a blend in and
// out moves the joints smoothly whatever the end does. Costs a few quaternion products.
TwoBoneRotations blend(const TwoBoneRotations& r, float weight);

// Takes a skeleton, a local pose, its world matrices (forward_kinematics of that pose), a limb
// and the rotations of a solve for it; changes the local rotations of limb.upper and
// limb.middle (and of limb.end, so the end keeps its world orientation, when
// keep_end_rotation) to turn the limb by them. `world` is not updated. Costs a few quaternion
// products; no allocation.
void turn_limb(const Skeleton& skeleton, Pose& local, std::span<const glm::mat4> world, const Limb& limb,
               const TwoBoneRotations& r, bool keep_end_rotation = true);

// Takes a skeleton, a local pose, its world matrices (forward_kinematics of that pose), a limb,
// a target, a pole and a weight in [0,1]; changes the local rotations of limb.upper and
// limb.middle (and of limb.end, so the end keeps its world orientation when keep_end_rotation)
// so the end reaches the target blended by weight (the end moves that fraction of the way, and
// the limb turns that fraction of the way towards the pole). `world` is not updated. Returns
// whether the target was reachable. Costs O(1) (a few quaternion products); no allocation.
bool apply_two_bone_ik(const Skeleton& skeleton, Pose& local, std::span<const glm::mat4> world,
                       const Limb& limb, const glm::vec3& target, const glm::vec3& pole,
                       float weight = 1.f, bool keep_end_rotation = true);

// Takes a limb's two bones (upper to middle, middle to end) and a hinge (any length); returns
// the bend from the first to the second about the hinge, taken across the first bone: radians,
// 0 straight, positive the hinge's way round (negative a knee bent backwards). `fallback` when
// the hinge lies along the first bone or a bone has no length across it.
float signed_bend(const glm::vec3& thigh, const glm::vec3& shin, const glm::vec3& hinge, float fallback);

// The shortest rotation taking direction a to direction b (both non-zero; opposite directions
// turn half a circle about an axis across them).
glm::quat rotation_between(const glm::vec3& a, const glm::vec3& b);

// The rotation part of a world matrix (scale removed).
glm::quat world_rotation(const glm::mat4& world);

}  // namespace toonamp
