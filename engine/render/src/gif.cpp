#include "toonamp/render/gif.h"

#include <gif_lib.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include "toonamp/io/file.h"
#include "toonamp/render/error.h"

namespace toonamp::render {

namespace {

// Colours are bucketed at 5 bits per channel for the palette search (32768 buckets).
constexpr int kBits = 5;
constexpr int kBuckets = 1 << (3 * kBits);

int bucket_of(const std::uint8_t* p) {
  return ((p[0] >> (8 - kBits)) << (2 * kBits)) | ((p[1] >> (8 - kBits)) << kBits) |
         (p[2] >> (8 - kBits));
}

struct Bucket {
  std::uint64_t count = 0;
  std::uint64_t sum[3] = {0, 0, 0};
};

struct Box {
  std::vector<int> buckets;  // indices of non-empty buckets
  std::uint64_t count = 0;
  int axis = 0;
  int range = 0;
};

void measure(Box& box, const std::vector<Bucket>& h) {
  int lo[3] = {255, 255, 255}, hi[3] = {0, 0, 0};
  box.count = 0;
  for (const int b : box.buckets) {
    box.count += h[b].count;
    for (int c = 0; c < 3; ++c) {
      const int v = static_cast<int>(h[b].sum[c] / h[b].count);
      lo[c] = std::min(lo[c], v);
      hi[c] = std::max(hi[c], v);
    }
  }
  box.axis = 0;
  box.range = -1;
  for (int c = 0; c < 3; ++c) {
    if (hi[c] - lo[c] > box.range) {
      box.range = hi[c] - lo[c];
      box.axis = c;
    }
  }
}

}  // namespace

int gif_delay_centiseconds(double frame_seconds) {
  return std::max(2, static_cast<int>(std::lround(frame_seconds * 100.0)));
}

std::vector<std::uint8_t> choose_palette(std::span<const Image> frames, int max_colors) {
  std::vector<Bucket> h(kBuckets);
  for (const Image& f : frames) {
    const std::size_t n = static_cast<std::size_t>(f.width) * f.height;
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint8_t* p = &f.rgba[i * 4];
      Bucket& b = h[static_cast<std::size_t>(bucket_of(p))];
      ++b.count;
      for (int c = 0; c < 3; ++c) b.sum[c] += p[c];
    }
  }
  std::vector<Box> boxes(1);
  for (int b = 0; b < kBuckets; ++b)
    if (h[b].count) boxes[0].buckets.push_back(b);
  if (boxes[0].buckets.empty()) return {0, 0, 0};
  measure(boxes[0], h);

  // Median cut: split the box that matters most (pixels × spread) at its weighted median.
  while (static_cast<int>(boxes.size()) < max_colors) {
    int best = -1;
    double best_score = 0.0;
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      if (boxes[i].buckets.size() < 2) continue;
      const double score = std::sqrt(static_cast<double>(boxes[i].count)) * boxes[i].range;
      if (score > best_score || best < 0) {
        best_score = score;
        best = static_cast<int>(i);
      }
    }
    if (best < 0) break;
    Box& box = boxes[static_cast<std::size_t>(best)];
    const int axis = box.axis;
    std::sort(box.buckets.begin(), box.buckets.end(), [&](int a, int b) {
      return h[a].sum[axis] * h[b].count < h[b].sum[axis] * h[a].count;
    });
    std::uint64_t half = 0;
    std::size_t cut = 1;
    for (; cut < box.buckets.size(); ++cut) {
      half += h[box.buckets[cut - 1]].count;
      if (half * 2 >= box.count) break;
    }
    cut = std::clamp<std::size_t>(cut, 1, box.buckets.size() - 1);
    Box other;
    other.buckets.assign(box.buckets.begin() + static_cast<std::ptrdiff_t>(cut), box.buckets.end());
    box.buckets.resize(cut);
    measure(box, h);
    measure(other, h);
    boxes.push_back(std::move(other));
  }

  std::vector<std::uint8_t> palette;
  for (const Box& box : boxes) {
    std::uint64_t sum[3] = {0, 0, 0}, count = 0;
    for (const int b : box.buckets) {
      count += h[b].count;
      for (int c = 0; c < 3; ++c) sum[c] += h[b].sum[c];
    }
    for (int c = 0; c < 3; ++c) palette.push_back(static_cast<std::uint8_t>((sum[c] + count / 2) / count));
  }
  return palette;
}

