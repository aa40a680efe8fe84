#include "toonamp/render/camera.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace toonamp::render {

glm::vec3 Camera::project(glm::vec3 world) const {
  const glm::vec4 p = world_to_pixels * glm::vec4(world, 1.f);
  const float w = std::fabs(p.w) > 1e-12f ? p.w : 1e-12f;
  return glm::vec3(p) / w;
}

float Camera::pixels_per_unit(glm::vec3 world) const {
  // A unit step across the view direction.
  const glm::vec3 helper = std::fabs(forward.y) < 0.9f ? glm::vec3(0.f, 1.f, 0.f) : glm::vec3(1.f, 0.f, 0.f);
  const glm::vec3 across = glm::normalize(glm::cross(forward, helper));
  const glm::vec3 a = project(world), b = project(world + across);
  return glm::length(glm::vec2(b - a));
}

void Bounds::add(glm::vec3 p) {
  if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))) return;
  min = glm::min(min, p);
  max = glm::max(max, p);
}

namespace {

glm::vec3 unit_or(glm::vec3 v, glm::vec3 fallback) {
  const float l = glm::length(v);
  return l > 1e-6f && std::isfinite(l) ? v / l : fallback;
}

}  // namespace

Camera side_view(const Bounds& bounds, std::uint32_t width, std::uint32_t height, const SideViewSettings& settings) {
  const glm::vec3 up = unit_or(settings.up, {0.f, 1.f, 0.f});
  // Travel: horizontal, from the settings or the bounds' longer horizontal side.
  glm::vec3 travel = settings.travel - up * glm::dot(settings.travel, up);
  if (glm::length(travel) < 1e-6f) {
    const glm::vec3 size = bounds.size();
    glm::vec3 a = std::fabs(up.x) > 0.9f ? glm::vec3(0.f, 1.f, 0.f) : glm::vec3(1.f, 0.f, 0.f);
    a = glm::normalize(a - up * glm::dot(a, up));
    glm::vec3 b = glm::cross(up, a);
    if (b.x + b.y + b.z < 0.f) b = -b;  // a positive world axis (+Z for Y up)
    travel = std::fabs(glm::dot(size, b)) > std::fabs(glm::dot(size, a)) * 1.2f ? b : a;
  }
  const glm::vec3 right = unit_or(travel - up * glm::dot(travel, up), {1.f, 0.f, 0.f});
  // Looking across the travel: right-handed (right, up, towards the viewer).
  const float e = glm::radians(settings.elevation);
  const glm::vec3 level_forward = glm::cross(up, right);
  const glm::vec3 forward = std::cos(e) * level_forward - std::sin(e) * up;
  const glm::vec3 screen_up = std::cos(e) * up + std::sin(e) * level_forward;

  // The box in view coordinates (X right, Y up, Z along forward).
  glm::vec3 lo(1e30f), hi(-1e30f);
  const glm::vec3 bmin = bounds.empty() ? glm::vec3(-0.5f) : bounds.min;
  const glm::vec3 bmax = bounds.empty() ? glm::vec3(0.5f) : bounds.max;
  for (int k = 0; k < 8; ++k) {
    const glm::vec3 c{(k & 1) ? bmax.x : bmin.x, (k & 2) ? bmax.y : bmin.y, (k & 4) ? bmax.z : bmin.z};
    const glm::vec3 v{glm::dot(c, right), glm::dot(c, screen_up), glm::dot(c, forward)};
    lo = glm::min(lo, v);
    hi = glm::max(hi, v);
  }
  const float W = float(std::max(width, 1u)), H = float(std::max(height, 1u));
  const float margin = std::clamp(settings.margin, 0.f, 0.45f);
  const float ground_room = std::clamp(settings.ground_room, 0.f, 0.8f);
  const float ext_x = std::max(hi.x - lo.x, 1e-3f), ext_y = std::max(hi.y - lo.y, 1e-3f);
  float s = std::min(W * (1.f - 2.f * margin) / ext_x, H * (1.f - margin - ground_room) / ext_y);
  if (!std::isfinite(s) || s <= 0.f) s = 1.f;
  const float mid_x = (lo.x + hi.x) * 0.5f;
  // Ground at H * (1 - ground_room); the picture's top then has at least `margin` free.
  const float ground_px = H * (1.f - ground_room);
  // Depth: the box's Z range, widened so moving parts stay inside, mapped to [0, 1].
  const float ext_z = std::max(hi.z - lo.z, 1e-3f);
  const float z0 = lo.z - ext_z, z_scale = 1.f / (3.f * ext_z);

  // Rows of the affine map (pixels x, pixels y, depth), then as a column-major mat4.
  const glm::vec4 row_x(right * s, W * 0.5f - s * mid_x);
  const glm::vec4 row_y(-screen_up * s, ground_px + s * lo.y);
  const glm::vec4 row_z(forward * z_scale, -z0 * z_scale);
  glm::mat4 m(0.f);
  for (int c = 0; c < 4; ++c) {
    m[c][0] = row_x[c];
    m[c][1] = row_y[c];
    m[c][2] = row_z[c];
  }
  m[3][3] = 1.f;
  Camera camera;
  camera.world_to_pixels = m;
  camera.forward = forward;
  // Light from the viewer's upper left, a little in front.
  camera.light = glm::normalize(-forward * 0.6f + screen_up * 0.8f - right * 0.45f);
  return camera;
}

}  // namespace toonamp::render
