// Spring follow-through on joint chains and bone squash & stretch (pose amplifiers).

#include "toonamp/skeleton/follow_through.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "toonamp/skeleton/two_bone_ik.h"

namespace toonamp {

namespace {
glm::quat rotation_between(const glm::vec3& a, const glm::vec3& b) {
  // q = (|a||b| + a.b, a x b), normalised: the half-way quaternion, two square roots.
  const float ab = std::sqrt(glm::dot(a, a) * glm::dot(b, b));
  const float d = glm::dot(a, b);
  if (!(ab > 1e-24f)) return glm::quat(1.f, 0.f, 0.f, 0.f);
  if (d < -0.999999f * ab) {
    const glm::vec3 u = a * (1.f / std::sqrt(glm::dot(a, a)));
    glm::vec3 axis = glm::cross(glm::vec3(1.f, 0.f, 0.f), u);
    if (glm::dot(axis, axis) < 1e-6f) axis = glm::cross(glm::vec3(0.f, 1.f, 0.f), u);
    return glm::angleAxis(std::numbers::pi_v<float>, glm::normalize(axis));
  }
  const glm::vec3 c = glm::cross(a, b);
  const float w = ab + d;
  const float inv = 1.f / std::sqrt(w * w + glm::dot(c, c));
  return glm::quat(w * inv, c.x * inv, c.y * inv, c.z * inv);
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
                                  const ChainFollowThroughSettings& settings) {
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
  std::vector<char> needed(skeleton.joints.size(), 0);
  for (size_t c = 0; c + 1 < s.start.size(); ++c)
    for (int j = s.joints[s.start[c]]; j >= 0 && !needed[j]; j = skeleton.joints[j].parent) needed[j] = 1;
  for (int j = 0; j < skeleton.size(); ++j)
    if (needed[j]) s.fk_joints.push_back(j);
  s.bone.assign(n, glm::vec3(0.f));
  s.joint.assign(s.start.size() - 1, glm::vec3(0.f));
  s.frame.assign(s.start.size() - 1, glm::quat(1.f, 0.f, 0.f, 0.f));
  for (size_t c = 0; c + 1 < s.start.size(); ++c)
    s.longest = std::max(s.longest, s.start[c + 1] - s.start[c] - 1);
  return s;
}

void reset(FollowThrough& s) {
  s.started = false;
  s.accumulator = 0.f;
}

void apply_follow_through(const Skeleton& skeleton, FollowThrough& s, float dt, Pose& pose) {
  const int chains = static_cast<int>(s.start.size()) - 1;
  if (chains <= 0) return;
  // World transforms of the chain bases (and their ancestors) only; down the chains the
  // animated bones are walked in world space directly.
  for (int j : s.fk_joints) {
    const int p = skeleton.joints[j].parent;
    s.world[j] = p >= 0 ? s.world[p] * local_matrix(pose, j) : local_matrix(pose, j);
  }
  for (int ch = 0; ch < chains; ++ch) s.frame[ch] = world_rotation(s.world[s.joints[s.start[ch]]]);
  for (int level = 0; level < s.longest; ++level)
    for (int ch = 0; ch < chains; ++ch) {
      const int i = s.start[ch] + level;
      if (i + 1 >= s.start[ch + 1]) continue;
      const int next = s.joints[i + 1];
      s.bone[i] = s.frame[ch] * pose.translations[next];
      s.frame[ch] = s.frame[ch] * pose.rotations[next];
    }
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
    for (int ch = 0; ch < chains; ++ch) {
      glm::vec3 at = position_of(s.world[s.joints[s.start[ch]]]);
      for (int i = s.start[ch]; i + 1 < s.start[ch + 1]; ++i) {
        at += s.bone[i];
        s.tip[i] = s.previous_tip[i] = at;
        s.tip_velocity[i] = glm::vec3(0.f);
      }
    }
    s.accumulator = 0.f;
    s.started = true;
  } else {
    s.accumulator += std::max(0.f, dt);
  }
  // Chains are walked level by level (bone 0 of every chain, then bone 1, ...): a chain is a
  // serial dependency (each bone hangs from the one before), so interleaving the chains keeps
  // the CPU busy instead of waiting on one square root after another.
  int steps = 0;
  while (s.accumulator >= h && steps < s.settings.max_steps) {
    s.accumulator -= h;
    ++steps;
    for (int ch = 0; ch < chains; ++ch) s.joint[ch] = position_of(s.world[s.joints[s.start[ch]]]);
    for (int level = 0; level < s.longest; ++level)
      for (int ch = 0; ch < chains; ++ch) {
        const int i = s.start[ch] + level;
        if (i + 1 >= s.start[ch + 1]) continue;
        const glm::vec3 joint = s.joint[ch];  // the base follows the animation exactly
        const glm::vec3 bone = s.bone[i];
        s.previous_tip[i] = s.tip[i];
        // Semi-implicit Euler on a damped spring towards the animated tip, then the bone's
        // length is restored (the tip stays on a sphere about its joint).
        const glm::vec3 accel = k * (joint + bone - s.tip[i]) - c * s.tip_velocity[i];
        s.tip_velocity[i] += accel * h;
        glm::vec3 p = s.tip[i] + s.tip_velocity[i] * h;
        const glm::vec3 d = p - joint;
        const float len2 = glm::dot(d, d);
        if (len2 > 1e-24f) p = joint + d * (s.length[i] / std::sqrt(len2));
        s.tip[i] = p;
        s.joint[ch] = p;
      }
  }
  if (steps == s.settings.max_steps) s.accumulator = std::min(s.accumulator, h);
  const float alpha = std::clamp(s.accumulator / h, 0.f, 1.f);
  const float strength = std::clamp(s.settings.strength, 0.f, 1.f);

  for (int ch = 0; ch < chains; ++ch) {
    const int base = s.joints[s.start[ch]];
    const int parent = skeleton.joints[base].parent;
    // New world rotation of the current joint's parent, walked down the chain.
    s.frame[ch] = parent >= 0 ? world_rotation(s.world[parent]) : glm::quat(1, 0, 0, 0);
    s.joint[ch] = position_of(s.world[base]);
    s.root[ch] = s.joint[ch];
  }
  for (int level = 0; level < s.longest; ++level)
    for (int ch = 0; ch < chains; ++ch) {
      const int i = s.start[ch] + level;
      if (i + 1 >= s.start[ch + 1]) continue;
      const int j = s.joints[i];
      const glm::vec3 tip = s.previous_tip[i] + (s.tip[i] - s.previous_tip[i]) * alpha;
      // Both directions in the parent's (new) frame: the animated bone and the simulated one.
      const glm::vec3 animated = pose.rotations[j] * pose.translations[s.joints[i + 1]];
      const glm::vec3 simulated = glm::conjugate(s.frame[ch]) * (tip - s.joint[ch]);
      glm::quat turn = rotation_between(animated, simulated);
      if (strength < 1.f) turn = glm::slerp(glm::quat(1, 0, 0, 0), turn, strength);
      pose.rotations[j] = turn * pose.rotations[j];  // unit times unit: no renormalising
      s.frame[ch] = s.frame[ch] * pose.rotations[j];
      s.joint[ch] = s.joint[ch] + s.frame[ch] * pose.translations[s.joints[i + 1]];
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
