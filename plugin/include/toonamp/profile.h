#pragma once
// Motion profiles: 1-D curves over u ∈ [0,1] (the paper's motion profile widget, Fig. 8 and 15).
// Authoring form (Profile: knots) is baked once into a table (ProfileTable) the step reads.

#include <array>
#include <memory_resource>
#include <span>
#include <vector>

#include <glm/vec2.hpp>

#include "toonamp/export.h"
#include "toonamp/status.h"

namespace toonamp TOONAMP_VISIBLE {

// One knot of a profile: value at parameter u ∈ [0,1].
struct ProfileKnot {
  float u = 0.f;
  float value = 0.f;
  friend bool operator==(const ProfileKnot&, const ProfileKnot&) = default;
};

// A curve through knots, interpolated by monotone cubic Hermite (Fritsch–Carlson): no overshoot
// between knots, so a sketched dip never rings. Values are clamped to [-1, 1]. An empty knot list
// evaluates to 0. Plain data: copy, compare, edit the knots freely (a copy's knots come from the
// default resource; assigning keeps the target's).
struct Profile {
  std::pmr::vector<ProfileKnot> knots;  // sorted by u (evaluate() tolerates unsorted input by
                                        // sorting a copy, from the knots' own resource)

  // The default bell: 0 at both ends, 1 at u = 0.5, smooth (samples of sin²(πu)).
  static Profile bell();
  // A constant curve.
  static Profile flat(float value = 1.f);
  // A straight line from `from` at u = 0 to `to` at u = 1.
  static Profile ramp(float from = 0.f, float to = 1.f);

  // Value at u (clamped into [0,1]). O(log knots). Never NaN for finite knots.
  float evaluate(float u) const;

  friend bool operator==(const Profile&, const Profile&) = default;
};

// Options for fitting a profile to a sketched polyline.
struct ProfileFitOptions {
  int max_knots = 12;       // at most this many knots in the result (≥ 2)
  float tolerance = 0.02f;  // largest vertical distance (profile units) a dropped point may have
};

// Fits a profile to a polyline sketched in the widget's space (x = u in [0,1], y = value).
// Points that run backwards in x are dropped (a shaky pen), x is clamped into [0,1], the ends are
// extended to u = 0 and u = 1, and the curve is simplified (Douglas–Peucker) to ≤ max_knots.
// Fails with kInvalidArgument (naming the point) on a non-finite coordinate or fewer than one point.
// Allocates the result; O(points · log points).
Status fit_profile(std::span<const glm::vec2> polyline, Profile& out, ProfileFitOptions options = {});

// A profile baked into evenly spaced samples: what the per-frame step reads (no allocation,
// O(1) lookup with linear interpolation).
struct ProfileTable {
  static constexpr int kSamples = 129;
  std::array<float, kSamples> values{};

  // Value at u (clamped into [0,1]). O(1).
  float at(float u) const;
};

// Samples `profile` into a table. O(kSamples · log knots), no allocation.
ProfileTable bake(const Profile& profile);

}  // namespace toonamp
