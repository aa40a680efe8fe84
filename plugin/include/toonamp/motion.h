#pragma once
// Motion: what moves an object (docs/ARCHITECTURE.md, Motion). Illustration mode plays a recorded
// translation or rotation in a loop; game mode ("driven") takes a transform the game sets every
// frame.

#include <array>
#include <cmath>
#include <cstdint>
#include <memory_resource>
#include <vector>

#include <glm/vec2.hpp>

#include "toonamp/export.h"

namespace toonamp TOONAMP_VISIBLE {

// A 2-D rigid transform x' = R(angle)·x + translation (angle in radians, counter-clockwise in
// a y-up frame, i.e. clockwise on a y-down canvas).
struct Rigid2 {
  float angle = 0.f;
  glm::vec2 translation{0.f};
  friend bool operator==(const Rigid2&, const Rigid2&) = default;
};

// Applies only the rotation of t to a direction d. O(1). (Inline: the step calls these per
// column and per path sample.)
inline glm::vec2 rotate(const Rigid2& t, glm::vec2 d) {
  // Most frames do not turn (translations, the identity): no cos/sin for them. (Same value up to
  // the sign of a zero: cos 0 = 1 and sin 0 = 0 exactly.)
  if (t.angle == 0.f) return d;
  const float c = std::cos(t.angle), s = std::sin(t.angle);
  return {c * d.x - s * d.y, s * d.x + c * d.y};
}
// Applies t to point p. O(1).
inline glm::vec2 apply(const Rigid2& t, glm::vec2 p) { return rotate(t, p) + t.translation; }
// a ∘ b: first b, then a. O(1).
inline Rigid2 compose(const Rigid2& a, const Rigid2& b) {
  return {a.angle + b.angle, rotate(a, b.translation) + a.translation};
}
// The inverse transform. O(1).
Rigid2 inverse(const Rigid2& t);
// The transform that rotates by `angle` about `pivot`, then translates by `translation`.
Rigid2 about_pivot(float angle, glm::vec2 pivot, glm::vec2 translation = glm::vec2(0.f));

// One recorded sample of a dragged translation: where the drag point was at time t (seconds).
// Only differences matter: the object sits at its rest place at the first sample.
struct TranslationSample {
  float t = 0.f;
  glm::vec2 position{0.f};
  friend bool operator==(const TranslationSample&, const TranslationSample&) = default;
};

// One recorded sample of a rotation: the angle (radians) about the pivot at time t (seconds).
// Only differences matter: the object sits at rest at the first sample.
struct RotationSample {
  float t = 0.f;
  float angle = 0.f;
  friend bool operator==(const RotationSample&, const RotationSample&) = default;
};

enum class MotionKind : std::uint8_t {
  kNone,         // the object stays at rest (amplifiers that need motion do nothing)
  kTranslation,  // recorded path, looped
  kRotation,     // recorded angle about `pivot`, looped
  kDriven,       // the game calls World::set_transform every frame
};

// The authoring form of a motion. Samples are built once into arc-length tables; a recording
// with unsorted times, repeated times or a single sample is accepted (sorted, spread evenly, or
// treated as still). The loop period is `period` if > 0, else the recorded duration, else 1 s.
struct Motion {
  MotionKind kind = MotionKind::kNone;
  std::pmr::vector<TranslationSample> translation;  // kTranslation
  std::pmr::vector<RotationSample> rotation;        // kRotation
  glm::vec2 pivot{0.f};                        // kRotation: canvas point the object turns about
  float period = 0.f;                          // seconds per loop; 0 = as recorded
  friend bool operator==(const Motion&, const Motion&) = default;
};

// A monotone map between loop phase τ ∈ [0,1] (time / period) and the path's arc-length
// parameter u ∈ [0,1], both ways, in evenly spaced samples. Built from a recording (the
// performer's own timing) or from the slow-in/out profile. Looking up costs O(1).
struct TimingTable {
  static constexpr int kSamples = 257;
  std::array<float, kSamples> u_of_tau{};
  std::array<float, kSamples> tau_of_u{};

  float u_at(float tau) const;  // tau clamped into [0,1]
  float tau_at(float u) const;  // u clamped into [0,1]
};

// Builds a timing table for constant speed (u = τ). O(kSamples).
TimingTable uniform_timing();

}  // namespace toonamp
