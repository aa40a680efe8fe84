// The sprite pipeline (render/sprite.h) on the test device: a mesh drawn undeformed is the PNG
// resampled; a deformed one puts every texel where the mesh says (checked against a CPU
// rasteriser of the same triangles); sprites lie under strokes; textures upload once.

#include "toonamp/render/sprite.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include <glm/geometric.hpp>

#include "render_test_util.h"
#include "toonamp/render/error.h"
#include "toonamp/render/stroke_renderer.h"

namespace toonamp::render {
namespace {

using test::test_device;

class SpriteTest : public ::testing::Test {
 protected:
  void TearDown() override { EXPECT_EQ(test_device().validation_messages(), 0u); }
};

// A texture with smooth gradients, hard edges and partial alpha: red/green ramps, a blue
// square, a transparent border ring and a half-transparent band.
Image test_texture(std::uint32_t w, std::uint32_t h) {
  Image img{w, h, std::vector<std::uint8_t>(std::size_t(w) * h * 4)};
  for (std::uint32_t y = 0; y < h; ++y)
    for (std::uint32_t x = 0; x < w; ++x) {
      std::uint8_t* p = &img.rgba[(std::size_t(y) * w + x) * 4];
      p[0] = std::uint8_t(255 * x / (w - 1));
      p[1] = std::uint8_t(255 * y / (h - 1));
      const bool square = x > w / 3 && x < w / 2 && y > h / 3 && y < h / 2;
      p[2] = square ? 255 : 40;
      p[3] = (x < 2 || y < 2 || x + 2 >= w || y + 2 >= h) ? 0 : (y > 3 * h / 4 ? 128 : 255);
    }
  return img;
}

struct Rgba {
  float r, g, b, a;  // premultiplied, 0..255
};

// The texture as the GPU holds it (premultiplied to 8 bits), sampled bilinearly with
// clamp-to-edge at texture coordinates uv, as Vulkan's linear filter does.
Rgba sample(const Image& img, glm::vec2 uv) {
  const float fx = uv.x * float(img.width) - 0.5f, fy = uv.y * float(img.height) - 0.5f;
  const int x0 = int(std::floor(fx)), y0 = int(std::floor(fy));
  const float tx = fx - float(x0), ty = fy - float(y0);
  Rgba out{0, 0, 0, 0};
  for (int dy = 0; dy < 2; ++dy)
    for (int dx = 0; dx < 2; ++dx) {
      const int x = std::clamp(x0 + dx, 0, int(img.width) - 1), y = std::clamp(y0 + dy, 0, int(img.height) - 1);
      const float w = (dx ? tx : 1.f - tx) * (dy ? ty : 1.f - ty);
      const std::uint8_t* p = &img.rgba[(std::size_t(y) * img.width + x) * 4];
      const unsigned a = p[3];
      out.r += w * float((p[0] * a + 127) / 255);
      out.g += w * float((p[1] * a + 127) / 255);
      out.b += w * float((p[2] * a + 127) / 255);
      out.a += w * float(a);
    }
  return out;
}

// A CPU rasteriser of the sprite's triangles (the split sprite_triangles() gives) over an opaque
// background: pixel centres inside a triangle take the texture at the interpolated uv.
// `inside_margin`: pixels whose centre is nearer than this to the mesh's outer boundary are
// reported as unknown (nullopt) -- there the GPU's edge rule decides.
std::vector<std::optional<std::array<int, 3>>> reference(const SpriteMesh& m, const Image& tex, std::uint32_t w,
                                                         std::uint32_t h, std::array<int, 3> background) {
  std::vector<std::optional<std::array<int, 3>>> out(std::size_t(w) * h);
  std::vector<std::uint32_t> tris;
  sprite_triangles(m.columns, m.rows, tris);
  for (std::uint32_t y = 0; y < h; ++y)
    for (std::uint32_t x = 0; x < w; ++x) {
      const glm::vec2 p{float(x) + 0.5f, float(y) + 0.5f};
      std::optional<glm::vec2> uv;
      bool near_edge = false;
      for (std::size_t t = 0; t < tris.size(); t += 3) {
        const glm::vec2 a = m.positions[tris[t]], b = m.positions[tris[t + 1]], c = m.positions[tris[t + 2]];
        const float area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
        const float l1 = ((p.x - a.x) * (c.y - a.y) - (p.y - a.y) * (c.x - a.x)) / area;
        const float l2 = ((b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x)) / area;
        const float l0 = 1.f - l1 - l2;
        const float eps = 1e-4f;
        if (l0 >= -eps && l1 >= -eps && l2 >= -eps) {
          if (std::min({l0, l1, l2}) < 0.02f) near_edge = true;  // maybe on the outer boundary
          uv = m.uvs[tris[t]] * l0 + m.uvs[tris[t + 1]] * l1 + m.uvs[tris[t + 2]] * l2;
          if (!near_edge) break;
        }
      }
      std::array<int, 3> rgb = background;
      if (uv) {
        const Rgba s = sample(tex, *uv);
        rgb = {int(std::lround(s.r + background[0] * (1.f - s.a / 255.f))),
               int(std::lround(s.g + background[1] * (1.f - s.a / 255.f))),
               int(std::lround(s.b + background[2] * (1.f - s.a / 255.f)))};
      }
      if (near_edge) continue;  // left unknown
      out[std::size_t(y) * w + x] = rgb;
    }
  return out;
}

// Pixels where the image and the reference differ by more than `tolerance` in some channel.
int mismatches(const Image& img, const std::vector<std::optional<std::array<int, 3>>>& ref, int tolerance,
               int* max_diff) {
  int bad = 0;
  *max_diff = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    if (!ref[i]) continue;
    int d = 0;
    for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(img.rgba[i * 4 + c]) - (*ref[i])[c]));
    *max_diff = std::max(*max_diff, d);
    if (d > tolerance) ++bad;
  }
  return bad;
}

