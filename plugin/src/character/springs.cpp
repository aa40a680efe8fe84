// The Character's spring chains and bone squash: run at a fixed internal step, their effect kept
// as a change per joint so a frame can interpolate it (character_impl.h, SpringRig).

#include <cmath>

#include "character/character_impl.h"

namespace toonamp::detail {

namespace {

// The chains with equal spring parameters share one state (its SIMD lanes); groups in order of
// their first chain.
std::vector<int> spring_groups(const CharacterSettings& settings) {
  std::vector<int> group(settings.springs.size(), -1);
  int groups = 0;
  for (size_t c = 0; c < settings.springs.size(); ++c) {
    const ChainFollowThroughSettings& a = settings.springs[c].spring;
    for (size_t d = 0; d < c && group[c] < 0; ++d) {
      const ChainFollowThroughSettings& b = settings.springs[d].spring;
      if (a.frequency == b.frequency && a.damping == b.damping && a.strength == b.strength &&
          a.teleport_distance == b.teleport_distance)
        group[c] = group[d];
    }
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
  const std::vector<int> group = spring_groups(settings);
  for (size_t g = 0; g < rig.chains.size(); ++g)
    for (size_t c = 0; c < group.size(); ++c)
      if (group[c] == static_cast<int>(g)) {
        rig.chains[g].settings = chain_settings(settings, static_cast<int>(c));
        break;
      }
  rig.squash.settings = squash_settings(settings);
}

bool same_spring_groups(const CharacterSettings& a, const CharacterSettings& b) {
  return spring_groups(a) == spring_groups(b);
}

void reset_springs(SpringRig& rig) {
  for (FollowThrough& ft : rig.chains) reset(ft);
  reset(rig.squash);
  rig.steps = 0;
  rig.cycle = 0.0;
}

void carry_springs(SpringRig& rig, const Rigid3& move) {
  for (FollowThrough& ft : rig.chains) {
    const size_t lanes = static_cast<size_t>(ft.lanes), S = static_cast<size_t>(ft.longest) * lanes;
    // Bone `level` of chain `ch` is slot level * lanes + ch, each vector as three planes.
    for (int level = 0; level < ft.longest; ++level)
      for (int ch = 0; ch < ft.active[level]; ++ch) {
        const size_t slot = static_cast<size_t>(level) * lanes + static_cast<size_t>(ch);
        for (std::vector<float>* points : {&ft.tip, &ft.previous_tip}) {
          float* p = points->data();
          const glm::vec3 x = apply(move, glm::vec3(p[slot], p[S + slot], p[2 * S + slot]));
          p[slot] = x.x, p[S + slot] = x.y, p[2 * S + slot] = x.z;
        }
        float* v = ft.tip_velocity.data();
        const glm::vec3 w = move.rotation * glm::vec3(v[slot], v[S + slot], v[2 * S + slot]);
        v[slot] = w.x, v[S + slot] = w.y, v[2 * S + slot] = w.z;
      }
    for (glm::vec3& r : ft.root) r = apply(move, r);
  }
  for (glm::vec3& p : rig.squash.previous) p = apply(move, p);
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
