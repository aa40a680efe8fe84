#include "toonamp/render/gif.h"

#include <gif_lib.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "toonamp/render/error.h"

namespace toonamp::render {
namespace {

// A smooth two-axis gradient with a moving disc: the hardest case for banding in 256 colours.
Image gradient_frame(std::uint32_t w, std::uint32_t h, int frame, int frames) {
  Image img{w, h, std::vector<std::uint8_t>(std::size_t(w) * h * 4)};
  const double cx = w * (0.2 + 0.6 * frame / frames), cy = h * 0.5;
  for (std::uint32_t y = 0; y < h; ++y)
    for (std::uint32_t x = 0; x < w; ++x) {
      std::uint8_t* p = &img.rgba[(std::size_t(y) * w + x) * 4];
      const bool disc = std::hypot(x - cx, y - cy) < h * 0.2;
      p[0] = disc ? 220 : static_cast<std::uint8_t>(255.0 * x / (w - 1));
      p[1] = disc ? 40 : static_cast<std::uint8_t>(255.0 * y / (h - 1));
      p[2] = disc ? 90 : 160;
      p[3] = 255;
    }
  return img;
}

struct Decoded {
  std::vector<Image> frames;
  std::vector<int> delays;
  bool loops_forever = false;
};

// Decodes with giflib itself, compositing frames as a viewer does.
Decoded decode(const std::string& path) {
  int error = 0;
  GifFileType* gif = DGifOpenFileName(path.c_str(), &error);
  EXPECT_NE(gif, nullptr);
  Decoded d;
  if (!gif) return d;
  EXPECT_EQ(DGifSlurp(gif), GIF_OK);
  const int w = gif->SWidth, h = gif->SHeight;
  Image canvas{std::uint32_t(w), std::uint32_t(h), std::vector<std::uint8_t>(std::size_t(w) * h * 4, 0)};
  for (int i = 0; i < gif->ImageCount; ++i) {
    const SavedImage& si = gif->SavedImages[i];
    GraphicsControlBlock gcb{};
    DGifSavedExtensionToGCB(gif, i, &gcb);
    d.delays.push_back(gcb.DelayTime);
    const ColorMapObject* map = si.ImageDesc.ColorMap ? si.ImageDesc.ColorMap : gif->SColorMap;
    for (int y = 0; y < si.ImageDesc.Height; ++y)
      for (int x = 0; x < si.ImageDesc.Width; ++x) {
        const int idx = si.RasterBits[y * si.ImageDesc.Width + x];
        if (idx == gcb.TransparentColor) continue;
        std::uint8_t* p = &canvas.rgba[(std::size_t(y + si.ImageDesc.Top) * w + x + si.ImageDesc.Left) * 4];
        p[0] = map->Colors[idx].Red, p[1] = map->Colors[idx].Green, p[2] = map->Colors[idx].Blue, p[3] = 255;
      }
    for (int e = 0; e < si.ExtensionBlockCount; ++e) {
      const ExtensionBlock& b = si.ExtensionBlocks[e];
      if (b.Function == APPLICATION_EXT_FUNC_CODE && b.ByteCount == 11 &&
          std::memcmp(b.Bytes, "NETSCAPE2.0", 11) == 0 && e + 1 < si.ExtensionBlockCount) {
        const ExtensionBlock& n = si.ExtensionBlocks[e + 1];
        d.loops_forever = n.ByteCount == 3 && n.Bytes[0] == 1 && n.Bytes[1] == 0 && n.Bytes[2] == 0;
      }
    }
    d.frames.push_back(canvas);
  }
  DGifCloseFile(gif, &error);
  return d;
}

TEST(GifExport, LoopsForeverWithTheRequestedDelayAndFaithfulColours) {
  const int n = 12;
  std::vector<Image> frames;
  for (int i = 0; i < n; ++i) frames.push_back(gradient_frame(160, 120, i, n));
  const auto path = (std::filesystem::temp_directory_path() / "toonamp_gif_test.gif").string();
  write_gif(path, frames, {.frame_seconds = 1.0 / 25.0});
  const Decoded d = decode(path);
  ASSERT_EQ(d.frames.size(), std::size_t(n));
  EXPECT_TRUE(d.loops_forever);
  for (const int delay : d.delays) EXPECT_EQ(delay, 4);

  // Colour error after quantisation: small on average and bounded everywhere, so a smooth
  // gradient shows no visible bands.
  for (int i = 0; i < n; ++i) {
    double sum = 0.0;
    int worst = 0;
    const auto& a = frames[i].rgba;
    const auto& b = d.frames[i].rgba;
    for (std::size_t k = 0; k < a.size(); k += 4)
      for (int c = 0; c < 3; ++c) {
        const int e = std::abs(int(a[k + c]) - int(b[k + c]));
        sum += e;
        worst = std::max(worst, e);
      }
    const double mean = sum / (a.size() / 4 * 3);
    EXPECT_LT(mean, 4.0) << "frame " << i;
    EXPECT_LE(worst, 24) << "frame " << i;
  }
  std::filesystem::remove(path);
}

TEST(GifExport, FlatArtIsExactAndSmall) {
  // Few colours: every one gets its own palette entry, so the GIF is lossless.
  std::vector<Image> frames;
  for (int f = 0; f < 8; ++f) {
    Image img{64, 64, std::vector<std::uint8_t>(64 * 64 * 4, 255)};
    for (int y = 10; y < 30; ++y)
      for (int x = 4 + f * 4; x < 20 + f * 4; ++x) {
        std::uint8_t* p = &img.rgba[(y * 64 + x) * 4];
        p[0] = 200, p[1] = 30, p[2] = 60;
      }
    frames.push_back(img);
  }
  const auto path = (std::filesystem::temp_directory_path() / "toonamp_gif_flat.gif").string();
  write_gif(path, frames);
  const Decoded d = decode(path);
  ASSERT_EQ(d.frames.size(), frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(d.frames[i].rgba, frames[i].rgba) << i;
  EXPECT_LT(std::filesystem::file_size(path), 3000u);
  std::filesystem::remove(path);
}

// Frames given one at a time, the palette from a sample of them: the same pictures as write_gif,
// nothing at the path until finish(), and a stream dropped unfinished leaves no file at all.
TEST(GifStream, StreamsFramesAndWritesOnlyWhenFinished) {
  const int n = 10;
  std::vector<Image> frames;
  for (int i = 0; i < n; ++i) frames.push_back(gradient_frame(96, 64, i, n));
  const auto dir = std::filesystem::temp_directory_path() / "toonamp_gif_stream_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "stream.gif").string(), whole = (dir / "whole.gif").string();
  write_gif(whole, frames);
  {
    GifStream gif(path, 96, 64, choose_palette(frames, 255));
    for (const Image& f : frames) gif.add(f);
    EXPECT_EQ(gif.frames(), n);
    EXPECT_FALSE(std::filesystem::exists(path)) << "the GIF appeared before finish()";
    gif.finish();
  }
  const Decoded a = decode(path), b = decode(whole);
  ASSERT_EQ(a.frames.size(), std::size_t(n));
  ASSERT_EQ(b.frames.size(), std::size_t(n));
  for (int i = 0; i < n; ++i) EXPECT_EQ(a.frames[i].rgba, b.frames[i].rgba) << "frame " << i;
  {
    GifStream dropped((dir / "dropped.gif").string(), 96, 64, choose_palette(frames, 255));
    dropped.add(frames[0]);
  }
  {
    GifStream wrong((dir / "wrong.gif").string(), 96, 64, choose_palette(frames, 255));
    EXPECT_THROW(wrong.add(gradient_frame(64, 64, 0, 1)), Error);
  }
  // Only the two finished GIFs are there: no temporary file, no dropped or wrong one.
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"stream.gif", "whole.gif"}));
  std::filesystem::remove_all(dir);
}

