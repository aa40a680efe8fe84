// Exaggeration on synthetic clips that need no data: a hinge stays a hinge and no joint turns
// by more than C; Euler channels that wrap at ±180 degrees are exaggerated as the motion, not
// the wrap; a bake is written on the source's Euler branch.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "toonamp/skeleton/channels.h"
#include "toonamp/skeleton/exaggerate.h"
#include "toonamp/skeleton/extrema.h"
#include "toonamp/skeleton/rotation.h"

#include "extreme_moves.h"

namespace toonamp {
namespace {

constexpr float kTwoPi = 2.f * std::numbers::pi_v<float>;

using test::degrees_between;

Skeleton two_joints() {
  Skeleton s;
  s.joints.push_back({"hip", -1, glm::vec3(0.f), glm::quat(1, 0, 0, 0), false});
  s.joints.push_back({"knee", 0, glm::vec3(0, -1, 0), glm::quat(1, 0, 0, 0), false});
  return s;
}

// A knee bending 5..85 degrees about a tilted axis (no Euler axis), wobbling 0.6 degrees off
// it, under a hip that turns about all three axes.
Clip hinge_clip(const glm::vec3& axis) {
  Clip clip;
  clip.frame_time = 1.0 / 60.0;
  clip.frame_count = 360;
  clip.joint_count = 2;
  const glm::vec3 side = glm::normalize(glm::cross(axis, glm::vec3(0, 0, 1)));
  for (int f = 0; f < clip.frame_count; ++f) {
    const float t = float(f);
    const glm::vec3 hip(20.f * std::sin(kTwoPi * t / 120.f), 12.f * std::sin(kTwoPi * t / 75.f + 1.f),
                        8.f * std::sin(kTwoPi * t / 50.f));
    clip.rotations.push_back(from_rotation_vector(glm::radians(hip)));
    const float bend = 45.f + 40.f * std::sin(kTwoPi * t / 90.f);
    const float wobble = 0.6f * std::sin(kTwoPi * t / 7.f);
    clip.rotations.push_back(from_rotation_vector(glm::radians(bend * axis + wobble * side)));
    clip.translations.push_back(glm::vec3(0.f));
    clip.translations.push_back(glm::vec3(0, -1, 0));
  }
  return clip;
}

// The hinge is found from the data (its tilted axis), exaggerated about that axis alone and
// never past its range widened by C; the hip (no hinge) and the knee turn by at most C at every
// frame, and the hip's farthest pose by about C.
TEST(ExaggerateHinge, TiltedKneeTurnsAboutItsAxisOnly) {
  const Skeleton s = two_joints();
  const glm::vec3 axis = glm::normalize(glm::vec3(0.9f, 0.35f, 0.25f));
  const Clip clip = hinge_clip(axis);
  for (ExaggerateMode mode : {ExaggerateMode::detail_preserving, ExaggerateMode::paper}) {
    ExaggerateSettings settings;
    settings.mode = mode;
    const ExaggeratedClip e = prepare_exaggeration(s, clip, nullptr, settings);
    ASSERT_EQ(e.hinge_axis.size(), 2u);
    EXPECT_EQ(glm::length(e.hinge_axis[0]), 0.f) << "the hip turns about three axes";
    EXPECT_GT(std::fabs(glm::dot(e.hinge_axis[1], axis)), 0.9999f);
    const glm::vec3 found = e.hinge_axis[1];
    const Clip rebuilt = bake(e, 0.f);
    for (float C : {10.f, 30.f}) {
      const Clip baked = bake(e, C);
      double hip_most = 0.0, total_most = 0.0, off_axis = 0.0, past = -1e9;
      float lo = 1e9f, hi = -1e9f;
      for (int f = 0; f < clip.frame_count; ++f) {
        const float t = glm::dot(glm::degrees(rotation_vector(glm::conjugate(e.median[1]) * clip.rotation(f, 1))), found);
        lo = std::min(lo, t);
        hi = std::max(hi, t);
      }
      for (int f = 0; f < clip.frame_count; ++f) {
        for (int j = 0; j < 2; ++j) total_most = std::max(total_most, degrees_between(baked.rotation(f, j), rebuilt.rotation(f, j)));
        hip_most = std::max(hip_most, degrees_between(baked.rotation(f, 0), rebuilt.rotation(f, 0)));
        // The change in the knee's motion about its median has no part off the axis.
        const glm::vec3 before = glm::degrees(rotation_vector(glm::conjugate(e.median[1]) * rebuilt.rotation(f, 1)));
        const glm::vec3 after = glm::degrees(rotation_vector(glm::conjugate(e.median[1]) * baked.rotation(f, 1)));
        const glm::vec3 change = after - before;
        off_axis = std::max(off_axis, double(glm::length(change - glm::dot(change, found) * found)));
        const float t = glm::dot(after, found);
        past = std::max(past, double(std::max(lo - C - t, t - hi - C)));
      }
      std::printf("  %s C = %.0f: knee off-axis change %.5f deg, past its range + C by %.4f, hip's largest turn %.3f, "
                  "any joint's %.3f\n",
                  mode == ExaggerateMode::paper ? "paper " : "detail", C, off_axis, past, hip_most, total_most);
      EXPECT_LT(off_axis, 0.01);
      EXPECT_LE(past, 0.01);
      EXPECT_LE(total_most, C + 1e-3);
      // The hip's farthest pose moves by about C; a hip that turns less than C (about 25 deg
      // here, its limit) by its own turn: at most doubled.
      const double expected = std::min<double>(C, e.limit[0]);
      EXPECT_GE(hip_most, 0.9 * expected);
      EXPECT_LE(hip_most, expected + 1e-3);
    }
  }
}

// Euler channels as some exporters write them: the Y rotation swings 90..210 degrees and is
// written wrapped into [-180, 180), so it jumps by 360 each time it passes 180.
ChannelCurves wrapped_curves(int frames) {
  ChannelCurves c;
  c.frame_time = 1.0 / 30.0;
  set_layout(c, {root_channels(), joint_channels()}, frames);  // root: Z X Y rotations at 3, 4, 5
  for (int f = 0; f < frames; ++f) {
    const float t = float(f);
    const float y = 150.f + 60.f * std::sin(kTwoPi * t / 80.f);
    c.value(f, 5) = y >= 180.f ? y - 360.f : y;
    c.value(f, 4) = 10.f * std::sin(kTwoPi * t / 50.f);
    c.value(f, 3) = 5.f * std::sin(kTwoPi * t / 65.f + 0.5f);
    c.value(f, 7) = 30.f + 25.f * std::sin(kTwoPi * t / 40.f);  // knee X
  }
  return c;
}

// The paper's reading in Euler channels: unwrapped before the rebuild, so at C = 0 the clip
// comes back within 0.5 degrees and, written on the source's branch, with the source's very
// numbers and wraps; at C = 10 every extreme of the unwrapped channel moves by at most C and
// keeps its side of the median, and the written curves jump only where the source does.
TEST(ExaggerateWrap, WrappedEulerChannelIsExaggeratedAsTheMotion) {
  const Skeleton s = two_joints();
  const ChannelCurves curves = wrapped_curves(400);
  const Clip clip = to_clip(s, curves);
  ExaggerateSettings settings;
  settings.mode = ExaggerateMode::paper;
  settings.space = RotationSpace::euler_channels;
  const ExaggeratedClip e = prepare_exaggeration(s, clip, &curves, settings);
  const Clip zero = bake(e, 0.f);
  double worst = 0.0;
  for (int f = 0; f < clip.frame_count; ++f)
    for (int j = 0; j < 2; ++j) worst = std::max(worst, degrees_between(zero.rotation(f, j), clip.rotation(f, j)));
  EXPECT_LE(worst, 0.5);
  const ChannelCurves written = to_channel_curves(s, zero, curves);
  double worst_value = 0.0;
  for (int f = 0; f < curves.frame_count; ++f)
    for (int ch : {3, 4, 5, 7}) worst_value = std::max(worst_value, double(std::fabs(written.value(f, ch) - curves.value(f, ch))));
  EXPECT_LE(worst_value, 0.5);

  const float C = 10.f;
  const ChannelCurves out = to_channel_curves(s, bake(e, C), curves);
  std::vector<float> y(curves.frame_count);
  for (int f = 0; f < curves.frame_count; ++f) y[f] = curves.value(f, 5);
  unwrap_degrees(y);
  std::vector<float> sorted = y;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const float median = sorted[sorted.size() / 2];
  const std::vector<int> extremes = find_extrema(y, {}, curves.frame_time);
  ASSERT_GE(extremes.size(), 8u);
  double largest_move = 0.0;
  for (int f : extremes) {
    const float was = y[f];
    const float now = out.value(f, 5) - 360.f * std::round((out.value(f, 5) - was) / 360.f);
    largest_move = std::max(largest_move, double(std::fabs(now - was)));
    EXPECT_LE(std::fabs(now - was), C + 1e-3f) << "frame " << f;
    EXPECT_GE((now - median) * (was - median), 0.f) << "frame " << f << ": " << was << " -> " << now;
  }
  int new_jumps = 0, source_jumps = 0;
  for (int f = 1; f < curves.frame_count; ++f) {
    const bool source = std::fabs(curves.value(f, 5) - curves.value(f - 1, 5)) > 180.f;
    source_jumps += source ? 1 : 0;
    new_jumps += std::fabs(out.value(f, 5) - out.value(f - 1, 5)) > 180.f && !source ? 1 : 0;
  }
  std::printf("  C = 0: %.3f deg off the source (rotations), %.3f in the written numbers; C = 10: %zu extremes, "
              "moved %.3f at most; the source wraps %d times, the bake adds %d jumps\n",
              worst, worst_value, extremes.size(), largest_move, source_jumps, new_jumps);
  EXPECT_GT(source_jumps, 4);
  EXPECT_EQ(new_jumps, 0);
}

// A joint whose file keeps its angles on the second Euler solution (Z X Y = 160, 150, 165 is the
// same turn as -20, 30, -15): decomposed nearest the previous frame from zero, the bake would
// take the other solution in every frame; with the source as reference it keeps the file's.
TEST(ExaggerateWrap, BakeKeepsTheSourcesEulerSolution) {
  const Skeleton s = two_joints();
  ChannelCurves c;
  set_layout(c, {root_channels(), joint_channels()}, 120);
  for (int f = 0; f < 120; ++f) {
    const float t = float(f);
    c.value(f, 6) = 160.f + 5.f * std::sin(kTwoPi * t / 40.f);  // knee Z
    c.value(f, 7) = 150.f + 4.f * std::sin(kTwoPi * t / 30.f);  // knee X
    c.value(f, 8) = 165.f + 3.f * std::sin(kTwoPi * t / 50.f);  // knee Y
  }
  const Clip clip = to_clip(s, c);
  const ChannelCurves kept = to_channel_curves(s, clip, c);
  const ChannelCurves plain = to_channel_curves(s, clip, c.layout);
  double kept_worst = 0.0, plain_worst = 0.0;
  for (int f = 0; f < 120; ++f)
    for (int ch = 6; ch < 9; ++ch) {
      kept_worst = std::max(kept_worst, double(std::fabs(kept.value(f, ch) - c.value(f, ch))));
      plain_worst = std::max(plain_worst, double(std::fabs(plain.value(f, ch) - c.value(f, ch))));
    }
  std::printf("  knee channels off the file's: with the source as reference %.4f deg, without %.1f deg\n",
              kept_worst, plain_worst);
  EXPECT_LT(kept_worst, 0.01);
  EXPECT_GT(plain_worst, 90.0);  // the other solution: what a bake wrote before
}

// A looping clip whose extremes lie near its ends (within the hold that keeps a capture's
// reference pose from popping): exaggerated in either mode and rotation space, its last frame is
// still its first, so a game looping it sees no seam; a take whose ends do not meet keeps the
// hold.
TEST(ExaggerateLoop, ALoopStaysSeamless) {
  const Skeleton s = two_joints();
  Clip clip;
  clip.frame_time = 1.0 / 30.0;
  clip.frame_count = 61;  // two seconds, frame 60 = frame 0
  clip.joint_count = 2;
  for (int f = 0; f < clip.frame_count; ++f) {
    // Peaks at 0.1 s past the start and before the end: inside the 0.25 s hold.
    const float phase = kTwoPi * float(f) / 60.f;
    const glm::vec3 hip(25.f * std::sin(phase + 1.2f), 10.f * std::sin(2.f * phase + 0.4f), 6.f * std::cos(phase));
    clip.rotations.push_back(from_rotation_vector(glm::radians(hip)));
    clip.rotations.push_back(from_rotation_vector(glm::radians(glm::vec3(30.f + 25.f * std::sin(phase - 1.2f), 0.f, 0.f))));
    clip.translations.push_back(glm::vec3(0.f));
    clip.translations.push_back(glm::vec3(0, -1, 0));
  }
  const ChannelCurves curves = to_channel_curves(s, clip, {root_channels(), joint_channels()});
  for (const ExaggerateMode mode : {ExaggerateMode::detail_preserving, ExaggerateMode::paper})
    for (const RotationSpace space : {RotationSpace::rotation_vectors, RotationSpace::euler_channels}) {
      ExaggerateSettings settings;
      settings.mode = mode;
      settings.space = space;
      const ExaggeratedClip e = prepare_exaggeration(s, clip, &curves, settings);
      Pose first, last;
      first.rotations.resize(2), first.translations.resize(2);
      last.rotations.resize(2), last.translations.resize(2);
      for (const float c : {10.f, 30.f}) {
        sample(e, c, 0.0, first);
        sample(e, c, clip.duration(), last);
        for (int j = 0; j < 2; ++j)
          EXPECT_LT(degrees_between(first.rotations[std::size_t(j)], last.rotations[std::size_t(j)]), 0.05)
              << "joint " << j << " at C = " << c << ", mode " << int(mode) << ", space " << int(space);
      }
    }
}

}  // namespace
}  // namespace toonamp
