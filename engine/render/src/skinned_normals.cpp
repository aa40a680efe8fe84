#include <cmath>

#include <glm/geometric.hpp>

#include "toonamp/render/skinned.h"

namespace toonamp::render {

std::vector<glm::vec3> smooth_normals(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices) {
  std::vector<glm::vec3> n(positions.size(), glm::vec3(0.f));
  for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
    const std::uint32_t a = indices[t], b = indices[t + 1], c = indices[t + 2];
    if (a >= n.size() || b >= n.size() || c >= n.size()) continue;
    // The cross product's length is twice the area: area weighting for free.
    const glm::vec3 f = glm::cross(positions[b] - positions[a], positions[c] - positions[a]);
    if (!std::isfinite(f.x) || !std::isfinite(f.y) || !std::isfinite(f.z)) continue;
    n[a] += f;
    n[b] += f;
    n[c] += f;
  }
  for (glm::vec3& v : n) {
    const float l = glm::length(v);
    v = l > 1e-20f ? v / l : glm::vec3(0.f, 1.f, 0.f);
  }
  return n;
}

}  // namespace toonamp::render
