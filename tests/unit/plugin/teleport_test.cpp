// Teleport and reset: a driven object put somewhere else moves its whole state with it, so
// nothing smears and no trail crosses the jump; a reset leaves the rest shape standing still.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "driven_ball.h"

namespace toonamp {
namespace {

const glm::vec2 kRest{100.f, 300.f};
constexpr float kRadius = 40.f, kSize = 2.f * kRadius;

struct JumpRun {
  float farthest = 0.f;       // from the frame after the jump: a point's distance from the ball's new place
  float longest_trail = 0.f;  // the longest trail segment, all along
  std::vector<glm::vec2> outline;  // after the jump, moved back by it
};

// The game drives the ball at 1190 px/s, then puts it 10 000 px away at 1 s and drives on.
// `how`: 0 set_transform (the world finds the jump), 1 teleport(), 2 set_transform with
// detection off, 3 no jump at all. `warp`: the time warp on too (it draws the outline from
// where the ball was a moment ago: at this speed up to 190 px behind it by design).
JumpRun drive_and_jump(int how, bool warp = false) {
  WorldSettings settings;
  if (how == 2) settings.teleport_distance = 0.f;
  World w(settings);
  ObjectId id;
  AmplifierSettings amps = test::every_amplifier();
  if (!warp) amps.time_warp.enabled = false;
  EXPECT_TRUE(w.create_object(test::driven_ball(kRest, kRadius, amps), id).ok());
  JumpRun run;
  for (int frame = 1; frame <= 120; ++frame) {
    const float t = float(frame) / 60.f;
    const glm::vec2 at = glm::vec2(1190.f * t, 0.f) + (frame > 60 && how != 3 ? glm::vec2(10000.f, 2500.f) : glm::vec2(0.f));
    const Rigid2 game{0.5f * t, at};
    if (frame == 61 && how == 1) {
      EXPECT_TRUE(w.teleport(id, game).ok());
    } else {
      EXPECT_TRUE(w.set_transform(id, game).ok());
    }
    w.step(1.f / 60.f);
    float here = 0.f;
    for (glm::vec2 p : w.deformed_stroke(id, 0)) here = std::max(here, glm::length(p - (kRest + at)));
    if (frame > 61) run.farthest = std::max(run.farthest, here);
    if (frame > 61) {  // where it is against where it would be had the game not jumped
      const glm::vec2 jump = how != 3 ? glm::vec2(10000.f, 2500.f) : glm::vec2(0.f);
      for (glm::vec2 p : w.deformed_stroke(id, 0)) run.outline.push_back(p - jump);
    }
    for (const Trail& trail : w.trails(id))
      for (std::size_t k = 1; k < trail.points.size(); ++k)
        run.longest_trail = std::max(run.longest_trail, glm::length(trail.points[k] - trail.points[k - 1]));
  }
  return run;
}

// Every amplifier but the time warp (see drive_and_jump).
TEST(Teleport, AJumpOfTenThousandPixelsDoesNotSmear) {
  for (const int how : {0, 1}) {
    const JumpRun run = drive_and_jump(how);
    EXPECT_LE(run.farthest, 2.f * kSize) << (how == 0 ? "set_transform" : "teleport");
    EXPECT_LE(run.longest_trail, kSize) << (how == 0 ? "set_transform" : "teleport");
    std::printf("%s: points at most %.1f px from the new place, trail segments at most %.1f px\n",
                how == 0 ? "jump found" : "teleport()", run.farthest, run.longest_trail);
  }
}

TEST(Teleport, WithEveryAmplifierTheJumpChangesNothingButThePlace) {
  const JumpRun still = drive_and_jump(3, true);
  for (const int how : {0, 1}) {
    const JumpRun run = drive_and_jump(how, true);
    ASSERT_EQ(run.outline.size(), still.outline.size());
    float apart = 0.f;
    for (std::size_t i = 0; i < run.outline.size(); ++i) apart = std::max(apart, glm::length(run.outline[i] - still.outline[i]));
    EXPECT_LE(apart, 2.f * kSize);
    EXPECT_LE(run.longest_trail, kSize);
    std::printf("every amplifier, %s: %.2f px from the run without the jump, trail segments at most %.1f px\n",
                how == 0 ? "jump found" : "teleport()", apart, run.longest_trail);
  }
}

TEST(Teleport, WithDetectionOffTheSameJumpSmears) {
  // What the two tests above guard against: the jump swept as motion.
  const JumpRun run = drive_and_jump(2);
  EXPECT_GT(run.farthest, 10.f * kSize);
}

TEST(Teleport, CountsAndKeepsItsPlace) {
  World w;
  ObjectId id;
  ASSERT_TRUE(w.create_object(test::driven_ball(kRest, kRadius), id).ok());
  w.step(1.f / 60.f);
  ASSERT_TRUE(w.teleport(id, Rigid2{0.f, {5000.f, 0.f}}).ok());
  EXPECT_EQ(w.stats().teleports, 1u);
  // Read at once, before a step: already there.
  for (glm::vec2 p : w.deformed_stroke(id, 0)) EXPECT_NEAR(glm::length(p - (kRest + glm::vec2(5000.f, 0.f))), kRadius, 1e-2f);
  for (int k = 0; k < 30; ++k) w.step(1.f / 60.f);
  for (glm::vec2 p : w.deformed_stroke(id, 0)) EXPECT_NEAR(glm::length(p - (kRest + glm::vec2(5000.f, 0.f))), kRadius, 1e-2f);
}

TEST(Teleport, ANonFiniteTransformIsRefusedAndChangesNothing) {
  World w;
  ObjectId id;
  ASSERT_TRUE(w.create_object(test::driven_ball(kRest, kRadius, test::every_amplifier()), id).ok());
  for (int k = 1; k <= 20; ++k) {
    ASSERT_TRUE(w.set_transform(id, Rigid2{0.f, {10.f * float(k), 0.f}}).ok());
    w.step(1.f / 60.f);
  }
  const auto before = std::vector<glm::vec2>(w.deformed_stroke(id, 0).begin(), w.deformed_stroke(id, 0).end());
  for (const Rigid2 bad : {Rigid2{NAN, {0.f, 0.f}}, Rigid2{0.f, {INFINITY, 0.f}}, Rigid2{0.f, {0.f, NAN}}}) {
    const Status s = w.teleport(id, bad);
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
    EXPECT_NE(s.message().find("not finite"), std::string::npos) << s.message();
  }
  EXPECT_EQ(w.stats().teleports, 0u);
  const auto after = w.deformed_stroke(id, 0);
  ASSERT_EQ(after.size(), before.size());
  for (std::size_t i = 0; i < after.size(); ++i) EXPECT_EQ(after[i], before[i]);
  EXPECT_EQ(w.teleport(ObjectId{7, 1}, Rigid2{}).code(), StatusCode::kNotFound);
}

TEST(Reset, LeavesTheRestShapeStandingStill) {
  World w;
  ObjectId id;
  const ObjectDesc desc = test::driven_ball(kRest, kRadius, test::every_amplifier());
  ASSERT_TRUE(w.create_object(desc, id).ok());
  Rigid2 game{};
  for (int k = 1; k <= 40; ++k) {  // a fast run that leaves the ball wobbling
    game = Rigid2{0.f, {20.f * float(k), 0.f}};
    ASSERT_TRUE(w.set_transform(id, game).ok());
    w.step(1.f / 60.f);
  }
  float wobble = 0.f;
  for (std::size_t i = 0; i < desc.strokes[0].points.size(); ++i)
    wobble = std::max(wobble, glm::length(w.deformed_stroke(id, 0)[i] - (desc.strokes[0].points[i].position + game.translation)));
  EXPECT_GT(wobble, 1.f);  // else the test shows nothing
  ASSERT_TRUE(w.reset(id).ok());
  for (int k = 0; k < 60; ++k) {  // the game holds the ball still
    w.step(1.f / 60.f);
    const auto s = w.deformed_stroke(id, 0);
    for (std::size_t i = 0; i < s.size(); ++i)
      ASSERT_LT(glm::length(s[i] - (desc.strokes[0].points[i].position + game.translation)), 0.05f) << "frame " << k;
    EXPECT_TRUE(w.trails(id).empty());
  }
  EXPECT_EQ(w.reset(ObjectId{}).code(), StatusCode::kNotFound);
}

}  // namespace
}  // namespace toonamp
