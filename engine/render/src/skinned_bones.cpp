#include "toonamp/render/skinned_bones.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "toonamp/skeleton/pose.h"

namespace toonamp::render {

std::size_t bone_strokes(const Skeleton& skeleton, std::span<const glm::mat4> world, const Camera& camera,
                         const BoneStyle& style, std::vector<Stroke>& out, std::size_t first) {
  const int n = std::min<int>(skeleton.size(), static_cast<int>(world.size()));
  // The motion root and the joints above it (a fixed reference root): parents come first, so
  // walking up from the motion root finds them (no per-call table: nothing allocated).
  auto above = [&](int j) {
    if (style.motion_root < 0 || style.motion_root >= n) return false;
    for (int k = style.motion_root; k >= 0; k = skeleton.joints[k].parent)
      if (k == j) return true;
    return false;
  };
  std::size_t next = first;
  for (int j = 0; j < n; ++j) {
    const Joint& joint = skeleton.joints[j];
    if (joint.parent < 0 || joint.parent >= n) continue;
    if (joint.end_site && !style.end_sites) continue;
    if (above(j)) continue;
    const glm::vec3 a = camera.project(position_of(world[joint.parent]));
    const glm::vec3 b = camera.project(position_of(world[j]));
    const glm::vec2 pa(a), pb(b);
    const float length = glm::length(pb - pa);
    if (!(length > 0.5f) || !std::isfinite(length)) continue;
    const float wide = std::clamp(length * style.width, style.min_width, style.max_width);
    if (next == out.size()) out.emplace_back();
    Stroke& s = out[next++];
    s.color = style.color;
    // Parent end, the swell at a fifth of the way, the thin child end.
    s.points.resize(3);
    s.points[0] = {pa, wide * 0.7f};
    s.points[1] = {pa + (pb - pa) * 0.2f, wide};
    s.points[2] = {pb, std::max(wide * style.tip, 1.f)};
  }
  return next;
}

void bone_strokes(const Skeleton& skeleton, std::span<const glm::mat4> world, const Camera& camera,
                  const BoneStyle& style, std::vector<Stroke>& out) {
  (void)bone_strokes(skeleton, world, camera, style, out, out.size());
}

void ground_line(const Camera& camera, glm::vec3 ground, float frame_width, float width, Color color, Stroke& into) {
  const glm::vec3 p = camera.project(ground);
  into.color = color;
  into.points.resize(2);
  into.points[0] = {{0.f, p.y}, width};
  into.points[1] = {{frame_width, p.y}, width};
}

Stroke ground_line(const Camera& camera, glm::vec3 ground, float frame_width, float width, Color color) {
  Stroke s;
  ground_line(camera, ground, frame_width, width, color, s);
  return s;
}

}  // namespace toonamp::render
