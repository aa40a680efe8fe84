#include "toonamp/skeleton/two_bone_ik.h"

#include <algorithm>
#include <cmath>

namespace toonamp {

namespace {
// The shortest rotation taking direction a to direction b (both non-zero).
glm::quat rotation_between(const glm::vec3& a, const glm::vec3& b) {
  const glm::vec3 u = glm::normalize(a), v = glm::normalize(b);
  const float d = glm::dot(u, v);
  if (d > 1.f - 1e-7f) return glm::quat(1.f, 0.f, 0.f, 0.f);
  if (d < -1.f + 1e-7f) {
    glm::vec3 axis = glm::cross(glm::vec3(1.f, 0.f, 0.f), u);
    if (glm::dot(axis, axis) < 1e-6f) axis = glm::cross(glm::vec3(0.f, 1.f, 0.f), u);
    return glm::angleAxis(3.14159265f, glm::normalize(axis));
  }
  const glm::vec3 c = glm::cross(u, v);
  return glm::normalize(glm::quat(1.f + d, c.x, c.y, c.z));
}
}  // namespace

glm::quat world_rotation(const glm::mat4& world) {
  glm::mat3 m(world);
  m[0] = glm::normalize(m[0]);
  m[1] = glm::normalize(m[1]);
  m[2] = glm::normalize(m[2]);
  return glm::normalize(glm::quat_cast(m));
}

TwoBoneRotations solve_two_bone_ik(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c,
                                   const glm::vec3& target, const glm::vec3& pole) {
  TwoBoneRotations r;
  const float l1 = glm::length(b - a), l2 = glm::length(c - b);
  glm::vec3 to_target = target - a;
  float d = glm::length(to_target);
  if (l1 < 1e-8f || l2 < 1e-8f) return r;
  const float lo = std::fabs(l1 - l2) + 1e-5f * (l1 + l2), hi = (l1 + l2) * (1.f - 1e-6f);
  r.reached = d >= lo && d <= hi;
  const glm::vec3 dir = d > 1e-8f ? to_target / d : glm::normalize(c - a);
  d = std::clamp(d, lo, hi);
  // The bend direction: the pole's component across the target line, or the current knee's.
  glm::vec3 bend = (pole - a) - dir * glm::dot(pole - a, dir);
  if (glm::dot(bend, bend) < 1e-10f * l1 * l1) bend = (b - a) - dir * glm::dot(b - a, dir);
  if (glm::dot(bend, bend) < 1e-10f * l1 * l1) {
    bend = glm::cross(dir, glm::vec3(1.f, 0.f, 0.f));
    if (glm::dot(bend, bend) < 1e-6f) bend = glm::cross(dir, glm::vec3(0.f, 0.f, 1.f));
  }
  bend = glm::normalize(bend);
  // Law of cosines for the angle at the upper joint.
  const float cos_a = std::clamp((l1 * l1 + d * d - l2 * l2) / (2.f * l1 * d), -1.f, 1.f);
  const float sin_a = std::sqrt(std::max(0.f, 1.f - cos_a * cos_a));
  const glm::vec3 new_b = a + l1 * (cos_a * dir + sin_a * bend);
  const glm::vec3 new_c = a + d * dir;
  r.upper = rotation_between(b - a, new_b - a);
  const glm::vec3 moved_lower = r.upper * (c - b);
  r.middle = rotation_between(moved_lower, new_c - new_b);
  return r;
}

bool apply_two_bone_ik(const Skeleton& skeleton, Pose& local, std::span<const glm::mat4> world,
                       const Limb& limb, const glm::vec3& target, const glm::vec3& pole,
                       float weight, bool keep_end_rotation) {
  if (weight <= 0.f) return true;
  const glm::vec3 a(world[limb.upper][3]), b(world[limb.middle][3]), c(world[limb.end][3]);
  const glm::vec3 goal = c + (target - c) * std::min(weight, 1.f);
  const TwoBoneRotations r = solve_two_bone_ik(a, b, c, goal, pole);
  // World delta R on joint j with parent world rotation P: local' = P^-1 R P local.
  const int pu = skeleton.joints[limb.upper].parent;
  const glm::quat Pu = pu >= 0 ? world_rotation(world[pu]) : glm::quat(1.f, 0.f, 0.f, 0.f);
  local.rotations[limb.upper] =
      glm::normalize(glm::conjugate(Pu) * r.upper * Pu * local.rotations[limb.upper]);
  // The middle's parent moved by r.upper: local' = Pm^-1 R1^-1 R2 R1 Pm local.
  const int pm = skeleton.joints[limb.middle].parent;
  const glm::quat Pm = world_rotation(world[pm]);
  local.rotations[limb.middle] = glm::normalize(glm::conjugate(Pm) * glm::conjugate(r.upper) *
                                                r.middle * r.upper * Pm *
                                                local.rotations[limb.middle]);
  if (keep_end_rotation) {
    // The end's parent turned by r.middle * r.upper in world; undo it on the end.
    const int pe = skeleton.joints[limb.end].parent;
    const glm::quat Pe = world_rotation(world[pe]);
    const glm::quat turn = r.middle * r.upper;
    local.rotations[limb.end] = glm::normalize(glm::conjugate(Pe) * glm::conjugate(turn) * Pe *
                                               local.rotations[limb.end]);
  }
  return r.reached;
}

}  // namespace toonamp
