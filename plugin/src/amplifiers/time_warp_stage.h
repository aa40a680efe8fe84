#pragma once
// Internal: the time warp's per-node stage. time_warp::apply runs it over a span; the world runs
// the same stage inside its one pass over the nodes (goal_shape.cpp), after the column stages.

#include <algorithm>

#include <glm/vec2.hpp>

#include "toonamp/amplifiers/time_warp.h"

namespace toonamp::time_warp {

// The shift of a node at projection a on the tangent: b = clamp((hi − a)/(hi − lo)) (0 at the
// front, 1 at the back), moved by b·(B + b·C), the quadratic through the centre's shifts at
// b = 0, ½, 1.
struct NodeStage {
  glm::vec2 tangent{1.f, 0.f}, B{0.f}, C{0.f};
  float hi = 0.f, inv = 0.f;
  void operator()(float& x, float& y) const {
    float b = (hi - (x * tangent.x + y * tangent.y)) * inv;
    b = std::min(std::max(b, 0.f), 1.f);  // (max then min: one instruction each, the same bits as selects)
    x += b * (B.x + b * C.x);
    y += b * (B.y + b * C.y);
  }
};

// The stage for nodes whose projections on unit `tangent` span [lo, hi]; false when there is
// none (no lag, no extent, a path that is not finite). O(1): three path queries.
bool make_stage(const TimeWarpSettings& settings, glm::vec2 tangent, const CentrePath& path, float lo, float hi,
                NodeStage& out);

}  // namespace toonamp::time_warp
