// Golden images of the stroke renderer on lavapipe, and an independent coverage check
// against Cairo.
//
// Golden tolerance: a pixel differs when some channel of its premultiplied colour differs by
// more than kChannelTolerance (of 255); a scene fails when more than kMaxDifferingFraction of its pixels differ. That
// absorbs rounding differences between LLVM/Mesa versions, not a changed shape. On failure
// the actual image and a diff (red = difference x4) are written to
// <build>/test-output/golden/ and their paths printed.
// TOONAMP_UPDATE_GOLDEN=1 writes the images into tests/golden/images/ instead (look at every
// one before committing it).
//
// Coverage check: each scene's strokes drawn opaque on a transparent background by the
// renderer and by Cairo (cairo_reference.h); pixels with alpha >= 0.5 are "covered"; the
// intersection over union of the two masks must be at least kMinIoU for every scene.

#include <gtest/gtest.h>

#include <cstdio>

#include "cairo_reference.h"
#include "render_test_util.h"
#include "scenes.h"
#include "toonamp/render/error.h"

namespace toonamp::render::golden {
namespace {

constexpr int kChannelTolerance = 3;
constexpr double kMaxDifferingFraction = 0.0005;
constexpr double kMinIoU = 0.97;

std::filesystem::path golden_path(const std::string& name) {
  return std::filesystem::path(TOONAMP_SOURCE_DIR) / "tests" / "golden" / "images" / (name + ".png");
}

Scene scene_named(const std::string& name) {
  for (auto& s : all_scenes())
    if (s.name == name) return s;
  throw Error("no scene " + name);
}

std::vector<std::string> scene_names() {
  std::vector<std::string> names;
  for (const auto& s : all_scenes()) names.push_back(s.name);
  return names;
}

class GoldenScene : public ::testing::TestWithParam<std::string> {
 protected:
  void TearDown() override { EXPECT_EQ(test::test_device().validation_messages(), 0u); }
};

TEST_P(GoldenScene, MatchesReviewedImage) {
  const Scene scene = scene_named(GetParam());
  StrokeRenderer renderer(test::test_device());
  const Image actual = renderer.render(scene.frame, scene.strokes);
  // A handful: one per layer of plan_draws (stroke_geometry.h), not one per stroke.
  EXPECT_LE(renderer.last_stats().draw_calls, kMaxStrokeDraws);
  test::expect_matches_golden(actual, golden_path(scene.name), "golden", scene.name, kChannelTolerance,
                              kMaxDifferingFraction);
  if (test::env_is_one("TOONAMP_UPDATE_GOLDEN"))
    GTEST_SKIP() << "wrote the golden of " << scene.name << " (TOONAMP_UPDATE_GOLDEN=1): look at it before committing";
}

// Same strokes, alpha forced to 1, on a transparent background: alpha is the union's coverage.
Scene coverage_scene(Scene s) {
  s.frame.background = {0.f, 0.f, 0.f, 0.f};
  for (auto& st : s.strokes) st.color.a = 1.f;
  return s;
}

struct Iou {
  std::uint64_t both = 0, either = 0;
  double value() const { return either ? double(both) / double(either) : 1.0; }
};

Iou coverage_iou(const Image& a, const Image& b) {
  Iou r;
  for (std::size_t i = 0; i < std::size_t(a.width) * a.height; ++i) {
    const bool ca = a.rgba[i * 4 + 3] >= 128, cb = b.rgba[i * 4 + 3] >= 128;
    r.both += ca && cb;
    r.either += ca || cb;
  }
  return r;
}

TEST_P(GoldenScene, CoverageMatchesCairo) {
  const Scene scene = coverage_scene(scene_named(GetParam()));
  StrokeRenderer renderer(test::test_device());
  const Image ours = renderer.render(scene.frame, scene.strokes);
  const Image cairo = cairo_render(scene.frame, scene.strokes);
  const Iou iou = coverage_iou(ours, cairo);
  std::printf("%s: coverage IoU vs Cairo %.4f (%llu covered pixels)\n", scene.name.c_str(), iou.value(),
              static_cast<unsigned long long>(iou.either));
  EXPECT_GT(iou.either, 500u);
  if (iou.value() < kMinIoU || test::env_is_one("TOONAMP_KEEP_IMAGES")) {
    const auto dir = test::output_dir("golden");
    write_png(dir / (scene.name + ".coverage.png"), ours);
    write_png(dir / (scene.name + ".coverage.cairo.png"), cairo);
    write_png(dir / (scene.name + ".coverage.diff.png"), test::diff_image(ours, cairo));
  }
  EXPECT_GE(iou.value(), kMinIoU) << scene.name << ": images in " << test::output_dir("golden");
}

// The colours too, translucency included: Cairo's single fill per stroke blends a stroke
// once, like the renderer. Differences are anti-aliasing (box filter vs exact area) on edges.
TEST_P(GoldenScene, ColoursMatchCairo) {
  const Scene scene = scene_named(GetParam());
  StrokeRenderer renderer(test::test_device());
  const Image ours = test::premultiplied(renderer.render(scene.frame, scene.strokes));
  const Image cairo = test::premultiplied(cairo_render(scene.frame, scene.strokes));
  const test::ImageDiff near = test::compare_images(ours, cairo, 4);
  const test::ImageDiff far = test::compare_images(ours, cairo, 64);
  std::printf("%s: vs Cairo %.3f %% of pixels differ by > 4, %.3f %% by > 64 (max %d)\n", scene.name.c_str(),
              100 * near.fraction_over(), 100 * far.fraction_over(), near.max_channel_diff);
  if (test::env_is_one("TOONAMP_KEEP_IMAGES")) {
    const auto dir = test::output_dir("golden");
    write_png(dir / (scene.name + ".cairo.png"), cairo);
    write_png(dir / (scene.name + ".ours.png"), ours);
    write_png(dir / (scene.name + ".cairo.diff.png"), test::diff_image(ours, cairo));
  }
  EXPECT_LT(near.fraction_over(), 0.05) << scene.name;
  EXPECT_LT(far.fraction_over(), 0.001) << scene.name;
}

INSTANTIATE_TEST_SUITE_P(Scenes, GoldenScene, ::testing::ValuesIn(scene_names()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
}  // namespace toonamp::render::golden
