#pragma once
// Internal: a Motion built into arc-length tables (the runtime form the step reads).

#include <array>
#include <memory_resource>
#include <vector>

#include <glm/vec2.hpp>

#include "numeric.h"
#include "toonamp/motion.h"
#include "toonamp/status.h"

namespace toonamp::detail {

// The centre's path with its corners rounded (line_of_action.h, round_corners): what arcs lays a
// thick object's line of action along. Made once per object, so the rounding belongs to the path
// and an object sliding round a corner moves smoothly. The curve's samples come from `memory`.
struct RoundedPath {
  static constexpr int kSamples = 257;
  RoundedPath() = default;
  explicit RoundedPath(std::pmr::memory_resource* memory) : curve(memory) {}
  float radius = -1.f;   // what its corners were rounded to (< 0: not made yet)
  float fold = 0.f;      // rounded only where the path turned tighter than this somewhere
  bool changed = false;  // some corner was rounded (else the path itself is the answer)
  glm::vec2 loop{0.f};   // a closed path: how far the rounded curve runs on over one loop
  glm::vec2 end_direction[2] = {};  // an open path: where the rounded curve goes on past u = 0, 1
  // At the centre path's own samples, u = k/(kSamples−1): kSamples points once made (a world keeps
  // them only where `changed`; else none, and the path itself is read).
  std::pmr::vector<glm::vec2> curve;
};

// The tables are sized by kind (a driven or still object has none): their samples come from
// `memory`.
struct BakedMotion {
  static constexpr int kSamples = 257;
  BakedMotion() = default;
  explicit BakedMotion(std::pmr::memory_resource* memory)
      : offset(memory), angle(memory), recorded(memory), rounded(memory) {}
  // (The scalars first, together: the step reads all of them and only a few table entries.)
  MotionKind kind = MotionKind::kNone;
  float period = 1.f;
  glm::vec2 pivot{0.f};
  glm::vec2 centre0{0.f};                    // the lattice centre at rest
  float length = 0.f;                        // centre path length, px
  float turn = 0.f;                          // rotation: total |Δangle|
  bool closed = true;                        // end meets start: the loop wraps smoothly
  glm::vec2 start_direction{1.f, 0.f};       // centre motion direction at u = 0
  float start_turn = 0.f;                    // rotation: sign of the first turn (+1/−1), 0 none
  glm::vec2 end_tangent[2] = {};             // tangent_at(0) and tangent_at(1) (fallback 0): where
                                             // an open path continues (centre_at beyond the ends)
  std::pmr::vector<glm::vec2> offset;        // translation: kSamples, vs u (uniform in arc length)
  std::pmr::vector<float> angle;             // rotation: kSamples, vs u (uniform in |Δangle|)
  std::pmr::vector<TimingTable> recorded;    // the performer's timing, where it has one
  RoundedPath rounded;                       // for arcs, made when first asked (round_corners)

  // The performer's timing (uniform where the recording has none). O(1).
  const TimingTable& timing() const {
    static const TimingTable uniform = uniform_timing();
    return recorded.empty() ? uniform : recorded.front();
  }
};

// Builds `motion` for an object whose lattice centre rests at `centre0`, its scratch (a sorted copy
// of the samples) from `scratch`. Fails with kInvalidArgument naming the sample on a non-finite
// value, leaving `out` as it was. Allocates from `scratch` and, for the tables, out's memory (and
// the message on failure).
Status bake_motion(const Motion& motion, glm::vec2 centre0, BakedMotion& out,
                   std::pmr::memory_resource* scratch = std::pmr::get_default_resource());

// The rigid frame at parameter u ∈ [0,1] (clamped). O(1). (Inline: arcs and the time warp ask
// for many path points per step.)
inline __attribute__((always_inline)) Rigid2 frame_at(const BakedMotion& m, float u) {
  switch (m.kind) {
    case MotionKind::kTranslation: return {0.f, lerp_table<BakedMotion::kSamples>(m.offset.data(), u)};
    case MotionKind::kRotation: return about_pivot(lerp_table<BakedMotion::kSamples>(m.angle.data(), u), m.pivot);
    default: return {};
  }
}
// The centre at parameter u; outside [0,1] a closed path wraps, an open one continues along its
// end tangent. O(1).
inline __attribute__((always_inline)) glm::vec2 centre_at(const BakedMotion& m, float u) {
  if (!std::isfinite(u)) u = 0.f;
  if (u >= 0.f && u <= 1.f) return apply(frame_at(m, u), m.centre0);
  if (m.closed) {
    u -= std::floor(u);
    return apply(frame_at(m, u), m.centre0);
  }
  const float end = u < 0.f ? 0.f : 1.f;
  const glm::vec2 c = apply(frame_at(m, end), m.centre0);
  const glm::vec2 t = m.end_tangent[u < 0.f ? 0 : 1];
  return c + (u - end) * m.length * t;
}
// The rounded centre path (m.rounded, made) at parameter u; outside [0,1] a closed path runs on
// by whole loops, an open one along its rounded end directions. O(1).
inline __attribute__((always_inline)) glm::vec2 rounded_at(const BakedMotion& m, float u) {
  const RoundedPath& r = m.rounded;
  if (!std::isfinite(u)) u = 0.f;
  if (u >= 0.f && u <= 1.f) return lerp_table<RoundedPath::kSamples>(r.curve.data(), u);
  if (m.closed) {
    const float loops = std::floor(u);
    return lerp_table<RoundedPath::kSamples>(r.curve.data(), u - loops) + loops * r.loop;
  }
  return u < 0.f ? r.curve.front() + u * m.length * r.end_direction[0]
                 : r.curve.back() + (u - 1.f) * m.length * r.end_direction[1];
}
// Unit direction of the centre's motion at u, or `fallback` where it does not move. O(1).
glm::vec2 tangent_at(const BakedMotion& m, float u, glm::vec2 fallback);

// Monotone inverse of a table f sampled evenly over x ∈ [0,1] with f(0) = 0, f(1) = 1:
// inv sampled evenly over y. O(N).
template <std::size_t N>
void invert_monotone(const std::array<float, N>& f, std::array<float, N>& inv);

}  // namespace toonamp::detail
