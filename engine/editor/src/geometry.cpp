#include "geometry.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

namespace toonamp::editor {

void Box::add(glm::vec2 p) {
  if (empty) {
    min = max = p;
    empty = false;
    return;
  }
  min = glm::min(min, p);
  max = glm::max(max, p);
}

bool Box::contains(glm::vec2 p, float margin) const {
  return !empty && p.x >= min.x - margin && p.x <= max.x + margin && p.y >= min.y - margin &&
         p.y <= max.y + margin;
}

bool inside_polygon(std::span<const glm::vec2> polygon, glm::vec2 p) {
  bool in = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const glm::vec2 a = polygon[i], b = polygon[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) in = !in;
  }
  return in;
}

float fraction_inside(std::span<const glm::vec2> polygon, const Stroke& stroke) {
  if (stroke.points.empty() || polygon.size() < 3) return 0.f;
  std::size_t n = 0;
  for (const StrokePoint& p : stroke.points) n += inside_polygon(polygon, p.position) ? 1 : 0;
  return static_cast<float>(n) / static_cast<float>(stroke.points.size());
}

float distance_to_segment(glm::vec2 p, glm::vec2 a, glm::vec2 b) {
  const glm::vec2 ab = b - a;
  const float len2 = glm::dot(ab, ab);
  const float t = len2 > 0.f ? std::clamp(glm::dot(p - a, ab) / len2, 0.f, 1.f) : 0.f;
  return glm::length(p - (a + t * ab));
}

namespace {

float cross(glm::vec2 a, glm::vec2 b) { return a.x * b.y - a.y * b.x; }

bool segments_cross(glm::vec2 a, glm::vec2 b, glm::vec2 c, glm::vec2 d) {
  const float d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const float d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  return ((d1 > 0.f) != (d2 > 0.f)) && ((d3 > 0.f) != (d4 > 0.f)) && d1 != 0.f && d2 != 0.f &&
         d3 != 0.f && d4 != 0.f;
}

float segment_distance(glm::vec2 a, glm::vec2 b, glm::vec2 c, glm::vec2 d) {
  if (segments_cross(a, b, c, d)) return 0.f;
  return std::min({distance_to_segment(a, c, d), distance_to_segment(b, c, d),
                   distance_to_segment(c, a, b), distance_to_segment(d, a, b)});
}

}  // namespace

bool touches(std::span<const glm::vec2> polyline, const Stroke& stroke, float radius) {
  if (polyline.empty() || stroke.points.empty()) return false;
  const std::size_t n = polyline.size(), m = stroke.points.size();
  for (std::size_t i = 0; i < std::max<std::size_t>(n - 1, 1); ++i) {
    const glm::vec2 a = polyline[i], b = polyline[std::min(i + 1, n - 1)];
    for (std::size_t k = 0; k < std::max<std::size_t>(m - 1, 1); ++k) {
      const StrokePoint& c = stroke.points[k];
      const StrokePoint& d = stroke.points[std::min(k + 1, m - 1)];
      // The stroke's own half width counts: touching its ink is enough.
      const float reach = radius + 0.5f * std::max(c.width, d.width);
      if (segment_distance(a, b, c.position, d.position) <= reach) return true;
    }
  }
  return false;
}

std::vector<glm::vec2> brush_outline(std::span<const glm::vec2> polyline, float radius) {
  std::vector<glm::vec2> pts;
  for (const glm::vec2 p : polyline)
    if (pts.empty() || glm::length(p - pts.back()) > 0.25f) pts.push_back(p);
  std::vector<glm::vec2> out;
  constexpr int kCap = 8;
  constexpr float kPi = std::numbers::pi_v<float>;
  if (pts.size() < 2) {
    const glm::vec2 c = pts.empty() ? glm::vec2(0.f) : pts.front();
    if (pts.empty()) return out;
    for (int k = 0; k < 2 * kCap; ++k) {
      const float a = 2.f * kPi * static_cast<float>(k) / (2.f * kCap);
      out.push_back(c + radius * glm::vec2(std::cos(a), std::sin(a)));
    }
    return out;
  }
  const std::size_t n = pts.size();
  auto normal_at = [&](std::size_t i) {
    const glm::vec2 d = pts[std::min(i + 1, n - 1)] - pts[i == 0 ? 0 : i - 1];
    const float l = glm::length(d);
    return l > 0.f ? glm::vec2(-d.y, d.x) / l : glm::vec2(0.f, 1.f);
  };
  std::vector<glm::vec2> right;
  for (std::size_t i = 0; i < n; ++i) {
    const glm::vec2 nm = normal_at(i);
    out.push_back(pts[i] + radius * nm);
    right.push_back(pts[i] - radius * nm);
  }
  // Round cap at the end: from the left side round to the right side.
  {
    const glm::vec2 nm = normal_at(n - 1);
    const float a0 = std::atan2(nm.y, nm.x);
    for (int k = 1; k < kCap; ++k) {
      const float a = a0 - kPi * static_cast<float>(k) / kCap;
      out.push_back(pts[n - 1] + radius * glm::vec2(std::cos(a), std::sin(a)));
    }
  }
  for (std::size_t i = n; i-- > 0;) out.push_back(right[i]);
  {
    const glm::vec2 nm = -normal_at(0);
    const float a0 = std::atan2(nm.y, nm.x);
    for (int k = 1; k < kCap; ++k) {
      const float a = a0 - kPi * static_cast<float>(k) / kCap;
      out.push_back(pts[0] + radius * glm::vec2(std::cos(a), std::sin(a)));
    }
  }
  return out;
}

std::optional<float> nearest_path_parameter(std::span<const glm::vec2> path, glm::vec2 p,
                                            float tolerance) {
  if (path.size() < 2) return std::nullopt;
  float total = 0.f, best = tolerance, best_s = -1.f;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const glm::vec2 a = path[i], b = path[i + 1];
    const float len = glm::length(b - a);
    const float d = distance_to_segment(p, a, b);
    if (d <= best) {
      best = d;
      const float t = len > 0.f ? std::clamp(glm::dot(p - a, b - a) / (len * len), 0.f, 1.f) : 0.f;
      best_s = total + t * len;
    }
    total += len;
  }
  if (best_s < 0.f || total <= 0.f) return std::nullopt;
  return best_s / total;
}

}  // namespace toonamp::editor
