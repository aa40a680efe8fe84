// Game mode at any frame rate: with no amplifier the object is drawn exactly where the game put
// it; with every amplifier on, frames at the same moment agree across frame rates.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "driven_ball.h"

namespace toonamp {
namespace {

const glm::vec2 kRest{100.f, 300.f};
constexpr float kRadius = 40.f;

// Where the game has the ball at time t: 1190 px/s to the right, bobbing, turning.
Rigid2 game_at(double t) {
  const float s = float(t);
  const float x = s < 0.5f ? s * s : s - 0.25f;
  return {1.5f * s * s / (1.f + s), glm::vec2(1190.f * x, 60.f * std::sin(4.f * s) * s / (1.f + s))};
}

// The frame lengths of a run: a fixed rate, or (hz = 0) an irregular game.
std::vector<float> frames(int hz, double seconds) {
  std::vector<float> dt;
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> jitter(0.002f, 0.04f);
  for (double t = 0.0; t < seconds - 1e-9;) {
    dt.push_back(hz > 0 ? 1.f / float(hz) : jitter(rng));
    t += double(dt.back());
  }
  return dt;
}

TEST(NoLag, WithNoAmplifierTheBallIsWhereTheGamePutIt) {
  for (const int hz : {30, 60, 144, 240, 0}) {
    World w;
    ObjectId id;
    const ObjectDesc desc = test::driven_ball(kRest, kRadius);
    ASSERT_TRUE(w.create_object(desc, id).ok());
    double t = 0.0, worst = 0.0;
    for (const float dt : frames(hz, 2.0)) {
      t += double(dt);
      ASSERT_TRUE(w.set_transform(id, game_at(t)).ok());
      w.step(dt);
      const Rigid2 g = game_at(t);
      const Rigid2 placed = about_pivot(g.angle, kRest, g.translation);
      const auto drawn = w.deformed_stroke(id, 0);
      for (std::size_t i = 0; i < drawn.size(); ++i)
        worst = std::max(worst, double(glm::length(drawn[i] - apply(placed, desc.strokes[0].points[i].position))));
    }
    EXPECT_LE(worst, 0.05) << hz << " Hz (0: irregular frames)";
    std::printf("no amplifier, %d Hz: drawn at most %.4f px from the game's place\n", hz, worst);
  }
}

// A car driving round a bend: it pulls away over the first second, then runs at 480 px/s on a
// circle of 160 px, turning with it.
Rigid2 round_the_bend(double t) {
  const double turned = t < 1.0 ? 1.5 * t * t : 3.0 * t - 1.5;  // rad (3 rad/s after the start)
  const glm::vec2 on = glm::vec2(std::sin(float(turned)), 1.f - std::cos(float(turned))) * 160.f;
  return {float(turned), on};
}

TEST(NoLag, WithEveryAmplifierFramesAtOneMomentAgreeAcrossRates) {
  const int rates[] = {240, 144, 60, 30};
  std::vector<std::vector<glm::vec2>> at[4];  // per rate, per moment: the outline
  for (int r = 0; r < 4; ++r) {
    World w;
    ObjectId id;
    ASSERT_TRUE(w.create_object(test::driven_ball(kRest, kRadius, test::every_amplifier()), id).ok());
    // The game places the ball when it spawns it, at time 0.
    ASSERT_TRUE(w.set_transform(id, round_the_bend(0.0)).ok());
    w.step(0.f);
    double t = 0.0;
    int next = 1;
    for (const float dt : frames(rates[r], 4.0)) {
      t += double(dt);
      ASSERT_TRUE(w.set_transform(id, round_the_bend(t)).ok());
      w.step(dt);
      if (std::fabs(t - double(next) / 6.0) < 1e-6) {  // every 1/6 s: a frame of every rate
        const auto s = w.deformed_stroke(id, 0);
        at[r].emplace_back(s.begin(), s.end());
        ++next;
      }
    }
    ASSERT_EQ(at[r].size(), 24u) << rates[r] << " Hz";
    // A smooth drive: no guard had to step in (its corrections are discrete events, which inputs
    // sampled at other moments meet at other steps).
    EXPECT_EQ(w.stats().guard_events, 0u) << rates[r] << " Hz";
  }
  const float size = 2.f * kRadius;
  for (int r = 1; r < 4; ++r) {
    float worst = 0.f;
    for (std::size_t m = 0; m < at[0].size(); ++m) {
      float here = 0.f;
      for (std::size_t i = 0; i < at[0][m].size(); ++i) here = std::max(here, glm::length(at[r][m][i] - at[0][m][i]));
      worst = std::max(worst, here);
    }
    // Within 1 % of the ball (0.3 % measured at 30 Hz, the furthest from 240).
    EXPECT_LT(worst, 0.01f * size) << rates[r] << " Hz against 240 Hz";
    std::printf("every amplifier, %d Hz against 240 Hz: %.3f px apart at most (%.2f %% of the ball)\n", rates[r],
                worst, 100.f * worst / size);
  }
}

}  // namespace
}  // namespace toonamp
