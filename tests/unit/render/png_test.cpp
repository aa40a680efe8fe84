// write_png / read_png: exact round trip, atomic writes, clear errors.

#include <gtest/gtest.h>

#include <fstream>

#include "render_test_util.h"
#include "toonamp/render/error.h"
#include "toonamp/render/image.h"

namespace toonamp::render {
namespace {

Image pattern(std::uint32_t w, std::uint32_t h) {
  Image img{w, h, std::vector<std::uint8_t>(std::size_t(w) * h * 4)};
  for (std::size_t i = 0; i < img.rgba.size(); ++i) img.rgba[i] = std::uint8_t((i * 37 + i / 7) & 0xff);
  return img;
}

std::size_t files_in(const std::filesystem::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++n;
  return n;
}

TEST(Png, RoundTripIsExact) {
  const auto dir = test::output_dir("png") / "roundtrip";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const Image img = pattern(37, 23);
  write_png(dir / "a.png", img);
  const Image back = read_png(dir / "a.png");
  EXPECT_EQ(back.width, 37u);
  EXPECT_EQ(back.height, 23u);
  EXPECT_EQ(back.rgba, img.rgba);
  EXPECT_EQ(files_in(dir), 1u);  // no temporary file left
  // Overwrite in place.
  write_png(dir / "a.png", pattern(5, 5));
  EXPECT_EQ(read_png(dir / "a.png").width, 5u);
  EXPECT_EQ(files_in(dir), 1u);
}

TEST(Png, FailedWriteLeavesNoFileAndKeepsTheOld) {
  const auto dir = test::output_dir("png") / "failed";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  EXPECT_THROW(write_png(dir / "missing-folder" / "x.png", pattern(4, 4)), Error);
  write_png(dir / "keep.png", pattern(4, 4));
  Image bad = pattern(4, 4);
  bad.rgba.resize(3);  // does not match its size
  try {
    write_png(dir / "keep.png", bad);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("keep.png"), std::string::npos);
  }
  EXPECT_EQ(read_png(dir / "keep.png").rgba, pattern(4, 4).rgba);
  EXPECT_EQ(files_in(dir), 1u);
}

TEST(Png, BadFilesNameTheFile) {
  const auto dir = test::output_dir("png");
  for (const char* name : {"nope.png", "garbage.png", "truncated.png"}) {
    const auto path = dir / name;
    if (std::string(name) == "garbage.png") std::ofstream(path) << "this is not a png";
    if (std::string(name) == "truncated.png") {
      write_png(path, pattern(64, 64));
      std::filesystem::resize_file(path, std::filesystem::file_size(path) / 2);
    }
    if (std::string(name) == "nope.png") std::filesystem::remove(path);
    try {
      read_png(path);
      ADD_FAILURE() << name << " was read";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace toonamp::render
