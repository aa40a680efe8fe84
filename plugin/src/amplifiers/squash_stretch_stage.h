#pragma once
// Internal: squash & stretch's per-node stage. squash_stretch::apply runs it over a span; the
// world runs the same stage inside its one pass over the nodes (goal_shape.cpp).

#include <glm/vec2.hpp>

#include "toonamp/amplifiers/squash_stretch.h"

namespace toonamp::squash_stretch {

// A point moved by the area-keeping matrix [[m00, m01], [m01, m11]] about `centre`.
struct NodeStage {
  glm::vec2 centre{0.f};
  float m00 = 1.f, m01 = 0.f, m11 = 1.f;
  void operator()(float& x, float& y) const {
    const float dx = x - centre.x, dy = y - centre.y;
    x = centre.x + m00 * dx + m01 * dy;
    y = centre.y + m01 * dx + m11 * dy;
  }
};

// The stage scaling by s = 1 + v (v clamped into [−0.5, 0.5]) along unit `tangent` and 1/s
// across, about `centre`; false when it is the identity (v = 0) or the tangent is not unit
// length. O(1).
bool make_stage(float v, glm::vec2 centre, glm::vec2 tangent, NodeStage& out);

}  // namespace toonamp::squash_stretch
