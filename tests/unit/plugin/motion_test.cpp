// Motion: rigid transforms, and recordings baked into arc-length and timing tables.
#include <gtest/gtest.h>

#include <cmath>

#include "scene_helpers.h"

namespace toonamp {
namespace {

TEST(Motion, RigidTransformsComposeAndInvert) {
  const Rigid2 a = about_pivot(0.6f, {10.f, -4.f}, {3.f, 7.f}), b{-1.1f, {5.f, 2.f}};
  const glm::vec2 p{12.f, 9.f};
  EXPECT_NEAR(glm::length(apply(compose(a, b), p) - apply(a, apply(b, p))), 0.f, 1e-4f);
  EXPECT_NEAR(glm::length(apply(inverse(a), apply(a, p)) - p), 0.f, 1e-4f);
  // About a pivot: the pivot stays put.
  EXPECT_NEAR(glm::length(apply(about_pivot(2.f, {10.f, -4.f}), {10.f, -4.f}) - glm::vec2(10.f, -4.f)), 0.f, 1e-4f);
}

TEST(Motion, TranslationIsEvaluatedByArcLengthWithTheRecordedTiming) {
  // An L-shaped path: 100 px right in 1 s, a 1 s hold, 100 px down in 0.25 s.
  World w;
  ObjectDesc d;
  d.strokes = test::square({0.f, 0.f}, 20.f);
  d.motion.kind = MotionKind::kTranslation;
  d.motion.translation = {{0.f, {0.f, 0.f}}, {1.f, {100.f, 0.f}}, {2.f, {100.f, 0.f}}, {2.25f, {100.f, 100.f}}};
  ObjectId id;
  ASSERT_TRUE(w.create_object(d, id).ok());
  const float h = w.settings().fixed_dt;
  for (int k = 0; k < 60; ++k) w.step(h);  // 0.5 s: halfway along the first leg
  EXPECT_NEAR(w.path_parameter(id), 0.25f, 2e-3f);
  EXPECT_NEAR(test::centroid(w.lattice(id)).x, 50.f, 0.5f);
  for (int k = 0; k < 120; ++k) w.step(h);  // 1.5 s: in the hold
  EXPECT_NEAR(w.path_parameter(id), 0.5f, 2e-3f);
  for (int k = 0; k < 75; ++k) w.step(h);  // 2.125 s: halfway down the second leg
  EXPECT_NEAR(test::centroid(w.lattice(id)).y, 50.f, 1.f);
  ASSERT_EQ(w.path(id).size(), 257u);
  EXPECT_NEAR(glm::length(w.path(id).back() - glm::vec2(100.f, 100.f)), 0.f, 1e-3f);
  EXPECT_EQ(w.motion(id)->translation.size(), 4u);
}

TEST(Motion, RotationTurnsAboutThePivot) {
  World w;
  ObjectDesc d;
  d.strokes = test::square({50.f, 0.f}, 20.f);
  d.motion = test::rotation({0.f, test::kPi / 2.f}, {0.f, 0.f}, 1.f);
  ObjectId id;
  ASSERT_TRUE(w.create_object(d, id).ok());
  for (int k = 0; k < 60; ++k) w.step(1.f / 120.f);  // half a turn of 90°
  const glm::vec2 c = test::centroid(w.lattice(id));
  EXPECT_NEAR(std::atan2(c.y, c.x), test::kPi / 4.f, 2e-3f);
  EXPECT_NEAR(glm::length(c), 50.f, 0.05f);
}

TEST(Motion, OddRecordingsAreAcceptedAndBadOnesRefused) {
  World w;
  ObjectId id;
  for (const std::vector<TranslationSample>& s :
       {std::vector<TranslationSample>{{0.f, {5.f, 5.f}}},                        // one sample
        std::vector<TranslationSample>{{1.f, {0.f, 0.f}}, {1.f, {10.f, 0.f}}},   // same time
        std::vector<TranslationSample>{{2.f, {0.f, 0.f}}, {0.f, {10.f, 0.f}}},   // unsorted
        std::vector<TranslationSample>{{0.f, {3.f, 3.f}}, {1.f, {3.f, 3.f}}}}) { // zero length
    ObjectDesc d;
    d.motion.kind = MotionKind::kTranslation;
    d.motion.translation.assign(s.begin(), s.end());
    ASSERT_TRUE(w.create_object(d, id).ok());
    for (int k = 0; k < 30; ++k) w.step(1.f / 30.f);
    EXPECT_TRUE(test::all_finite(w.lattice(id)));
  }
  ObjectDesc bad;
  bad.motion.kind = MotionKind::kRotation;
  bad.motion.rotation = {{0.f, 0.f}, {1.f, NAN}};
  const Status s = w.create_object(bad, id);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("rotation[1]"), std::string::npos);
  bad.motion.rotation = {};
  bad.motion.period = -1.f;
  EXPECT_EQ(w.create_object(bad, id).code(), StatusCode::kInvalidArgument);
}

TEST(Motion, UniformTimingIsTheIdentity) {
  const TimingTable t = uniform_timing();
  for (float x : {0.f, 0.1f, 0.5f, 0.99f, 1.f}) {
    EXPECT_FLOAT_EQ(t.u_at(x), x);
    EXPECT_FLOAT_EQ(t.tau_at(x), x);
  }
}

}  // namespace
}  // namespace toonamp
