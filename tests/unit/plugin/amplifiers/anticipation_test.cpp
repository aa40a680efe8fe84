// Anticipation (docs/ARCHITECTURE.md, Anticipation): before the action the object moves against the
// motion, for translation and rotation; the line of action takes the pose; area within a few %.
#include <gtest/gtest.h>

#include <cmath>

#include "../scene_helpers.h"

namespace toonamp {
namespace {

TEST(Anticipation, TranslationPullsBackBeforeTheAction) {
  World w;
  ObjectDesc d;
  d.strokes = test::square({0.f, 0.f}, 60.f);
  d.motion = test::translation({{0.f, 0.f}, {150.f, 0.f}, {300.f, 0.f}}, 2.f);
  d.amplifiers.anticipation.enabled = true;  // lead: first 20 % of the loop
  ObjectId id;
  ASSERT_TRUE(w.create_object(d, id).ok());
  const float rest_area = test::rest_area(w.lattice(id));
  float min_x = 0.f, max_in_window = -1e9f, worst_area = 0.f;
  for (int k = 1; k <= 240; ++k) {
    w.step(w.settings().fixed_dt);
    const LatticeView v = w.lattice(id);
    const float x = test::centroid(v).x;
    const float tau = w.phase(id);
    if (tau < 0.2f) min_x = std::min(min_x, x), max_in_window = std::max(max_in_window, x);
    worst_area = std::max(worst_area, std::fabs(test::area(v) / rest_area - 1.f));
  }
  EXPECT_LT(min_x, -0.5f * 0.15f * 62.f);  // pulled back by at least half the default distance
  EXPECT_LE(max_in_window, 1e-3f);         // never ahead during the anticipation
  EXPECT_LT(worst_area, 0.05f);
}

TEST(Anticipation, RotationTurnsBackBeforeTheTurn) {
  World w;
  ObjectDesc d;
  d.strokes = test::square({60.f, 0.f}, 40.f);
  d.motion = test::rotation({0.f, 1.f, 0.f}, {0.f, 0.f}, 2.f);  // +1 rad and back, about the origin
  d.amplifiers.anticipation.enabled = true;
  ObjectId id;
  ASSERT_TRUE(w.create_object(d, id).ok());
  float min_angle = 0.f, max_angle = 0.f, max_in_window = -1e9f;
  for (int k = 1; k <= 240; ++k) {
    w.step(w.settings().fixed_dt);
    const glm::vec2 c = test::centroid(w.lattice(id));
    const float a = std::atan2(c.y, c.x);
    if (w.phase(id) < 0.2f) min_angle = std::min(min_angle, a), max_in_window = std::max(max_in_window, a);
    max_angle = std::max(max_angle, a);
  }
  EXPECT_LT(min_angle, -0.15f);  // turned back against the turn (default 0.35 rad at the peak)
  EXPECT_LE(max_in_window, 1e-4f);
  EXPECT_GT(max_angle, 0.9f);    // and then the action itself
}

TEST(Anticipation, DrivenTriggerPullsAgainstTheDirection) {
  World w;
  ObjectDesc d;
  d.strokes = test::square({0.f, 0.f}, 60.f);
  d.motion.kind = MotionKind::kDriven;
  d.amplifiers.anticipation.enabled = true;
  ObjectId id;
  ASSERT_TRUE(w.create_object(d, id).ok());
  for (int k = 0; k < 10; ++k) {
    ASSERT_TRUE(w.set_transform(id, {}).ok());
    w.step(1.f / 60.f);
  }
  ASSERT_TRUE(w.anticipate(id, {0.f, -1.f}, 0.4f).ok());  // about to jump up (y down canvas)
  float max_y = 0.f;
  for (int k = 0; k < 24; ++k) {
    ASSERT_TRUE(w.set_transform(id, {}).ok());
    w.step(1.f / 60.f);
    max_y = std::max(max_y, test::centroid(w.lattice(id)).y);
  }
  EXPECT_GT(max_y, 4.f);  // crouched down, against the coming jump
  for (int k = 0; k < 10; ++k) {
    ASSERT_TRUE(w.set_transform(id, {}).ok());
    w.step(1.f / 60.f);
  }
  EXPECT_NEAR(test::centroid(w.lattice(id)).y, 0.f, 1e-3f);  // released
}

TEST(Anticipation, PoseLengthDecidesSquashOrStretch) {
  const LatticeGrid g = make_lattice_grid({-50.f, -20.f}, {50.f, 20.f}, {.resolution = 10});
  std::vector<float> rx, ry;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) rx.push_back(g.rest(i, j).x), ry.push_back(g.rest(i, j).y);
  const float rest = lattice_area(g, rx, ry);
  for (float scale : {0.7f, 1.3f}) {
    AnticipationSettings s;
    s.enabled = true;
    s.strength = 1.f;
    const glm::vec2 c = g.centre();
    const float half = 0.5f * float(g.nx - 1) * g.cell_size;
    s.pose = {c - glm::vec2(scale * half, 0.f), c + glm::vec2(scale * half, 0.f)};
    AnticipationContext ctx;
    anticipation::prepare(s, g, ctx);
    std::vector<float> x = rx, y = ry;
    anticipation::shape(s, ctx, g, Rigid2{}, 1.f, x, y);
    const float width = x[std::size_t(g.index(g.nx - 1, g.ny / 2))] - x[std::size_t(g.index(0, g.ny / 2))];
    const float height = y[std::size_t(g.index(g.nx / 2, g.ny - 1))] - y[std::size_t(g.index(g.nx / 2, 0))];
    EXPECT_NEAR(width, scale * 2.f * half, 1e-2f);
    EXPECT_NEAR(height, float(g.ny - 1) * g.cell_size / scale, 1e-2f);
    EXPECT_NEAR(lattice_area(g, x, y) / rest, 1.f, 0.01f);
  }
}

}  // namespace
}  // namespace toonamp