struct Grid {
  std::vector<glm::vec2> positions, uvs;
  int columns, rows;
  SpriteMesh mesh(const Image& tex) const { return {positions, uvs, columns, rows, &tex}; }
};

// A columns x rows grid over the rectangle [x0, x0 + w] x [y0, y0 + h].
Grid grid(int columns, int rows, float x0, float y0, float w, float h) {
  Grid g{{}, {}, columns, rows};
  for (int j = 0; j <= rows; ++j)
    for (int i = 0; i <= columns; ++i) {
      const glm::vec2 uv{float(i) / float(columns), float(j) / float(rows)};
      g.uvs.push_back(uv);
      g.positions.push_back({x0 + uv.x * w, y0 + uv.y * h});
    }
  return g;
}

Frame frame(std::uint32_t w, std::uint32_t h) {
  Frame f;
  f.width = w;
  f.height = h;
  f.background = {0.9f, 0.8f, 0.7f, 1.f};
  return f;
}

constexpr std::array<int, 3> kBackground = {230, 204, 179};  // 0.9, 0.8, 0.7 in 8 bits

TEST_F(SpriteTest, UndeformedAtOneToOneIsThePng) {
  const Image tex = test_texture(48, 40);
  const Grid g = grid(4, 3, 10.f, 6.f, 48.f, 40.f);
  StrokeRenderer r(test_device());
  const SpriteMesh m = g.mesh(tex);
  const Image img = r.render(frame(64, 52), std::span(&m, 1), {});
  EXPECT_EQ(r.last_stats().sprites, 1u);
  // Pixel (10 + x, 6 + y) is texel (x, y) over the background, exactly up to rounding.
  int worst = 0;
  for (std::uint32_t y = 0; y < 40; ++y)
    for (std::uint32_t x = 0; x < 48; ++x) {
      const std::uint8_t* t = &tex.rgba[(std::size_t(y) * 48 + x) * 4];
      const std::uint8_t* p = &img.rgba[(std::size_t(6 + y) * 64 + 10 + x) * 4];
      const float a = t[3] / 255.f;
      for (int c = 0; c < 3; ++c) {
        const float want = float((t[c] * unsigned(t[3]) + 127) / 255) + kBackground[c] * (1.f - a);
        worst = std::max(worst, std::abs(int(p[c]) - int(std::lround(want))));
      }
      ASSERT_EQ(p[3], 255);
    }
  EXPECT_LE(worst, 2);
  // Outside the mesh: the background.
  for (std::uint32_t x = 0; x < 64; ++x) EXPECT_EQ(img.rgba[(std::size_t(2) * 64 + x) * 4 + 0], kBackground[0]);
}

