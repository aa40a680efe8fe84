#pragma once
// Helpers for the renderer's tests: one device per test process, image comparison, and
// where failure images go.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "toonamp/render/device.h"
#include "toonamp/render/image.h"

namespace toonamp::render::test {

// The device the render tests draw with: lavapipe (the golden images are lavapipe's) unless
// TOONAMP_DEVICE names another; validation as TOONAMP_VALIDATION says (ctest sets it to 1).
inline Device& test_device() {
  static std::unique_ptr<Device> device = [] {
    DeviceOptions o = DeviceOptions::from_environment();
    if (o.device_filter.empty()) o.device_filter = "llvmpipe";
    return Device::create(o);
  }();
  return *device;
}

// ctest runs the render tests with TOONAMP_VALIDATION=1; a test run by hand without it says so.
inline void expect_validation_on_under_ctest(const Device& device) {
  const char* v = std::getenv("TOONAMP_VALIDATION");
  if (v && std::string(v) == "1") {
    EXPECT_TRUE(device.validation_enabled());
  }
}

struct ImageDiff {
  std::uint64_t pixels = 0;
  std::uint64_t over_tolerance = 0;  // pixels with some channel differing by more than the tolerance
  int max_channel_diff = 0;
  double fraction_over() const { return pixels ? double(over_tolerance) / double(pixels) : 0.0; }
};

inline ImageDiff compare_images(const Image& a, const Image& b, int tolerance) {
  ImageDiff d;
  if (a.width != b.width || a.height != b.height) {
    d.pixels = d.over_tolerance = std::max<std::uint64_t>(1, std::uint64_t(a.width) * a.height);
    d.max_channel_diff = 255;
    return d;
  }
  d.pixels = std::uint64_t(a.width) * a.height;
  for (std::uint64_t i = 0; i < d.pixels; ++i) {
    int m = 0;
    for (int c = 0; c < 4; ++c) m = std::max(m, std::abs(int(a.rgba[i * 4 + c]) - int(b.rgba[i * 4 + c])));
    d.max_channel_diff = std::max(d.max_channel_diff, m);
    if (m > tolerance) ++d.over_tolerance;
  }
  return d;
}

// Straight RGBA -> premultiplied (rounded): compare this way where alpha can be small, as
// straight colour under a tiny alpha is mostly rounding noise.
inline Image premultiplied(Image img) {
  for (std::size_t i = 0; i < img.rgba.size(); i += 4)
    for (int c = 0; c < 3; ++c) img.rgba[i + c] = std::uint8_t((img.rgba[i + c] * img.rgba[i + 3] + 127) / 255);
  return img;
}

// Black where equal, the difference scaled up (x4) in red where not: easy to see by eye.
inline Image diff_image(const Image& a, const Image& b) {
  Image d{a.width, a.height, std::vector<std::uint8_t>(std::size_t(a.width) * a.height * 4, 0)};
  if (a.width != b.width || a.height != b.height) return d;
  for (std::size_t i = 0; i < std::size_t(a.width) * a.height; ++i) {
    int m = 0;
    for (int c = 0; c < 4; ++c) m = std::max(m, std::abs(int(a.rgba[i * 4 + c]) - int(b.rgba[i * 4 + c])));
    d.rgba[i * 4 + 0] = std::uint8_t(std::min(255, m * 4));
    d.rgba[i * 4 + 1] = std::uint8_t(m ? 0 : std::min(255, int(a.rgba[i * 4 + 1]) / 4));
    d.rgba[i * 4 + 3] = 255;
  }
  return d;
}

// Where tests write images for a person to look at: <build>/test-output/<group>/.
inline std::filesystem::path output_dir(const std::string& group) {
  const std::filesystem::path dir = std::filesystem::path(TOONAMP_BINARY_DIR) / "test-output" / group;
  std::filesystem::create_directories(dir);
  return dir;
}

inline bool env_is_one(const char* name) {
  const char* v = std::getenv(name);
  return v && std::string(v) == "1";
}

// Compares `actual` with the reviewed PNG at `golden`: a pixel differs when a channel differs by
// more than `tolerance`, and at most `max_fraction` of the pixels may. On failure writes
// <build>/test-output/<group>/<tag>.actual.png and .diff.png and names them. With
// TOONAMP_UPDATE_GOLDEN=1 it writes the golden instead (look at it before committing).
inline void expect_matches_golden(const Image& actual, const std::filesystem::path& golden,
                                  const std::string& group, const std::string& tag, int tolerance,
                                  double max_fraction) {
  if (env_is_one("TOONAMP_UPDATE_GOLDEN")) {
    std::filesystem::create_directories(golden.parent_path());
    write_png(golden, actual);
    return;
  }
  ASSERT_TRUE(std::filesystem::exists(golden)) << golden << " is missing; TOONAMP_UPDATE_GOLDEN=1 makes it";
  const Image expected = read_png(golden);
  const ImageDiff d = compare_images(actual, expected, tolerance);
  if (d.fraction_over() <= max_fraction) return;
  const auto dir = output_dir(group);
  const auto actual_path = dir / (tag + ".actual.png"), diff_path = dir / (tag + ".diff.png");
  write_png(actual_path, actual);
  if (actual.width == expected.width && actual.height == expected.height)
    write_png(diff_path, diff_image(actual, expected));
  ADD_FAILURE() << tag << ": " << d.over_tolerance << " of " << d.pixels << " pixels differ by more than "
                << tolerance << " (max " << d.max_channel_diff << "), allowed " << max_fraction * 100
                << " %\n  expected: " << golden << "\n  actual:   " << actual_path << "\n  diff:     " << diff_path;
}

}  // namespace toonamp::render::test
