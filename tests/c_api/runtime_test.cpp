// Teleport, reset and impact through the C API: the same as the C++ calls, and bad input refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "scenes.h"

namespace toonamp::c_test {
namespace {

struct Ball {
  toonamp_world* world = nullptr;
  toonamp_object_id id{};
  std::vector<toonamp_stroke_point> ring;
  Ball() {
    toonamp_world_settings ws = toonamp_default_world_settings();
    EXPECT_EQ(ws.teleport_distance, 8.f);
    EXPECT_EQ(toonamp_world_create(&ws, &world), TOONAMP_OK) << toonamp_last_error();
    for (int k = 0; k <= 32; ++k) {
      const float a = 6.2831853f * float(k) / 32.f;
      ring.push_back({{200.f + 40.f * std::cos(a), 100.f + 40.f * std::sin(a)}, 2.f});
    }
    toonamp_stroke stroke{ring.data(), ring.size(), {0.f, 0.f, 0.f, 1.f}};
    toonamp_object_desc d = toonamp_default_object_desc();
    d.strokes = &stroke;
    d.stroke_count = 1;
    d.motion.kind = TOONAMP_MOTION_DRIVEN;
    EXPECT_EQ(toonamp_world_create_object(world, &d, &id), TOONAMP_OK) << toonamp_last_error();
  }
  ~Ball() { toonamp_world_destroy(world); }
  std::vector<toonamp_vec2> outline() const {
    std::vector<toonamp_vec2> out(ring.size());
    std::size_t n = 0;
    EXPECT_EQ(toonamp_world_read_stroke(world, id, 0, out.data(), out.size(), &n), TOONAMP_OK);
    return out;
  }
};

float height(const std::vector<toonamp_vec2>& p) {
  float lo = 1e9f, hi = -1e9f;
  for (const toonamp_vec2& q : p) lo = std::min(lo, q.y), hi = std::max(hi, q.y);
  return hi - lo;
}

TEST(CApiRuntime, ImpactSquashesAndRecovers) {
  Ball b;
  toonamp_world_step(b.world, 1.f / 60.f);
  const float rest = height(b.outline());
  ASSERT_EQ(toonamp_world_impact(b.world, b.id, {0.f, -1.f}, 1200.f), TOONAMP_OK) << toonamp_last_error();
  toonamp_world_step(b.world, 1.f / 60.f);
  EXPECT_LT(height(b.outline()), 0.85f * rest);
  for (int k = 0; k < 30; ++k) toonamp_world_step(b.world, 1.f / 60.f);
  EXPECT_NEAR(height(b.outline()), rest, 1e-3f * rest);
  toonamp_step_stats st{};
  ASSERT_EQ(toonamp_world_get_stats(b.world, &st), TOONAMP_OK);
  EXPECT_EQ(st.impacts, 1u);
}

TEST(CApiRuntime, TeleportMovesAndResetRests) {
  Ball b;
  toonamp_world_step(b.world, 1.f / 60.f);
  ASSERT_EQ(toonamp_world_teleport(b.world, b.id, {0.f, {3000.f, 0.f}}), TOONAMP_OK) << toonamp_last_error();
  ASSERT_EQ(toonamp_world_reset(b.world, b.id), TOONAMP_OK) << toonamp_last_error();
  for (int k = 0; k < 10; ++k) toonamp_world_step(b.world, 1.f / 60.f);
  const auto p = b.outline();
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_NEAR(p[i].x, b.ring[i].position.x + 3000.f, 1e-2f);
    EXPECT_NEAR(p[i].y, b.ring[i].position.y, 1e-2f);
  }
  toonamp_step_stats st{};
  ASSERT_EQ(toonamp_world_get_stats(b.world, &st), TOONAMP_OK);
  EXPECT_EQ(st.teleports, 1u);
}

TEST(CApiRuntime, BadInputIsRefusedAndNamed) {
  Ball b;
  EXPECT_EQ(toonamp_world_teleport(b.world, b.id, {NAN, {0.f, 0.f}}), TOONAMP_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(toonamp_last_error()).find("toonamp_world_teleport"), std::string::npos) << toonamp_last_error();
  EXPECT_EQ(toonamp_world_impact(b.world, b.id, {0.f, 0.f}, 900.f), TOONAMP_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(toonamp_last_error()).find("normal"), std::string::npos) << toonamp_last_error();
  EXPECT_EQ(toonamp_world_impact(b.world, b.id, {0.f, -1.f}, -1.f), TOONAMP_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(toonamp_last_error()).find("speed"), std::string::npos) << toonamp_last_error();
  EXPECT_EQ(toonamp_world_reset(nullptr, b.id), TOONAMP_ERROR_INVALID_ARGUMENT);
  toonamp_world_settings ws = toonamp_default_world_settings();
  ws.teleport_distance = -1.f;
  toonamp_world* w = nullptr;
  EXPECT_EQ(toonamp_world_create(&ws, &w), TOONAMP_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(toonamp_last_error()).find("teleport_distance"), std::string::npos) << toonamp_last_error();
}

}  // namespace
}  // namespace toonamp::c_test
