#pragma once
// Internal: the inversion guard, one policy in one place. No step leaves a NaN or an inverted
// lattice cell; three defences, each the next one's fallback:
//
// 1. The goal shape (guard_goal_shape). The rigid frame and squash & stretch cannot fold a cell;
//    bending amplifiers (arcs on a hairpin path, anticipation's pose drawn back on itself, the
//    time warp) can. Where they do, their bending is reduced toward the rest shape until no cell
//    of the goal is thinner than kMinTargetRatio of its rest area.
// 2. The dynamics (follow-through's integration, through scan_cells and cell_stiffness below, run
//    inside its solver pass). A cell that is thinner than SolverSettings::inversion_guard of its
//    rest area, now or kGuardLookAhead steps on at its nodes' velocities, stiffens its nodes
//    toward their goals and damps their motion relative to the targets. The dynamics report the
//    cells they leave at or below kMinCellAreaRatio.
// 3. The lattice (guard_lattice), for those cells: their free nodes are released toward their
//    targets, locally, for up to kReleaseRounds rounds; failing that the whole lattice takes the
//    goal shape, then the rest shape in the rigid frame, then the rest shape itself.
//
// The world calls 1 and 3 (world/step.cpp) and counts what they did in StepStats.

#include <cstddef>
#include <span>

#include "simd.h"
#include "toonamp/amplifiers/follow_through.h"
#include "toonamp/lattice.h"
#include "toonamp/motion.h"

