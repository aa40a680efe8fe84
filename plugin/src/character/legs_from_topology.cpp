// Legs found from a skeleton's shape instead of its joint names: the end chains that reach the
// floor (toonamp/character.h, find_legs_from_topology).

#include <algorithm>
#include <cmath>

#include "toonamp/character.h"

namespace toonamp {

namespace {

// An end chain: from the joint below the last fork down to a leaf, End Sites dropped.
std::vector<std::vector<int>> end_chains(const Skeleton& s) {
  std::vector<int> children(static_cast<size_t>(s.size()), 0);
  for (const Joint& j : s.joints)
    if (j.parent >= 0) ++children[j.parent];
  std::vector<std::vector<int>> chains;
  for (int leaf = 0; leaf < s.size(); ++leaf) {
    if (children[leaf] != 0) continue;
    std::vector<int> chain;
    int j = leaf;
    for (; j >= 0; j = s.joints[j].parent) {
      chain.push_back(j);
      const int p = s.joints[j].parent;
      if (p < 0 || children[p] != 1) break;
    }
    // A chain that climbs to a root without a fork is the body itself, not a limb.
    if (j < 0 || s.joints[j].parent < 0) continue;
    std::reverse(chain.begin(), chain.end());
    if (!chain.empty() && s.joints[chain.back()].end_site) chain.pop_back();
    if (chain.size() >= 3) chains.push_back(std::move(chain));
  }
  return chains;
}

}  // namespace

std::vector<Limb> find_legs_from_topology(const Skeleton& skeleton, const Clip* clip) {
  const std::vector<std::vector<int>> chains = end_chains(skeleton);
  if (chains.size() < 2) return {};
  const bool animated = clip && clip->frame_count > 0 && clip->joint_count == skeleton.size() &&
                        clip->rotations.size() == static_cast<size_t>(clip->frame_count) * clip->joint_count &&
                        clip->translations.size() == clip->rotations.size();
  const int moving = animated ? moving_root(skeleton, *clip) : -1;
  const int body = moving >= 0 ? moving : 0;

  // Joint positions relative to the body, over (up to 240 of) the clip's frames, or at rest.
  const int frames = animated ? std::min(clip->frame_count, 240) : 1;
  const size_t nj = static_cast<size_t>(skeleton.size());
  std::vector<glm::vec3> at(nj * static_cast<size_t>(frames));
  Pose pose = rest_pose(skeleton);
  std::vector<glm::mat4> world(nj);
  for (int f = 0; f < frames; ++f) {
    if (animated) {
      const int key = frames > 1 ? static_cast<int>(std::lround(double(f) * (clip->frame_count - 1) / (frames - 1))) : 0;
      sample(*clip, key * clip->frame_time, pose);
    }
    forward_kinematics(skeleton, pose, world);
    for (size_t j = 0; j < nj; ++j) at[f * nj + j] = position_of(world[j]) - position_of(world[body]);
  }

  // Along each candidate up axis (+Y first, as glTF and most BVH files have it), a chain reaches
  // the floor when its lowest point over the clip comes within 15 % of the deepest reach below
  // the body; the legs are those chains along the axis where at least two reach it and the floor
  // lies deepest below the body (arms held out reach one side only, a head or tail one end).
  const glm::vec3 axes[] = {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}, {0, -1, 0}, {0, 0, -1}, {-1, 0, 0}};
  std::vector<size_t> best;
  float best_depth = 0.f;
  for (const glm::vec3& up : axes) {
    std::vector<float> lowest(chains.size(), 0.f);
    float floor = 0.f;
    for (size_t c = 0; c < chains.size(); ++c) {
      float low = INFINITY;
      for (int f = 0; f < frames; ++f)
        for (int j : chains[c]) low = std::min(low, glm::dot(at[f * nj + static_cast<size_t>(j)], up));
      lowest[c] = low;
      floor = std::min(floor, low);
    }
    const float depth = -floor;
    if (!(depth > 0.f)) continue;
    std::vector<size_t> reaching;
    for (size_t c = 0; c < chains.size(); ++c)
      if (lowest[c] <= floor + 0.15f * depth) reaching.push_back(c);
    if (reaching.size() >= 2 && depth > best_depth * 1.05f) {
      best = std::move(reaching);
      best_depth = depth;
    }
  }

  // The ankle is the chain's last joint, or the one before it when the chain goes on to a toe.
  std::vector<Limb> legs;
  for (size_t c : best) {
    const std::vector<int>& chain = chains[c];
    const size_t end = chain.size() >= 4 ? chain.size() - 2 : chain.size() - 1;
    legs.push_back({chain[end - 2], chain[end - 1], chain[end]});
  }
  return legs;
}

}  // namespace toonamp
