#pragma once
// Internal: arcs' stage in the goal shape. It moves whole columns along lines (goal_shape.h), so
// it adds to the columns; arcs::apply expands the same columns onto a span.

#include "../baked_motion.h"
#include "../goal_shape.h"
#include "toonamp/amplifiers/arcs.h"

namespace toonamp::arcs {

// Whether arcs bends the line at all (strength above 0). O(1).
bool bends(const ArcsSettings& settings);

// How tightly a line of action may bend on `grid` (at thickness 1) before the lattice's inside
// folds, px: fold_radius. What a recorded path's corners are rounded to when it has one tighter
// than that (round_corners), more generously, so the outline bends smoothly: bend_radius. O(1).
float fold_radius(const LatticeGrid& grid);
float bend_radius(const LatticeGrid& grid);

// Makes `motion`'s path rounded for arcs (its corners to bend_radius where it has one tighter than
// fold_radius over a column: round_corners) unless it already is, for this grid; the rounded
// curve is kept only where a corner was rounded (elsewhere the path is its own answer). Done when
// an object with arcs on is built, its motion set or arcs switched on, so a step finds it made.
// O(samples); allocates the curve (from the motion's memory) when it makes one.
void prepare_path(const LatticeGrid& grid, detail::BakedMotion& motion);

// arcs::apply's displacement, as column lines added to `g`. O(nx), no allocation (O(nx) more
// where the line must be kept from bending too tightly).
void add_columns(const ArcsSettings& settings, const LatticeGrid& grid, const Rigid2& frame, glm::vec2 tangent,
                 const CentrePath& path, detail::GoalColumns& g, float thickness = 1.f);

}  // namespace toonamp::arcs
