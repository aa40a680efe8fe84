// The BVH reader against its Frames line, on small files made here: more data rows than the count
// (a common off-by-one that Assimp and Blender read) are all read, with a warning naming the line
// of the first extra row; fewer whole rows, a cut row, or a bad value anywhere stay an error naming
// the line.

#include <gtest/gtest.h>

#include <string>

#include "toonamp/io/bvh.h"

#include "io_status.h"

namespace toonamp::io {
namespace {

// A two-joint file (root with three channels, one End Site); the data rows start on line 14.
std::string clip_with(const std::string& frames_line, const std::string& rows, const std::string& eol = "\n") {
  const char* lines[] = {"HIERARCHY", "ROOT Hips", "{", "\tOFFSET 0 0 0", "\tCHANNELS 3 Xposition Yposition Zrotation",
                         "\tEnd Site", "\t{", "\t\tOFFSET 0 1 0", "\t}", "}", "MOTION"};
  std::string text;
  for (const char* l : lines) text += std::string(l) + eol;
  return text + frames_line + eol + "Frame Time: 0.04" + eol + rows;
}
constexpr std::uint32_t kFirstRowLine = 14;

std::string rows(int n, const std::string& eol = "\n") {
  std::string out;
  for (int f = 0; f < n; ++f) out += std::to_string(f) + " 0 " + std::to_string(10 * f) + eol;
  return out;
}

Status read(const std::string& text, Bvh& out) { return parse_bvh(text, "clip.bvh", out); }

TEST(BvhFramesCount, RowsAsCountedGiveNoWarning) {
  Bvh b;
  ASSERT_TRUE(read(clip_with("Frames: 3", rows(3)), b).ok());
  EXPECT_EQ(b.curves.frame_count, 3);
  EXPECT_TRUE(b.warnings.empty()) << b.warnings.front();
}

TEST(BvhFramesCount, OneRowMoreIsReadWithAWarningNamingItsLine) {
  Bvh b;
  const Status st = read(clip_with("Frames: 2", rows(3)), b);
  ASSERT_TRUE(st.ok()) << st.message();
  ASSERT_EQ(b.curves.frame_count, 3);
  ASSERT_EQ(b.curves.values.size(), 9u);
  EXPECT_FLOAT_EQ(b.curves.value(2, 0), 2.f);  // the extra row's values, in order
  EXPECT_FLOAT_EQ(b.curves.value(2, 2), 20.f);
  ASSERT_EQ(b.warnings.size(), 1u);
  const std::string line = "clip.bvh:" + std::to_string(kFirstRowLine + 2) + ": warning: ";
  EXPECT_EQ(b.warnings[0].rfind(line, 0), 0u) << b.warnings[0];
  EXPECT_NE(b.warnings[0].find("1 more data row than 'Frames: 2' on line 12"), std::string::npos) << b.warnings[0];
  EXPECT_NE(b.warnings[0].find("all 3 frames are read"), std::string::npos) << b.warnings[0];
}

TEST(BvhFramesCount, ManyExtraRowsWithCrlfAndTrailingBlankLines) {
  Bvh b;
  const Status st = read(clip_with("Frames: 2", rows(5, "\r\n") + "\r\n  \r\n", "\r\n"), b);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(b.curves.frame_count, 5);
  EXPECT_FLOAT_EQ(b.curves.value(4, 2), 40.f);
  ASSERT_EQ(b.warnings.size(), 1u);
  EXPECT_EQ(b.warnings[0].rfind("clip.bvh:" + std::to_string(kFirstRowLine + 2) + ": warning: 3 more data rows", 0), 0u)
      << b.warnings[0];
}

TEST(BvhFramesCount, ZeroCountWithRowsReadsThemAll) {
  Bvh b;
  ASSERT_TRUE(read(clip_with("Frames: 0", rows(2)), b).ok());
  EXPECT_EQ(b.curves.frame_count, 2);
  ASSERT_EQ(b.warnings.size(), 1u);
  EXPECT_EQ(b.warnings[0].rfind("clip.bvh:" + std::to_string(kFirstRowLine) + ": warning: 2 more data rows", 0), 0u)
      << b.warnings[0];
}

TEST(BvhFramesCount, WhatIsReadWritesBackWithTheTrueCount) {
  Bvh b;
  ASSERT_TRUE(read(clip_with("Frames: 1", rows(4)), b).ok());
  const Bvh again = test::bvh_of(test::bvh_text(b.skeleton, b.curves), "again.bvh");
  EXPECT_EQ(again.curves.frame_count, 4);
  EXPECT_TRUE(again.warnings.empty());
  EXPECT_EQ(again.curves.values, b.curves.values);
}

// Expects an error on `line` whose message has `words`, and `out` untouched.
void expect_error(const std::string& text, std::uint32_t line, const std::string& words) {
  Bvh b;
  b.curves.frame_count = -7;
  const Status st = read(text, b);
  ASSERT_FALSE(st.ok()) << "no error; expected one on line " << line << " about '" << words << "'";
  const test::ErrorParts e = test::error_parts(st);
  EXPECT_EQ(st.code(), StatusCode::kParse) << st.message();
  EXPECT_EQ(e.file, "clip.bvh") << st.message();
  EXPECT_EQ(e.line, line) << st.message();
  EXPECT_GT(e.column, 0u) << st.message();
  EXPECT_NE(e.message.find(words), std::string::npos) << st.message();
  EXPECT_EQ(b.curves.frame_count, -7) << "the output was changed by a failed read";
}

TEST(BvhFramesCount, FewerWholeRowsIsAnError) {
  expect_error(clip_with("Frames: 4", rows(3)), kFirstRowLine + 3, "the file ends after 3 frames of 4");
}

TEST(BvhFramesCount, ACutRowIsAnErrorWithinTheCountAndPastIt) {
  expect_error(clip_with("Frames: 3", "0 0 0\n1 0\n2 0 20\n"), kFirstRowLine + 1, "frame 2 has 2 values, expected 3");
  // The last row of a file that has one row more than it says, cut short.
  expect_error(clip_with("Frames: 2", rows(2) + "2 0\n"), kFirstRowLine + 2, "too few channels");
  expect_error(clip_with("Frames: 2", rows(2) + "2 0\n"), kFirstRowLine + 2, "past the count ('Frames: 2' on line 12)");
}

TEST(BvhFramesCount, ExtraRowsAreReadAsStrictlyAsTheOthers) {
  expect_error(clip_with("Frames: 2", rows(3) + "3 0 30 4\n"), kFirstRowLine + 3, "too many channels");
  expect_error(clip_with("Frames: 2", rows(3) + "3 zero 30\n"), kFirstRowLine + 3, "'zero' is not a finite number");
  expect_error(clip_with("Frames: 2", rows(2) + "2 0 nan\n"), kFirstRowLine + 2, "not a finite number (frame 3");
  expect_error(clip_with("Frames: 2", rows(2) + "}\n"), kFirstRowLine + 2, "not a finite number");
}

TEST(BvhFramesCount, DataWithNoChannelsIsAnError) {
  const std::string text =
      "HIERARCHY\nROOT a\n{\n\tOFFSET 0 0 0\n\tCHANNELS 0\n}\nMOTION\nFrames: 1\nFrame Time: 0.04\n1 2 3\n";
  expect_error(text, 10, "no joint has channels");
}

}  // namespace
}  // namespace toonamp::io
