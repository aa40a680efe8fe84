// The Character's spring chains and bone squash: run at a fixed internal step, their effect kept
// as a change per joint so a frame can interpolate it (character_impl.h, SpringRig).

#include <cmath>

#include "character/character_impl.h"

namespace toonamp::detail {

namespace {

bool same_spring(const ChainFollowThroughSettings& a, const ChainFollowThroughSettings& b) {
  return a.frequency == b.frequency && a.damping == b.damping && a.strength == b.strength &&
         a.teleport_distance == b.teleport_distance;
}

// The chains with equal spring parameters share one state (its SIMD lanes); groups in order of
// their first chain.
std::vector<int> spring_groups(const CharacterSettings& settings) {
  std::vector<int> group(settings.springs.size(), -1);
  int groups = 0;
  for (size_t c = 0; c < settings.springs.size(); ++c) {
    for (size_t d = 0; d < c && group[c] < 0; ++d)
      if (same_spring(settings.springs[c].spring, settings.springs[d].spring)) group[c] = group[d];
    if (group[c] < 0) group[c] = groups++;
  }
  return group;
}

ChainFollowThroughSettings chain_settings(const CharacterSettings& settings, int chain) {
  ChainFollowThroughSettings s = settings.springs[static_cast<size_t>(chain)].spring;
  s.step = settings.step;
  s.max_steps = 1;  // the rig calls once per internal step
  return s;
}

BoneSquashSettings squash_settings(const CharacterSettings& settings) {
  BoneSquashSettings s = settings.squash;
  s.step = settings.step;
  return s;
}

glm::quat nlerp(const glm::quat& a, const glm::quat& b, float t) {
  const float sign = glm::dot(a, b) < 0.f ? -1.f : 1.f;
  return glm::normalize(a * (1.f - t) + b * (sign * t));
}

}  // namespace

Rigid3 rigid_of(const glm::mat4& m) {
  const glm::mat3 r(glm::normalize(glm::vec3(m[0])), glm::normalize(glm::vec3(m[1])), glm::normalize(glm::vec3(m[2])));
  return {glm::normalize(glm::quat_cast(r)), glm::vec3(m[3])};
}

SpringRig make_spring_rig(const Skeleton& skeleton, const Clip& clip, const ResolvedJoints& joints,
                          const CharacterSettings& settings) {
  SpringRig rig;
  const std::vector<int> group = spring_groups(settings);
  int groups = 0;
  for (int g : group) groups = std::max(groups, g + 1);
  for (int g = 0; g < groups; ++g) {
    std::vector<std::vector<int>> chains;
    int first = -1;
    for (size_t c = 0; c < group.size(); ++c)
      if (group[c] == g) {
        chains.push_back(joints.chains[c]);
        if (first < 0) first = static_cast<int>(c);
      }
    rig.chains.push_back(make_follow_through(skeleton, chains, chain_settings(settings, first)));
    rig.group_first.push_back(first);
  }
  for (const std::vector<int>& chain : joints.chains)
    for (size_t i = 0; i + 1 < chain.size(); ++i) rig.turned.push_back(chain[i]);
  rig.squash = make_bone_squash(skeleton, joints.squash, squash_settings(settings));
  rig.animated.assign(rig.turned.size(), glm::quat(1.f, 0.f, 0.f, 0.f));
  rig.turn_before = rig.turn_after = rig.animated;
  rig.stretch_before.assign(rig.squash.bones.size(), 1.f);
  rig.stretch_after = rig.stretch_before;
  rig.pose = rest_pose(skeleton);
  rig.seam_pose = rig.pose;
  rig.seam_world.resize(static_cast<size_t>(skeleton.size()));
  const int moving = moving_root(skeleton, clip);
  rig.seam_joint = moving >= 0 ? moving : 0;
  return rig;
}

void set_spring_parameters(SpringRig& rig, const CharacterSettings& settings) {
  for (size_t g = 0; g < rig.chains.size(); ++g) rig.chains[g].settings = chain_settings(settings, rig.group_first[g]);
  rig.squash.settings = squash_settings(settings);
}

bool same_spring_groups(const CharacterSettings& a, const CharacterSettings& b) {
  // The same groups exactly when every pair of chains shares a setting in both or in neither
  // (equality of parameters is an equivalence): pairwise, so nothing is allocated.
  if (a.springs.size() != b.springs.size()) return false;
  for (size_t c = 0; c < a.springs.size(); ++c)
    for (size_t d = 0; d < c; ++d)
      if (same_spring(a.springs[c].spring, a.springs[d].spring) != same_spring(b.springs[c].spring, b.springs[d].spring))
        return false;
  return true;
}

void reset_springs(SpringRig& rig) {
  for (FollowThrough& ft : rig.chains) reset(ft);
  reset(rig.squash);
  rig.steps = 0;
  rig.cycle = 0.0;
}

void carry_springs(SpringRig& rig, const Rigid3& move) {
  for (FollowThrough& ft : rig.chains) carry(ft, move.rotation, move.position);
  carry(rig.squash, move.rotation, move.position);
}

void spring_step(const Skeleton& skeleton, SpringRig& rig, float step, Pose& pose) {
  for (size_t i = 0; i < rig.turned.size(); ++i) rig.animated[i] = pose.rotations[rig.turned[i]];
  for (FollowThrough& ft : rig.chains) apply_follow_through(skeleton, ft, step, pose);
  if (!rig.squash.bones.empty()) apply_bone_squash(skeleton, rig.squash, step, pose);
  for (size_t i = 0; i < rig.turned.size(); ++i) {
    rig.turn_before[i] = rig.turn_after[i];
    rig.turn_after[i] = glm::normalize(pose.rotations[rig.turned[i]] * glm::conjugate(rig.animated[i]));
  }
  for (size_t b = 0; b < rig.squash.bones.size(); ++b) {
    rig.stretch_before[b] = rig.stretch_after[b];
    rig.stretch_after[b] = rig.squash.stretch[b];
  }
  if (!(step > 0.f)) {  // started at rest: nothing to interpolate from
    rig.turn_before = rig.turn_after;
    rig.stretch_before = rig.stretch_after;
  }
}

void apply_springs(SpringRig& rig, float alpha, Pose& pose) {
  for (size_t i = 0; i < rig.turned.size(); ++i) {
    glm::quat& q = pose.rotations[rig.turned[i]];
    q = glm::normalize(nlerp(rig.turn_before[i], rig.turn_after[i], alpha) * q);
  }
  const BoneSquash& squash = rig.squash;
  for (size_t b = 0; b < squash.bones.size(); ++b) {
    const float st = rig.stretch_before[b] + (rig.stretch_after[b] - rig.stretch_before[b]) * alpha;
    // Written as apply_bone_squash writes it: along the bone and thinner across (volume kept),
    // or by lengthening the child's offset when the bone lies along no local axis.
    if (squash.axis[b] >= 0 && !pose.scales.empty()) {
      glm::vec3 scale(1.f / std::sqrt(st));
      scale[squash.axis[b]] = st;
      pose.scales[squash.bones[b]] = scale;
    } else {
      pose.translations[squash.child[b]] *= st;
    }
  }
}

}  // namespace toonamp::detail
