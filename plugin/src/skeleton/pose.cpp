#include "toonamp/skeleton/pose.h"

#include <glm/gtc/matrix_transform.hpp>

namespace toonamp {

Pose rest_pose(const Skeleton& skeleton) {
  Pose pose;
  pose.rotations.reserve(skeleton.joints.size());
  pose.translations.reserve(skeleton.joints.size());
  for (const Joint& j : skeleton.joints) {
    pose.rotations.push_back(j.rest_rotation);
    pose.translations.push_back(j.rest_offset);
  }
  pose.scales.reserve(skeleton.joints.size());
  for (const Joint& j : skeleton.joints) pose.scales.push_back(j.rest_scale);
  return pose;
}

void forward_kinematics(const Skeleton& skeleton, const Pose& local, std::span<glm::mat4> world) {
  const int n = skeleton.size();
  const bool scaled = local.scales.size() >= static_cast<size_t>(n);
  for (int j = 0; j < n; ++j) {
    glm::mat4 m = glm::mat4_cast(local.rotations[j]);
    if (scaled) {
      const glm::vec3 s = local.scales[j];
      m[0] *= s.x;
      m[1] *= s.y;
      m[2] *= s.z;
    }
    m[3] = glm::vec4(local.translations[j], 1.f);
    const int p = skeleton.joints[j].parent;
    world[j] = p >= 0 ? world[p] * m : m;
  }
}

}  // namespace toonamp
