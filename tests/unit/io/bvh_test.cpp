// BVH reader/writer on every shared mocap clip, the edge cases, and inputs broken at test time.

#include "toonamp/io/bvh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "toonamp/skeleton/clip.h"
#include "toonamp/skeleton/pose.h"

#include "io_status.h"
#include "shared_data.h"

namespace toonamp::io {
namespace {

namespace fs = std::filesystem;

using test::mocap_dir;
using test::mocap_files;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

int real_joints(const Skeleton& s) {
  int n = 0;
  for (const Joint& j : s.joints) n += j.end_site ? 0 : 1;
  return n;
}

// Expects parse_bvh(text) to fail with kParse at `line` with a message containing `words`.
void expect_error(const std::string& text, std::uint32_t line, const std::string& words) {
  Bvh b;
  const Status st = parse_bvh(text, "broken.bvh", b);
  if (st.ok()) {
    ADD_FAILURE() << "no error; expected one on line " << line << " about '" << words << "'";
    return;
  }
  const test::ErrorParts e = test::error_parts(st);
  EXPECT_EQ(st.code(), StatusCode::kParse) << st.message();
  EXPECT_EQ(e.line, line) << st.message();
  EXPECT_GT(e.column, 0u) << st.message();
  EXPECT_NE(e.message.find(words), std::string::npos) << st.message();
  const std::string prefix = "broken.bvh:" + std::to_string(line) + ":";
  EXPECT_EQ(st.message().rfind(prefix, 0), 0u) << st.message();
}

// Line number (1-based) of the first line that starts with `s` after CR/LF normalisation.
std::uint32_t line_of(const std::string& text, const std::string& s) {
  std::uint32_t line = 1;
  size_t start = 0;
  for (size_t i = 0; i <= text.size(); ++i) {
    if (i == text.size() || text[i] == '\n' || text[i] == '\r') {
      std::string_view l(text.data() + start, i - start);
      while (!l.empty() && (l[0] == ' ' || l[0] == '\t')) l.remove_prefix(1);
      if (l.substr(0, s.size()) == s) return line;
      if (i < text.size() && text[i] == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      ++line;
      start = i + 1;
    }
  }
  return 0;
}

TEST(BvhEdgeCases, RotationBeforePositionOnTheRoot) {
  SKIP_WITHOUT_MOCAP();
  const Bvh b = test::load_bvh((mocap_dir() / "edge_cases/edge_pybvh_rotation_first_root.bvh").string());
  ASSERT_EQ(real_joints(b.skeleton), 4);
  const JointChannels& root = b.curves.layout[0];
  ASSERT_EQ(root.count, 6);
  EXPECT_EQ(root.channels[0], Channel::z_rotation);
  EXPECT_EQ(root.channels[3], Channel::x_position);
  const Clip clip = to_clip(b.skeleton, b.curves);
  // Frame 0 root position is (10, 50, -20): the fourth to sixth values.
  EXPECT_FLOAT_EQ(clip.translation(0, 0).x, 10.f);
  EXPECT_FLOAT_EQ(clip.translation(0, 0).y, 50.f);
  EXPECT_FLOAT_EQ(clip.translation(0, 0).z, -20.f);
  // Root rotation Z=5, X=-3, Y=0 in that order.
  const glm::quat expected = glm::angleAxis(glm::radians(5.f), glm::vec3(0, 0, 1)) *
                             glm::angleAxis(glm::radians(-3.f), glm::vec3(1, 0, 0));
  EXPECT_GT(std::fabs(glm::dot(clip.rotation(0, 0), expected)), 1.f - 1e-6f);
}

TEST(BvhEdgeCases, FullPrecisionFrameTimeIsKept) {
  SKIP_WITHOUT_MOCAP();
  const Bvh b =
      test::load_bvh((mocap_dir() / "edge_cases/edge_pybvh_full_precision_frame_time.bvh").string());
  EXPECT_EQ(b.curves.frame_time, 0.0417083750417);
  EXPECT_EQ(b.curves.frame_count, 3);
  const Bvh again = test::bvh_of(test::bvh_text(b.skeleton, b.curves), "again.bvh");
  EXPECT_EQ(again.curves.frame_time, 0.0417083750417);
}

TEST(BvhEdgeCases, RareRotationOrders) {
  SKIP_WITHOUT_MOCAP();
  const Bvh b = test::load_bvh((mocap_dir() / "edge_cases/edge_pybvh_mixed_rotation_orders.bvh").string());
  EXPECT_EQ(real_joints(b.skeleton), 24);
  EXPECT_EQ(b.curves.frame_count, 75);
  int xzy = 0;
  for (const JointChannels& jc : b.curves.layout) {
    int axes[3], n = 0;
    for (int c = 0; c < jc.count; ++c)
      if (is_rotation(jc.channels[c])) axes[n++] = channel_axis(jc.channels[c]);
    if (n == 3 && axes[0] == 0 && axes[1] == 2 && axes[2] == 1) ++xzy;
  }
  EXPECT_EQ(xzy, 16);
}

TEST(BvhEdgeCases, SmallestFile) {
  SKIP_WITHOUT_MOCAP();
  const Bvh b = test::load_bvh((mocap_dir() / "edge_cases/edge_bvh_anim_test_simple.bvh").string());
  EXPECT_EQ(real_joints(b.skeleton), 2);
  EXPECT_EQ(b.skeleton.size(), 3);  // plus one End Site
  EXPECT_TRUE(b.skeleton.joints[2].end_site);
  EXPECT_EQ(b.curves.frame_count, 2);
}

TEST(BvhEdgeCases, HundredNineteenPointEightSevenFiveFps) {
  SKIP_WITHOUT_MOCAP();
  const Bvh b = test::load_bvh((mocap_dir() / "ad_fair1_jumping.bvh").string());
  EXPECT_NEAR(1.0 / b.curves.frame_time, 119.875, 0.01);
}

// Every clip: parses, frame count matches, every frame's pose is finite, and
// clip -> channel curves -> BVH text -> parse -> clip reproduces the poses within 1e-4.
TEST(BvhEveryClip, ParsesFinitePosesAndRoundTrips) {
  SKIP_WITHOUT_MOCAP();
  const auto files = mocap_files();
  ASSERT_GE(files.size(), 20u);
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.filename().string());
    const Bvh b = test::load_bvh(file.string());
    ASSERT_TRUE(validate(b.skeleton).ok());
    ASSERT_GT(b.curves.frame_count, 0);
    ASSERT_EQ(b.curves.values.size(), size_t(b.curves.frame_count) * b.curves.channel_count);
    const Clip clip = to_clip(b.skeleton, b.curves);
    ASSERT_TRUE(validate(b.skeleton, clip).ok()) << validate(b.skeleton, clip).message();
    Pose pose = rest_pose(b.skeleton);
    std::vector<glm::mat4> world(b.skeleton.joints.size());
    for (int f = 0; f < clip.frame_count; ++f) {
      sample(clip, f * clip.frame_time, pose);
      forward_kinematics(b.skeleton, pose, world);
      for (const glm::mat4& m : world) {
        const glm::vec3 p = position_of(m);
        ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) << "frame " << f;
      }
    }
    // Bake the quaternion clip back to Euler channels in the file's own layout.
    const ChannelCurves baked = to_channel_curves(b.skeleton, clip, b.curves.layout);
    const Bvh back = test::bvh_of(test::bvh_text(b.skeleton, baked), "roundtrip.bvh");
    ASSERT_EQ(back.skeleton.size(), b.skeleton.size());
    EXPECT_EQ(back.curves.frame_time, b.curves.frame_time);
    const Clip again = to_clip(back.skeleton, back.curves);
    ASSERT_EQ(again.frame_count, clip.frame_count);
    float worst_q = 0.f, worst_t = 0.f;
    for (size_t i = 0; i < clip.rotations.size(); ++i) {
      const glm::quat a = clip.rotations[i];
      glm::quat c = again.rotations[i];
      if (glm::dot(a, c) < 0.f) c = -c;
      for (int k = 0; k < 4; ++k) worst_q = std::fmax(worst_q, std::fabs(a[k] - c[k]));
      const glm::vec3 d = clip.translations[i] - again.translations[i];
      worst_t = std::fmax(worst_t, std::fmax(std::fabs(d.x), std::fmax(std::fabs(d.y), std::fabs(d.z))));
    }
    EXPECT_LT(worst_q, 1e-4f);
    EXPECT_LT(worst_t, 1e-4f);
  }
}

