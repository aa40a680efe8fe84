#pragma once
// Rotation helpers shared by the skeleton code: Euler angles in any channel order, rotation
// vectors (log / exp), the median rotation of a set.

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <span>

#include "toonamp/export.h"

namespace toonamp TOONAMP_VISIBLE {

// Takes three axis indices (0 = X, 1 = Y, 2 = Z, all different) and three angles in radians;
// returns R = R_axis0(a0) * R_axis1(a1) * R_axis2(a2). Double precision.
glm::dquat euler_to_quat(const int axes[3], const glm::dvec3& angles);

// Takes a rotation and an axis order; returns angles (radians) with euler_to_quat(axes, a) == q.
// Of the two solutions (and their 360° copies) it returns the one nearest `near`, so a curve
// decomposed frame by frame stays continuous. Handles gimbal lock (middle angle ±90°) by
// keeping the first angle of `near`.
glm::dvec3 quat_to_euler(const glm::dquat& q, const int axes[3], const glm::dvec3& near);

// Rotation vector (axis * angle, angle in [0, pi]) of a unit quaternion; the shorter arc.
glm::vec3 rotation_vector(const glm::quat& q);
// Unit quaternion of a rotation vector. Exact for any length.
glm::quat from_rotation_vector(const glm::vec3& v);

// Takes unit quaternions; returns the rotation nearest to all of them in the geodesic sense
// (a few Weiszfeld steps in the tangent space of the normalised mean). Promises a unit
// quaternion; identity for an empty span. Costs O(n) per step, 8 steps, no allocation.
glm::quat median_rotation(std::span<const glm::quat> rotations);

// Shorter-arc normalised lerp, the interpolation used between keys.
inline glm::quat nlerp(const glm::quat& a, const glm::quat& b, float t) {
  const float d = glm::dot(a, b);
  const glm::quat bb = d < 0.f ? -b : b;
  return glm::normalize(a * (1.f - t) + bb * t);
}

}  // namespace toonamp
