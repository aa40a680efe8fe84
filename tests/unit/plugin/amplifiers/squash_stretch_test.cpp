// Squash & stretch (docs/ARCHITECTURE.md, Squash & stretch): area within 1 %, stretch axis within
// 5° of the true tangent, on diagonals too; |v| ≤ 0.5; below the neutral line squashes.
#include <gtest/gtest.h>

#include <cmath>

#include "../scene_helpers.h"

namespace toonamp {
namespace {

struct Stats {
  float worst_area = 0.f, worst_axis = 0.f, max_aspect = 1.f;
  int measured = 0;
};

// Extents of the node cloud along and across `dir`.
float aspect(const LatticeView& v, glm::vec2 dir) {
  const glm::vec2 c = test::centroid(v);
  double a = 0, b = 0;
  for (std::size_t i = 0; i < v.x.size(); ++i) {
    const glm::vec2 d = glm::vec2(v.x[i], v.y[i]) - c;
    a += double(glm::dot(d, dir)) * glm::dot(d, dir);
    b += double(d.x * dir.y - d.y * dir.x) * (d.x * dir.y - d.y * dir.x);
  }
  return float(std::sqrt(a / b));
}

Stats run(glm::vec2 to, Profile profile, float strength = 0.4f) {
  World w;
  ObjectDesc d;
  d.strokes = test::square({0.f, 0.f}, 60.f);
  d.motion = test::back_and_forth({0.f, 0.f}, to, 2.f);
  d.amplifiers.squash_stretch.enabled = true;
  d.amplifiers.squash_stretch.strength = strength;
  d.amplifiers.squash_stretch.profile = profile;
  ObjectId id;
  EXPECT_TRUE(w.create_object(d, id).ok());
  const float rest = test::rest_area(w.lattice(id));
  const glm::vec2 dir = glm::normalize(to);
  const float tangent_axis = std::fmod(std::atan2(dir.y, dir.x) + test::kPi, test::kPi);
  Stats s;
  for (int k = 0; k < 240; ++k) {
    w.step(w.settings().fixed_dt);
    const LatticeView v = w.lattice(id);
    s.worst_area = std::max(s.worst_area, std::fabs(test::area(v) / rest - 1.f));
    const float asp = aspect(v, dir);
    s.max_aspect = std::max({s.max_aspect, asp, 1.f / asp});
    if (std::fabs(asp - 1.f) > 0.1f) {  // clearly deformed: the axis is defined
      const float major = test::principal_axis(v);
      const float expect = asp > 1.f ? tangent_axis : std::fmod(tangent_axis + 0.5f * test::kPi, test::kPi);
      s.worst_axis = std::max(s.worst_axis, test::axis_difference(major, expect));
      ++s.measured;
    }
  }
  return s;
}

TEST(SquashStretch, DiagonalKeepsAreaAndStretchesAlongTheTangent) {
  const Stats s = run({300.f, 300.f}, Profile::bell());
  EXPECT_LT(s.worst_area, 0.01f);
  EXPECT_LT(s.worst_axis, 5.f * test::kPi / 180.f);
  EXPECT_GT(s.measured, 60);
  EXPECT_GT(s.max_aspect, 1.6f);  // s = 1.4 at the peak: aspect s² ≈ 1.96
}

TEST(SquashStretch, ShallowDiagonalAndHorizontalToo) {
  for (glm::vec2 to : {glm::vec2(400.f, 0.f), glm::vec2(300.f, -120.f), glm::vec2(-50.f, 300.f)}) {
    const Stats s = run(to, Profile::bell());
    EXPECT_LT(s.worst_area, 0.01f) << to.x << "," << to.y;
    EXPECT_LT(s.worst_axis, 5.f * test::kPi / 180.f) << to.x << "," << to.y;
    EXPECT_GT(s.measured, 60);
  }
}

TEST(SquashStretch, BelowTheNeutralLineSquashes) {
  // A profile below 0 squashes: the object gets shorter along the motion (major axis across it).
  const Stats s = run({300.f, 300.f}, Profile::flat(-1.f), 0.3f);
  EXPECT_LT(s.worst_area, 0.01f);
  EXPECT_LT(s.worst_axis, 5.f * test::kPi / 180.f);
  EXPECT_GT(s.measured, 200);
}

TEST(SquashStretch, AmountIsClampedToHalf) {
  SquashStretchSettings s;
  s.enabled = true;
  s.strength = 5.f;
  s.profile = Profile::flat(1.f);
  SquashStretchContext c;
  squash_stretch::prepare(s, c);
  EXPECT_FLOAT_EQ(squash_stretch::amount(s, c, 0.3f), 0.5f);
  s.profile = Profile::flat(-1.f);
  squash_stretch::prepare(s, c);
  EXPECT_FLOAT_EQ(squash_stretch::amount(s, c, 0.3f), -0.5f);
  EXPECT_FLOAT_EQ(squash_stretch::amount_driven(SquashStretchSettings{.strength = 0.3f}, 1e9f), 0.3f);
}

TEST(SquashStretch, ApplyIsAreaPreservingForAnyTangent) {
  for (float angle = 0.f; angle < 3.2f; angle += 0.4f) {
    std::vector<float> x{0.f, 10.f, 10.f, 0.f}, y{0.f, 0.f, 10.f, 10.f};
    const glm::vec2 t{std::cos(angle), std::sin(angle)};
    squash_stretch::apply(0.5f, {5.f, 5.f}, t, x, y);
    // Shoelace of the square after the map.
    float a = 0.f;
    for (int i = 0; i < 4; ++i) a += x[i] * y[(i + 1) % 4] - x[(i + 1) % 4] * y[i];
    EXPECT_NEAR(0.5f * a, 100.f, 1e-3f);
    // The diagonal along t got 1.5× longer in its t component.
    const glm::vec2 p{x[2] - 5.f, y[2] - 5.f};
    EXPECT_NEAR(glm::dot(p, t), 1.5f * glm::dot(glm::vec2(5.f, 5.f), t), 1e-3f);
  }
}

}  // namespace
}  // namespace toonamp
