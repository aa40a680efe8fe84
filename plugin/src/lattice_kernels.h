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

// The lattice guard's repair of the cells whose area is not above `limit`, by their free nodes
// (kind 0), toward their targets (tx, ty):
// - kPartOfTheWay: each such cell asks for the first sixteenth of the way that takes it to `want`
//   (all of it if none does); a node moves by the most its cells ask and loses that fraction of
//   its velocity. Independent of the order of the cells.
// - kToTargets: cell by cell in order, the free nodes go to their targets, at rest.
// `valid` as for count_thin_cells; `scratch`: 2·nx·ny floats. Returns how many cells were thin
// (before the repair; 0: nothing was done). O(nodes).
enum class Release { kPartOfTheWay, kToTargets };
int release_thin_cells(const LatticeGrid& g, Release how, float limit, float want, const float* valid,
                        const float* kind, const float* tx, const float* ty, float* x, float* y, float* vx,
                        float* vy, float* scratch);

}  // namespace toonamp::detail