namespace {

// Nearest palette entry per 6-bit-per-channel colour, filled on first use.
class NearestColor {
 public:
  NearestColor(const std::vector<std::uint8_t>& palette, std::size_t count)
      : palette_(palette), count_(count), cache_(1 << 18, -1) {}

  std::uint8_t operator()(const std::uint8_t* p) {
    const int key = ((p[0] >> 2) << 12) | ((p[1] >> 2) << 6) | (p[2] >> 2);
    int& hit = cache_[static_cast<std::size_t>(key)];
    if (hit < 0) {
      // Search from the bucket's centre so every colour in it maps the same way.
      const int r = (p[0] & ~3) + 2, g = (p[1] & ~3) + 2, b = (p[2] & ~3) + 2;
      int best = 0, best_d = 1 << 30;
      for (std::size_t i = 0; i < count_; ++i) {
        const int dr = r - palette_[i * 3], dg = g - palette_[i * 3 + 1], db = b - palette_[i * 3 + 2];
        // Weighted toward green, as the eye is.
        const int d = 2 * dr * dr + 4 * dg * dg + 3 * db * db;
        if (d < best_d) {
          best_d = d;
          best = static_cast<int>(i);
        }
      }
      hit = best;
    }
    return static_cast<std::uint8_t>(hit);
  }

 private:
  const std::vector<std::uint8_t>& palette_;
  std::size_t count_;
  std::vector<int> cache_;
};

int write_to_string(GifFileType* gif, const GifByteType* data, int length) {
  static_cast<std::string*>(gif->UserData)->append(reinterpret_cast<const char*>(data),
                                                   static_cast<std::size_t>(length));
  return length;
}

void check(int status, GifFileType* gif, const char* what) {
  if (status != GIF_OK) {
    const char* reason = GifErrorString(gif ? gif->Error : 0);
    throw Error(std::string("GIF encoding failed at ") + what + ": " + (reason ? reason : "?"));
  }
}

}  // namespace

