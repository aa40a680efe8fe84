#pragma once
// Looping GIF export: one global palette (so colours don't flicker between frames), frames
// stored as changed rectangles, infinite loop. write_gif takes frames in memory; GifStream takes
// them one at a time, so a long clip needs the memory of two frames, not of all of them.

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "toonamp/render/image.h"

namespace toonamp::render {

struct GifOptions {
  double frame_seconds = 1.0 / 25.0;  // stored in centiseconds: 0.04 s -> 4 cs (GIF's unit)
  bool loop = true;                   // NETSCAPE2.0 "loop forever"
};

// A palette of up to `max_colors` (RGB triples) chosen by median cut over the colours of all
// frames, weighted by how often they occur.
std::vector<std::uint8_t> choose_palette(std::span<const Image> frames, int max_colors);

// choose_palette one frame at a time: count() the frames (or a sample of them), then choose().
// Holds 1 MiB of counts (colours bucketed at 5 bits a channel), whatever the frames' size.
class GifPalette {
 public:
  GifPalette();
  // Adds a frame's colours. O(pixels), no allocation.
  void count(const Image& frame);
  // The palette of up to `max_colors` over the frames counted so far (one black entry when none).
  std::vector<std::uint8_t> choose(int max_colors) const;

 private:
  std::vector<std::uint64_t> counts_;  // per bucket: pixels, then the red, green, blue sums
};

// Encodes frames (all the same size, at least one) as a GIF in memory. Throws Error on
// frames of different sizes or a giflib failure. Costs O(pixels) plus palette search.
std::string encode_gif(std::span<const Image> frames, const GifOptions& options = {});

// choose_palette of all frames, then a GifStream. Throws Error.
void write_gif(const std::string& path, std::span<const Image> frames,
               const GifOptions& options = {});

class GifEncoder;

// A GIF written frame by frame to a temporary file beside `path`, renamed over it by finish()
// (fsync first): until then, and when anything fails, `path` is untouched, and a stream dropped
// unfinished leaves no file. Keeps two frames' palette indices (2 bytes a pixel), whatever the
// frame count.
class GifStream {
 public:
  // Takes the frames' size (1 to 65535 a side) and the palette (RGB triples, up to 255 are
  // used: index 255 is kept for unchanged pixels). Throws Error naming the path when the
  // temporary file cannot be made.
  GifStream(const std::string& path, std::uint32_t width, std::uint32_t height, std::vector<std::uint8_t> palette,
            const GifOptions& options = {});
  GifStream(const GifStream&) = delete;
  GifStream& operator=(const GifStream&) = delete;
  ~GifStream();
  // Encodes one frame (the stream's size) against the previous one. O(pixels). Throws Error on
  // a frame of another size or a failed write.
  void add(const Image& frame);
  // Frames added so far.
  int frames() const;
  // Ends the GIF (at least one frame) and puts it at `path` atomically. Throws Error naming the
  // path; then no file is left behind.
  void finish();

 private:
  void discard();
  std::string path_, temp_;
  int fd_ = -1;
  std::unique_ptr<GifEncoder> encoder_;
  int frames_ = 0;
};

// GIF's frame delay is whole centiseconds, and most viewers treat delays under 2 cs as
// 10 cs; this is the delay actually stored for a frame time.
int gif_delay_centiseconds(double frame_seconds);

}  // namespace toonamp::render
