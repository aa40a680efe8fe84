// StrokeRenderer and Device on the test device (lavapipe under ctest, with validation on).

#include "toonamp/render/stroke_renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>

#include "render_test_util.h"
#include "toonamp/render/error.h"

namespace toonamp::render {
namespace {

using test::test_device;

Stroke line(std::initializer_list<StrokePoint> points, Color color) {
  Stroke s;
  s.points = points;
  s.color = color;
  return s;
}

const std::uint8_t* pixel(const Image& img, std::uint32_t x, std::uint32_t y) {
  return img.rgba.data() + (std::size_t(y) * img.width + x) * 4;
}

class StrokeRendererTest : public ::testing::Test {
 protected:
  void TearDown() override { EXPECT_EQ(test_device().validation_messages(), 0u); }
};

TEST_F(StrokeRendererTest, ValidationIsOnUnderCtest) {
  test::expect_validation_on_under_ctest(test_device());
  EXPECT_FALSE(test_device().name().empty());
}

TEST_F(StrokeRendererTest, EmptyFrameIsTheBackground) {
  StrokeRenderer r(test_device());
  Frame f;
  f.width = 17;
  f.height = 9;
  f.background = {0.2f, 0.4f, 0.6f, 1.f};
  const Image img = r.render(f, {});
  ASSERT_EQ(img.width, 17u);
  ASSERT_EQ(img.height, 9u);
  for (std::uint32_t y = 0; y < 9; ++y)
    for (std::uint32_t x = 0; x < 17; ++x) {
      const std::uint8_t* p = pixel(img, x, y);
      EXPECT_EQ(p[0], 51);
      EXPECT_EQ(p[1], 102);
      EXPECT_EQ(p[2], 153);
      EXPECT_EQ(p[3], 255);
    }
  EXPECT_EQ(r.last_stats().draw_calls, 0u);
}

TEST_F(StrokeRendererTest, OnePixelAndMaximumSidesRender) {
  StrokeRenderer r(test_device());
  Frame f;
  f.width = 1;
  f.height = 1;
  const Stroke dot = line({{{0.5f, 0.5f}, 4.f}}, {0.f, 0.f, 0.f, 1.f});
  Image img = r.render(f, std::span(&dot, 1));
  EXPECT_EQ(img.rgba, (std::vector<std::uint8_t>{0, 0, 0, 255}));

  // The widest frame there is: 16384 x 8 (tiled, the tiles meet seamlessly).
  f.width = kMaxTargetSize;
  f.height = 8;
  const Stroke across = line({{{2.f, 4.f}, 4.f}, {{16380.f, 4.f}, 4.f}}, {1.f, 0.f, 0.f, 1.f});
  img = r.render(f, std::span(&across, 1));
  EXPECT_GE(r.last_stats().tiles, 8u);
  for (std::uint32_t x = 4; x < 16378; x += 97) {
    const std::uint8_t* p = pixel(img, x, 3);
    ASSERT_EQ(p[0], 255) << "x " << x;
    ASSERT_EQ(p[1], 0) << "x " << x;
  }
}

TEST_F(StrokeRendererTest, RefusesBadSizesWithAClearError) {
  StrokeRenderer r(test_device());
  auto message_of = [&](std::uint32_t w, std::uint32_t h) -> std::string {
    Frame f;
    f.width = w;
    f.height = h;
    try {
      r.render(f, {});
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message_of(0, 10).find("at least 1"), std::string::npos);
  EXPECT_NE(message_of(10, 0).find("at least 1"), std::string::npos);
  EXPECT_NE(message_of(kMaxTargetSize + 1, 10).find("16384"), std::string::npos);
  EXPECT_NE(message_of(kMaxTargetSize, kMaxTargetSize).find("MiB"), std::string::npos);
  Frame f;
  f.width = f.height = 8;
  f.view.scale = 0.f;
  EXPECT_THROW(r.render(f, {}), Error);
  // The renderer still works after refusing.
  EXPECT_EQ(message_of(4, 4), "");
}

// One layer of 50 % blue over white is (127 or 128, same, 255); count pixels darker than that.
struct Layers {
  int one_layer = 0, darker = 0, darkest = 255;
};
Layers count_layers(const Image& img) {
  Layers l;
  for (std::size_t i = 0; i < std::size_t(img.width) * img.height; ++i) {
    const std::uint8_t* p = img.rgba.data() + i * 4;
    EXPECT_EQ(p[2], 255);
    if (p[0] == 127 || p[0] == 128) ++l.one_layer;
    if (p[0] < 126) ++l.darker;
    l.darkest = std::min<int>(l.darkest, p[0]);
  }
  return l;
}

// A translucent stroke whose neighbouring segments overlap a lot (a zigzag of 2 px steps,
// 24-36 px wide) is blended exactly once everywhere, edges included.
TEST_F(StrokeRendererTest, TranslucentStrokeIsBlendedOnceWhereItsSegmentsOverlap) {
  StrokeRenderer r(test_device());
  Frame f;
  f.width = 160;
  f.height = 120;
  Stroke s;
  s.color = {0.f, 0.f, 1.f, 0.5f};
  for (int i = 0; i <= 60; ++i)
    s.points.push_back({{20.f + 2.f * float(i), 40.f + ((i % 2) ? 6.f : -6.f)}, 24.f + 0.2f * float(i)});
  s.points.push_back({{140.f, 100.f}, 10.f});  // a sharp turn down
  s.points.push_back({{150.f, 60.f}, 10.f});   // and a sharp turn back up
  const Layers l = count_layers(r.render(f, std::span(&s, 1)));
  EXPECT_EQ(l.darker, 0) << "darkest red " << l.darkest;
  EXPECT_GT(l.one_layer, 3000);
}

// A translucent stroke that comes back over itself (parts far apart along the stroke) is
// blended once too, its anti-aliased edges included.
TEST_F(StrokeRendererTest, TranslucentStrokeComingBackOverItself) {
  StrokeRenderer r(test_device());
  Frame f;
  f.width = 160;
  f.height = 100;
  Stroke s;
  s.color = {0.f, 0.f, 1.f, 0.5f};
  for (int i = 0; i <= 12; ++i) s.points.push_back({{20.f + 10.f * float(i), 40.f}, 20.f});
  s.points.push_back({{140.f, 80.f}, 20.f});
  s.points.push_back({{30.f, 50.f}, 24.f});  // back across the first part
  for (int i = 0; i <= 40; ++i) {            // and a loop of short segments
    const float a = float(i) * 0.2f;
    s.points.push_back({{60.f + 25.f * std::cos(a) + float(i), 50.f + 25.f * std::sin(a)}, 12.f});
  }
  const Image img = r.render(f, std::span(&s, 1));
  const Layers l = count_layers(img);
  EXPECT_GT(l.one_layer, 4000);
  EXPECT_EQ(l.darker, 0) << "darkest red " << l.darkest;
  EXPECT_NEAR(pixel(img, 60, 43)[0], 128, 1);  // deep inside both parts: one layer
}

// Opaque stroke crossing itself: the crossing has no light seam (the later part's interior
// is not held back by the earlier part's anti-aliased edge).
TEST_F(StrokeRendererTest, OpaqueSelfCrossingHasNoSeam) {
  StrokeRenderer r(test_device());
  Frame f;
  f.width = 100;
  f.height = 100;
  const Stroke s = line({{{10.f, 50.f}, 12.f}, {{90.f, 50.f}, 12.f}, {{90.f, 90.f}, 12.f}, {{50.f, 90.f}, 12.f},
                         {{50.f, 10.f}, 12.f}},
                        {0.f, 0.f, 0.f, 1.f});
  const Image img = r.render(f, std::span(&s, 1));
  // Everything within 4 px of the crossing at (50, 50) is solid black.
  for (std::uint32_t y = 46; y <= 54; ++y)
    for (std::uint32_t x = 46; x <= 54; ++x) EXPECT_EQ(pixel(img, x, y)[0], 0) << x << "," << y;
}

TEST_F(StrokeRendererTest, LaterStrokesAreOnTop) {
  StrokeRenderer r(test_device());
  Frame f;
  f.width = 40;
  f.height = 40;
  const Stroke strokes[] = {line({{{5.f, 20.f}, 10.f}, {{35.f, 20.f}, 10.f}}, {1.f, 0.f, 0.f, 1.f}),
                            line({{{20.f, 5.f}, 10.f}, {{20.f, 35.f}, 10.f}}, {0.f, 1.f, 0.f, 1.f})};
  const Image img = r.render(f, strokes);
  EXPECT_EQ(pixel(img, 20, 20)[1], 255);
  EXPECT_EQ(pixel(img, 20, 20)[0], 0);
  EXPECT_EQ(pixel(img, 8, 20)[0], 255);
  const Stroke reversed[] = {strokes[1], strokes[0]};
  const Image img2 = r.render(f, reversed);
  EXPECT_EQ(pixel(img2, 20, 20)[0], 255);
}

TEST_F(StrokeRendererTest, ManyStrokesInOneDrawLastOnTop) {
  StrokeRenderer r(test_device());
  Frame f;
  f.width = 64;
  f.height = 64;
  // 20001 dots at one place, alternating colour: the last one (blue) wins.
  std::vector<Stroke> strokes;
  for (std::uint32_t i = 0; i <= 20000; ++i)
    strokes.push_back(line({{{32.f, 32.f}, 20.f}}, i % 2 ? Color{1.f, 0.f, 0.f, 1.f} : Color{0.f, 0.f, 1.f, 1.f}));
  const Image img = r.render(f, strokes);
  EXPECT_EQ(r.last_stats().draw_calls, 1u);
  EXPECT_EQ(pixel(img, 32, 32)[0], 0);
  EXPECT_EQ(pixel(img, 32, 32)[2], 255);
}

// A stroke that crosses itself needs the comparing pipeline, the others not: several draws,
// and still the later stroke on top of the earlier ones where they share pixels.
TEST_F(StrokeRendererTest, StrokesStayInOrderAcrossTheComparingDraw) {
  StrokeRenderer r(test_device());
  Frame f;
  f.width = 80;
  f.height = 80;
  const Stroke under = line({{{5.f, 40.5f}, 6.f}, {{75.f, 40.5f}, 6.f}}, {0.f, 1.f, 0.f, 1.f});
  const Stroke loop = line({{{10.f, 20.f}, 6.f}, {{60.f, 60.f}, 6.f}, {{60.f, 20.f}, 6.f}, {{10.f, 60.f}, 6.f}},
                           {1.f, 0.f, 0.f, 0.5f});  // crosses itself at (35, 40)
  const Stroke over = line({{{40.5f, 5.f}, 4.f}, {{40.5f, 75.f}, 4.f}}, {0.f, 0.f, 1.f, 1.f});
  const Stroke strokes[] = {under, loop, over};
  const Image img = r.render(f, strokes);
  EXPECT_GE(r.last_stats().draw_calls, 2u);
  EXPECT_LE(r.last_stats().draw_calls, kMaxStrokeDraws);
  // The blue line is on top of the loop's crossing.
  EXPECT_EQ(pixel(img, 40, 40)[2], 255);
  EXPECT_EQ(pixel(img, 40, 40)[0], 0);
  // At the loop's crossing (35, 40), over the green line: half red over green, blended once.
  const std::uint8_t* c = pixel(img, 35, 40);
  EXPECT_NEAR(c[0], 128, 2);
  EXPECT_NEAR(c[1], 127, 2);
  EXPECT_EQ(c[2], 0);
}

TEST_F(StrokeRendererTest, TiledRenderMatchesOneTile) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  std::vector<Stroke> strokes(30);
  for (auto& s : strokes) {
    glm::vec2 p{u(rng) * 300.f, u(rng) * 200.f};
    for (int i = 0; i < 12; ++i) {
      s.points.push_back({p, 1.f + 25.f * u(rng)});
      p += glm::vec2(u(rng) * 40.f - 20.f, u(rng) * 40.f - 20.f);
    }
    s.color = {u(rng), u(rng), u(rng), 0.3f + 0.7f * u(rng)};
  }
  Frame f;
  f.width = 301;
  f.height = 203;
  f.background = {1.f, 1.f, 0.9f, 0.7f};
  StrokeRenderer whole(test_device());
  StrokeRenderer tiled(test_device(), RendererOptions{64});
  const Image a = whole.render(f, strokes);
  const Image b = tiled.render(f, strokes);
  EXPECT_EQ(whole.last_stats().tiles, 1u);
  EXPECT_EQ(tiled.last_stats().tiles, 20u);
  // Not bit-identical: a pixel's position in its capsule's frame is interpolated across the
  // tile's own viewport, which rounds differently; a difference of 2 of 255 at most.
  const test::ImageDiff d = test::compare_images(a, b, 2);
  EXPECT_EQ(d.over_tolerance, 0u) << "max diff " << d.max_channel_diff;
}

TEST_F(StrokeRendererTest, TransparentBackgroundGivesCoverageInAlpha) {
  StrokeRenderer r(test_device());
  Frame f;
  f.width = 40;
  f.height = 20;
  f.background = {0.f, 0.f, 0.f, 0.f};
  const Stroke s = line({{{5.f, 10.5f}, 8.f}, {{35.f, 10.5f}, 8.f}}, {1.f, 0.5f, 0.f, 1.f});
  const Image img = r.render(f, std::span(&s, 1));
  EXPECT_EQ(pixel(img, 20, 10)[3], 255);
  EXPECT_EQ(pixel(img, 20, 1)[3], 0);
  // The edges are at y = 6.5 and 14.5: the rows whose pixel centres lie on them are half covered.
  EXPECT_NEAR(pixel(img, 20, 6)[3], 128, 1);
  EXPECT_NEAR(pixel(img, 20, 14)[3], 128, 1);
  EXPECT_EQ(pixel(img, 20, 5)[3], 0);
  // Straight colour comes back even where alpha is partial.
  EXPECT_NEAR(pixel(img, 20, 6)[0], 255, 1);
  EXPECT_NEAR(pixel(img, 20, 6)[1], 128, 3);
}

TEST_F(StrokeRendererTest, DrawReusesTheTargetAndCountsTriangles) {
  StrokeRenderer r(test_device());
  Frame f;
  f.width = 64;
  f.height = 48;
  const Stroke s = line({{{5.f, 5.f}, 3.f}, {{60.f, 40.f}, 3.f}, {{5.f, 40.f}, 3.f}}, {0.f, 0.f, 0.f, 1.f});
  for (int i = 0; i < 3; ++i) r.draw(f, std::span(&s, 1));
  EXPECT_EQ(r.last_stats().segments, 2u);
  EXPECT_EQ(r.last_stats().triangles, 4u);
  EXPECT_EQ(r.last_stats().draw_calls, 1u);
  r.set_raw_triangles(f, std::span(&s, 1));
  r.draw_raw_triangles();
  EXPECT_EQ(r.last_stats().triangles, 4u);
}

TEST(Device, UnknownFilterListsTheDevices) {
  DeviceOptions o;
  o.device_filter = "no-such-gpu-xyz";
  try {
    Device::create(o);
    FAIL() << "created a device for a filter that matches nothing";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("no-such-gpu-xyz"), std::string::npos) << m;
    EXPECT_NE(m.find(test_device().name()), std::string::npos) << m;
  }
}

TEST(Device, FilterIsACaseInsensitiveSubstring) {
  DeviceOptions o;
  o.device_filter = "LLVMPIPE";
  auto d = Device::create(o);
  EXPECT_NE(d->name().find("llvmpipe"), std::string::npos);
  EXPECT_TRUE(d->is_cpu());
}

// Environment changes below affect only this test process (ctest runs each test alone).
TEST(Device, NoVulkanDriverIsAClearError) {
  ::setenv("VK_ICD_FILENAMES", "/nonexistent/none.json", 1);
  ::setenv("VK_DRIVER_FILES", "/nonexistent/none.json", 1);
  DeviceOptions o;
  try {
    Device::create(o);
    ADD_FAILURE() << "created a device with no driver";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no Vulkan device"), std::string::npos) << e.what();
  }
  ::unsetenv("VK_ICD_FILENAMES");
  ::unsetenv("VK_DRIVER_FILES");
}

TEST(Device, MissingValidationLayerIsAnError) {
  ::setenv("VK_LAYER_PATH", "/nonexistent", 1);
  DeviceOptions o;
  o.validation = true;
  try {
    Device::create(o);
    ADD_FAILURE() << "validation asked for, but the device was created without the layer";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("VK_LAYER_KHRONOS_validation"), std::string::npos) << e.what();
  }
  ::unsetenv("VK_LAYER_PATH");
}

