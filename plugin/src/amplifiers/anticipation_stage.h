#pragma once
// Internal: anticipation's stage in the goal shape. Its pose moves whole columns along lines
// (goal_shape.h), so it adds to the columns; anticipation::shape expands the same columns onto a
// span.

#include "../goal_shape.h"
#include "toonamp/amplifiers/anticipation.h"

namespace toonamp::anticipation {

// anticipation::shape's displacement, as column lines added to `g`. O(nx), no allocation.
void add_columns(const AnticipationSettings& settings, const AnticipationContext& ctx, const LatticeGrid& grid,
                 const Rigid2& frame, float pull, detail::GoalColumns& g);

}  // namespace toonamp::anticipation
