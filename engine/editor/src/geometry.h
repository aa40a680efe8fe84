#pragma once
// Small plane geometry the tools need: hit tests, distances, brush outlines. Canvas pixels.

#include <optional>
#include <span>
#include <vector>

#include <glm/vec2.hpp>

#include "toonamp/stroke.h"

namespace toonamp::editor {

struct Box {
  glm::vec2 min{0.f}, max{0.f};
  bool empty = true;
  void add(glm::vec2 p);
  bool contains(glm::vec2 p, float margin = 0.f) const;
  glm::vec2 centre() const { return (min + max) * 0.5f; }
};

// Even-odd rule, like toonamp::paint_roles. O(points).
bool inside_polygon(std::span<const glm::vec2> polygon, glm::vec2 p);
// Fraction of the stroke's points inside the polygon (0 for an empty stroke). O(points²).
float fraction_inside(std::span<const glm::vec2> polygon, const Stroke& stroke);
// Distance from p to segment ab. O(1).
float distance_to_segment(glm::vec2 p, glm::vec2 a, glm::vec2 b);
// Whether any part of the stroke comes within `radius` of the polyline. O(points · points).
bool touches(std::span<const glm::vec2> polyline, const Stroke& stroke, float radius);
// The outline of a brush of `radius` dragged along `polyline` (round caps), as one polygon.
std::vector<glm::vec2> brush_outline(std::span<const glm::vec2> polyline, float radius);
// Arc-length parameter u ∈ [0,1] of the point of `path` nearest p, if within `tolerance`.
std::optional<float> nearest_path_parameter(std::span<const glm::vec2> path, glm::vec2 p,
                                            float tolerance);

}  // namespace toonamp::editor
