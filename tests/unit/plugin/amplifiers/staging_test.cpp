// Staging (docs/ARCHITECTURE.md, Staging): no trails below the speed threshold, `density` trails
// above it, behind the object, deterministic for a seed.
#include <gtest/gtest.h>

#include <cmath>

#include "../scene_helpers.h"

namespace toonamp {
namespace {

ObjectDesc runner(float speed, int density = 6) {
  ObjectDesc d;
  d.strokes = test::square({0.f, 0.f}, 60.f);
  d.motion = test::translation({{0.f, 0.f}, {speed * 5.f, 0.f}}, 5.f);  // constant speed for 5 s
  d.amplifiers.staging.enabled = true;
  d.amplifiers.staging.threshold = 150.f;
  d.amplifiers.staging.density = density;
  return d;
}

TEST(Staging, NoTrailsBelowTheThreshold) {
  World w;
  ObjectId id;
  ASSERT_TRUE(w.create_object(runner(100.f), id).ok());
  for (int k = 0; k < 240; ++k) {
    w.step(1.f / 60.f);
    EXPECT_TRUE(w.trails(id).empty()) << "step " << k;
  }
}

TEST(Staging, DensityTrailsAboveTheThresholdBehindTheObject) {
  World w;
  ObjectId id;
  ASSERT_TRUE(w.create_object(runner(400.f), id).ok());
  for (int k = 0; k < 60; ++k) w.step(1.f / 60.f);
  const auto trails = w.trails(id);
  ASSERT_EQ(trails.size(), 6u);
  const float back = w.lattice(id).grid.centre().x + 400.f * 1.f - 31.f;  // the square's back edge now
  for (const Trail& t : trails) {
    EXPECT_GE(t.points.size(), 2u);
    EXPECT_GT(t.width, 0.f);
    EXPECT_LE(t.points.front().x, back + 1.f);           // starts at the back
    EXPECT_LT(t.points.back().x, t.points.front().x - 20.f);  // and reaches back along the path
  }
  // Density changes at once, without a reset.
  AmplifierSettings a = *w.amplifiers(id);
  a.staging.density = 3;
  ASSERT_TRUE(w.set_amplifiers(id, a).ok());
  for (int k = 0; k < 5; ++k) w.step(1.f / 60.f);
  EXPECT_EQ(w.trails(id).size(), 3u);
  a.staging.threshold = 1000.f;
  ASSERT_TRUE(w.set_amplifiers(id, a).ok());
  w.step(1.f / 60.f);
  EXPECT_TRUE(w.trails(id).empty());
}

TEST(Staging, SeededJitterIsDeterministic) {
  auto widths = [](std::uint32_t seed) {
    World w;
    ObjectDesc d = runner(400.f);
    d.amplifiers.staging.seed = seed;
    ObjectId id;
    EXPECT_TRUE(w.create_object(d, id).ok());
    for (int k = 0; k < 30; ++k) w.step(1.f / 60.f);
    std::vector<float> out;
    for (const Trail& t : w.trails(id)) out.push_back(t.width), out.push_back(float(t.points.size()));
    return out;
  };
  EXPECT_EQ(widths(5), widths(5));
  EXPECT_NE(widths(5), widths(6));
}

// The ring takes the room its settings ask (density · (length + 1) points, not the limits'), and
// more trails widen it without losing what it holds: the trails read the same just after the
// widening, and the new ones show from the next steps on.
TEST(Staging, MoreTrailsWidenTheRingAndKeepWhatItHolds) {
  const LatticeGrid g = make_lattice_grid({-30.f, -30.f}, {30.f, 30.f}, {.resolution = 6, .margin = 0.f});
  const std::vector<std::uint8_t> solid(std::size_t(g.cell_count()), 1);
  const StagingSettings few{.enabled = true, .threshold = 0.f, .density = 2, .length = 10};
  StagingSettings more = few;
  more.density = 5;
  StagingContext ctx;
  staging::prepare(g, solid, ctx);
  staging::reserve(few, ctx);
  EXPECT_EQ(ctx.history.size(), 2u * 11u);
  EXPECT_EQ(staging::max_trails(few), 2u);
  EXPECT_EQ(staging::max_trail_points(few), 22u);
  std::vector<float> x(std::size_t(g.node_count())), y(x.size());
  const auto move_to = [&](float dx) {
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        x[std::size_t(g.index(i, j))] = g.rest(i, j).x + dx;
        y[std::size_t(g.index(i, j))] = g.rest(i, j).y;
      }
  };
  const auto trails_of = [&](const StagingSettings& s) {
    std::vector<glm::vec2> points(staging::max_trail_points(more));
    std::vector<Trail> trails(staging::max_trails(more));
    trails.resize(std::size_t(staging::collect(s, ctx, {1.f, 0.f}, points, trails)));
    std::vector<std::vector<glm::vec2>> out;
    for (const Trail& t : trails) out.emplace_back(t.points.begin(), t.points.end());
    return out;
  };
  for (int k = 0; k < 8; ++k) move_to(5.f * float(k)), staging::record(few, g, x, y, Rigid2{}, {1.f, 0.f}, 500.f, ctx);
  const auto before = trails_of(few);
  ASSERT_EQ(before.size(), 2u);
  EXPECT_EQ(before[0].size(), 8u);
  staging::reserve(more, ctx);
  EXPECT_EQ(ctx.history.size(), 5u * 11u);
  EXPECT_EQ(trails_of(few), before) << "the widening lost recorded points";
  for (int k = 8; k < 12; ++k) move_to(5.f * float(k)), staging::record(more, g, x, y, Rigid2{}, {1.f, 0.f}, 500.f, ctx);
  EXPECT_EQ(trails_of(more).size(), 5u);
}

}  // namespace
}  // namespace toonamp
