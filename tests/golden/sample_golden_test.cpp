// Golden images of every sample scene (assets/scenes) at three moments of its loop, rendered
// on lavapipe through the same path as `toonamp render --phase`: the scene played by a
// scene::Player settled into its loop, drawn by the StrokeRenderer (sprites under strokes).
//
// Tolerance as for the stroke goldens: a pixel differs when a channel differs by more than
// kChannelTolerance; at most kMaxDifferingFraction of the pixels may. Failures write actual and
// diff images to <build>/test-output/samples/. TOONAMP_UPDATE_GOLDEN=1 rewrites the goldens
// (tests/golden/images/samples/) — look at each before committing.

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "render_test_util.h"
#include "toonamp/io/scene.h"
#include "toonamp/render/stroke_renderer.h"
#include "toonamp/scene/player.h"
#include "io_status.h"

namespace toonamp::render::golden {
namespace {

constexpr int kChannelTolerance = 3;
constexpr double kMaxDifferingFraction = 0.001;
constexpr float kPhases[] = {0.f, 1.f / 3.f, 2.f / 3.f};

const std::vector<std::string>& samples() {
  static const std::vector<std::string> names = {"bouncing_ball", "rocket", "flower_pot", "bird",  "fox",
                                                 "cart",          "snake",  "sprite",     "zigzag", "impact"};
  return names;
}

std::filesystem::path source(const std::string& rel) { return std::filesystem::path(TOONAMP_SOURCE_DIR) / rel; }

class SampleGolden : public ::testing::TestWithParam<std::string> {
 protected:
  void TearDown() override { EXPECT_EQ(test::test_device().validation_messages(), 0u); }
};

TEST_P(SampleGolden, ThreePhasesMatchReviewedImages) {
  const std::string name = GetParam();
  const auto scene_path = source("assets/scenes/" + name + ".json");
  const io::Scene scene = toonamp::test::load_scene_file(scene_path.string());
  scene::Player player(scene, scene_path.parent_path().string());
  const float seconds = io::loop_seconds(scene);
  const int frames = scene::loop_frame_count(seconds, scene.playback.fps);
  const float dt = seconds / static_cast<float>(frames);
  player.settle(seconds, static_cast<float>(frames) / seconds);

  Frame frame;
  frame.width = scene.canvas.width / 2;
  frame.height = scene.canvas.height / 2;
  frame.background = scene.canvas.background;
  frame.view.scale = 0.5f;
  StrokeRenderer renderer(test::test_device());
  // Sprites as the CLI draws them: each PNG read once, drawn under the strokes.
  std::map<std::string, Image> textures;
  std::vector<SpriteMesh> sprites;
  int at = 0;
  for (const float phase : kPhases) {
    const int target = static_cast<int>(std::lround(phase * frames));
    for (; at < target; ++at) player.step(dt);
    sprites.clear();
    for (const scene::SpriteDraw& d : player.sprites()) {
      auto it = textures.find(d.image);
      if (it == textures.end()) it = textures.emplace(d.image, read_png(d.image)).first;
      sprites.push_back({d.vertices, d.uvs, d.columns, d.rows, &it->second});
    }
    const Image actual = renderer.render(frame, sprites, player.strokes());
    const std::string tag = name + "_" + std::to_string(static_cast<int>(std::lround(phase * 100)));
    const auto path = source("tests/golden/images/samples/" + tag + ".png");
    test::expect_matches_golden(actual, path, "samples", tag, kChannelTolerance, kMaxDifferingFraction);
  }
  if (test::env_is_one("TOONAMP_UPDATE_GOLDEN")) GTEST_SKIP() << "wrote goldens for " << name << ": look at them";
}

INSTANTIATE_TEST_SUITE_P(Samples, SampleGolden, ::testing::ValuesIn(samples()),
                         [](const auto& sample) { return sample.param; });

}  // namespace
}  // namespace toonamp::render::golden
