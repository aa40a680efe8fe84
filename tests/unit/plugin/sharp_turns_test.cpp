// Sharp turns (the first paper's own limitation, Fig. 21b): a comet with every amplifier on runs a
// zigzag of 150° turns, and the same comet runs two smooth paths (the snake's and the bird's
// samples') at the same mean speed. On the zigzag its line of action stays within a quarter of
// its size of the path, and its outline turns no more sharply than on the smooth paths.
//
// Before arcs rounded the path to the object's thickness and the time warp followed the path,
// the zigzag threw the line of action 0.8 sizes off the path (the warp's spike) and the outline's
// kink figure reached 130°; the smooth paths strayed 0.6 to 1.0 sizes under the warp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "outline_measures.h"
#include "scene_helpers.h"

namespace toonamp {
namespace {

constexpr float kSpeed = 208.f;  // px/s along every path: the zigzag sample's 1000 px in 4.8 s
constexpr int kLegs = 5;

// The comet of the zigzag sample: a head of radius 9 at +48, a tapering tail to −66, two streaks.
std::vector<Stroke> comet(glm::vec2 c) {
  std::vector<Stroke> s(3);
  const float hx = c.x + 48.f, r = 9.f, tip = c.x - 66.f;
  for (int i = 0; i <= 40; ++i) {
    const float a = -0.5f * test::kPi + test::kPi * float(i) / 40.f;
    s[0].points.push_back({{hx + r * std::cos(a), c.y + r * std::sin(a)}, 4.f});
  }
  for (int side : {1, -1})
    for (int i = 1; i <= 24; ++i) {
      const float f = side > 0 ? float(i) / 24.f : float(24 - i) / 24.f;
      s[0].points.push_back({{hx + (tip - hx) * f, c.y + float(side) * r * (1.f - f) * (1.f - 0.3f * f)}, 4.f * (1.f - 0.7f * f)});
    }
  for (int k = 1; k <= 2; ++k)
    for (int i = 0; i <= 16; ++i)
      s[std::size_t(k)].points.push_back(
          {{hx - 18.f - 70.f * float(i) / 16.f, c.y + (k == 1 ? -3.5f : 3.5f) * (1.f - 0.6f * float(i) / 16.f)}, 2.f});
  return s;
}

// A path f(s), s ∈ [0, 1], recorded at a steady kSpeed.
Motion recorded(const std::function<glm::vec2(float)>& f) {
  std::vector<glm::vec2> p;
  float length = 0.f;
  for (int i = 0; i <= 200; ++i) {
    p.push_back(f(float(i) / 200.f));
    if (i > 0) length += glm::length(p[std::size_t(i)] - p[std::size_t(i) - 1]);
  }
  return test::translation(p, length / kSpeed);
}

glm::vec2 zigzag(float s) {  // legs 75° either side of the way: 150° turns
  const float a = 75.f * test::kPi / 180.f, f = s * float(kLegs);
  const int k = std::min(int(f), kLegs - 1);
  const glm::vec2 up{200.f * std::cos(a), -200.f * std::sin(a)}, down{up.x, -up.y};
  glm::vec2 p{0.f};
  for (int j = 0; j < k; ++j) p += j % 2 ? down : up;
  return p + (f - float(k)) * (k % 2 ? down : up);
}
glm::vec2 snake(float s) { return {460.f * s, 80.f * std::sin(2.f * test::kPi * 1.5f * s)}; }
glm::vec2 bird(float s) { return {380.f * s, 55.f * std::sin(2.f * test::kPi * 2.f * s)}; }

struct Figures {
  float stray = 0.f;  // the line of action's, in object sizes
  float kink = 0.f;   // degrees
  std::uint64_t goal_blends = 0;
};

// The comet on `path` for three loops after one, measured every 60 Hz frame. every: the zigzag
// sample's settings (a rigid head, follow-through, anticipation, staging, a spark riding on it);
// otherwise the three the time warp joins (arcs, slow-in/out, squash & stretch) alone.
// corner_dips: slow-in/out dips at the zigzag's corners, as the sample has them.
Figures run(const std::function<glm::vec2(float)>& path, bool every, bool corner_dips) {
  const glm::vec2 c{150.f, 292.f};
  ObjectDesc d;
  d.strokes = comet(c);
  d.lattice.resolution = 16;
  Motion m = recorded([&](float s) { return path(s) - path(0.f); });
  d.motion = m;
  AmplifierSettings& a = d.amplifiers;
  a.slow_in_out.enabled = a.squash_stretch.enabled = a.arcs.enabled = true;
  a.squash_stretch.strength = 0.3f;
  if (corner_dips)
    for (int k = 1; k < kLegs; ++k) a.slow_in_out.slow_points.push_back({float(k) / float(kLegs), 0.5f, 0.04f});
  if (every) {
    a.follow_through = {.enabled = true, .strength = 0.3f};
    a.anticipation.enabled = true, a.anticipation.lead = 0.12f;
    a.staging.enabled = true, a.staging.threshold = 160.f, a.staging.density = 4, a.staging.length = 16;
    a.secondary_motion.enabled = true;
  }
  World w;
  ObjectId id;
  EXPECT_TRUE(w.create_object(d, id).ok());
  if (every) {
    EXPECT_TRUE(w.paint_roles(id, std::vector<glm::vec2>{c + glm::vec2(-30.f, -30.f), c + glm::vec2(80.f, -30.f),
                                                       c + glm::vec2(80.f, 30.f), c + glm::vec2(-30.f, 30.f)},
                              NodeRole::kRigid)
                    .ok());
    ObjectDesc spark;
    spark.strokes = test::square(c + glm::vec2(42.f, -16.f), 10.f, 2);
    spark.lattice.resolution = 6;
    spark.amplifiers.secondary_motion.enabled = true;
    ObjectId child;
    EXPECT_TRUE(w.create_object(spark, child).ok());
    EXPECT_TRUE(w.set_parent(child, id).ok());
  }
  test::KinkFigure kink(w, id);
  const float period = m.translation.back().t;
  const int frames = int(std::lround(4.f * period * 60.f));
  Figures f;
  for (int k = 0; k < frames; ++k) {
    w.step(1.f / 60.f);
    if (k < frames / 4) continue;  // one loop in
    kink.record(w);
    f.stray = std::max(f.stray, test::line_of_action_stray(w, id));
  }
  f.kink = kink.degrees();
  f.goal_blends = w.stats().goal_blends;
  return f;
}

void expect_reads_well(bool every, bool corner_dips) {
  const Figures z = run(zigzag, every, corner_dips), s = run(snake, every, false), b = run(bird, every, false);
  std::printf("%s%s: zigzag stray %.3f kink %.1f° | snake %.3f %.1f° | bird %.3f %.1f°\n",
              every ? "every amplifier" : "arcs, slow-in/out, squash & stretch", corner_dips ? ", dips at the corners" : "",
              z.stray, z.kink, s.stray, s.kink, b.stray, b.kink);
  EXPECT_LT(z.stray, 0.25f) << "the line of action stays within a quarter of the comet's size of the zigzag";
  EXPECT_LT(s.stray, 0.1f);
  EXPECT_LT(b.stray, 0.1f);
  // The outline turns at its corners no more sharply than where the bird's path swoops (as
  // tightly as the comet is thick: it rounds there too), give or take a tenth.
  EXPECT_LT(z.kink, 1.1f * std::max(s.kink, b.kink)) << "no crumpled outline at the corners";
  EXPECT_EQ(z.goal_blends, 0u) << "no goal cell folds at a corner";
}

TEST(SharpTurns, TheTimeWarpsPartnersReadWellOnAZigzag) {
  expect_reads_well(false, false);
  expect_reads_well(false, true);
}

TEST(SharpTurns, EveryAmplifierReadsWellOnAZigzag) {
  expect_reads_well(true, false);
  expect_reads_well(true, true);
}

}  // namespace
}  // namespace toonamp