std::string encode_gif(std::span<const Image> frames, const GifOptions& options) {
  if (frames.empty()) throw Error("a GIF needs at least one frame");
  const std::uint32_t w = frames[0].width, h = frames[0].height;
  if (w == 0 || h == 0 || w > 65535 || h > 65535) throw Error("GIF frames must be 1..65535 pixels a side");
  for (const Image& f : frames)
    if (f.width != w || f.height != h || f.rgba.size() != std::size_t(w) * h * 4)
      throw Error("all GIF frames must have the same size");

  // Index 255 is kept for "unchanged since the previous frame" (transparent).
  constexpr int kTransparent = 255;
  std::vector<std::uint8_t> palette = choose_palette(frames, 255);
  const std::size_t used = palette.size() / 3;
  palette.resize(256 * 3, 0);
  NearestColor nearest(palette, used);

  std::string out;
  int error = 0;
  GifFileType* gif = EGifOpen(&out, write_to_string, &error);
  if (!gif) throw Error(std::string("cannot start GIF encoder: ") + GifErrorString(error));
  struct Closer {
    GifFileType*& g;
    ~Closer() {
      if (g) EGifCloseFile(g, nullptr);
    }
  } closer{gif};

  std::array<GifColorType, 256> colors{};
  for (int i = 0; i < 256; ++i)
    colors[i] = {palette[i * 3], palette[i * 3 + 1], palette[i * 3 + 2]};
  ColorMapObject* map = GifMakeMapObject(256, colors.data());
  EGifSetGifVersion(gif, true);
  const int screen = EGifPutScreenDesc(gif, static_cast<int>(w), static_cast<int>(h), 8, 0, map);
  GifFreeMapObject(map);
  check(screen, gif, "the screen descriptor");

  if (options.loop) {
    // NETSCAPE2.0 application extension: loop count 0 = forever.
    const GifByteType app[] = {'N', 'E', 'T', 'S', 'C', 'A', 'P', 'E', '2', '.', '0'};
    const GifByteType loop[] = {1, 0, 0};
    check(EGifPutExtensionLeader(gif, APPLICATION_EXT_FUNC_CODE), gif, "the loop extension");
    check(EGifPutExtensionBlock(gif, sizeof app, app), gif, "the loop extension");
    check(EGifPutExtensionBlock(gif, sizeof loop, loop), gif, "the loop extension");
    check(EGifPutExtensionTrailer(gif), gif, "the loop extension");
  }

  const int delay = gif_delay_centiseconds(options.frame_seconds);
  std::vector<std::uint8_t> indices(std::size_t(w) * h), previous;
  std::vector<GifByteType> rect;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    for (std::size_t i = 0; i < indices.size(); ++i) indices[i] = nearest(&frames[f].rgba[i * 4]);

    // Only the rectangle that changed since the last frame is stored; inside it, unchanged
    // pixels are transparent so the previous frame shows through (disposal: leave in place).
    std::uint32_t x0 = 0, y0 = 0, x1 = w, y1 = h;
    if (f > 0) {
      x0 = w, y0 = h, x1 = 0, y1 = 0;
      for (std::uint32_t y = 0; y < h; ++y)
        for (std::uint32_t x = 0; x < w; ++x)
          if (indices[y * w + x] != previous[y * w + x]) {
            x0 = std::min(x0, x), y0 = std::min(y0, y);
            x1 = std::max(x1, x + 1), y1 = std::max(y1, y + 1);
          }
      if (x1 <= x0) x0 = 0, y0 = 0, x1 = 1, y1 = 1;  // nothing changed: one transparent pixel
    }
    GraphicsControlBlock gcb{};
    gcb.DisposalMode = DISPOSE_DO_NOT;
    gcb.DelayTime = delay;
    gcb.TransparentColor = f > 0 ? kTransparent : NO_TRANSPARENT_COLOR;
    GifByteType ext[4];
    const std::size_t ext_len = EGifGCBToExtension(&gcb, ext);
    check(EGifPutExtension(gif, GRAPHICS_EXT_FUNC_CODE, static_cast<int>(ext_len), ext), gif,
          "a frame's timing");
    check(EGifPutImageDesc(gif, static_cast<int>(x0), static_cast<int>(y0),
                           static_cast<int>(x1 - x0), static_cast<int>(y1 - y0), false, nullptr),
          gif, "a frame header");
    rect.resize(x1 - x0);
    for (std::uint32_t y = y0; y < y1; ++y) {
      for (std::uint32_t x = x0; x < x1; ++x) {
        const std::uint8_t v = indices[y * w + x];
        rect[x - x0] = (f > 0 && v == previous[y * w + x]) ? kTransparent : v;
      }
      check(EGifPutLine(gif, rect.data(), static_cast<int>(rect.size())), gif, "frame pixels");
    }
    previous.swap(indices);
    indices.resize(previous.size());
  }
  GifFileType* g = gif;
  gif = nullptr;
  if (EGifCloseFile(g, &error) != GIF_OK)
    throw Error(std::string("GIF encoding failed: ") + GifErrorString(error));
  return out;
}

void write_gif(const std::string& path, std::span<const Image> frames, const GifOptions& options) {
  const std::string bytes = encode_gif(frames, options);
  if (const Status st = io::write_file_atomic(path, bytes); !st) throw Error(st.message());
}

}  // namespace toonamp::render
