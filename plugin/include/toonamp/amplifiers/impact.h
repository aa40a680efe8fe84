#pragma once
// Impact (docs/ARCHITECTURE.md): the squash a collision gives, which the first paper left as
// future work ("collisions") and its study's users asked for. The game calls
// World::impact(id, normal, speed) when the object hits something; the goal shape squashes
// against the normal about the side that touched, in proportion to the speed, keeps its area
// (it widens across the normal as much as it shortens along it), and springs back within
// `recovery` seconds, overshooting into a stretch `wobble` times on the way.

#include <span>

#include <glm/vec2.hpp>

#include "toonamp/export.h"

namespace toonamp TOONAMP_VISIBLE {

struct ImpactSettings {
  bool enabled = true;        // on by default: it acts only when the game calls impact()
  float strength = 0.35f;     // squash at full_speed: this fraction shorter along the normal
  float full_speed = 1500.f;  // px/s
  float max_squash = 0.6f;    // the most any impact squashes, clamped into [0, 0.9]
  float recovery = 0.4f;      // s until the shape is back at rest, clamped into [1/120, 10]
  float wobble = 1.f;         // overshoots on the way back (cycles over the recovery), [0, 8]
  friend bool operator==(const ImpactSettings&, const ImpactSettings&) = default;
};

// Per-object state: the impact in flight.
struct ImpactContext {
  glm::vec2 normal{0.f, -1.f};  // world space, unit, pointing away from what was hit
  float reach = 0.f;            // how far the rest shape reaches from its centre against the normal
  float squash = 0.f;           // at the moment of the impact
  float elapsed = 0.f;          // s since it
  bool active = false;
};

namespace impact {

// The squash an impact at `speed` (px/s) gives: strength · speed / full_speed, in
// [0, max_squash]. 0 for a non-finite speed. O(1).
float squash_for(const ImpactSettings& settings, float speed);

// The squash `t` seconds after an impact of squash `a0`: a0 · (1 − t/T)³ · cos(2π · wobble · t/T)
// for T = recovery, and exactly 0 from T on (the cube ends it smoothly). Positive shortens along
// the normal, negative (an overshoot) lengthens. O(1).
float profile(const ImpactSettings& settings, float a0, float t);

// Starts an impact against unit `normal` (world space) at `speed`, `reach` px from the centre to
// the side that touched. A weaker impact while a stronger one is still squashing more only turns
// it to the new normal. O(1).
void trigger(const ImpactSettings& settings, ImpactContext& context, glm::vec2 normal, float speed, float reach);

// Advances the impact in flight by h seconds and returns its squash now (0 when none). O(1).
float advance(const ImpactSettings& settings, ImpactContext& context, float h);

// Drops the impact in flight (the object was reset). O(1).
void cancel(ImpactContext& context);

// Scales the points (x[i], y[i]) by 1 − a along unit `normal` and by 1 / (1 − a) across it,
// about `contact`: area kept, the contact line fixed. a is clamped into [−0.9, 0.9]. O(n).
void apply(float a, glm::vec2 contact, glm::vec2 normal, std::span<float> x, std::span<float> y);

}  // namespace impact
}  // namespace toonamp
