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

// The body the limbs hang from: down from the root of the largest tree, the first joint where
// at least two branches that go on split (past reference roots, and mesh nodes beside them).
int body_joint(const Skeleton& s) {
  const size_t n = static_cast<size_t>(s.size());
  std::vector<int> size(n, 1), branches(n, 0);
  for (size_t j = n; j-- > 0;)
    if (const int p = s.joints[j].parent; p >= 0) {
      size[static_cast<size_t>(p)] += size[j];
      if (size[j] > 1) ++branches[static_cast<size_t>(p)];
    }
  int body = -1;
  for (size_t j = 0; j < n; ++j)
    if (s.joints[j].parent < 0 && (body < 0 || size[j] > size[static_cast<size_t>(body)])) body = static_cast<int>(j);
  while (branches[static_cast<size_t>(body)] == 1) {
    int next = -1;  // the one branch that goes on
    for (size_t k = static_cast<size_t>(body) + 1; k < n && next < 0; ++k)
      if (s.joints[k].parent == body && size[k] > 1) next = static_cast<int>(k);
    body = next;
  }
  return body;
}

}  // namespace

std::vector<Limb> find_legs_from_topology(const Skeleton& skeleton, const Clip* clip) {
  const std::vector<std::vector<int>> chains = end_chains(skeleton);
  if (chains.size() < 2) return {};
  const bool animated = clip && clip->frame_count > 0 && clip->joint_count == skeleton.size() &&
                        clip->rotations.size() == static_cast<size_t>(clip->frame_count) * clip->joint_count &&
                        clip->translations.size() == clip->rotations.size();
  const int body = body_joint(skeleton);
  const size_t nj = static_cast<size_t>(skeleton.size());
  // Only the body's descendants count (not a reference root at the origin, nor a mesh node).
  std::vector<char> below(nj, 0);
  below[static_cast<size_t>(body)] = 1;
  for (size_t j = static_cast<size_t>(body) + 1; j < nj; ++j) {
    const int p = skeleton.joints[j].parent;
    below[j] = p >= 0 && below[static_cast<size_t>(p)];
  }

  // The mean pose relative to the body over (up to 240 of) the clip's frames, or the rest pose:
  // a walk's feet are low on average, while paws that reach forward at the end of a stride are
  // not forward on average.
  const int frames = animated ? std::min(clip->frame_count, 240) : 1;
  std::vector<glm::vec3> at(nj, glm::vec3(0.f));
  Pose pose = rest_pose(skeleton);
  std::vector<glm::mat4> world(nj);
  for (int f = 0; f < frames; ++f) {
    if (animated) {
      const int key = frames > 1 ? static_cast<int>(std::lround(double(f) * (clip->frame_count - 1) / (frames - 1))) : 0;
      sample(*clip, key * clip->frame_time, pose);
    }
    forward_kinematics(skeleton, pose, world);
    for (size_t j = 0; j < nj; ++j) at[j] += (position_of(world[j]) - position_of(world[body])) / static_cast<float>(frames);
  }

  // Along each candidate up axis (+Y first, as glTF and most BVH files have it), the floor is the
  // lowest any joint of the body lies below it, and a chain reaches it when one of its joints
  // comes within 20 % of that depth. The legs are the chains along the axis where at least two
  // reach the floor and it lies deepest: arms held out reach one side only, and along the body's
  // length a head or tail sets the floor where no pair of chains reaches.
  const glm::vec3 axes[] = {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}, {0, -1, 0}, {0, 0, -1}, {-1, 0, 0}};
  std::vector<Limb> best;
  float best_depth = 0.f;
  for (const glm::vec3& up : axes) {
    float floor = 0.f;
    for (size_t j = 0; j < nj; ++j)
      if (below[j]) floor = std::min(floor, glm::dot(at[j], up));
    const float depth = -floor;
    if (!(depth > 0.f)) continue;
    std::vector<Limb> reaching;
    for (const std::vector<int>& chain : chains) {
      const auto height = [&](size_t i) { return glm::dot(at[static_cast<size_t>(chain[i])], up); };
      // A leg hangs from the upper half of the body's depth down into the floor band, and is at
      // least half as long as the body is deep (fingers and toes are short chains far down).
      float low = INFINITY;
      for (size_t i = 0; i < chain.size(); ++i) low = std::min(low, height(i));
      std::vector<float> rest(chain.size(), 0.f);  // bone lengths from joint i down to the leaf
      for (size_t i = chain.size() - 1; i > 0; --i)
        rest[i - 1] = rest[i] + glm::length(skeleton.joints[static_cast<size_t>(chain[i])].rest_offset);
      if (height(0) < floor + 0.5f * depth || low > floor + 0.2f * depth || rest[0] < 0.5f * depth) continue;
      // The ankle: the first joint (from the third on) below which the chain is short, a foot
      // and toes rather than a shin.
      size_t end = chain.size() - 1;
      for (size_t i = 2; i < chain.size(); ++i)
        if (rest[i] < 0.35f * (rest[0] - rest[i])) {
          end = i;
          break;
        }
      reaching.push_back({chain[end - 2], chain[end - 1], chain[end]});
    }
    if (reaching.size() >= 2 && depth > best_depth * 1.05f) {
      best = std::move(reaching);
      best_depth = depth;
    }
  }
  return best;
}

}  // namespace toonamp
