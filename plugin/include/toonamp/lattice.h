#pragma once
// The lattice: the object's bounding box (plus margin) discretised into a uniform square grid
// (docs/ARCHITECTURE.md; paper "IMPLEMENTATION", Fig. 16a). Each node has a role set by painting.

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec2.hpp>

#include "toonamp/export.h"
#include "toonamp/status.h"

namespace toonamp TOONAMP_VISIBLE {

// How the grid is sized. Node counts are always odd in both directions, so there is a centre
// node and a centred horizontal row (the line of action).
struct LatticeSettings {
  int resolution = 12;     // cells along the longer side of the box (used when cell_size ≤ 0)
  float cell_size = 0.f;   // if > 0: the cell edge in canvas pixels (overrides resolution)
  float margin = 0.5f;     // extra border around the box, in cells
  friend bool operator==(const LatticeSettings&, const LatticeSettings&) = default;
};

// The most nodes along one side; a larger request is clamped (and the cell grows to fit).
inline constexpr int kMaxLatticeSide = 129;

// What a node does under follow-through (paper "Follow through"): rigid nodes move with the
// motion exactly, stationary nodes stay where they are at rest, passive nodes lag and settle.
enum class NodeRole : std::uint8_t { kPassive = 0, kRigid = 1, kStationary = 2 };

// The rest geometry of a lattice: node (i, j) sits at origin + cell_size · (i, j),
// index j·nx + i (row-major, y down like the canvas).
struct LatticeGrid {
  int nx = 0, ny = 0;
  float cell_size = 1.f;
  glm::vec2 origin{0.f};

  int node_count() const { return nx * ny; }
  int cell_count() const { return (nx - 1) * (ny - 1); }
  int index(int i, int j) const { return j * nx + i; }
  glm::vec2 rest(int i, int j) const { return origin + cell_size * glm::vec2(float(i), float(j)); }
  glm::vec2 centre() const { return rest(nx / 2, ny / 2); }
  int line_of_action_row() const { return ny / 2; }
};

// Makes the grid for a box [lo, hi] (canvas pixels). A degenerate box (a point, a line, NaN
// corners replaced by 0) still gets a grid of at least 3×3 nodes and cells of ≥ 1 px.
// O(1), no allocation.
LatticeGrid make_lattice_grid(glm::vec2 lo, glm::vec2 hi, const LatticeSettings& settings);

// A raster mask in canvas space for painting roles: pixel (x, y) covers
// [origin + pixel_size·(x, y), origin + pixel_size·(x+1, y+1)); non-zero means painted.
struct RoleMask {
  int width = 0, height = 0;
  std::span<const std::uint8_t> pixels;  // width·height bytes, row-major
  glm::vec2 origin{0.f};
  float pixel_size = 1.f;
};

// Sets `role` on every node of `grid` whose rest position lies inside `polygon` or on its outline
// (even-odd rule, canvas pixels; a brush stroke's outline or a lasso). Fails on fewer than 3 points or a
// non-finite point. O(nodes · points), no allocation.
Status paint_roles(const LatticeGrid& grid, std::span<const glm::vec2> polygon, NodeRole role,
                   std::span<NodeRole> roles);

// Sets `role` on every node whose rest position falls on a non-zero pixel of `mask`.
// Fails if the mask's size does not match its pixels or pixel_size ≤ 0. O(nodes).
Status paint_roles(const LatticeGrid& grid, const RoleMask& mask, NodeRole role,
                   std::span<NodeRole> roles);

// Signed area of cell (i, j) for node positions x, y (shoelace; positive = not inverted,
// same orientation as the rest grid). O(1).
float cell_area(const LatticeGrid& grid, std::span<const float> x, std::span<const float> y, int i,
                int j);

// Smallest cell area divided by the rest cell area (1 at rest, ≤ 0 means some cell is
// inverted). O(cells).
float min_cell_area_ratio(const LatticeGrid& grid, std::span<const float> x,
                          std::span<const float> y);

// Sum of all signed cell areas (the lattice's area). O(cells).
float lattice_area(const LatticeGrid& grid, std::span<const float> x, std::span<const float> y);

// A read-only view of an object's lattice as the world holds it after a step.
struct LatticeView {
  LatticeGrid grid;
  std::span<const float> x, y;            // deformed node positions (canvas pixels)
  std::span<const float> rest_x, rest_y;  // rest positions
  std::span<const NodeRole> roles;        // painted roles
  std::span<const std::uint8_t> solid;    // per cell: 1 if a stroke or the sprite touches it
};

}  // namespace toonamp