// The same CMU 05_20 take in the MotionBuilder (31 joints) and Daz (43 joints) layouts: the
// root paths agree after one uniform scale (and an offset).
TEST(BvhEveryClip, TwoSkeletonLayoutsGiveTheSameRootPath) {
  SKIP_WITHOUT_MOCAP();
  const Bvh mb = test::load_bvh((mocap_dir() / "cmu_05_20_dance_mb.bvh").string());
  const Bvh daz = test::load_bvh((mocap_dir() / "cmu_05_20_dance_daz.bvh").string());
  EXPECT_EQ(real_joints(mb.skeleton), 31);
  EXPECT_EQ(real_joints(daz.skeleton), 43);
  ASSERT_EQ(mb.curves.frame_count, daz.curves.frame_count);
  const Clip a = to_clip(mb.skeleton, mb.curves);
  const Clip b = to_clip(daz.skeleton, daz.curves);
  // Least squares over frames 1.. (frame 0 is a T-pose): b = s * a + R(f) * c + o, one scale
  // s, one hip offset c in the root's frame (the Daz hip sits elsewhere on the pelvis), one o.
  const int n = a.frame_count;
  double ata[7][7] = {}, atb[7] = {};
  auto row = [&](int f, int axis, double out[7]) {
    const glm::dmat3 r = glm::mat3_cast(glm::dquat(a.rotation(f, 0)));
    out[0] = a.translation(f, 0)[axis];
    for (int k = 0; k < 3; ++k) out[1 + k] = r[k][axis];
    for (int k = 0; k < 3; ++k) out[4 + k] = k == axis ? 1.0 : 0.0;
  };
  for (int f = 1; f < n; ++f)
    for (int axis = 0; axis < 3; ++axis) {
      double r[7];
      row(f, axis, r);
      for (int i = 0; i < 7; ++i) {
        for (int k = 0; k < 7; ++k) ata[i][k] += r[i] * r[k];
        atb[i] += r[i] * b.translation(f, 0)[axis];
      }
    }
  for (int i = 0; i < 7; ++i)  // Gauss-Jordan; the system is small and well conditioned
    for (int k = 0; k < 7; ++k) {
      if (k == i) continue;
      const double m = ata[k][i] / ata[i][i];
      for (int c = 0; c < 7; ++c) ata[k][c] -= m * ata[i][c];
      atb[k] -= m * atb[i];
    }
  double x[7];
  for (int i = 0; i < 7; ++i) x[i] = atb[i] / ata[i][i];
  const double s = x[0];
  EXPECT_GT(s, 4.0);  // Daz units are about five times CMU's
  EXPECT_LT(s, 7.0);
  double worst = 0.0;
  glm::dvec3 lo(1e30), hi(-1e30);
  for (int f = 1; f < n; ++f) {
    glm::dvec3 fit(0.0);
    for (int axis = 0; axis < 3; ++axis) {
      double r[7];
      row(f, axis, r);
      for (int i = 0; i < 7; ++i) fit[axis] += r[i] * x[i];
    }
    const glm::dvec3 actual(b.translation(f, 0));
    worst = std::fmax(worst, glm::length(actual - fit));
    lo = glm::min(lo, actual);
    hi = glm::max(hi, actual);
  }
  const double range = glm::length(hi - lo);
  EXPECT_LT(worst, 0.01 * range) << "scale " << s << ", worst " << worst << ", range " << range;
  // The root rotations are the same take: equal in every frame.
  float worst_angle = 0.f;
  for (int f = 1; f < n; ++f)
    worst_angle = std::fmax(worst_angle, 2.f * std::acos(std::fmin(1.f, std::fabs(glm::dot(
                                                  a.rotation(f, 0), b.rotation(f, 0))))));
  EXPECT_LT(worst_angle, glm::radians(0.5f));
}

