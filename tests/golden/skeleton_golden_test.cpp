// Golden images of skinned characters (DESIGN.md §4 Rendering) on lavapipe: the glTF samples
// Fox.glb and CesiumMan.glb from the shared data (skipped when absent) with their textures,
// and our own clips (assets/clips) with the generated cartoon body and its bones, each at three
// moments of its clip, seen through the side-view camera that frames the whole clip.
//
// Tolerance as for the other goldens. Failures write actual and diff images to
// <build>/test-output/skeleton/. TOONAMP_UPDATE_GOLDEN=1 rewrites the goldens
// (tests/golden/images/skeleton/) -- look at each before committing.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "render_test_util.h"
#include "toonamp/io/bvh.h"
#include "toonamp/io/gltf.h"
#include "toonamp/render/skinned_character.h"
#include "toonamp/render/stroke_renderer.h"
#include "toonamp/skeleton/channels.h"
#include "toonamp/skeleton/clip.h"
#include "io_status.h"

namespace toonamp::render::golden {
namespace {

constexpr int kChannelTolerance = 3;
constexpr double kMaxDifferingFraction = 0.002;
constexpr float kPhases[] = {0.f, 1.f / 3.f, 2.f / 3.f};
constexpr std::uint32_t kWidth = 320, kHeight = 240;

std::filesystem::path source(const std::string& rel) { return std::filesystem::path(TOONAMP_SOURCE_DIR) / rel; }
std::filesystem::path shared(const std::string& rel) { return std::filesystem::path(TOONAMP_SHARED_DIR) / rel; }

class SkeletonGolden : public ::testing::Test {
 protected:
  void TearDown() override { EXPECT_EQ(test::test_device().validation_messages(), 0u); }

  // Draws the character at three moments of `clip` and compares each with its golden image.
  void check(const std::string& name, SkinnedCharacter& character, const Clip& clip, bool bones) {
    Pose pose = rest_pose(character.skeleton());
    Bounds bounds;
    const int samples = 48;
    for (int i = 0; i < samples; ++i) {
      sample(clip, clip.duration() * i / (samples - 1), pose);
      character.set_pose(pose);
      character.add_to(bounds);
    }
    MeshScene scene;
    scene.camera = side_view(bounds, kWidth, kHeight);
    Frame frame;
    frame.width = kWidth;
    frame.height = kHeight;
    frame.background = {0.97f, 0.95f, 0.9f, 1.f};
    StrokeRenderer renderer(test::test_device());
    for (const float phase : kPhases) {
      sample(clip, clip.duration() * phase, pose);
      character.set_pose(pose);
      scene.meshes = character.draws();
      std::vector<Stroke> strokes = {ground_line(scene.camera, bounds.min, float(kWidth))};
      if (bones) bone_strokes(character.skeleton(), character.world(), scene.camera, {}, strokes);
      const Image actual = renderer.render(frame, {}, scene, strokes);
      EXPECT_EQ(renderer.last_stats().meshes, character.draws().size());
      const std::string tag = name + "_" + std::to_string(static_cast<int>(std::lround(phase * 100)));
      const auto path = source("tests/golden/images/skeleton/" + tag + ".png");
      test::expect_matches_golden(actual, path, "skeleton", tag, kChannelTolerance, kMaxDifferingFraction);
    }
    if (test::env_is_one("TOONAMP_UPDATE_GOLDEN")) GTEST_SKIP() << "wrote goldens for " << name << ": look at them";
  }

  void check_gltf(const std::string& file, const std::string& name, int animation) {
    const auto path = shared("data/gltf/" + file);
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent (TOONAMP_SHARED_DIR): skipped";
    const io::Gltf gltf = toonamp::test::load_gltf(path.string());
    std::vector<std::string> notes;
    std::vector<SkinnedModel> models = read_gltf_models(path.string(), gltf, &notes);
    EXPECT_TRUE(notes.empty()) << notes.front();
    ASSERT_FALSE(models.empty());
    for (const SkinnedModel& m : models) EXPECT_GT(m.texture.width, 0u) << file << " " << m.name << " has its texture";
    ASSERT_GT(static_cast<int>(gltf.animations.size()), animation);
    SkinnedCharacter character(gltf.skeleton, std::move(models));
    check(name, character, gltf.animations[animation].clip, false);
  }

  void check_bvh(const std::string& rel, const std::string& name) {
    const io::Bvh bvh = toonamp::test::load_bvh(source(rel).string());
    const Clip clip = to_clip(bvh.skeleton, bvh.curves);
    SkinnedCharacter character(bvh.skeleton, {cartoon_body(bvh.skeleton, moving_root(bvh.skeleton, clip))});
    check(name, character, clip, true);
  }
};

TEST_F(SkeletonGolden, OurWalkWithCartoonBodyAndBones) { check_bvh("assets/clips/walk.bvh", "clip_walk"); }

TEST_F(SkeletonGolden, OurJumpWithCartoonBodyAndBones) { check_bvh("assets/clips/jump.bvh", "clip_jump"); }

TEST_F(SkeletonGolden, FoxWalks) { check_gltf("Fox.glb", "fox_walk", 1); }

TEST_F(SkeletonGolden, CesiumManWalks) { check_gltf("CesiumMan.glb", "cesium_man", 0); }

}  // namespace
}  // namespace toonamp::render::golden