// Everything a renderer creates is destroyed with it: the validation layer reports leaked
// objects when the device is destroyed, and there must be none.
TEST(Device, RendererAndDeviceLeaveNoVulkanObjects) {
  DeviceOptions o = DeviceOptions::from_environment();
  o.device_filter = o.device_filter.empty() ? "llvmpipe" : o.device_filter;
  o.validation = true;
  const std::uint32_t before = validation_messages_in_process();
  {
    auto device = Device::create(o);
    ASSERT_TRUE(device->validation_enabled());
    StrokeRenderer r(*device, RendererOptions{48});
    Frame f;
    f.width = 70;
    f.height = 40;
    const Stroke s = line({{{5.f, 5.f}, 6.f}, {{60.f, 30.f}, 2.f}}, {0.f, 0.f, 0.f, 0.5f});
    r.render(f, std::span(&s, 1));
    r.draw(f, std::span(&s, 1));
    f.width = 20;  // a new target size
    r.render(f, std::span(&s, 1));
    r.set_raw_triangles(f, std::span(&s, 1));
    r.draw_raw_triangles();
    EXPECT_EQ(device->validation_messages(), 0u);
  }
  EXPECT_EQ(validation_messages_in_process(), before);
}

}  // namespace
}  // namespace toonamp::render
