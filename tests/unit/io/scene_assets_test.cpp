// The bundled sample scenes parse, build and animate: every object stays finite over two loops.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "io_status.h"
#include "toonamp/io/scene.h"

namespace toonamp::io {
namespace {

TEST(SceneAssets, EverySampleParsesBuildsAndAnimates) {
  const std::filesystem::path dir = std::filesystem::path(TOONAMP_SOURCE_DIR) / "assets" / "scenes";
  int scenes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".json") continue;
    SCOPED_TRACE(entry.path().string());
    ++scenes;
    const Scene scene = test::load_scene_file(entry.path().string());
    // The file is what the writer would write back, read again.
    EXPECT_TRUE(test::scene_of(to_scene_json(scene), "again.json") == scene);
    World world;
    std::vector<ObjectId> ids;
    ASSERT_TRUE(build_world(scene, world, ids).ok());
    ASSERT_EQ(ids.size(), scene.objects.size());
    const float seconds = loop_seconds(scene);
    for (int frame = 0; frame < static_cast<int>(2 * seconds * 25); ++frame) {
      world.step(1.f / 25.f);
      for (const ObjectId id : ids)
        for (std::size_t k = 0; k < world.stroke_count(id); ++k)
          for (const glm::vec2 p : world.deformed_stroke(id, k))
            ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y)) << "frame " << frame;
    }
  }
  EXPECT_GE(scenes, 9);
}

}  // namespace
}  // namespace toonamp::io
