#pragma once
// Squash & stretch (docs/ARCHITECTURE.md; paper "Squash and Stretch"): the goal shape is scaled by
// s = 1 + v along the true motion tangent and by 1/s across it (area-preserving), with
// v = strength · profile(u), |v| ≤ 0.5. Above the profile's neutral line (0) stretches, below
// squashes. The paper projected on the x and y axes and failed on diagonals; this does not.
// Where arcs lays the line of action along a curved path, the tangent is the path itself: the
// object stretches along the path (StretchedPath, which arcs lays the line on) and thins across
// it (arcs lays its rows 1/s as far apart).

#include <span>

#include <glm/vec2.hpp>

#include "toonamp/export.h"
#include "toonamp/path.h"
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

// s = 1 + v with v clamped into [−0.5, 0.5] (0 if not finite): how much longer the object is. O(1).
float stretch(float v);

// Scales points (x, y) about `centre` by s = 1 + v along unit `tangent` and 1/s across
// (determinant 1: every area is kept). A non-unit or zero tangent leaves the points as they are.
// The world runs this same per-node stage on the goal shape. O(points), no allocation.
void apply(float v, glm::vec2 centre, glm::vec2 tangent, std::span<float> x, std::span<float> y);

// The stretch along a path: `path` with its arc offsets scaled by s = 1 + v (v clamped as above),
// so a line of action laid along it (arcs) is s times as long and follows the path however it
// turns. The rest passes through. Holds a reference to `path`.
class TOONAMP_API StretchedPath final : public CentrePath {
 public:
  StretchedPath(const CentrePath& path, float v);
  glm::vec2 at_arc(float sigma) const override { return path_.at_arc(s_ * sigma); }
  glm::vec2 at_time(float dt) const override { return path_.at_time(dt); }
  float arc_at_time(float dt) const override { return path_.arc_at_time(dt); }
  float arc_of(float sigma) const override { return path_.arc_of(s_ * sigma); }
  float min_radius() const override { return path_.min_radius(); }
  void along(int first, float step, std::span<glm::vec2> out) const override { path_.along(first, s_ * step, out); }
  float scale() const { return s_; }

 private:
  const CentrePath& path_;
  float s_ = 1.f;
};


}  // namespace squash_stretch
}  // namespace toonamp
