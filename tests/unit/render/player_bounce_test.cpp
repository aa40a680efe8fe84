// The scene player's "game" for bounce motions: it places the object on its flight and calls
// World::impact on each landing, so the sample squashes on the floor at every bounce.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "toonamp/io/scene.h"
#include "toonamp/scene/player.h"

namespace toonamp::scene {
namespace {

TEST(PlayerBounce, TheImpactSampleSquashesOnTheFloorAtEveryLanding) {
  const auto path = std::filesystem::path(TOONAMP_SOURCE_DIR) / "assets/scenes/impact.json";
  io::Scene scene;
  ASSERT_TRUE(io::load_scene(path.string(), scene).ok());
  ASSERT_TRUE(scene.objects.at(0).bounce.has_value());
  const io::Bounce bounce = *scene.objects[0].bounce;
  Player player(scene, path.parent_path().string());
  const ObjectId ball = player.ids()[0];
  const auto extent = [&] {
    float x0 = 1e9f, x1 = -1e9f, y0 = 1e9f, y1 = -1e9f;
    for (glm::vec2 p : player.world().deformed_stroke(ball, 0))
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
    return glm::vec2(x1 - x0, y1 - y0);
  };
  const glm::vec2 rest = extent();
  const float dt = 1.f / 50.f;
  int landings = 0;
  float widest_on_floor = 0.f;
  for (int frame = 0; frame < int(3.5f * bounce.period() / dt); ++frame) {  // landings at 0, T, 2T, 3T
    player.step(dt);
    const double since = player.time() - std::floor(player.time() / bounce.period()) * bounce.period();
    if (since < bounce.contact) widest_on_floor = std::max(widest_on_floor, extent().x / extent().y);
  }
  landings = int(player.world().stats().impacts);
  EXPECT_EQ(landings, 4);
  EXPECT_GT(widest_on_floor, 1.3f * rest.x / rest.y) << "squashed wide while on the floor";
}

}  // namespace
}  // namespace toonamp::scene
