#pragma once
// Squash & stretch (docs/ARCHITECTURE.md; paper "Squash and Stretch"): the goal shape is scaled by
// s = 1 + v along the true motion tangent and by 1/s across it (area-preserving), with
// v = strength · profile(u), |v| ≤ 0.5. Above the profile's neutral line (0) stretches, below
// squashes. The paper projected on the x and y axes and failed on diagonals; this does not.

#include <span>

#include <glm/vec2.hpp>

#include "toonamp/export.h"
#include "toonamp/profile.h"

namespace toonamp TOONAMP_VISIBLE {

struct SquashStretchSettings {
  bool enabled = false;
  float strength = 0.35f;              // scales the profile; v is clamped into [-0.5, 0.5]
  Profile profile = Profile::bell();   // > 0 stretch, < 0 squash, along the path (rotation: one
                                       // oscillation cycle)
  float driven_full_speed = 900.f;     // driven mode: centre speed (px/s) giving v = strength
  friend bool operator==(const SquashStretchSettings&, const SquashStretchSettings&) = default;
};

// Baked profile, made when the settings are set.
struct SquashStretchContext {
  ProfileTable table = bake(Profile::bell());
};

namespace squash_stretch {

// Bakes the profile. O(ProfileTable::kSamples · knots), no allocation.
void prepare(const SquashStretchSettings& settings, SquashStretchContext& context);

// v for a recorded motion at arc-length parameter u: strength · profile(u), clamped. O(1).
float amount(const SquashStretchSettings& settings, const SquashStretchContext& context, float u);

// v for a driven object moving at `speed` px/s: strength · min(1, speed / driven_full_speed). O(1).
float amount_driven(const SquashStretchSettings& settings, float speed);

// Scales points (x, y) about `centre` by s = 1 + v along unit `tangent` and 1/s across
// (determinant 1: every area is kept). A non-unit or zero tangent leaves the points as they are.
// The world runs this same per-node stage on the goal shape. O(points), no allocation.
void apply(float v, glm::vec2 centre, glm::vec2 tangent, std::span<float> x, std::span<float> y);

}  // namespace squash_stretch
}  // namespace toonamp
