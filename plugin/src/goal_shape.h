#pragma once
// Internal: the goal shape in one pass (docs/ARCHITECTURE.md, The per-frame flow).
//
// The rigid frame, anticipation's pose and arcs each move a lattice column along a straight line:
// node (c, r) = p_c + (r − row)·q_c, with row the line of action. So those stages only add to
// per-column lines (GoalColumns, O(nx) each: arcs::add_columns, anticipation::add_columns; the time
// warp retimes the path arcs lays the line along), and one per-node pass (fill_goal) expands the
// columns and runs the stages that act per node, squash & stretch's and secondary motion's
// NodeStage, in that order. Each stage is its amplifier's, in its own files (amplifiers/*_stage.h);
// its span function (arcs::apply, squash_stretch::apply, ...) runs the same stage on its own. This
// file only composes them.

#include <span>

#include <glm/vec2.hpp>

#include "amplifiers/secondary_motion_stage.h"
#include "amplifiers/squash_stretch_stage.h"
#include "toonamp/lattice.h"
#include "toonamp/motion.h"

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

// The per-node stages of fill_goal, each its amplifier's own (amplifiers/*_stage.h), run in this
// order where switched on.
struct NodeStages {
  bool squash = false, lock = false;
  squash_stretch::NodeStage scale;
  secondary_motion::NodeStage turn;
};

// t(c, r) = the stages applied to p_c + (r − row)·q_c. O(nodes).
// Writes g's columns nx … nx + kGoalBlock − 1 (the first ones repeated).
void fill_goal(const LatticeGrid& grid, GoalColumns& g, const NodeStages& stages, float* tx, float* ty);

}  // namespace toonamp::detail
