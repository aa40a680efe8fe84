// Game mode at any frame rate: with no amplifier the object is drawn exactly where the game put
// it; with every amplifier on, frames at the same moment agree across frame rates.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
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

// The drive at 240, 144, 60 and 30 Hz with these amplifiers: per rate, the outline at every 1/6 s
// (a frame of every rate), and how many times a guard stepped in.
struct Runs {
  std::vector<std::vector<glm::vec2>> at[4];
  std::uint64_t guard_events[4] = {};
};
constexpr int kRates[] = {240, 144, 60, 30};

Runs drive_round_the_bend(const AmplifierSettings& amps) {
  Runs runs;
  for (int r = 0; r < 4; ++r) {
    World w;
    ObjectId id;
    EXPECT_TRUE(w.create_object(test::driven_ball(kRest, kRadius, amps), id).ok());
    // The game places the ball when it spawns it, at time 0.
    EXPECT_TRUE(w.set_transform(id, round_the_bend(0.0)).ok());
    w.step(0.f);
    double t = 0.0;
    int next = 1;
    for (const float dt : frames(kRates[r], 4.0)) {
      t += double(dt);
      EXPECT_TRUE(w.set_transform(id, round_the_bend(t)).ok());
      w.step(dt);
      if (std::fabs(t - double(next) / 6.0) < 1e-6) {
        const auto s = w.deformed_stroke(id, 0);
        runs.at[r].emplace_back(s.begin(), s.end());
        ++next;
      }
    }
    EXPECT_EQ(runs.at[r].size(), 24u) << kRates[r] << " Hz";
    runs.guard_events[r] = w.stats().guard_events;
  }
  return runs;
}

// How far apart rate r's outlines are from 240 Hz's at the same moments, at most.
float apart_from_240(const Runs& runs, int r) {
  float worst = 0.f;
  for (std::size_t m = 0; m < runs.at[0].size() && m < runs.at[r].size(); ++m)
    for (std::size_t i = 0; i < runs.at[0][m].size(); ++i)
      worst = std::max(worst, glm::length(runs.at[r][m][i] - runs.at[0][m][i]));
  return worst;
}

TEST(NoLag, WithAmplifiersOnFramesAtOneMomentAgreeAcrossRates) {
  // Every amplifier; the common pairs a game turns on; each one alone.
  struct Case {
    const char* name;
    AmplifierSettings amps;
  };
  std::vector<Case> cases{{"every amplifier", test::every_amplifier()}};
  AmplifierSettings jelly;
  jelly.follow_through.enabled = jelly.squash_stretch.enabled = true;
  cases.push_back({"follow-through + squash & stretch", jelly});
  AmplifierSettings no_arcs = test::every_amplifier();
  no_arcs.arcs.enabled = false;
  cases.push_back({"every amplifier but arcs", no_arcs});
  for (int k = 0; k < 7; ++k) {
    AmplifierSettings a;
    a.staging.threshold = 1.f;
    const char* names[] = {"slow-in/out", "squash & stretch", "follow-through", "arcs", "anticipation", "staging",
                           "time warp"};
    bool* on[] = {&a.slow_in_out.enabled, &a.squash_stretch.enabled, &a.follow_through.enabled, &a.arcs.enabled,
                  &a.anticipation.enabled, &a.staging.enabled, &a.time_warp.enabled};
    *on[k] = true;
    cases.push_back({names[k], a});
  }
  const float size = 2.f * kRadius;
  for (const Case& c : cases) {
    const Runs runs = drive_round_the_bend(c.amps);
    for (int r = 0; r < 4; ++r)
      // A smooth drive: no guard had to step in (its corrections are discrete events, which inputs
      // sampled at other moments meet at other steps). Before the follow-through anchor grew with
      // the lattice, a ball pinned at its centre sheared the cells beside the pin flat on this
      // bend, and with squash & stretch the guard's repairs popped it open at different steps at
      // different rates (27 % apart at 144 Hz).
      EXPECT_EQ(runs.guard_events[r], 0u) << c.name << ", " << kRates[r] << " Hz";
    for (int r = 1; r < 4; ++r) {
      const float worst = apart_from_240(runs, r);
      EXPECT_LT(worst, 0.01f * size) << c.name << ", " << kRates[r] << " Hz against 240 Hz";
      std::printf("%s, %d Hz against 240 Hz: %.3f px apart at most (%.2f %% of the ball)\n", c.name, kRates[r],
                  worst, 100.f * worst / size);
    }
  }
}

}  // namespace
}  // namespace toonamp
