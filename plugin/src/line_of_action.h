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

// A lattice bent along a line of action folds on the inside of any turn tighter than its half
// height: its rows there would cross (paper Fig. 21b: on a zigzag the outline crumples). These
// keep the line bending no tighter than a radius: the direction along the line is made
// (1/radius)-Lipschitz in its length, changed only where it was not, so a lone corner becomes an
// arc of that radius centred on it and a gentle bend stays as it was.
//
// The recorded path rounded once, for arcs: left as it is (out.changed false) unless somewhere it
// turns tighter than `fold` over `scale` px (a lattice's column spacing: the kinks of a recorded
// polyline at its samples do not count); then out.curve follows m's centre path except round its corners,
// which bend no tighter than `radius` (≥ fold) and cut inside the sharp corner as much as they
// swing outside it (at a 150° corner about 0.6 radii either way). A reversal, where the path
// doubles back, is left as it is: there the line of action flips end for end along a straight
// path. O(samples); allocates out.curve's samples (from its memory) where it has none.
struct BakedMotion;
struct RoundedPath;
void round_corners(const BakedMotion& m, float fold, float radius, float scale, RoundedPath& out);

// Whether `curve` (one point per column, at most kMaxLatticeSide) may turn faster than that
// somewhere: false only when every turn is within (l₀ + l₁)/(2·radius), l₀ and l₁ the chords
// either side (so never false when limit_bend would change something). O(points).
bool bends_too_sharply(std::span<const glm::vec2> curve, float radius);
// Where the curve turns faster, spreads the turn over the columns around the corner and rebuilds
// the line from column `centre`, which stays put. `arc` gives each point's arc position along the
// path it was laid on (monotone), which sets the rebuilt chords' lengths, so a chord that cut a
// corner short gets its length back. Returns whether it changed the curve. O(points), no
// allocation.
bool limit_bend(std::span<glm::vec2> curve, std::span<const float> arc, int centre, float radius);

}  // namespace toonamp::detail