// ---- Broken input, made at test time from a real clip with mixed CRLF / LF line endings.

class BvhBroken : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::is_directory(mocap_dir()))
      GTEST_SKIP() << "shared mocap folder absent (" << mocap_dir().string() << ")";
    text_ = slurp(mocap_dir() / "cmu_02_01_walk_mixed_eol.bvh");
    Bvh good;
    ASSERT_TRUE(parse_bvh(text_, "good.bvh", good).ok());
  }
  // Offset just past the first line break after `pos`.
  size_t next_line(size_t pos) const {
    const size_t nl = text_.find('\n', pos);
    return nl == std::string::npos ? text_.size() : nl + 1;
  }
  std::string text_;
};

TEST_F(BvhBroken, MissingMotion) {
  std::string t = text_;
  const size_t at = t.find("MOTION");
  t.replace(at, 6, "");
  expect_error(t, line_of(text_, "MOTION") + 1, "expected ROOT or MOTION");
  std::string cut = text_.substr(0, at);
  expect_error(cut, line_of(text_, "MOTION"), "MOTION");
}

TEST_F(BvhBroken, FramesCountTooLarge) {
  std::string t = text_;
  const size_t at = t.find("Frames: 344");
  t.replace(at, 11, "Frames: 349");
  expect_error(t, line_of(text_, "Frame Time") + 345, "ends after 344 frames of 349");
}

