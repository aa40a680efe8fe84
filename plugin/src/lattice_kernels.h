#pragma once
// Internal: flat-loop lattice checks the step runs every internal step.

#include "toonamp/lattice.h"

namespace toonamp::detail {

// Number of cells whose signed area is not above min_ratio · rest area (NaN counts).
// `valid` is 1 for a node that is a cell's top-left corner, 0 otherwise (nx·ny floats). O(nodes).
int count_thin_cells(const LatticeGrid& g, const float* x, const float* y, const float* valid,
                     float min_ratio);

// The goal-shape guard's estimate: for targets t and the rest shape b carried by a rotation
// (c, s), the first k < kBlendsEstimated for which every valid cell of b + λ·(t − b), λ = 2^−k
// (t itself, then its halvings), has an area above min_ratio · rest area, or kBlendsEstimated. A
// cell's area is quadratic in λ, so one pass answers for every λ. Its rounding is not the blended
// lattice's: `sure` says the smallest margin at that λ is over 1 % of the rest area, which
// rounding cannot undo; otherwise callers count. O(nodes).
inline constexpr int kBlendsEstimated = 5;
int first_unfolded_blend(const LatticeGrid& g, float c, float s, const float* x, const float* y, const float* valid,
                         float min_ratio, bool& sure);

// The lattice guard's local repair: the free nodes (kind 0) of each cell whose area is not above
// `limit` move toward their targets (tx, ty) by the first sixteenth that takes the cell to `want`
// (all the way if none does; a node of several such cells by the most of theirs), and lose that
// fraction of their velocity. Independent of the order of the cells. `scratch`: nx·ny floats.
// O(nodes).
void release_thin_cells(const LatticeGrid& g, float limit, float want, const float* kind, const float* tx,
                        const float* ty, float* x, float* y, float* vx, float* vy, float* scratch);

}  // namespace toonamp::detail
