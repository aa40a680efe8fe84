// The README's "API in 20 lines", compiled and run: a driven ball that squashes, follows
// through, anticipates and leaves trails while a game moves it.
#include <gtest/gtest.h>

#include <cmath>

#include "toonamp/toonamp.h"

namespace {

std::vector<toonamp::Stroke> circle_strokes() {
  toonamp::Stroke s;
  for (int i = 0; i <= 32; ++i) {
    const float a = 6.2831853f * static_cast<float>(i) / 32.f;
    s.points.push_back({{100.f + 30.f * std::cos(a), 100.f + 30.f * std::sin(a)}, 4.f});
  }
  return {s};
}

TEST(ReadmeExample, DrivenBallGetsJuice) {
  toonamp::World world;
  toonamp::ObjectDesc ball;
  ball.strokes = circle_strokes();
  ball.motion.kind = toonamp::MotionKind::kDriven;
  ball.amplifiers.squash_stretch.enabled = true;
  ball.amplifiers.follow_through.enabled = true;
  ball.amplifiers.staging.enabled = true;
  toonamp::ObjectId id;
  ASSERT_TRUE(world.create_object(ball, id).ok());

  std::size_t trails_seen = 0;
  float widest = 0.f;
  for (int frame = 0; frame < 120; ++frame) {
    const float t = static_cast<float>(frame) / 60.f;
    const glm::vec2 player_position{600.f * t, 0.f};  // 600 px/s to the right
    ASSERT_TRUE(world.set_transform(id, {.angle = 0.f, .translation = player_position}).ok());
    if (frame == 30) {
      ASSERT_TRUE(world.anticipate(id, {0.f, -1.f}, 0.15f).ok());
    }
    world.step(1.f / 60.f);
    ASSERT_EQ(world.stroke_count(id), 1u);
    float lo = 1e9f, hi = -1e9f;
    for (const glm::vec2 p : world.deformed_stroke(id, 0)) {
      ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y));
      lo = std::min(lo, p.x), hi = std::max(hi, p.x);
    }
    widest = std::max(widest, hi - lo);
    trails_seen += world.trails(id).size();
  }
  EXPECT_GT(widest, 64.f + 4.f) << "moving fast, the ball stretches along its motion";
  EXPECT_GT(trails_seen, 0u) << "above the staging threshold there are speed lines";
}

}  // namespace
