#pragma once
// Internal: the goal shape in one pass (docs/ARCHITECTURE.md, The per-frame flow).
//
// The rigid frame, anticipation's pose and arcs each move a lattice column along a straight line:
// node (c, r) = p_c + (r − row)·q_c, with row the line of action. So those stages only add to
// per-column lines (GoalColumns, O(nx) each), and one per-node pass (fill_goal) expands the
// columns and applies the stages that act per node — the time warp, squash & stretch and the
// secondary-motion lock — in that order. The amplifiers' own span functions (arcs::apply,
// anticipation::shape, ...) are the same code run on their own.

#include <algorithm>
#include <span>

#include <glm/vec2.hpp>

#include "toonamp/amplifiers/anticipation.h"
#include "toonamp/amplifiers/arcs.h"
#include "toonamp/amplifiers/time_warp.h"
#include "toonamp/lattice.h"
#include "toonamp/motion.h"
#include "toonamp/path.h"

namespace toonamp::detail {

// fill_goal computes blocks of kGoalBlock nodes that may run into the next rows: it repeats the
// first columns after column nx − 1 for them.
inline constexpr int kGoalBlock = 16;
inline constexpr int kGoalColumnsCapacity = kMaxLatticeSide + kGoalBlock;

struct GoalColumns {
  int nx = 0;
  float px[kGoalColumnsCapacity], py[kGoalColumnsCapacity];  // the line-of-action node of column c
  float qx[kGoalColumnsCapacity], qy[kGoalColumnsCapacity];  // one row further down
  void clear(int columns);
};

// The rest shape carried by `frame`.
void rigid_columns(const LatticeGrid& grid, const Rigid2& frame, GoalColumns& g);
// Adds the columns' lines to every node: t(c, r) += p_c + (r − row)·q_c.
void add_columns_to(const LatticeGrid& grid, const GoalColumns& g, std::span<float> tx, std::span<float> ty);

}  // namespace toonamp::detail

namespace toonamp::arcs {
// arcs::apply's displacement, as column lines added to `g`.
void add_columns(const ArcsSettings& settings, const LatticeGrid& grid, const Rigid2& frame, glm::vec2 tangent,
                 const CentrePath& path, detail::GoalColumns& g);
}  // namespace toonamp::arcs

namespace toonamp::anticipation {
// anticipation::shape's displacement, as column lines added to `g`.
void add_columns(const AnticipationSettings& settings, const AnticipationContext& ctx, const LatticeGrid& grid,
                 const Rigid2& frame, float pull, detail::GoalColumns& g);
}  // namespace toonamp::anticipation

namespace toonamp::time_warp {
// The shift of a node at projection a on the tangent: b = clamp((hi − a)/(hi − lo)), moved by
// b·(B + b·C).
struct Warp {
  glm::vec2 tangent{1.f, 0.f}, B{0.f}, C{0.f};
  float hi = 0.f, inv = 0.f;
};
// The warp for targets whose projections on `tangent` span [lo, hi]; false when there is none.
bool prepare(const TimeWarpSettings& settings, glm::vec2 tangent, const CentrePath& path, float lo, float hi,
             Warp& out);
inline void warp(const Warp& w, float& x, float& y) {
  float b = (w.hi - (x * w.tangent.x + y * w.tangent.y)) * w.inv;  // 0 at the front, 1 at the back
  b = std::min(std::max(b, 0.f), 1.f);  // (max then min: one instruction each, the same bits as selects)
  x += b * (w.B.x + b * w.C.x);
  y += b * (w.B.y + b * w.C.y);
}
}  // namespace toonamp::time_warp

namespace toonamp::squash_stretch {
// The area-keeping matrix [[m00, m01], [m01, m11]] of amount v along the unit `tangent`; false
// when it is the identity (v = 0) or the tangent is not unit length.
bool matrix(float v, glm::vec2 tangent, float& m00, float& m01, float& m11);
}  // namespace toonamp::squash_stretch

namespace toonamp::detail {

// Squash & stretch (about `centre`) and the lock, as the per-node stages of fill_goal.
struct NodeStages {
  bool warp = false, squash = false, lock = false;
  time_warp::Warp w;
  glm::vec2 centre{0.f};
  float m00 = 1.f, m01 = 0.f, m11 = 1.f;  // the squash matrix (symmetric)
  float c = 1.f, s = 0.f;                  // the lock's rotation
  glm::vec2 t{0.f};                        // and translation
};

// The projections on `tangent` of the columns' boundary nodes (where a lattice reaches its
// extremes): [lo, hi].
void projection_range(const LatticeGrid& grid, const GoalColumns& g, glm::vec2 tangent, float& lo, float& hi);

// t(c, r) = the stages applied to p_c + (r − row)·q_c. O(nodes).
// Writes g's columns nx … nx + kGoalBlock − 1 (the first ones repeated).
void fill_goal(const LatticeGrid& grid, GoalColumns& g, const NodeStages& stages, float* tx, float* ty);

}  // namespace toonamp::detail
