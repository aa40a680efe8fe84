// Impacts: a ball the game's physics drops on a floor squashes at each bounce against the floor,
// keeps its area, and is back at rest within the recovery time.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "driven_ball.h"

namespace toonamp {
namespace {

const glm::vec2 kRest{200.f, 100.f};
constexpr float kRadius = 40.f, kFloor = 500.f;  // y grows down: the floor is below

struct Extent {
  float width = 0.f, height = 0.f, bottom = 0.f;
};
Extent extent(std::span<const glm::vec2> p) {
  float x0 = 1e9f, x1 = -1e9f, y0 = 1e9f, y1 = -1e9f;
  for (glm::vec2 q : p) x0 = std::min(x0, q.x), x1 = std::max(x1, q.x), y0 = std::min(y0, q.y), y1 = std::max(y1, q.y);
  return {x1 - x0, y1 - y0, y1};
}

struct Bounce {
  double at = 0.0;         // s
  float speed = 0.f;       // px/s into the floor
  float least_height = 1e9f, widest = 0.f;
  double back_at = -1.0;   // when the outline was last off its rest height by more than 0.5 %
  double next = 1e9;       // the next bounce
};

// Drops the ball from 300 px above the floor (gravity 2000 px/s², restitution 0.7) for 3 s at
// 60 Hz; the game calls impact() on each bounce. Returns the bounces and the worst area error.
std::vector<Bounce> drop(const AmplifierSettings& amps, float& worst_area) {
  World w;
  ObjectId id;
  EXPECT_TRUE(w.create_object(test::driven_ball(kRest, kRadius, amps), id).ok());
  const float rest_area = test::outline_area(w.deformed_stroke(id, 0));
  const float rest_height = extent(w.deformed_stroke(id, 0)).height;
  float y = kFloor - kRadius - 300.f, vy = 0.f;
  std::vector<Bounce> bounces;
  worst_area = 0.f;
  const float dt = 1.f / 60.f;
  for (int frame = 1; frame <= 180; ++frame) {
    vy += 2000.f * dt;
    y += vy * dt;
    bool hit = false;
    if (y + kRadius > kFloor && vy > 0.f) {
      y = kFloor - kRadius;
      if (!bounces.empty()) bounces.back().next = frame * dt;
      bounces.push_back({frame * dt, vy});
      vy = -0.7f * vy;
      hit = true;
    }
    EXPECT_TRUE(w.set_transform(id, Rigid2{0.f, {0.f, y - kRest.y}}).ok());
    if (hit) {
      EXPECT_TRUE(w.impact(id, {0.f, -1.f}, bounces.back().speed).ok());
    }
    w.step(dt);
    const auto outline = w.deformed_stroke(id, 0);
    worst_area = std::max(worst_area, std::fabs(test::outline_area(outline) / rest_area - 1.f));
    const Extent e = extent(outline);
    if (!bounces.empty()) {
      Bounce& b = bounces.back();
      b.least_height = std::min(b.least_height, e.height), b.widest = std::max(b.widest, e.width);
      if (std::fabs(e.height / rest_height - 1.f) > 0.005f) b.back_at = frame * dt;
      if (hit && !amps.follow_through.enabled) {  // (follow-through lets the ball sink in and lift on its own)
        EXPECT_NEAR(e.bottom, kFloor + 1.f, 1.5f) << "the side that touched stays on the floor";
      }
    }
  }
  return bounces;
}

TEST(Impact, ADroppedBallSquashesAtEachBounceKeepsItsAreaAndRecovers) {
  AmplifierSettings amps;  // the impact alone (on by default)
  float worst_area = 0.f;
  const auto bounces = drop(amps, worst_area);
  ASSERT_GE(bounces.size(), 3u);
  const float rest = 2.f * kRadius + 2.f;  // the outline with its width
  for (const Bounce& b : bounces) {
    if (b.speed < 300.f) continue;  // the last little hops: squash below a pixel
    const float expect = impact::squash_for(amps.impact, b.speed);
    EXPECT_LT(b.least_height, rest * (1.f - 0.8f * expect)) << "bounce at " << b.at << " s, " << b.speed << " px/s";
    EXPECT_GT(b.widest, rest * (1.f + 0.5f * expect)) << "bounce at " << b.at << " s";
    if (b.next - b.at > amps.impact.recovery + 0.05) {  // not cut short by the next bounce
      EXPECT_LE(b.back_at - b.at, amps.impact.recovery + 1e-3) << "bounce at " << b.at << " s";
    }
    std::printf("bounce at %.2f s, %4.0f px/s: height %.1f of %.1f, width %.1f, back after %.3f s\n", b.at, b.speed,
                b.least_height, rest, b.widest, b.back_at - b.at);
  }
  EXPECT_LT(worst_area, 0.02f);
  std::printf("area within %.3f %% of rest\n", 100.f * worst_area);
}

TEST(Impact, ProfileEndsAtTheRecoveryTime) {
  ImpactSettings s;
  EXPECT_FLOAT_EQ(impact::profile(s, 0.3f, 0.f), 0.3f);
  EXPECT_EQ(impact::profile(s, 0.3f, s.recovery), 0.f);
  EXPECT_LT(std::fabs(impact::profile(s, 0.3f, 0.95f * s.recovery)), 0.3f * 1e-3f);
  float least = 0.f;  // the overshoot: a stretch on the way back
  for (int k = 0; k < 100; ++k) least = std::min(least, impact::profile(s, 0.3f, s.recovery * float(k) / 100.f));
  EXPECT_LT(least, -0.02f);
  s.wobble = 0.f;
  for (int k = 0; k < 100; ++k) EXPECT_GE(impact::profile(s, 0.3f, s.recovery * float(k) / 100.f), 0.f);
}

TEST(Impact, BadInputIsRefusedAndChangesNothing) {
  World a, b;
  ObjectId ia, ib;
  ASSERT_TRUE(a.create_object(test::driven_ball(kRest, kRadius), ia).ok());
  ASSERT_TRUE(b.create_object(test::driven_ball(kRest, kRadius), ib).ok());
  for (const auto& [normal, speed] : {std::pair{glm::vec2(0.f), 900.f}, std::pair{glm::vec2(NAN, 1.f), 900.f},
                                      std::pair{glm::vec2(0.f, -1.f), float(INFINITY)}}) {
    const Status s = a.impact(ia, normal, speed);
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
    EXPECT_FALSE(s.message().empty());
  }
  EXPECT_EQ(a.stats().impacts, 0u);
  EXPECT_TRUE(a.impact(ia, {0.f, -1.f}, -5.f).ok());  // moving away: nothing to squash
  EXPECT_EQ(a.stats().impacts, 0u);
  for (int k = 0; k < 30; ++k) {
    a.step(1.f / 60.f), b.step(1.f / 60.f);
    const auto pa = a.deformed_stroke(ia, 0), pb = b.deformed_stroke(ib, 0);
    for (std::size_t i = 0; i < pa.size(); ++i) ASSERT_EQ(pa[i], pb[i]);
  }
  EXPECT_EQ(a.impact(ObjectId{}, {0.f, -1.f}, 1.f).code(), StatusCode::kNotFound);
}

}  // namespace
}  // namespace toonamp
