#include "toonamp/render/skinned_bones.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "toonamp/skeleton/pose.h"

namespace toonamp::render {

void bone_strokes(const Skeleton& skeleton, std::span<const glm::mat4> world, const Camera& camera,
                  const BoneStyle& style, std::vector<Stroke>& out) {
  const int n = std::min<int>(skeleton.size(), static_cast<int>(world.size()));
  std::vector<bool> above(static_cast<std::size_t>(n), false);
  if (style.motion_root >= 0 && style.motion_root < n)
    for (int j = style.motion_root; j >= 0; j = skeleton.joints[j].parent) above[j] = true;
  for (int j = 0; j < n; ++j) {
    if (above[j]) continue;
    const Joint& joint = skeleton.joints[j];
    if (joint.parent < 0 || joint.parent >= n) continue;
    if (joint.end_site && !style.end_sites) continue;
    const glm::vec3 a = camera.project(position_of(world[joint.parent]));
    const glm::vec3 b = camera.project(position_of(world[j]));
    const glm::vec2 pa(a), pb(b);
    const float length = glm::length(pb - pa);
    if (!(length > 0.5f) || !std::isfinite(length)) continue;
    const float wide = std::clamp(length * style.width, style.min_width, style.max_width);
    Stroke s;
    s.color = style.color;
    // Parent end, the swell at a fifth of the way, the thin child end.
    s.points = {{pa, wide * 0.7f}, {pa + (pb - pa) * 0.2f, wide}, {pb, std::max(wide * style.tip, 1.f)}};
    out.push_back(std::move(s));
  }
}

Stroke ground_line(const Camera& camera, glm::vec3 ground, float frame_width, float width, Color color) {
  const glm::vec3 p = camera.project(ground);
  Stroke s;
  s.color = color;
  s.points = {{{0.f, p.y}, width}, {{frame_width, p.y}, width}};
  return s;
}

}  // namespace toonamp::render
