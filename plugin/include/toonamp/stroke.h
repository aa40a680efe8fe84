#pragma once
// Strokes: the vector data an illustration is made of (docs/ARCHITECTURE.md, Strokes).

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>
#include <memory_resource>
#include <vector>

#include "toonamp/export.h"

namespace toonamp TOONAMP_VISIBLE {

// Straight (non-premultiplied) RGBA in [0,1], sRGB-encoded like the PNG it ends up in.
struct Color {
  float r = 0.f, g = 0.f, b = 0.f, a = 1.f;
  friend bool operator==(const Color&, const Color&) = default;
};

// One sample of a stroke: position in canvas pixels (y down) and full width (pressure).
struct StrokePoint {
  glm::vec2 position{0.f};
  float width = 4.f;
  friend bool operator==(const StrokePoint&, const StrokePoint&) = default;
};

// A polyline with per-point width, drawn with round joins and caps. (The points are a
// std::pmr::vector so a World can keep its copy in its own memory; a copy of a Stroke takes the
// default resource, like a std::vector.)
struct Stroke {
  std::pmr::vector<StrokePoint> points;
  Color color{};
  friend bool operator==(const Stroke&, const Stroke&) = default;
};

}  // namespace toonamp
