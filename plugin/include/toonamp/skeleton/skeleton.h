#pragma once
// Skeleton: named joints with parents and rest offsets (docs/ARCHITECTURE.md, Skeleton and clip).

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "toonamp/export.h"
#include "toonamp/status.h"

namespace toonamp TOONAMP_VISIBLE {

// One joint of a skeleton. An End Site (BVH) is a joint with end_site = true: it has no
// channels and exists so the tip of the last bone has a position (feet, head, fingertips).
struct Joint {
  std::string name;
  int parent = -1;                      // index into Skeleton::joints, -1 for a root
  glm::vec3 rest_offset{0.f};           // translation from the parent in the parent's frame
  glm::quat rest_rotation{1.f, 0.f, 0.f, 0.f};  // glTF rest orientation; identity for BVH
  bool end_site = false;
  glm::vec3 rest_scale{1.f};            // glTF rest scale; 1 for BVH
};

// Joints in parent-before-child order (every parent index is smaller than its child's), so a
// single forward pass computes world transforms.
struct Skeleton {
  std::vector<Joint> joints;

  // Takes a name; returns the first joint with that name or -1. Costs a linear scan.
  int find(std::string_view name) const;

  // Number of joints, End Sites included.
  int size() const { return static_cast<int>(joints.size()); }
};

// Takes a skeleton; returns ok when every parent index points at an earlier joint that is not an
// End Site, otherwise kInvalidArgument with a sentence naming the first bad joint. Costs
// O(joints); allocates only the message.
Status validate(const Skeleton& skeleton);

// Takes a skeleton and a joint; returns the chain of joint indices from that joint up to its
// root, joint first. Costs O(depth), allocates the result.
std::vector<int> chain_to_root(const Skeleton& skeleton, int joint);

}  // namespace toonamp
