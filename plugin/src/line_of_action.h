#pragma once
// Internal: laying a lattice along a curve through its line-of-action row (shared by arcs and
// anticipation, which both bend the line of action and let the rest of each column follow; see
// goal_shape.h for how the columns follow).

#include <span>

#include <glm/vec2.hpp>

#include "toonamp/lattice.h"

namespace toonamp::detail {

// Unit tangent of `curve` (one point per lattice column) at column c, in column order; falls back
// to `fallback` where the curve has no length.
glm::vec2 curve_tangent(std::span<const glm::vec2> curve, int c, glm::vec2 fallback);

}  // namespace toonamp::detail
