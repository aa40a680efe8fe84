#pragma once
// Internal: secondary motion's per-node stage, the lock. secondary_motion::apply runs it over a
// span; the world runs the same stage inside its one pass over the nodes (goal_shape.cpp), last.

#include <glm/vec2.hpp>

#include "../numeric.h"
#include "toonamp/amplifiers/secondary_motion.h"

namespace toonamp::secondary_motion {

// A point carried by the parent node's frame (rotation c, s, then translation t).
struct NodeStage {
  float c = 1.f, s = 0.f;
  glm::vec2 t{0.f};
  void operator()(float& x, float& y) const {
    const float u = x, v = y;
    x = c * u - s * v + t.x;
    y = s * u + c * v + t.y;
  }
};

// The stage for the lock `lock` (node_frame() of the parent's node). O(1).
inline NodeStage make_stage(const Rigid2& lock) {
  const detail::Transform turn(lock);
  return {turn.c, turn.s, turn.t};
}

}  // namespace toonamp::secondary_motion
