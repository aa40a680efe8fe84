#pragma once
// Follow-through (docs/ARCHITECTURE.md, Follow-through; paper "Follow through", Fig. 12, 16b):
// rigid nodes follow the motion exactly, stationary nodes stay where they rest, passive nodes are
// pulled toward their shape-matching goals with stiffness = strength, so they lag when motion
// starts, overshoot when it stops (overlapping action), then settle.

#include <cstddef>
#include <memory_resource>
#include <span>
#include <vector>

#include "toonamp/export.h"
#include "toonamp/lattice.h"
#include "toonamp/motion.h"
#include "toonamp/solver.h"

namespace toonamp TOONAMP_VISIBLE {

struct FollowThroughSettings {
  bool enabled = false;
  float strength = 0.4f;  // stiffness: fraction of the way to the goal per internal step, (0, 1]
  friend bool operator==(const FollowThroughSettings&, const FollowThroughSettings&) = default;
};

// The node arrays the dynamics stage reads and writes (all nx·ny long).
struct LatticeNodes {
  std::span<float> x, y;                  // positions, in/out
  std::span<float> vx, vy;                // velocities (px/s), in/out
  std::span<const float> tx, ty;          // goal shape of this step (targets), world space
  std::span<const float> rest_x, rest_y;  // rest positions (where stationary nodes stay)
  std::span<const NodeRole> roles;        // effective roles of this step
};

namespace detail {
struct FollowThroughAccess;  // follow_through.cpp
}

// Follow-through's state from one step to the next and its scratch, sized at creation: the last
// targets (the frame's velocity), the roles as the solver reads them, and the inversion guard's
// per-cell stiffness and count of thin cells. Only follow_through's functions below read or
// write it. Its arrays come from `memory` (a world keeps every object's state in its own pool).
class FollowThroughContext {
 public:
  FollowThroughContext() : FollowThroughContext(std::pmr::get_default_resource()) {}
  explicit FollowThroughContext(std::pmr::memory_resource* memory) : block_(memory), matcher_(memory) {}
  // A copy continues exactly as the original would (its arrays from the original's resource).
  FollowThroughContext(const FollowThroughContext& other);
  FollowThroughContext& operator=(const FollowThroughContext& other);

  // Sizes everything for `grid` and starts afresh. Where given, `shared_matcher` (sized for the
  // grid) is the solver's scratch instead of the context's own, and `shared_cell_valid` (1 where a
  // node is a cell's top-left corner, nx·ny values) the cell table: each step() writes all of
  // the scratch before reading it, so lattices of one size stepped one at a time can share one
  // set that stays in the cache (46 KB at 16×16). They must outlive the context's use. Allocates.
  void resize(const LatticeGrid& grid, ShapeMatcher* shared_matcher = nullptr,
              const float* shared_cell_valid = nullptr);
  // The nodes it is sized for (0 before the first resize()). O(1).
  std::size_t nodes() const { return nodes_; }

 private:
  friend struct detail::FollowThroughAccess;
  // What step() keeps for the next one (follow_through.cpp says what each means).
  struct Kept {
    bool primed = false, roles_changed = true, areas_valid = false, stiffness_valid = false;
    int thin_cells = 0;
    float stiffness_thin = 0.f;
  };
  Kept kept_;
  ShapeMatcher* shared_matcher_ = nullptr;
  const float* shared_cell_valid_ = nullptr;
  std::size_t nodes_ = 0, nx_ = 0;
  std::pmr::vector<float> block_;  // every array, each from a cache line (follow_through.cpp)
  ShapeMatcher matcher_;           // the solver's scratch, unless shared
};

// The dynamics never leave a cell with less than this fraction of its rest area (the world's
// inversion guard takes over below it).
inline constexpr float kMinCellAreaRatio = 0.02f;

namespace follow_through {

// Makes sure the lattice has an anchor: if no node is rigid, a block round the centre node
// becomes rigid (otherwise nothing would carry the motion into the passive region), reaching
// anchor_half_width(nx) columns and anchor_half_width(ny) rows either side of it. O(nodes), no
// allocation.
void ensure_anchor(const LatticeGrid& grid, std::span<NodeRole> roles);
// How far the anchor reaches either side of the centre along a side of `nodes` nodes: an eighth
// of its cells, rounded, at least 1 (3x3 nodes up to 11 cells, 5x5 from 12 to 19, the default resolution among them).
int anchor_half_width(int nodes);

// One internal step of length h (seconds): shape-matching goals against the targets, passive
// nodes integrated (Müller 2005: v += α(g − x)/h, x += h·v; damping acts on the velocity relative
// to the targets' own motion, so it calms the wobble without dragging the object). Inversion
// guard: in cells that are thin, or will be within a few steps at their nodes' velocities, α is
// raised toward 1 and the velocity relative to the targets damped as much. Rigid nodes are placed
// on their targets, stationary nodes on their rest positions. Speeds are clamped to solver.max_speed · object_size; a non-finite
// result is replaced by the target. Returns the number of cells left at or below
// kMinCellAreaRatio of their rest area (0 almost always). O(nodes · w), no allocation.
int step(const FollowThroughSettings& settings, const SolverSettings& solver,
          const LatticeGrid& grid, float object_size, float h, LatticeNodes nodes,
          FollowThroughContext& context);

// What the world tells follow-through instead of writing its state. Each O(1) unless said.
//
// It did not run this step (follow-through is off): the next step() starts afresh from its
// targets, as the first one does.
void pause(FollowThroughContext& context);
// Something other than step() moved the nodes (the lattice guard): the next step() measures the
// cells afresh instead of trusting what the last one left.
void nodes_moved(FollowThroughContext& context);
// The roles the next step() gets differ from the last ones (painting, an amplifier switch).
void roles_changed(FollowThroughContext& context);
// The object's whole state moved rigidly by `move` (an open loop jumping back to its start): the
// last targets move with it, so the frame's velocity does not see the jump. O(nodes).
void carry(FollowThroughContext& context, const Rigid2& move);
// Per node, 0 where step() integrates the node (passive) and non-zero where it places it (rigid
// or stationary), as of the last step(); nx·ny values, valid until the next resize().
std::span<const float> fixed_nodes(const FollowThroughContext& context);

}  // namespace follow_through
}  // namespace toonamp
