#include "toonamp/render/gif.h"

#include <gif_lib.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>

#include <sys/stat.h>
#include <unistd.h>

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

GifPalette::GifPalette() : counts_(std::size_t(kBuckets) * 4, 0) {}

void GifPalette::count(const Image& frame) {
  const std::size_t n = static_cast<std::size_t>(frame.width) * frame.height;
  for (std::size_t i = 0; i < n && i * 4 + 3 < frame.rgba.size(); ++i) {
    const std::uint8_t* p = &frame.rgba[i * 4];
    std::uint64_t* b = &counts_[static_cast<std::size_t>(bucket_of(p)) * 4];
    ++b[0];
    for (int c = 0; c < 3; ++c) b[1 + c] += p[c];
  }
}

std::vector<std::uint8_t> choose_palette(std::span<const Image> frames, int max_colors) {
  GifPalette counts;
  for (const Image& f : frames) counts.count(f);
  return counts.choose(max_colors);
}

std::vector<std::uint8_t> GifPalette::choose(int max_colors) const {
  std::vector<Bucket> h(kBuckets);
  for (std::size_t b = 0; b < h.size(); ++b) {
    h[b].count = counts_[b * 4];
    for (int c = 0; c < 3; ++c) h[b].sum[c] = counts_[b * 4 + 1 + c];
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

int write_to_fd(GifFileType* gif, const GifByteType* data, int length) {
  const int fd = *static_cast<int*>(gif->UserData);
  int done = 0;
  while (done < length) {
    const ssize_t n = ::write(fd, data + done, static_cast<std::size_t>(length - done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return done;  // giflib reports the short write as an error
    done += static_cast<int>(n);
  }
  return done;
}

void check(int status, GifFileType* gif, const char* what) {
  if (status != GIF_OK) {
    const char* reason = GifErrorString(gif ? gif->Error : 0);
    throw Error(std::string("GIF encoding failed at ") + what + ": " + (reason ? reason : "?"));
  }
}

// Index 255 is kept for "unchanged since the previous frame" (transparent).
constexpr int kTransparent = 255;

}  // namespace

// The encoder behind encode_gif and GifStream: frames go out one at a time, as changed
// rectangles against the previous frame, which is all it keeps (two index planes).
class GifEncoder {
 public:
  GifEncoder(void* sink, OutputFunc write, std::uint32_t w, std::uint32_t h, std::vector<std::uint8_t> palette,
             const GifOptions& options)
      : w_(w), h_(h), used_(std::min<std::size_t>(palette.size() / 3, 255)), palette_(std::move(palette)),
        delay_(gif_delay_centiseconds(options.frame_seconds)) {
    if (w == 0 || h == 0 || w > 65535 || h > 65535) throw Error("GIF frames must be 1..65535 pixels a side");
    if (used_ == 0) palette_ = {0, 0, 0}, used_ = 1;
    palette_.resize(256 * 3, 0);
    nearest_.emplace(palette_, used_);
    int error = 0;
    gif_ = EGifOpen(sink, write, &error);
    if (!gif_) throw Error(std::string("cannot start GIF encoder: ") + GifErrorString(error));
    std::array<GifColorType, 256> colors{};
    for (int i = 0; i < 256; ++i) colors[i] = {palette_[i * 3], palette_[i * 3 + 1], palette_[i * 3 + 2]};
    ColorMapObject* map = GifMakeMapObject(256, colors.data());
    EGifSetGifVersion(gif_, true);
    const int screen = EGifPutScreenDesc(gif_, static_cast<int>(w), static_cast<int>(h), 8, 0, map);
    GifFreeMapObject(map);
    check(screen, gif_, "the screen descriptor");
    if (options.loop) {
      // NETSCAPE2.0 application extension: loop count 0 = forever.
      const GifByteType app[] = {'N', 'E', 'T', 'S', 'C', 'A', 'P', 'E', '2', '.', '0'};
      const GifByteType loop[] = {1, 0, 0};
      check(EGifPutExtensionLeader(gif_, APPLICATION_EXT_FUNC_CODE), gif_, "the loop extension");
      check(EGifPutExtensionBlock(gif_, sizeof app, app), gif_, "the loop extension");
      check(EGifPutExtensionBlock(gif_, sizeof loop, loop), gif_, "the loop extension");
      check(EGifPutExtensionTrailer(gif_), gif_, "the loop extension");
    }
    indices_.resize(std::size_t(w) * h);
  }
  GifEncoder(const GifEncoder&) = delete;
  GifEncoder& operator=(const GifEncoder&) = delete;
  ~GifEncoder() {
    if (gif_) EGifCloseFile(gif_, nullptr);
  }

  void add(const Image& frame) {
    if (frame.width != w_ || frame.height != h_ || frame.rgba.size() != std::size_t(w_) * h_ * 4)
      throw Error("all GIF frames must have the same size");
    const std::uint32_t w = w_, h = h_;
    for (std::size_t i = 0; i < indices_.size(); ++i) indices_[i] = (*nearest_)(&frame.rgba[i * 4]);
    const bool first = frames_ == 0;
    // Only the rectangle that changed since the last frame is stored; inside it, unchanged
    // pixels are transparent so the previous frame shows through (disposal: leave in place).
    std::uint32_t x0 = 0, y0 = 0, x1 = w, y1 = h;
    if (!first) {
      x0 = w, y0 = h, x1 = 0, y1 = 0;
      for (std::uint32_t y = 0; y < h; ++y)
        for (std::uint32_t x = 0; x < w; ++x)
          if (indices_[y * w + x] != previous_[y * w + x]) {
            x0 = std::min(x0, x), y0 = std::min(y0, y);
            x1 = std::max(x1, x + 1), y1 = std::max(y1, y + 1);
          }
      if (x1 <= x0) x0 = 0, y0 = 0, x1 = 1, y1 = 1;  // nothing changed: one transparent pixel
    }
    GraphicsControlBlock gcb{};
    gcb.DisposalMode = DISPOSE_DO_NOT;
    gcb.DelayTime = delay_;
    gcb.TransparentColor = first ? NO_TRANSPARENT_COLOR : kTransparent;
    GifByteType ext[4];
    const std::size_t ext_len = EGifGCBToExtension(&gcb, ext);
    check(EGifPutExtension(gif_, GRAPHICS_EXT_FUNC_CODE, static_cast<int>(ext_len), ext), gif_, "a frame's timing");
    check(EGifPutImageDesc(gif_, static_cast<int>(x0), static_cast<int>(y0), static_cast<int>(x1 - x0),
                           static_cast<int>(y1 - y0), false, nullptr),
          gif_, "a frame header");
    rect_.resize(x1 - x0);
    for (std::uint32_t y = y0; y < y1; ++y) {
      for (std::uint32_t x = x0; x < x1; ++x) {
        const std::uint8_t v = indices_[y * w + x];
        rect_[x - x0] = (!first && v == previous_[y * w + x]) ? kTransparent : v;
      }
      check(EGifPutLine(gif_, rect_.data(), static_cast<int>(rect_.size())), gif_, "frame pixels");
    }
    previous_.swap(indices_);
    indices_.resize(previous_.size());
    ++frames_;
  }

  int frames() const { return frames_; }

  // Writes the trailer. Throws Error when a write failed.
  void close() {
    if (frames_ == 0) throw Error("a GIF needs at least one frame");
    GifFileType* g = gif_;
    gif_ = nullptr;
    int error = 0;
    if (EGifCloseFile(g, &error) != GIF_OK) throw Error(std::string("GIF encoding failed: ") + GifErrorString(error));
  }

 private:
  std::uint32_t w_, h_;
  std::size_t used_;
  std::vector<std::uint8_t> palette_;
  int delay_;
  std::optional<NearestColor> nearest_;
  GifFileType* gif_ = nullptr;
  std::vector<std::uint8_t> indices_, previous_;
  std::vector<GifByteType> rect_;
  int frames_ = 0;
};

std::string encode_gif(std::span<const Image> frames, const GifOptions& options) {
  if (frames.empty()) throw Error("a GIF needs at least one frame");
  std::string out;
  GifEncoder encoder(&out, write_to_string, frames[0].width, frames[0].height, choose_palette(frames, 255), options);
  for (const Image& f : frames) encoder.add(f);
  encoder.close();
  return out;
}

GifStream::GifStream(const std::string& path, std::uint32_t width, std::uint32_t height,
                     std::vector<std::uint8_t> palette, const GifOptions& options)
    : path_(path), temp_(path + ".tmp-XXXXXX") {
  // Beside the target, so the final rename is atomic on one file system.
  fd_ = ::mkstemp(temp_.data());
  if (fd_ < 0) throw Error(path + ": cannot create a file there: " + std::strerror(errno));
  try {
    encoder_ = std::make_unique<GifEncoder>(&fd_, write_to_fd, width, height, std::move(palette), options);
  } catch (...) {
    discard();
    throw;
  }
}

GifStream::~GifStream() { discard(); }

void GifStream::discard() {
  encoder_.reset();
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
    std::remove(temp_.c_str());
  }
}

void GifStream::add(const Image& frame) {
  if (!encoder_) throw Error(path_ + ": the GIF is already finished");
  encoder_->add(frame);
}

int GifStream::frames() const { return encoder_ ? encoder_->frames() : frames_; }

void GifStream::finish() {
  if (!encoder_) throw Error(path_ + ": the GIF is already finished");
  try {
    frames_ = encoder_->frames();
    encoder_->close();
  } catch (const Error& e) {
    discard();
    throw Error(path_ + ": " + e.what());
  }
  encoder_.reset();
  const auto fail = [&](const char* what) {
    const int err = errno;
    discard();
    throw Error(path_ + ": " + what + ": " + std::strerror(err));
  };
  if (::fchmod(fd_, 0644) != 0) fail("cannot set permissions");
  if (::fsync(fd_) != 0) fail("cannot flush to disk");
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    const int err = errno;
    std::remove(temp_.c_str());
    throw Error(path_ + ": cannot close: " + std::strerror(err));
  }
  if (std::rename(temp_.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    std::remove(temp_.c_str());
    throw Error(path_ + ": cannot replace: " + std::strerror(err));
  }
}

void write_gif(const std::string& path, std::span<const Image> frames, const GifOptions& options) {
  if (frames.empty()) throw Error("a GIF needs at least one frame");
  GifStream gif(path, frames[0].width, frames[0].height, choose_palette(frames, 255), options);
  for (const Image& f : frames) gif.add(f);
  gif.finish();
}

}  // namespace toonamp::render