namespace toonamp::detail {

// The goal shape never asks for a cell thinner than this fraction of its rest area.
inline constexpr float kMinTargetRatio = 0.05f;
// (The dynamics' floor, kMinCellAreaRatio, is follow-through's promise: toonamp/amplifiers/
// follow_through.h.)
static_assert(kMinCellAreaRatio < kMinTargetRatio);

// Rounds of releasing a thin cell's free nodes before the whole lattice takes its goal shape: the
// first part of the way (a squeeze, as when a jelly lands: no pop), the others to the targets (a
// goal that jumped). Twice the most a hard case needs (docs/PERFORMANCE.md, "The lattice guard
// repairs without popping"), so a snap is a real failure to repair, not a count running out.
inline constexpr int kReleaseRounds = 16;

// How far ahead the dynamics' guard looks, in internal steps: a soft region that stops against a
// rigid one (a rider on a cart that turns back, a jelly landing) closes a cell in two or three
// steps, faster than a guard on the present area alone can react.
inline constexpr float kGuardLookAhead = 3.f;

// --- 1 and 3: what the world calls -----------------------------------------------------------

// One object's lattice as the guards see it; every span holds grid.node_count() values.
struct GuardedLattice {
  const LatticeGrid& grid;
  const float* cell_valid;                // 1 where a node is a cell's top-left corner
  std::span<const float> rest_x, rest_y;  // the rest shape
  std::span<float> tx, ty;                // the goal shape (targets)
  std::span<float> x, y, vx, vy;          // the dynamics' state
};

// What a guard did.
enum class GuardAction {
  kNone,      // every cell was fine
  kBlended,   // the goal shape was bent back toward rest
  kRepaired,  // thin cells' free nodes moved toward their targets
  kSnapped,   // that was not enough: the whole lattice took its goal (or rest) shape
};

// Defence 1, on the targets: blends them toward the rest shape carried by `frame` (λ = ½, ¼, …
// 2⁻¹¹, then 0) until no cell is thinner than kMinTargetRatio. `folded` is the guard's memory
// of the last step (whether it blended): a goal that did not fold seldom folds now, so it counts
// first; one that did goes straight to the estimate. Returns kNone or kBlended. O(nodes) per
// blend tried; usually one count.
inline GuardAction guard_goal_shape(const GuardedLattice& lattice, const Rigid2& frame, bool& folded);

// Defence 3, on the state, after the dynamics reported thin cells: releases the free nodes of
// cells at or below kMinCellAreaRatio toward their targets (`fixed`: per node, 0 where the node is
// free, non-zero where the dynamics place it), then the fallbacks above. `scratch` holds ≥ 2·nodes
// floats. Returns kNone, kRepaired or kSnapped. O(nodes) per round.
GuardAction guard_lattice(const GuardedLattice& lattice, const Rigid2& frame, const float* fixed,
                          std::span<float> scratch);

// --- 2: the dynamics' per-cell rule (inlined into follow-through's solver pass) ----------------

// What a cell of area `ar` asks of its nodes: 1 − ar/thin in [0, 1] below `thin` (a NaN area:
// nothing, −∞: all), else 0.
inline __attribute__((always_inline)) float cell_stiffness(float ar, float thin) {
  const float q = ar / thin;
  const float t = q < 0.f ? 0.f : (q > 1.f ? 1.f : q);
  return ar < thin ? 1.f - t : 0.f;
}

// The cells [lo, hi) of positions (x, y) moving at (vx, vy): into out[i] each one's stiffness
// (kStiffness) or area as the guard sees it, the smaller of its area now and `ahead` seconds on at
// these velocities; added to *t how many of those are at or below `thin`, to *hd how many areas now
// are at or below `hard` (NaN counts). A cell is the quad of nodes i, i + 1, i + nx, i + nx + 1;
// where valid[i] is 0 (the last column) it is no cell and counts as rest_area. (The area is stored
// even where nothing needs it: without the store, GCC turns the select on `valid` into a branch
// and the loop stays scalar.)
template <bool kStiffness>
inline __attribute__((always_inline)) void scan_cells(const float* __restrict x, const float* __restrict y,
                                                      const float* __restrict vx, const float* __restrict vy,
                                                      float ahead, const float* __restrict valid,
                                                      float* __restrict out, std::size_t nx, std::size_t lo,
                                                      std::size_t hi, float rest_area, float thin, float hard,
                                                      int* t, int* hd) {
  int below_thin = 0, below_hard = 0;
  const float ahead2 = ahead * ahead;
  TOONAMP_IVDEP for (std::size_t i = lo; i < hi; ++i) {
    // The diagonals of the positions (d) and of the velocities (e): the area `ahead` on is
    // ½(d1 + a·e1) × (d2 + a·e2), a quadratic in a.
    const float d1x = x[i + nx + 1] - x[i], d1y = y[i + nx + 1] - y[i];
    const float d2x = x[i + nx] - x[i + 1], d2y = y[i + nx] - y[i + 1];
    const float e1x = vx[i + nx + 1] - vx[i], e1y = vy[i + nx + 1] - vy[i];
    const float e2x = vx[i + nx] - vx[i + 1], e2y = vy[i + nx] - vy[i + 1];
    const float ar = 0.5f * (d1x * d2y - d1y * d2x);
    const float soon = ar + 0.5f * (ahead * ((d1x * e2y - d1y * e2x) + (e1x * d2y - e1y * d2x)) +
                                    ahead2 * (e1x * e2y - e1y * e2x));
    const float now = valid[i] > 0.f ? ar : rest_area, later = valid[i] > 0.f ? soon : rest_area;
    const float v = later < now ? later : now;
    out[i] = kStiffness ? cell_stiffness(v, thin) : v;
    below_thin += v > thin ? 0 : 1;
    below_hard += now > hard ? 0 : 1;
  }
  *t += below_thin;
  *hd += below_hard;
}

// --- the kernels the guards (and the outputs) run --------------------------------------------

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
// (fixed 0), toward their targets (tx, ty):
// - kPartOfTheWay: each such cell asks for the first sixteenth of the way that takes it to `want`
//   (all of it if none does); a node moves by the most its cells ask and loses that fraction of
//   its velocity. Independent of the order of the cells.
// - kToTargets: cell by cell in order, the free nodes go to their targets, at rest.
// `valid` as for count_thin_cells; `scratch`: 2·nx·ny floats. Returns how many cells were thin
// (before the repair; 0: nothing was done). O(nodes).
enum class Release { kPartOfTheWay, kToTargets };
int release_thin_cells(const LatticeGrid& g, Release how, float limit, float want, const float* valid,
                       const float* fixed, const float* tx, const float* ty, float* x, float* y, float* vx,
                       float* vy, float* scratch);

// --- guard_goal_shape's common case, inline: a goal that did not fold and does not now ----------

// The rest of guard_goal_shape (inversion_guard.cpp).
GuardAction unfold_goal_shape(const GuardedLattice& lattice, const Rigid2& frame, bool& folded);

inline GuardAction guard_goal_shape(const GuardedLattice& lattice, const Rigid2& frame, bool& folded) {
  if (!folded && count_thin_cells(lattice.grid, lattice.tx.data(), lattice.ty.data(), lattice.cell_valid,
                                  kMinTargetRatio) == 0)
    return GuardAction::kNone;
  return unfold_goal_shape(lattice, frame, folded);
}

}  // namespace toonamp::detail