TEST_F(SpriteTest, UndeformedScaledIsThePngResampledBilinearly) {
  const Image tex = test_texture(40, 32);
  const Grid g = grid(5, 4, 7.3f, 5.1f, 100.f, 80.f);
  const SpriteMesh m = g.mesh(tex);
  StrokeRenderer r(test_device());
  const Image img = r.render(frame(120, 96), std::span(&m, 1), {});
  const auto ref = reference(m, tex, 120, 96, kBackground);
  int worst = 0;
  const int bad = mismatches(img, ref, 3, &worst);
  EXPECT_EQ(bad, 0) << "worst channel difference " << worst;
}

TEST_F(SpriteTest, DeformedMeshMovesPixelsAsTheMeshSays) {
  const Image tex = test_texture(40, 32);
  Grid g = grid(6, 5, 20.f, 16.f, 90.f, 70.f);
  // A lattice-like deformation: shear, a bulge and a moved corner.
  for (glm::vec2& p : g.positions) {
    const glm::vec2 q = p - glm::vec2(65.f, 51.f);
    p += glm::vec2(5.f + 0.25f * q.y + 6.f * std::sin(q.y * 0.06f), 3.f + 4.f * std::cos(q.x * 0.05f));
  }
  g.positions.back() += glm::vec2(12.f, 9.f);
  const SpriteMesh m = g.mesh(tex);
  StrokeRenderer r(test_device());
  const Image img = r.render(frame(170, 130), std::span(&m, 1), {});
  const auto ref = reference(m, tex, 170, 130, kBackground);
  int worst = 0;
  const int bad = mismatches(img, ref, 3, &worst);
  EXPECT_EQ(bad, 0) << "worst channel difference " << worst;

  // And the blue square's centre (uv of its texel centre) lands where the mesh maps that uv.
  const Grid flat_grid = grid(6, 5, 20.f, 16.f, 90.f, 70.f);  // outlives the mesh's spans
  const SpriteMesh flat = flat_grid.mesh(tex);
  const Image before = r.render(frame(170, 130), std::span(&flat, 1), {});
  auto centroid = [](const Image& im) {
    glm::dvec2 sum{0.0};
    double n = 0;
    for (std::uint32_t y = 0; y < im.height; ++y)
      for (std::uint32_t x = 0; x < im.width; ++x) {
        const std::uint8_t* p = &im.rgba[(std::size_t(y) * im.width + x) * 4];
        if (p[2] > 200 && p[0] < 150) {
          sum += glm::dvec2(x + 0.5, y + 0.5);
          n += 1;
        }
      }
    return n > 0 ? glm::vec2(sum / n) : glm::vec2(-1.f);
  };
  const glm::vec2 c0 = centroid(before), c1 = centroid(img);
  ASSERT_GT(c0.x, 0.f);
  ASSERT_GT(c1.x, 0.f);
  // Map c0 through the deformation the mesh encodes (find its triangle in the flat mesh).
  std::vector<std::uint32_t> tris;
  sprite_triangles(6, 5, tris);
  std::optional<glm::vec2> mapped;
  for (std::size_t t = 0; t < tris.size() && !mapped; t += 3) {
    const glm::vec2 a = flat.positions[tris[t]], b = flat.positions[tris[t + 1]], c = flat.positions[tris[t + 2]];
    const float area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    const float l1 = ((c0.x - a.x) * (c.y - a.y) - (c0.y - a.y) * (c.x - a.x)) / area;
    const float l2 = ((b.x - a.x) * (c0.y - a.y) - (b.y - a.y) * (c0.x - a.x)) / area;
    if (l1 >= 0 && l2 >= 0 && l1 + l2 <= 1)
      mapped = m.positions[tris[t]] * (1 - l1 - l2) + m.positions[tris[t + 1]] * l1 + m.positions[tris[t + 2]] * l2;
  }
  ASSERT_TRUE(mapped);
  EXPECT_GT(glm::length(*mapped - c0), 5.f) << "the deformation should move the square";
  EXPECT_LT(glm::length(c1 - *mapped), 1.f) << "square at " << c1.x << "," << c1.y << ", mesh says " << mapped->x
                                            << "," << mapped->y;
}

