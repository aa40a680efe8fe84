#pragma once
// Internal: arcs' stage in the goal shape. It moves whole columns along lines (goal_shape.h), so
// it adds to the columns; arcs::apply expands the same columns onto a span.

#include "../goal_shape.h"
#include "toonamp/amplifiers/arcs.h"

namespace toonamp::arcs {

// arcs::apply's displacement, as column lines added to `g`. O(nx), no allocation.
void add_columns(const ArcsSettings& settings, const LatticeGrid& grid, const Rigid2& frame, glm::vec2 tangent,
                 const CentrePath& path, detail::GoalColumns& g);

}  // namespace toonamp::arcs
