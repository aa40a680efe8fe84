// Motion profiles: built-ins, monotone knots (no overshoot), fitting a sketch, baking.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "toonamp/profile.h"

namespace toonamp {
namespace {

TEST(Profile, BuiltIns) {
  const Profile bell = Profile::bell();
  EXPECT_NEAR(bell.evaluate(0.f), 0.f, 1e-6f);
  EXPECT_NEAR(bell.evaluate(1.f), 0.f, 1e-6f);
  EXPECT_NEAR(bell.evaluate(0.5f), 1.f, 1e-6f);
  EXPECT_NEAR(bell.evaluate(0.25f), 0.5f, 1e-3f);
  EXPECT_NEAR(bell.evaluate(0.3f), bell.evaluate(0.7f), 1e-5f);  // symmetric
  EXPECT_FLOAT_EQ(Profile::flat(0.3f).evaluate(0.77f), 0.3f);
  EXPECT_NEAR(Profile::ramp(0.f, 1.f).evaluate(0.25f), 0.25f, 1e-6f);
  EXPECT_EQ(Profile{}.evaluate(0.4f), 0.f);
}

TEST(Profile, MonotoneCubicDoesNotOvershoot) {
  // A step: classic cubic splines ring here; Fritsch–Carlson stays inside [0, 1] and monotone.
  const Profile p{{{0.f, 0.f}, {0.4f, 0.f}, {0.5f, 1.f}, {1.f, 1.f}}};
  float prev = -1.f;
  for (int i = 0; i <= 1000; ++i) {
    const float v = p.evaluate(float(i) / 1000.f);
    EXPECT_GE(v, 0.f);
    EXPECT_LE(v, 1.f);
    EXPECT_GE(v, prev - 1e-6f);
    prev = v;
  }
  // It interpolates the knots.
  EXPECT_FLOAT_EQ(p.evaluate(0.5f), 1.f);
  EXPECT_FLOAT_EQ(p.evaluate(0.4f), 0.f);
}

TEST(Profile, UnsortedAndOutOfRangeKnotsAreTolerated) {
  const Profile p{{{1.f, 0.f}, {0.f, 0.f}, {0.5f, 3.f}, {NAN, 0.2f}}};
  for (float u : {0.f, 0.2f, 0.5f, 0.9f}) {
    const float v = p.evaluate(u);
    EXPECT_TRUE(std::isfinite(v));
    EXPECT_LE(v, 1.f);
  }
}

TEST(Profile, FitFromASketchedPolyline) {
  // A shaky sketch of a bell, with a backwards wobble, 200 points.
  std::vector<glm::vec2> sketch;
  for (int i = 0; i <= 200; ++i) {
    const float u = float(i) / 200.f;
    const float s = std::sin(3.14159265f * u);
    sketch.push_back({u + (i % 7 == 3 ? -0.01f : 0.f), s * s + 0.005f * std::sin(float(i))});
  }
  Profile p;
  ASSERT_TRUE(fit_profile(sketch, p).ok());
  EXPECT_LE(p.knots.size(), 12u);
  EXPECT_GE(p.knots.size(), 4u);
  EXPECT_EQ(p.knots.front().u, 0.f);
  EXPECT_EQ(p.knots.back().u, 1.f);
  for (int i = 0; i <= 50; ++i) {
    const float u = float(i) / 50.f, s = std::sin(3.14159265f * u);
    EXPECT_NEAR(p.evaluate(u), s * s, 0.06f) << u;
  }
  // A partial sketch is extended to the ends.
  ASSERT_TRUE(fit_profile(std::vector<glm::vec2>{{0.3f, 0.5f}, {0.6f, 0.7f}}, p).ok());
  EXPECT_FLOAT_EQ(p.evaluate(0.f), 0.5f);
  EXPECT_FLOAT_EQ(p.evaluate(1.f), 0.7f);
}

TEST(Profile, FitRejectsBadInput) {
  Profile p;
  EXPECT_EQ(fit_profile({}, p).code(), StatusCode::kInvalidArgument);
  const Status s = fit_profile(std::vector<glm::vec2>{{0.f, 0.f}, {NAN, 1.f}}, p);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("point 1"), std::string::npos);
}

TEST(Profile, BakedTableMatchesTheCurve) {
  const Profile p = Profile::bell();
  const ProfileTable t = bake(p);
  for (int i = 0; i <= 100; ++i) {
    const float u = float(i) / 100.f;
    EXPECT_NEAR(t.at(u), p.evaluate(u), 2e-3f);
  }
  EXPECT_EQ(t.at(-5.f), t.at(0.f));
  EXPECT_EQ(t.at(NAN), t.at(0.f));
}

}  // namespace
}  // namespace toonamp
