#pragma once
// Internal numeric helpers: guarded normalisation and table lookups (never NaN).

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "toonamp/motion.h"

namespace toonamp::detail {

// v / |v|, or `fallback` when |v| is too small or not finite.
inline glm::vec2 safe_normalize(glm::vec2 v, glm::vec2 fallback) {
  const float l2 = v.x * v.x + v.y * v.y;
  if (!(l2 > 1e-20f) || !std::isfinite(l2)) return fallback;
  return v / std::sqrt(l2);
}

inline bool finite(glm::vec2 v) { return std::isfinite(v.x) && std::isfinite(v.y); }

inline float clamp01(float x) { return std::isfinite(x) ? std::clamp(x, 0.f, 1.f) : 0.f; }

// Linear lookup in a table of N values sampled evenly over [0,1] from `t` on; x is clamped.
template <std::size_t N, typename T>
inline __attribute__((always_inline)) T lerp_table(const T* t, float x) {
  x = clamp01(x);
  const float f = x * float(N - 1);
  const std::size_t i = std::size_t(std::min(int(f), int(N) - 2));  // f ∈ [0, N−1]: a 32-bit convert
  const float w = f - float(i);
  return t[i] + w * (t[i + 1] - t[i]);
}
template <typename T, std::size_t N>
inline __attribute__((always_inline)) T lerp_table(const std::array<T, N>& t, float x) {
  return lerp_table<N>(t.data(), x);
}

inline glm::vec2 perp(glm::vec2 t) { return {-t.y, t.x}; }

// atan2(y, x) by a polynomial, within 2e-6 rad of the exact angle; the same bits on every libm,
// and cheap enough for a loop over a lattice's columns. 0 at the origin. O(1).
inline float poly_atan2(float y, float x) {
  const float ax = std::fabs(x), ay = std::fabs(y);
  const float hi = std::max(ax, ay), lo = std::min(ax, ay);
  const float a = hi > 0.f ? lo / hi : 0.f, s = a * a;
  float r = a * (0.99997726f + s * (-0.33262347f + s * (0.19354346f + s * (-0.11643287f + s * (0.05265332f + s * -0.01172120f)))));
  if (ay > ax) r = 1.57079633f - r;
  if (x < 0.f) r = 3.14159265f - r;
  return y < 0.f ? -r : r;
}

// (cos x, sin x) by polynomials for |x| ≤ π, within 1e-6 of the exact values; exactly (1, 0) at
// x = 0. O(1).
inline glm::vec2 poly_cos_sin(float x) {
  // sin and cos on [−π/2, π/2], the rest by symmetry about ±π/2.
  const float half_pi = 1.57079633f, pi = 3.14159265f;
  float r = x, sign = 1.f;
  if (x > half_pi) r = pi - x, sign = -1.f;
  if (x < -half_pi) r = -pi - x, sign = -1.f;
  const float s = r * r;
  const float sine = r * (1.f + s * (-1.f / 6.f + s * (1.f / 120.f + s * (-1.f / 5040.f + s * (1.f / 362880.f + s * (-1.f / 39916800.f))))));
  const float cosine = 1.f + s * (-0.5f + s * (1.f / 24.f + s * (-1.f / 720.f + s * (1.f / 40320.f + s * (-1.f / 3628800.f + s * (1.f / 479001600.f))))));
  return {sign * cosine, sine};
}

// A Rigid2 with its cosine and sine evaluated once, for loops over nodes.
struct Transform {
  float c = 1.f, s = 0.f;
  glm::vec2 t{0.f};
  explicit Transform(const Rigid2& r)
      : c(r.angle == 0.f ? 1.f : std::cos(r.angle)), s(r.angle == 0.f ? 0.f : std::sin(r.angle)), t(r.translation) {}
  glm::vec2 rotate(glm::vec2 d) const { return {c * d.x - s * d.y, s * d.x + c * d.y}; }
  glm::vec2 operator()(glm::vec2 p) const { return rotate(p) + t; }
};

// The frame t of the way from a to b (t beyond [0,1] goes on at the same rate): translations
// lerped, the angle along the shorter turn (a game that wraps its angle at ±π does not spin the
// object round). O(1).
inline Rigid2 lerp_frame(const Rigid2& a, const Rigid2& b, float t) {
  const float turn = std::remainder(b.angle - a.angle, 6.28318530718f);
  return {a.angle + t * turn, a.translation + t * (b.translation - a.translation)};
}

}  // namespace toonamp::detail
