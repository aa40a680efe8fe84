#pragma once
// A ball for the game-mode tests: a round outline (stroke 0) with hatching inside, so its cells
// are solid, driven by the game's transform.

#include <cmath>
#include <vector>

#include "scene_helpers.h"

namespace toonamp::test {

inline std::vector<Stroke> ball_strokes(glm::vec2 c, float radius) {
  std::vector<Stroke> s(1);
  for (int k = 0; k <= 48; ++k) {
    const float a = 2.f * kPi * float(k) / 48.f;
    s[0].points.push_back({c + radius * glm::vec2(std::cos(a), std::sin(a)), 2.f});
  }
  for (int row = -2; row <= 2; ++row) {
    Stroke line;
    const float y = radius * 0.35f * float(row), half = std::sqrt(radius * radius - y * y) * 0.9f;
    for (int i = 0; i <= 6; ++i) line.points.push_back({c + glm::vec2(-half + 2.f * half * float(i) / 6.f, y), 2.f});
    s.push_back(line);
  }
  return s;
}

// Every amplifier that acts in game mode, on (trails shown at any speed).
inline AmplifierSettings every_amplifier() {
  AmplifierSettings a;
  a.slow_in_out.enabled = a.squash_stretch.enabled = a.follow_through.enabled = a.arcs.enabled = true;
  a.anticipation.enabled = a.staging.enabled = a.time_warp.enabled = true;
  a.staging.threshold = 1.f;
  return a;
}

inline ObjectDesc driven_ball(glm::vec2 c, float radius, const AmplifierSettings& amps = {}) {
  ObjectDesc d;
  d.strokes = ball_strokes(c, radius);
  d.motion.kind = MotionKind::kDriven;
  d.amplifiers = amps;
  return d;
}

// The polygon area of a closed outline.
inline float outline_area(std::span<const glm::vec2> p) {
  double a = 0.0;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) a += double(p[i].x) * p[i + 1].y - double(p[i + 1].x) * p[i].y;
  return float(std::abs(a) * 0.5);
}

}  // namespace toonamp::test
