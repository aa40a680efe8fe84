// Every sample's exported loop closes: settled as the CLI's export settles it (Player::settle),
// the scene one loop after its first frame is back at its first frame, every stroke point and
// sprite vertex within 0.05 px. Every scene in assets/scenes is played, so a new sample is
// covered. No GPU: the points are the runtime's.
//
// After the two loops the export used to play first, the seam was 0.17 px on the flower pot,
// 0.62 px on the cart and 0.04 px on the fox (soft follow-through still swinging).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include <glm/geometric.hpp>

#include "io_status.h"
#include "toonamp/io/scene.h"
#include "toonamp/scene/player.h"

namespace toonamp::scene {
namespace {

TEST(SampleLoops, EveryExportedLoopClosesWithinAPixelTwentieth) {
  const std::filesystem::path dir = std::filesystem::path(TOONAMP_SOURCE_DIR) / "assets" / "scenes";
  int scenes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".json") continue;
    SCOPED_TRACE(entry.path().filename().string());
    ++scenes;
    const io::Scene scene = toonamp::test::load_scene_file(entry.path().string());
    Player player(scene, dir.string());
    const float seconds = io::loop_seconds(scene);
    const int frames = loop_frame_count(seconds, scene.playback.fps);
    const float settled = player.settle(seconds, static_cast<float>(frames) / seconds);
    const std::vector<glm::vec2> first = player.points();
    for (int i = 0; i < frames; ++i) player.step(seconds / static_cast<float>(frames));
    const std::vector<glm::vec2> again = player.points();  // frame n: would be frame 0
    ASSERT_EQ(again.size(), first.size());
    float seam = 0.f;
    for (std::size_t i = 0; i < first.size(); ++i) seam = std::max(seam, glm::length(again[i] - first[i]));
    std::printf("%-16s seam %.4f px (settled to %.4f)\n", entry.path().stem().string().c_str(), seam, settled);
    EXPECT_LE(settled, Player::kSeamTolerance);
    EXPECT_LE(seam, 0.05f);
  }
  EXPECT_GE(scenes, 10);
}

// The settling itself: a scene whose follow-through is soft does not close after two loops but
// does once settled, and settling stops as soon as a loop closes (a still scene plays one).
TEST(SampleLoops, SettlingPlaysUntilTheLoopCloses) {
  const std::filesystem::path dir = std::filesystem::path(TOONAMP_SOURCE_DIR) / "assets" / "scenes";
  const io::Scene pot = toonamp::test::load_scene_file((dir / "flower_pot.json").string());
  const float seconds = io::loop_seconds(pot);
  const int frames = loop_frame_count(seconds, pot.playback.fps);
  const float fps = static_cast<float>(frames) / seconds;
  Player two(pot, dir.string());
  two.preroll(seconds, fps);
  const std::vector<glm::vec2> a = two.points();
  two.preroll(seconds, fps);
  const std::vector<glm::vec2> b = two.points();
  float after_two = 0.f;
  for (std::size_t i = 0; i < a.size(); ++i) after_two = std::max(after_two, glm::length(b[i] - a[i]));
  EXPECT_GT(after_two, 0.05f) << "two loops leave the flower pot's seam open";
  Player settled(pot, dir.string());
  EXPECT_LE(settled.settle(seconds, fps), Player::kSeamTolerance);
  EXPECT_GT(settled.time(), 4.f * seconds) << "it took more loops than that";

  const io::Scene still = toonamp::test::load_scene_file((dir / "sketchbook.json").string());
  Player sketch(still, dir.string());
  EXPECT_EQ(sketch.settle(io::loop_seconds(still), 25.f), 0.f);
  EXPECT_NEAR(sketch.time(), io::loop_seconds(still), 1e-3);
}

}  // namespace
}  // namespace toonamp::scene
