#pragma once
// Arcs (docs/ARCHITECTURE.md, Arcs; paper "Arcs", Fig. 11, 16c): the line of action — the lattice's
// centred horizontal row — becomes rigid and is laid along the motion path, trailing nodes at
// earlier path positions; every other node keeps its distance from the line of action along the
// path's normal, so the object bends along the path and keeps its area.

#include <span>

#include <glm/vec2.hpp>

#include "toonamp/export.h"
#include "toonamp/lattice.h"
#include "toonamp/motion.h"
#include "toonamp/path.h"

namespace toonamp TOONAMP_VISIBLE {

struct ArcsSettings {
  bool enabled = false;
  float strength = 1.f;  // 0 = straight, 1 = line of action exactly on the path
  friend bool operator==(const ArcsSettings&, const ArcsSettings&) = default;
};

namespace arcs {

// Marks the line-of-action row rigid (so follow-through cannot pull it off the path).
// O(nx), no allocation.
void mark_line_of_action(const LatticeGrid& grid, std::span<NodeRole> roles);

// Moves the targets (tx, ty) of the goal shape: each column's line-of-action node goes to the
// path point its rest offset from the centre reaches along `path` (the end of the row facing the
// motion `tangent` goes ahead), and the column's other nodes follow at their rest distance times
// `thickness` along the path normal; the result is blended with the incoming targets by strength.
// Where the path turns more sharply than the lattice is thick (its half height times thickness),
// the line rounds the corner instead, bending no tighter than that, as close to the path as it
// can, so no cell folds. `frame` is the object's rigid frame (for which end of the row faces
// forward). `scratch` holds ≥ 4·nx floats. The world adds the same displacement to its goal
// shape, column by column. O(nodes), no allocation.
void apply(const ArcsSettings& settings, const LatticeGrid& grid, const Rigid2& frame,
           glm::vec2 tangent, const CentrePath& path, std::span<float> tx, std::span<float> ty,
           std::span<float> scratch, float thickness = 1.f);

}  // namespace arcs
}  // namespace toonamp
