#pragma once
// Secondary motion (docs/ARCHITECTURE.md; paper "Secondary motion", Fig. 12h-j): a child object is
// locked to the position and orientation of the parent's lattice node nearest the child's centre;
// its own follow-through then adds hierarchical lag. Links are made with World::set_parent,
// which refuses a cycle with StatusCode::kCycle.

#include <span>

#include <glm/vec2.hpp>

#include "toonamp/export.h"
#include "toonamp/lattice.h"
#include "toonamp/motion.h"

namespace toonamp TOONAMP_VISIBLE {

struct SecondaryMotionSettings {
  bool enabled = false;  // on the child: follow the parent it is linked to
  friend bool operator==(const SecondaryMotionSettings&, const SecondaryMotionSettings&) = default;
};

namespace secondary_motion {

// Index of the node of `grid` whose rest position is nearest `point`. O(1).
int nearest_node(const LatticeGrid& grid, glm::vec2 point);

// The rigid transform carrying node `node`'s rest position and rest orientation to where it is
// now in (x, y): translation to its current position, rotation = the polar rotation of the
// node's local deformation (from its neighbours). O(1), never NaN for finite input.
Rigid2 node_frame(const LatticeGrid& grid, std::span<const float> x, std::span<const float> y,
                  int node);

// Applies the parent's node frame to the child's targets (the lock): the same per-node stage the
// world runs, last, on the goal shape. O(nodes), no allocation.
void apply(const Rigid2& lock, std::span<float> tx, std::span<float> ty);

}  // namespace secondary_motion
}  // namespace toonamp
