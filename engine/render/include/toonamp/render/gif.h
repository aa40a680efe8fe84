#pragma once
// Looping GIF export: one global palette chosen from all frames (so colours don't flicker
// between frames), frames stored as changed rectangles, infinite loop.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "toonamp/render/image.h"

namespace toonamp::render {

struct GifOptions {
  double frame_seconds = 1.0 / 25.0;  // stored in centiseconds: 0.04 s -> 4 cs (GIF's unit)
  bool loop = true;                   // NETSCAPE2.0 "loop forever"
};

// A palette of up to `max_colors` chosen by median cut over the colours of all frames,
// weighted by how often they occur.
std::vector<std::uint8_t> choose_palette(std::span<const Image> frames, int max_colors);

// Encodes frames (all the same size, at least one) as a GIF in memory. Throws Error on
// frames of different sizes or a giflib failure. Costs O(pixels) plus palette search.
std::string encode_gif(std::span<const Image> frames, const GifOptions& options = {});

// encode_gif, then an atomic write (temporary file, fsync, rename). Throws Error.
void write_gif(const std::string& path, std::span<const Image> frames,
               const GifOptions& options = {});

// GIF's frame delay is whole centiseconds, and most viewers treat delays under 2 cs as
// 10 cs; this is the delay actually stored for a frame time.
int gif_delay_centiseconds(double frame_seconds);

}  // namespace toonamp::render
