#pragma once
// Helpers the runtime tests share: small scenes and measurements on lattices.

#include <cmath>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "toonamp/toonamp.h"

namespace toonamp::test {

inline constexpr float kPi = 3.14159265358979f;

// A filled square of side `size` centred at `c`: an outline plus horizontal hatching, so every
// cell inside is solid.
inline std::vector<Stroke> square(glm::vec2 c, float size, int hatch = 6) {
  std::vector<Stroke> s;
  const float h = size * 0.5f;
  Stroke outline;
  for (glm::vec2 p : {glm::vec2(-h, -h), glm::vec2(h, -h), glm::vec2(h, h), glm::vec2(-h, h), glm::vec2(-h, -h)})
    outline.points.push_back({c + p, 2.f});
  s.push_back(outline);
  for (int k = 1; k < hatch; ++k) {
    const float y = -h + size * float(k) / float(hatch);
    Stroke line;
    for (int i = 0; i <= 8; ++i) line.points.push_back({c + glm::vec2(-h + size * float(i) / 8.f, y), 2.f});
    s.push_back(line);
  }
  return s;
}

// A translation recorded at even times through `points` over `period` seconds.
inline Motion translation(const std::vector<glm::vec2>& points, float period) {
  Motion m;
  m.kind = MotionKind::kTranslation;
  for (std::size_t i = 0; i < points.size(); ++i)
    m.translation.push_back({period * float(i) / float(points.size() - 1), points[i]});
  return m;
}

// A straight translation from a to b and back (closed loop), `samples` per leg.
inline Motion back_and_forth(glm::vec2 a, glm::vec2 b, float period, int samples = 16) {
  std::vector<glm::vec2> p;
  for (int i = 0; i <= samples; ++i) p.push_back(a + (b - a) * (float(i) / float(samples)));
  for (int i = samples - 1; i >= 0; --i) p.push_back(a + (b - a) * (float(i) / float(samples)));
  return translation(p, period);
}

// A rotation recorded at even times through `angles` about `pivot`.
inline Motion rotation(const std::vector<float>& angles, glm::vec2 pivot, float period) {
  Motion m;
  m.kind = MotionKind::kRotation;
  m.pivot = pivot;
  for (std::size_t i = 0; i < angles.size(); ++i) m.rotation.push_back({period * float(i) / float(angles.size() - 1), angles[i]});
  return m;
}

inline glm::vec2 node(const LatticeView& v, int i, int j) {
  const std::size_t k = std::size_t(v.grid.index(i, j));
  return {v.x[k], v.y[k]};
}

inline glm::vec2 centroid(const LatticeView& v) {
  glm::vec2 c{0.f};
  for (std::size_t i = 0; i < v.x.size(); ++i) c += glm::vec2(v.x[i], v.y[i]);
  return c / float(v.x.size());
}

inline float area(const LatticeView& v) { return lattice_area(v.grid, v.x, v.y); }
inline float rest_area(const LatticeView& v) { return lattice_area(v.grid, v.rest_x, v.rest_y); }
inline float min_ratio(const LatticeView& v) { return min_cell_area_ratio(v.grid, v.x, v.y); }

// Angle (radians, in [0, π)) of the major principal axis of the node cloud.
inline float principal_axis(const LatticeView& v) {
  const glm::vec2 c = centroid(v);
  double xx = 0, xy = 0, yy = 0;
  for (std::size_t i = 0; i < v.x.size(); ++i) {
    const double dx = v.x[i] - c.x, dy = v.y[i] - c.y;
    xx += dx * dx, xy += dx * dy, yy += dy * dy;
  }
  double a = 0.5 * std::atan2(2.0 * xy, xx - yy);
  if (a < 0) a += kPi;
  return float(a);
}

// Smallest difference between two axis angles (mod π).
inline float axis_difference(float a, float b) {
  float d = std::fmod(std::fabs(a - b), kPi);
  return std::min(d, kPi - d);
}

inline bool all_finite(const LatticeView& v) {
  for (std::size_t i = 0; i < v.x.size(); ++i)
    if (!std::isfinite(v.x[i]) || !std::isfinite(v.y[i])) return false;
  return true;
}

}  // namespace toonamp::test
