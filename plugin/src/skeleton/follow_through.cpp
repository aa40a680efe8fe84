// Spring follow-through on joint chains and bone squash & stretch (pose amplifiers).

#include "toonamp/skeleton/follow_through.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "toonamp/skeleton/two_bone_ik.h"

namespace toonamp {

namespace {
glm::quat rotation_between(const glm::vec3& a, const glm::vec3& b) {
  const float la = glm::length(a), lb = glm::length(b);
  if (la < 1e-12f || lb < 1e-12f) return glm::quat(1.f, 0.f, 0.f, 0.f);
  const glm::vec3 u = a / la, v = b / lb;
  const float d = glm::dot(u, v);
  if (d < -1.f + 1e-6f) {
    glm::vec3 axis = glm::cross(glm::vec3(1.f, 0.f, 0.f), u);
    if (glm::dot(axis, axis) < 1e-6f) axis = glm::cross(glm::vec3(0.f, 1.f, 0.f), u);
    return glm::angleAxis(std::numbers::pi_v<float>, glm::normalize(axis));
  }
  const glm::vec3 c = glm::cross(u, v);
  return glm::normalize(glm::quat(1.f + d, c.x, c.y, c.z));
}
}  // namespace

std::vector<int> chain_between(const Skeleton& skeleton, int base, int tip) {
  std::vector<int> chain;
  for (int j = tip; j >= 0; j = skeleton.joints[j].parent) {
    chain.push_back(j);
    if (j == base) {
      std::reverse(chain.begin(), chain.end());
      return chain;
    }
  }
  return {};
}

FollowThrough make_follow_through(const Skeleton& skeleton,
                                  const std::vector<std::vector<int>>& chains,
                                  const FollowThroughSettings& settings) {
  FollowThrough s;
  s.settings = settings;
  for (const std::vector<int>& chain : chains) {
    if (chain.size() < 2) continue;
    s.start.push_back(static_cast<int>(s.joints.size()));
    for (int j : chain) s.joints.push_back(j);
  }
  s.start.push_back(static_cast<int>(s.joints.size()));
  const size_t n = s.joints.size();
  s.length.assign(n, 0.f);
  for (size_t c = 0; c + 1 < s.start.size(); ++c)
    for (int i = s.start[c]; i + 1 < s.start[c + 1]; ++i)
      s.length[i] = glm::length(skeleton.joints[s.joints[i + 1]].rest_offset);
  s.tip.assign(n, glm::vec3(0.f));
  s.tip_velocity.assign(n, glm::vec3(0.f));
  s.previous_tip.assign(n, glm::vec3(0.f));
  s.root.assign(s.start.size() - 1, glm::vec3(0.f));
  s.world.resize(skeleton.joints.size());
  return s;
}

void reset(FollowThrough& s) {
  s.started = false;
  s.accumulator = 0.f;
}

void apply_follow_through(const Skeleton& skeleton, FollowThrough& s, float dt, Pose& pose) {
  const int chains = static_cast<int>(s.start.size()) - 1;
  if (chains <= 0) return;
  forward_kinematics(skeleton, pose, s.world);
  const float h = s.settings.step;
  const float omega = 2.f * std::numbers::pi_v<float> * s.settings.frequency;
  const float k = omega * omega, c = 2.f * s.settings.damping * omega;
  bool restart = !s.started;
  for (int ch = 0; ch < chains && !restart; ++ch) {
    float total = 0.f;
    for (int i = s.start[ch]; i + 1 < s.start[ch + 1]; ++i) total += s.length[i];
    const glm::vec3 base = position_of(s.world[s.joints[s.start[ch]]]);
    if (glm::length(base - s.root[ch]) > s.settings.teleport_distance * total) restart = true;
  }
  if (restart) {
    for (int ch = 0; ch < chains; ++ch)
      for (int i = s.start[ch]; i + 1 < s.start[ch + 1]; ++i) {
        s.tip[i] = s.previous_tip[i] = position_of(s.world[s.joints[i + 1]]);
        s.tip_velocity[i] = glm::vec3(0.f);
      }
    s.accumulator = 0.f;
    s.started = true;
  } else {
    s.accumulator += std::max(0.f, dt);
  }
  int steps = 0;
  while (s.accumulator >= h && steps < s.settings.max_steps) {
    s.accumulator -= h;
    ++steps;
    for (int ch = 0; ch < chains; ++ch) {
      glm::vec3 joint = position_of(s.world[s.joints[s.start[ch]]]);  // the base follows exactly
      for (int i = s.start[ch]; i + 1 < s.start[ch + 1]; ++i) {
        const glm::vec3 bone = position_of(s.world[s.joints[i + 1]]) - position_of(s.world[s.joints[i]]);
        s.previous_tip[i] = s.tip[i];
        // Semi-implicit Euler on a damped spring towards the animated tip, then the bone's
        // length is restored (the tip stays on a sphere about its joint).
        const glm::vec3 accel = k * (joint + bone - s.tip[i]) - c * s.tip_velocity[i];
        s.tip_velocity[i] += accel * h;
        glm::vec3 p = s.tip[i] + s.tip_velocity[i] * h;
        const glm::vec3 d = p - joint;
        const float len = glm::length(d);
        if (len > 1e-12f) p = joint + d * (s.length[i] / len);
        s.tip[i] = p;
        joint = p;
      }
    }
  }
  if (steps == s.settings.max_steps) s.accumulator = std::min(s.accumulator, h);
  const float alpha = std::clamp(s.accumulator / h, 0.f, 1.f);
  const float strength = std::clamp(s.settings.strength, 0.f, 1.f);

  for (int ch = 0; ch < chains; ++ch) {
    const int first = s.start[ch];
    const int base = s.joints[first];
    const int parent = skeleton.joints[base].parent;
    // New world rotation of the current joint's parent, walked down the chain.
    glm::quat parent_rotation = parent >= 0 ? world_rotation(s.world[parent]) : glm::quat(1, 0, 0, 0);
    glm::vec3 joint = position_of(s.world[base]);
    s.root[ch] = joint;
    for (int i = first; i + 1 < s.start[ch + 1]; ++i) {
      const int j = s.joints[i];
      const glm::vec3 tip = s.previous_tip[i] + (s.tip[i] - s.previous_tip[i]) * alpha;
      // Both directions in the parent's (new) frame: the animated bone and the simulated one.
      const glm::vec3 animated = pose.rotations[j] * pose.translations[s.joints[i + 1]];
      const glm::vec3 simulated = glm::conjugate(parent_rotation) * (tip - joint);
      glm::quat turn = rotation_between(animated, simulated);
      if (strength < 1.f) turn = glm::slerp(glm::quat(1, 0, 0, 0), turn, strength);
      pose.rotations[j] = glm::normalize(turn * pose.rotations[j]);
      parent_rotation = parent_rotation * pose.rotations[j];
      joint = joint + parent_rotation * pose.translations[s.joints[i + 1]];
    }
  }
}

BoneSquash make_bone_squash(const Skeleton& skeleton, std::span<const int> joints,
                            const BoneSquashSettings& settings) {
  BoneSquash s;
  s.settings = settings;
  for (int j : joints) {
    int child = -1;
    for (int k = j + 1; k < skeleton.size(); ++k)
      if (skeleton.joints[k].parent == j) {
        child = k;
        break;
      }
    if (child < 0) continue;
    const glm::vec3 o = skeleton.joints[child].rest_offset;
    const float len = glm::length(o);
    if (len < 1e-9f) continue;
    int axis = -1;
    for (int a = 0; a < 3; ++a)
      if (std::fabs(o[a]) > 0.99f * len) axis = a;
    s.bones.push_back(j);
    s.child.push_back(child);
    s.axis.push_back(axis);
    s.length.push_back(len);
  }
  const size_t n = s.bones.size();
  s.previous.assign(n, glm::vec3(0.f));
  s.stretch.assign(n, 1.f);
  s.stretch_velocity.assign(n, 0.f);
  s.world.resize(skeleton.joints.size());
  return s;
}

void reset(BoneSquash& s) {
  s.started = false;
  s.accumulator = 0.f;
}

void apply_bone_squash(const Skeleton& skeleton, BoneSquash& s, float dt, Pose& pose) {
  if (s.bones.empty()) return;
  forward_kinematics(skeleton, pose, s.world);
  const BoneSquashSettings& set = s.settings;
  const float omega = 2.f * std::numbers::pi_v<float> * set.frequency;
  const float k = omega * omega, c = 2.f * set.damping * omega;
  const bool first = !s.started || !(dt > 0.f);
  if (!first) s.accumulator += dt;
  int steps = 0;
  const float h = set.step;
  while (!first && s.accumulator >= h && steps < 16) {
    s.accumulator -= h;
    ++steps;
  }
  for (size_t b = 0; b < s.bones.size(); ++b) {
    const glm::vec3 tip = position_of(s.world[s.child[b]]);
    float speed = first ? 0.f : glm::length(tip - s.previous[b]) / dt / s.length[b];
    s.previous[b] = tip;
    if (first || speed > set.teleport_speed) {
      s.stretch[b] = 1.f;
      s.stretch_velocity[b] = 0.f;
      speed = 0.f;
      if (!first) continue;
    }
    const float target = std::min(1.f + set.strength * speed, set.max_stretch);
    for (int i = 0; i < steps; ++i) {
      s.stretch_velocity[b] += (k * (target - s.stretch[b]) - c * s.stretch_velocity[b]) * h;
      s.stretch[b] += s.stretch_velocity[b] * h;
    }
    s.stretch[b] = std::clamp(s.stretch[b], 1.f / set.max_stretch, set.max_stretch);
    const float st = s.stretch[b];
    if (s.axis[b] >= 0 && !pose.scales.empty()) {
      glm::vec3 scale(1.f / std::sqrt(st));
      scale[s.axis[b]] = st;
      pose.scales[s.bones[b]] = scale;
    } else {
      pose.translations[s.child[b]] *= st;
    }
  }
  s.started = true;
}

}  // namespace toonamp
