#include "toonamp/skeleton/two_bone_ik.h"

#include <algorithm>
#include <cmath>

namespace toonamp {

namespace {
constexpr float kPi = 3.14159265f;
constexpr float kPlaneBend = 0.35f;  // radians (20°): a limb bent less has a loosely defined plane

// The signed angle from a to b about axis (unit), both taken across it; 0 when either lies on it.
float angle_about(const glm::vec3& a, const glm::vec3& b, const glm::vec3& axis) {
  const glm::vec3 u = a - axis * glm::dot(a, axis), v = b - axis * glm::dot(b, axis);
  if (glm::dot(u, u) < 1e-12f || glm::dot(v, v) < 1e-12f) return 0.f;
  return std::atan2(glm::dot(glm::cross(u, v), axis), glm::dot(u, v));
}

// The rest of a solve: the middle turns by `turn` about `hinge`, the limb swings onto the
// target line, then turns about it towards the pole. `now` and `bend` are the bends' sizes
// before and after (radians from straight).
TwoBoneRotations finish(const glm::vec3& thigh, const glm::vec3& shin, const glm::vec3& dir, const glm::vec3& pole_across,
                        const glm::vec3& hinge, float turn, float now, float bend, const TwoBoneLimits& limits,
                        TwoBoneRotations r) {
  const glm::quat knee = glm::angleAxis(turn, hinge);
  const glm::vec3 reach = thigh + knee * shin;  // upper joint to end after the knee turns
  const glm::quat swing = rotation_between(reach, dir);
  // Then about the line to the target, towards the pole: all the way up to 60° off, then less,
  // none from a quarter turn on (a limb bent the other way is not spun round), and less the
  // straighter the limb (none when straight), where the bend's plane is only noise.
  const float off = angle_about(swing * thigh, pole_across, dir);
  const float bent = std::min(1.f, std::min(now, bend) / kPlaneBend);
  const float near = std::clamp(2.f * std::cos(off), 0.f, 1.f);
  const float twist = off * near * bent * std::clamp(limits.pole_weight, 0.f, 1.f);
  r.upper = glm::normalize(glm::angleAxis(twist, dir) * swing);
  r.middle = glm::normalize(r.upper * knee * glm::conjugate(r.upper));
  return r;
}

}  // namespace

float signed_bend(const glm::vec3& thigh, const glm::vec3& shin, const glm::vec3& hinge, float fallback) {
  if (!(glm::dot(thigh, thigh) > 0.f)) return fallback;
  const glm::vec3 h = hinge - thigh * (glm::dot(hinge, thigh) / glm::dot(thigh, thigh));
  if (!(glm::dot(h, h) > 1e-6f * glm::dot(hinge, hinge))) return fallback;
  const glm::vec3 axis = glm::normalize(h);
  const glm::vec3 u = thigh - axis * glm::dot(thigh, axis), v = shin - axis * glm::dot(shin, axis);
  if (glm::dot(u, u) < 1e-12f || glm::dot(v, v) < 1e-12f) return fallback;
  return angle_about(thigh, shin, axis);
}

glm::quat rotation_between(const glm::vec3& a, const glm::vec3& b) {
  const glm::vec3 u = glm::normalize(a), v = glm::normalize(b);
  const float d = glm::dot(u, v);
  if (d > 1.f - 1e-7f) return glm::quat(1.f, 0.f, 0.f, 0.f);
  if (d < -1.f + 1e-7f) {
    glm::vec3 axis = glm::cross(glm::vec3(1.f, 0.f, 0.f), u);
    if (glm::dot(axis, axis) < 1e-6f) axis = glm::cross(glm::vec3(0.f, 1.f, 0.f), u);
    return glm::angleAxis(kPi, glm::normalize(axis));
  }
  const glm::vec3 c = glm::cross(u, v);
  return glm::normalize(glm::quat(1.f + d, c.x, c.y, c.z));
}

glm::quat world_rotation(const glm::mat4& world) {
  glm::mat3 m(world);
  m[0] = glm::normalize(m[0]);
  m[1] = glm::normalize(m[1]);
  m[2] = glm::normalize(m[2]);
  return glm::normalize(glm::quat_cast(m));
}

TwoBoneRotations solve_two_bone_ik(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c,
                                   const glm::vec3& target, const glm::vec3& pole, const TwoBoneLimits& limits) {
  TwoBoneRotations r;
  const glm::vec3 thigh = b - a, shin = c - b;
  const float l1 = glm::length(thigh), l2 = glm::length(shin);
  if (l1 < 1e-8f || l2 < 1e-8f) return r;
  const glm::vec3 to_target = target - a;
  const float want = glm::length(to_target);
  const glm::vec3 dir = want > 1e-8f * l1 ? to_target / want : glm::normalize(c - a);
  const glm::vec3 pole_across = (pole - a) - dir * glm::dot(pole - a, dir);

  // The bend (0 = straight) that spans the distance, by the law of cosines.
  const auto bend_for = [&](float d) {
    const float cos_inner = std::clamp((l1 * l1 + l2 * l2 - d * d) / (2.f * l1 * l2), -1.f, 1.f);
    return kPi - std::acos(cos_inner);
  };
  const float lo = std::fabs(l1 - l2) + 1e-5f * (l1 + l2), hi = (l1 + l2) * (1.f - 1e-6f);

  // A given hinge, across the thigh: the bend is the signed angle from the thigh to the shin
  // about it. The shin's part along the hinge does not turn, so the distance spanned is
  // l1² + l2² + 2·l1·|shin across|·cos(bend).
  glm::vec3 hinge = limits.hinge - thigh * (glm::dot(limits.hinge, thigh) / (l1 * l1));
  const float shin_across = glm::length(shin - hinge * (glm::dot(shin, hinge) / std::max(glm::dot(hinge, hinge), 1e-30f)));
  if (glm::dot(hinge, hinge) > 1e-6f * glm::dot(limits.hinge, limits.hinge) && glm::dot(limits.hinge, limits.hinge) > 0.f &&
      shin_across > 1e-3f * l2) {
    hinge = glm::normalize(hinge);
    const float now = angle_about(thigh, shin, hinge);
    const float cos_bend = (want * want - l1 * l1 - l2 * l2) / (2.f * l1 * shin_across);
    const float least = std::clamp(limits.min_bend, -kPi, kPi), most = std::clamp(limits.max_bend, least, kPi);
    // The usual way (positive), then held within the limits: the sign is never chosen by which
    // side fits, so the bend moves smoothly as the target and limits do.
    float bend = std::acos(std::clamp(cos_bend, -1.f, 1.f));
    r.reached = cos_bend >= -1.f && cos_bend <= 1.f && want >= lo && want <= hi && bend >= least - 1e-6f &&
                bend <= most + 1e-6f;
    bend = std::clamp(bend, least, most);
    return finish(thigh, shin, dir, pole_across, hinge, bend - now, std::fabs(now), std::fabs(bend), limits, r);
  }

  // Otherwise across the two bones, or for a straight limb the axis that bends it so the
  // middle goes towards the pole.
  hinge = glm::cross(thigh, shin);
  if (glm::dot(hinge, hinge) < 1e-8f * l1 * l1 * l2 * l2) hinge = glm::cross(pole_across, thigh);
  if (glm::dot(hinge, hinge) < 1e-12f * l1 * l1 * l1 * l1) {
    hinge = glm::cross(thigh, glm::vec3(1.f, 0.f, 0.f));
    if (glm::dot(hinge, hinge) < 1e-6f * l1 * l1) hinge = glm::cross(thigh, glm::vec3(0.f, 0.f, 1.f));
  }
  hinge = glm::normalize(hinge);

  // The bend that spans the distance, held within the limits.
  const float now = bend_for(glm::length(c - a));
  const float least = std::clamp(limits.min_bend, 0.f, kPi), most = std::clamp(limits.max_bend, least, kPi);
  float bend = bend_for(std::clamp(want, lo, hi));
  r.reached = want >= lo && want <= hi && bend >= least - 1e-6f && bend <= most + 1e-6f;
  bend = std::clamp(bend, least, most);
  return finish(thigh, shin, dir, pole_across, hinge, bend - now, now, bend, limits, r);
}

TwoBoneRotations blend(const TwoBoneRotations& r, float weight) {
  const float w = std::clamp(weight, 0.f, 1.f);
  if (w >= 1.f) return r;
  const glm::quat none(1.f, 0.f, 0.f, 0.f);
  // middle = upper · knee · upper⁻¹: the knee's own turn, before the limb swings.
  const glm::quat knee = glm::normalize(glm::conjugate(r.upper) * r.middle * r.upper);
  TwoBoneRotations out = r;
  out.upper = glm::normalize(glm::slerp(none, r.upper, w));
  out.middle = glm::normalize(out.upper * glm::slerp(none, knee, w) * glm::conjugate(out.upper));
  return out;
}

void turn_limb(const Skeleton& skeleton, Pose& local, std::span<const glm::mat4> world, const Limb& limb,
               const TwoBoneRotations& r, bool keep_end_rotation) {
  // World delta R on joint j with parent world rotation P: local' = P^-1 R P local.
  const int pu = skeleton.joints[limb.upper].parent;
  const glm::quat Pu = pu >= 0 ? world_rotation(world[pu]) : glm::quat(1.f, 0.f, 0.f, 0.f);
  local.rotations[limb.upper] = glm::normalize(glm::conjugate(Pu) * r.upper * Pu * local.rotations[limb.upper]);
  // The middle's parent moved by r.upper: local' = Pm^-1 R1^-1 R2 R1 Pm local.
  const glm::quat Pm = world_rotation(world[skeleton.joints[limb.middle].parent]);
  local.rotations[limb.middle] = glm::normalize(glm::conjugate(Pm) * glm::conjugate(r.upper) * r.middle * r.upper *
                                                Pm * local.rotations[limb.middle]);
  if (keep_end_rotation) {
    // The end's parent turned by r.middle * r.upper in world; undo it on the end.
    const glm::quat Pe = world_rotation(world[skeleton.joints[limb.end].parent]);
    const glm::quat turn = r.middle * r.upper;
    local.rotations[limb.end] = glm::normalize(glm::conjugate(Pe) * glm::conjugate(turn) * Pe * local.rotations[limb.end]);
  }
}

bool apply_two_bone_ik(const Skeleton& skeleton, Pose& local, std::span<const glm::mat4> world,
                       const Limb& limb, const glm::vec3& target, const glm::vec3& pole,
                       float weight, bool keep_end_rotation) {
  if (weight <= 0.f) return true;
  const glm::vec3 a(world[limb.upper][3]), b(world[limb.middle][3]), c(world[limb.end][3]);
  const float w = std::min(weight, 1.f);
  TwoBoneLimits limits;
  limits.pole_weight = w;  // so a small weight changes the limb a little
  const TwoBoneRotations r = solve_two_bone_ik(a, b, c, c + (target - c) * w, pole, limits);
  turn_limb(skeleton, local, world, limb, r, keep_end_rotation);
  return r.reached;
}

}  // namespace toonamp