// Rows past the count are read (as Assimp and Blender do), with a warning naming the first.
TEST_F(BvhBroken, FramesCountTooSmall) {
  std::string t = text_;
  t.replace(t.find("Frames: 344"), 11, "Frames: 340");
  Bvh b;
  const Status st = parse_bvh(t, "short.bvh", b);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(b.curves.frame_count, 344);
  ASSERT_EQ(b.warnings.size(), 1u);
  const std::string where = "short.bvh:" + std::to_string(line_of(text_, "Frame Time") + 341) + ": warning: 4 more";
  EXPECT_EQ(b.warnings[0].rfind(where, 0), 0u) << b.warnings[0];
}

TEST_F(BvhBroken, NonNumericValue) {
  std::string t = text_;
  const size_t row = next_line(t.find("Frame Time"));  // first data row
  const size_t second = next_line(row);
  const size_t at = t.find(' ', second) + 1;  // second value of frame 2
  t.insert(at, 1, 'x');
  Bvh b;
  const Status st = parse_bvh(t, "broken.bvh", b);
  ASSERT_FALSE(st.ok()) << "no error";
  const test::ErrorParts e = test::error_parts(st);
  EXPECT_EQ(e.line, line_of(text_, "Frame Time") + 2);
  EXPECT_EQ(e.column, at - second + 1);
  EXPECT_NE(e.message.find("not a finite number"), std::string::npos) << st.message();
  EXPECT_NE(e.message.find("frame 2"), std::string::npos) << st.message();
  EXPECT_NE(e.message.find("Hips Yposition"), std::string::npos) << st.message();
  std::string nan = text_;
  nan.replace(nan.find(' ', second) + 1, 1, "nan ");
  expect_error(nan, line_of(text_, "Frame Time") + 2, "not a finite number");
}

TEST_F(BvhBroken, TooFewChannelsInARow) {
  std::string t = text_;
  const size_t row = next_line(next_line(next_line(t.find("Frame Time"))));  // frame 3
  // Drop the row's last value (rows end with "value \r\n" or "value \n").
  size_t end = t.find_first_of("\r\n", row);
  size_t e = end;
  while (t[e - 1] == ' ') --e;
  size_t b = t.rfind(' ', e - 1) + 1;
  t.erase(b, e - b);
  expect_error(t, line_of(text_, "Frame Time") + 3, "too few channels");
  (void)end;
}

TEST_F(BvhBroken, UnbalancedBraces) {
  // Remove the last '}' of the hierarchy: MOTION then arrives inside the root.
  std::string t = text_;
  const size_t motion = t.find("MOTION");
  t.erase(t.rfind('}', motion), 1);
  expect_error(t, line_of(text_, "MOTION"), "unbalanced braces");
  // An extra '}' after the root closes nothing.
  std::string extra = text_;
  extra.insert(extra.find("MOTION"), "}\n");
  expect_error(extra, line_of(text_, "MOTION"), "unbalanced braces");
  // Only the hierarchy, cut before its end: the root's '{' is never closed.
  // The innermost open joint (LeftFingerBase, '{' on the line after its JOINT) is named.
  std::string cut = text_.substr(0, text_.find("JOINT LeftHandIndex1"));
  expect_error(cut, line_of(text_, "JOINT LeftFingerBase") + 1, "'LeftFingerBase' is never closed");
}

