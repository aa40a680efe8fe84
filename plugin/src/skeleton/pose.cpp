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

glm::mat4 local_matrix(const Pose& local, int j) {
  glm::mat4 m = glm::mat4_cast(local.rotations[j]);
  if (static_cast<int>(local.scales.size()) > j) {
    m[0] *= local.scales[j].x;
    m[1] *= local.scales[j].y;
    m[2] *= local.scales[j].z;
  }
  m[3] = glm::vec4(local.translations[j], 1.f);
  return m;
}

void forward_kinematics(const Skeleton& skeleton, const Pose& local, std::span<glm::mat4> world) {
  const int n = skeleton.size();
  const bool scaled = local.scales.size() >= static_cast<size_t>(n);
  for (int j = 0; j < n; ++j) {
    // Local T * R * S as three rotation columns and a translation (affine: last row 0 0 0 1).
    const glm::quat q = local.rotations[j];
    const float xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z;
    const float xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z;
    const float wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
    glm::vec3 r0(1.f - 2.f * (yy + zz), 2.f * (xy + wz), 2.f * (xz - wy));
    glm::vec3 r1(2.f * (xy - wz), 1.f - 2.f * (xx + zz), 2.f * (yz + wx));
    glm::vec3 r2(2.f * (xz + wy), 2.f * (yz - wx), 1.f - 2.f * (xx + yy));
    if (scaled) {
      const glm::vec3 s = local.scales[j];
      r0 *= s.x;
      r1 *= s.y;
      r2 *= s.z;
    }
    const glm::vec3 t = local.translations[j];
    const int p = skeleton.joints[j].parent;
    glm::mat4& w = world[j];
    if (p < 0) {
      w[0] = glm::vec4(r0, 0.f);
      w[1] = glm::vec4(r1, 0.f);
      w[2] = glm::vec4(r2, 0.f);
      w[3] = glm::vec4(t, 1.f);
      continue;
    }
    const glm::mat4& m = world[p];
    const glm::vec4 c0 = m[0], c1 = m[1], c2 = m[2], c3 = m[3];
    w[0] = c0 * r0.x + c1 * r0.y + c2 * r0.z;
    w[1] = c0 * r1.x + c1 * r1.y + c2 * r1.z;
    w[2] = c0 * r2.x + c1 * r2.y + c2 * r2.z;
    w[3] = c0 * t.x + c1 * t.y + c2 * t.z + c3;
  }
}

}  // namespace toonamp
