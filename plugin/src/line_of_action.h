#pragma once
// Internal: laying a lattice along a curve through its line-of-action row (shared by arcs and
// anticipation, which both bend the line of action and let the rest of each column follow).

#include <span>

#include <glm/vec2.hpp>

#include "toonamp/lattice.h"

namespace toonamp::detail {

// Unit tangent of `curve` (one point per lattice column) at column c, in column order; falls back
// to `fallback` where the curve has no length.
glm::vec2 curve_tangent(std::span<const glm::vec2> curve, int c, glm::vec2 fallback);

// Calls out(node, position) with node (c, r) placed at curve[c] + k·d_r·N_c, where d_r is the
// rest distance of row r below the line of action and N_c the curve normal (the tangent turned
// +90°, which is "down" for a left-to-right row). O(nodes).
template <typename Out>
void tube_map(const LatticeGrid& g, std::span<const glm::vec2> curve, float k, glm::vec2 fallback,
              Out&& out) {
  const int row = g.line_of_action_row();
  for (int c = 0; c < g.nx; ++c) {
    const glm::vec2 t = curve_tangent(curve, c, fallback);
    const glm::vec2 n{-t.y, t.x};
    for (int r = 0; r < g.ny; ++r) {
      const float d = float(r - row) * g.cell_size * k;
      out(g.index(c, r), curve[std::size_t(c)] + d * n);
    }
  }
}

}  // namespace toonamp::detail
