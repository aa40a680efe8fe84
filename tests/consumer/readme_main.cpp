// The README's "API in 20 lines", compiled as a game would and checked: a driven ball that
// jumps, falls and lands gets squashed and stretched, lags with follow-through, and trails at
// speed. The README's own lines are included from readme_setup.inc / readme_frame.inc.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <toonamp/toonamp.h>

namespace {

// What the example assumes the game has: a ball's outline, and somewhere to draw.
std::vector<toonamp::Stroke> ball_outline() {
  toonamp::Stroke circle;
  for (int k = 0; k <= 32; ++k) {
    const float a = 6.2831853f * static_cast<float>(k) / 32.f;
    circle.points.push_back({.position = {40.f * std::cos(a), 40.f * std::sin(a)}, .width = 4.f});
  }
  return {circle};
}

struct Drawn {
  float min_x = 1e9f, max_x = -1e9f, min_y = 1e9f, max_y = -1e9f;
  bool finite = true;
};

}  // namespace

int main() {
  const std::vector<toonamp::Stroke> my_strokes = ball_outline();
  glm::vec2 player_position{0.f, 0.f};
  bool jump_pressed = false;
  const float dt = 1.f / 60.f;
  Drawn drawn;
  auto draw = [&](std::span<const glm::vec2> points) {
    for (glm::vec2 p : points) {
      drawn.finite = drawn.finite && std::isfinite(p.x) && std::isfinite(p.y);
      drawn.min_x = std::min(drawn.min_x, p.x), drawn.max_x = std::max(drawn.max_x, p.x);
      drawn.min_y = std::min(drawn.min_y, p.y), drawn.max_y = std::max(drawn.max_y, p.y);
    }
  };
  std::size_t trail_segments = 0;
  auto draw_trail = [&](std::span<const glm::vec2> points, float width) {
    trail_segments += points.size() > 1 && width > 0.f ? points.size() - 1 : 0;
  };

#include "readme_setup.inc"

  // A jump every second: up at 900 px/s (y down), gravity 2400 px/s², a floor at y = 0.
  float height = 0.f, speed = 0.f;
  float most_stretch = 1.f, most_squash = 1.f;
  int frames = 0;
  for (; frames < 180; ++frames) {
    jump_pressed = frames % 60 == 0;
    if (jump_pressed) speed = -900.f;
    speed += 2400.f * dt;
    height = std::min(0.f, height + speed * dt);
    if (height == 0.f && speed > 0.f) speed = 0.f;
    player_position = {0.f, height};
    drawn = {};

#include "readme_frame.inc"

    const float ratio = (drawn.max_y - drawn.min_y) / (drawn.max_x - drawn.min_x);
    most_stretch = std::max(most_stretch, ratio);
    most_squash = std::min(most_squash, ratio);
    if (!drawn.finite) {
      std::fprintf(stderr, "readme example: frame %d drew a non-finite point\n", frames);
      return 1;
    }
  }
  // What the example promises: stretched when fast, trails above a speed, and the library it
  // was compiled against. Only then the line the consumer tests look for.
  bool ok = true;
  if (most_stretch < 1.05f) std::fprintf(stderr, "readme example: the ball never stretched\n"), ok = false;
  if (trail_segments == 0) std::fprintf(stderr, "readme example: no trail was drawn\n"), ok = false;
  if (std::string(toonamp::version()) != TOONAMP_VERSION_STRING) {
    std::fprintf(stderr, "readme example: linked %s, compiled against %s\n", toonamp::version(), TOONAMP_VERSION_STRING);
    ok = false;
  }
  std::printf("readme example %s (toonamp %s): %d frames, tallest/wide %.3f, flattest %.3f, %zu trail segments\n",
              ok ? "OK" : "FAILED", toonamp::version(), frames, most_stretch, most_squash, trail_segments);
  return ok ? 0 : 1;
}