TEST(GifPalette, CountedFrameByFrameIsThePaletteOfAllFrames) {
  std::vector<Image> frames;
  for (int i = 0; i < 6; ++i) frames.push_back(gradient_frame(80, 60, i, 6));
  GifPalette counts;
  for (const Image& f : frames) counts.count(f);
  EXPECT_EQ(counts.choose(255), choose_palette(frames, 255));
  EXPECT_EQ(GifPalette().choose(16), (std::vector<std::uint8_t>{0, 0, 0}));
}

TEST(GifExport, RefusesMismatchedFrames) {
  std::vector<Image> frames{Image{4, 4, std::vector<std::uint8_t>(64)}, Image{5, 4, std::vector<std::uint8_t>(80)}};
  EXPECT_THROW(encode_gif(frames), Error);
  EXPECT_THROW(encode_gif(std::span<const Image>{}), Error);
}

TEST(GifExport, DelayIsWholeCentiseconds) {
  EXPECT_EQ(gif_delay_centiseconds(1.0 / 25.0), 4);
  EXPECT_EQ(gif_delay_centiseconds(1.0 / 50.0), 2);
  EXPECT_EQ(gif_delay_centiseconds(1.0 / 100.0), 2);  // viewers slow anything faster down
  EXPECT_EQ(gif_delay_centiseconds(0.1), 10);
}

}  // namespace
}  // namespace toonamp::render