TEST_F(SpriteTest, SpritesAreUnderStrokesAndInArrayOrder) {
  Image red{1, 1, {255, 0, 0, 255}}, blue{1, 1, {0, 0, 255, 255}};
  const Grid a = grid(1, 1, 0.f, 0.f, 30.f, 30.f), b = grid(1, 1, 15.f, 0.f, 30.f, 30.f);
  const SpriteMesh sprites[] = {a.mesh(red), b.mesh(blue)};
  Stroke s;
  s.points = {{{0.f, 20.f}, 6.f}, {{60.f, 20.f}, 6.f}};
  s.color = {0.f, 1.f, 0.f, 1.f};
  StrokeRenderer r(test_device());
  const Image img = r.render(frame(60, 30), sprites, std::span(&s, 1));
  auto px = [&](int x, int y) { return &img.rgba[(std::size_t(y) * 60 + x) * 4]; };
  EXPECT_EQ(px(5, 5)[0], 255);   // red alone
  EXPECT_EQ(px(20, 5)[2], 255);  // blue over red
  EXPECT_EQ(px(20, 5)[0], 0);
  EXPECT_EQ(px(20, 20)[1], 255);  // the stroke over both
  EXPECT_EQ(px(20, 20)[2], 0);
  EXPECT_EQ(px(55, 5)[0], kBackground[0]);
  EXPECT_EQ(r.last_stats().sprites, 2u);
  EXPECT_EQ(r.last_stats().strokes, 1u);
}

TEST_F(SpriteTest, NoSpritesIsTheStrokeRender) {
  Stroke s;
  s.points = {{{3.f, 4.f}, 5.f}, {{30.f, 20.f}, 2.f}};
  s.color = {0.2f, 0.3f, 0.9f, 0.6f};
  StrokeRenderer r(test_device());
  const Image plain = r.render(frame(40, 30), std::span(&s, 1));
  const Image with = r.render(frame(40, 30), {}, std::span(&s, 1));
  EXPECT_EQ(plain.rgba, with.rgba);
}

TEST_F(SpriteTest, TexturesUploadOnceAcrossFramesAndAgainWhenChanged) {
  Image tex = test_texture(16, 16);
  Grid g = grid(2, 2, 2.f, 2.f, 20.f, 20.f);
  StrokeRenderer r(test_device());
  for (int frame_index = 0; frame_index < 5; ++frame_index) {
    g.positions[4].x += 0.5f;  // the mesh moves every frame, the texture does not
    const SpriteMesh m = g.mesh(tex);
    r.render(frame(24, 24), std::span(&m, 1), {});
    EXPECT_EQ(r.last_stats().texture_uploads, frame_index == 0 ? 1u : 0u) << "frame " << frame_index;
  }
  tex.rgba[0] ^= 0xff;
  const SpriteMesh m = g.mesh(tex);
  r.render(frame(24, 24), std::span(&m, 1), {});
  EXPECT_EQ(r.last_stats().texture_uploads, 1u);
}

TEST_F(SpriteTest, TiledFramesMatchOneTile) {
  const Image tex = test_texture(32, 32);
  const Grid g = grid(3, 3, 3.f, 4.f, 70.f, 60.f);
  const SpriteMesh m = g.mesh(tex);
  StrokeRenderer whole(test_device()), tiled(test_device(), {.max_tile_size = 16});
  const Image a = whole.render(frame(80, 70), std::span(&m, 1), {});
  const Image b = tiled.render(frame(80, 70), std::span(&m, 1), {});
  EXPECT_GT(tiled.last_stats().tiles, 1u);
  EXPECT_EQ(a.rgba, b.rgba);
}

TEST_F(SpriteTest, BadMeshesAreRefused) {
  const Image tex = test_texture(8, 8);
  StrokeRenderer r(test_device());
  Grid g = grid(2, 2, 0.f, 0.f, 8.f, 8.f);
  SpriteMesh m = g.mesh(tex);
  m.columns = 3;
  EXPECT_THROW(r.render(frame(8, 8), std::span(&m, 1), {}), Error);
  m = g.mesh(tex);
  m.texture = nullptr;
  EXPECT_THROW(r.render(frame(8, 8), std::span(&m, 1), {}), Error);
  const Image broken{4, 4, std::vector<std::uint8_t>(10)};
  m = g.mesh(broken);
  EXPECT_THROW(r.render(frame(8, 8), std::span(&m, 1), {}), Error);
  // Non-finite vertices drop their triangles, nothing else.
  g.positions[0] = {std::nanf(""), 0.f};
  m = g.mesh(tex);
  EXPECT_NO_THROW(r.render(frame(8, 8), std::span(&m, 1), {}));
}

}  // namespace
}  // namespace toonamp::render