TEST_F(BvhBroken, BadChannelsAndKeywords) {
  std::string t = text_;
  t.replace(t.find("Zrotation"), 9, "Wrotation");
  expect_error(t, 5, "Wrotation");
  std::string dup = text_;
  dup.replace(dup.find("Zrotation"), 9, "Yrotation");
  expect_error(dup, 5, "twice");
  std::string count = text_;
  count.replace(count.find("CHANNELS 6"), 10, "CHANNELS 9");
  expect_error(count, 5, "count from 0 to 6");
  expect_error("", 1, "empty");
  expect_error("HIERARCHY\nROOT a\n{\n OFFSET 0 0 zero\n}\nMOTION\n", 4, "not a number");
}

// Truncate the file at many places and flip bytes at random: always a kParse Status or a valid
// result, never a crash (the ASan build of io tests runs this too when enabled).
TEST_F(BvhBroken, TruncatedAnywhereOrMutatedNeverCrashes) {
  std::mt19937 rng(42);
  int errors = 0;
  std::uniform_int_distribution<size_t> pos(0, text_.size() - 1);
  for (int i = 0; i < 300; ++i) {
    const std::string t = text_.substr(0, pos(rng));
    Bvh b;
    if (const Status st = parse_bvh(t, "cut.bvh", b); !st) {
      ++errors;
      EXPECT_EQ(st.code(), StatusCode::kParse);
      EXPECT_EQ(st.message().rfind("cut.bvh:", 0), 0u);
    }
  }
  EXPECT_GE(errors, 295);  // only a cut right after a row's line break... still misses rows
  const char junk[] = {'{', '}', 'x', '-', '.', '\n', '\r', ' ', '\0', 'E', '9'};
  std::uniform_int_distribution<int> pick(0, sizeof junk - 1);
  for (int i = 0; i < 300; ++i) {
    std::string t = text_;
    for (int k = 0; k < 3; ++k) t[pos(rng)] = junk[pick(rng)];
    Bvh b;
    if (const Status st = parse_bvh(t, "mutated.bvh", b); st)
      EXPECT_EQ(b.curves.values.size(), size_t(b.curves.frame_count) * b.curves.channel_count);
    else
      EXPECT_EQ(st.code(), StatusCode::kParse) << st.message();
  }
}

TEST(BvhWrite, WriteIsAtomicAndReadsBack) {
  Skeleton s;
  s.joints.push_back({"root", -1, glm::vec3(0, 1, 0), glm::quat(1, 0, 0, 0), false});
  s.joints.push_back({"tip", 0, glm::vec3(0, 2, 0), glm::quat(1, 0, 0, 0), true});
  ChannelCurves c;
  c.frame_time = 1.0 / 119.875;
  set_layout(c, {root_channels(), JointChannels{}}, 2);
  for (int i = 0; i < 12; ++i) c.values[i] = 0.1f * i - 0.3f;
  const fs::path p = fs::temp_directory_path() / "toonamp_bvh_write_test.bvh";
  ASSERT_TRUE(write_bvh(p.string(), s, c).ok());
  const Bvh b = test::load_bvh(p.string());
  EXPECT_EQ(b.curves.frame_time, c.frame_time);
  EXPECT_EQ(b.curves.values, c.values);
  EXPECT_EQ(b.skeleton.joints[1].rest_offset, s.joints[1].rest_offset);
  fs::remove(p);
  Bvh none;
  const std::string missing = (fs::temp_directory_path() / "no_such_dir/x.bvh").string();
  const Status st = read_bvh(missing, none);
  EXPECT_EQ(st.code(), StatusCode::kIo);
  EXPECT_EQ(st.message().rfind(missing + ": cannot open file", 0), 0u) << st.message();
  // A write that cannot happen says where and why, and leaves nothing behind.
  const Status unwritten = write_bvh((fs::temp_directory_path() / "no_such_dir/y.bvh").string(), s, c);
  EXPECT_EQ(unwritten.code(), StatusCode::kIo);
  EXPECT_NE(unwritten.message().find("no_such_dir/y.bvh: cannot create a file there"), std::string::npos)
      << unwritten.message();
  // Curves for another skeleton are refused before anything is written.
  ChannelCurves other = c;
  other.layout.pop_back();
  std::string text = "untouched";
  EXPECT_NE(format_bvh(s, other, text).message().find("do not match the skeleton"), std::string::npos);
  EXPECT_EQ(text, "untouched");
}

}  // namespace
}  // namespace toonamp::io
