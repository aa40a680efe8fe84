#include "toonamp/skeleton/skinning.h"

#include <cmath>

namespace toonamp {

void skin_matrices(std::span<const glm::mat4> world, const SkinBinding& binding,
                   std::span<glm::mat4> out) {
  for (size_t i = 0; i < binding.joints.size(); ++i)
    out[i] = world[binding.joints[i]] * binding.inverse_bind[i];
}

void skin(const SkinnedMesh& mesh, std::span<const glm::mat4> matrices,
          std::span<glm::vec3> positions, std::span<glm::vec3> normals) {
  const size_t n = mesh.positions.size();
  const bool with_normals = !mesh.normals.empty() && normals.size() >= n;
  for (size_t v = 0; v < n; ++v) {
    const std::array<std::uint16_t, 4>& j = mesh.joints[v];
    const glm::vec4 w = mesh.weights[v];
    // Blend the 3x4 part only: the last row of an affine matrix is (0, 0, 0, 1).
    const glm::mat4& m0 = matrices[j[0]];
    const glm::mat4& m1 = matrices[j[1]];
    const glm::mat4& m2 = matrices[j[2]];
    const glm::mat4& m3 = matrices[j[3]];
    const glm::vec3 c0 = glm::vec3(m0[0]) * w.x + glm::vec3(m1[0]) * w.y + glm::vec3(m2[0]) * w.z +
                         glm::vec3(m3[0]) * w.w;
    const glm::vec3 c1 = glm::vec3(m0[1]) * w.x + glm::vec3(m1[1]) * w.y + glm::vec3(m2[1]) * w.z +
                         glm::vec3(m3[1]) * w.w;
    const glm::vec3 c2 = glm::vec3(m0[2]) * w.x + glm::vec3(m1[2]) * w.y + glm::vec3(m2[2]) * w.z +
                         glm::vec3(m3[2]) * w.w;
    const glm::vec3 c3 = glm::vec3(m0[3]) * w.x + glm::vec3(m1[3]) * w.y + glm::vec3(m2[3]) * w.z +
                         glm::vec3(m3[3]) * w.w;
    const glm::vec3 p = mesh.positions[v];
    positions[v] = c0 * p.x + c1 * p.y + c2 * p.z + c3;
    if (with_normals) {
      const glm::vec3 q = mesh.normals[v];
      const glm::vec3 r = c0 * q.x + c1 * q.y + c2 * q.z;
      const float len2 = glm::dot(r, r);
      normals[v] = len2 > 0.f ? r * (1.f / std::sqrt(len2)) : q;
    }
  }
}

int normalise_weights(SkinnedMesh& mesh) {
  int fixed = 0;
  for (glm::vec4& w : mesh.weights) {
    const float sum = w.x + w.y + w.z + w.w;
    if (!(sum > 1e-8f) || !std::isfinite(sum)) {
      w = glm::vec4(1.f, 0.f, 0.f, 0.f);
      ++fixed;
      continue;
    }
    if (std::fabs(sum - 1.f) > 1e-3f) ++fixed;
    w /= sum;
  }
  return fixed;
}

}  // namespace toonamp
