#pragma once
// CPU images and PNG files.

#include <cstdint>
#include <filesystem>
#include <vector>

namespace toonamp::render {

// Straight (not premultiplied) RGBA8, sRGB-encoded, row-major, top row first.
struct Image {
  std::uint32_t width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4 bytes
};

// Writes an 8-bit RGBA PNG atomically: a temporary file in the same folder, fsync, rename;
// on failure no file is left behind and the old file (if any) is untouched. Throws Error
// naming the path and the reason. Refuses an image whose rgba size does not match its size.
void write_png(const std::filesystem::path& path, const Image& image);

// Reads any PNG (grey, palette, 16-bit, with or without alpha) as straight RGBA8. Throws
// Error naming the file on a missing, truncated or malformed file.
Image read_png(const std::filesystem::path& path);

}  // namespace toonamp::render
