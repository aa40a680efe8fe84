// Jump, time shift and the cartoon animation filter (DESIGN.md §4).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "toonamp/skeleton/cartoon_filter.h"
#include "toonamp/skeleton/jump.h"
#include "toonamp/skeleton/rotation.h"
#include "toonamp/skeleton/time_shift.h"

namespace toonamp {
namespace {

Skeleton hopper() {
  Skeleton s;
  s.joints.push_back({"Hips", -1, glm::vec3(0.f), glm::quat(1, 0, 0, 0), false});
  s.joints.push_back({"Spine", 0, glm::vec3(0, 10, 0), glm::quat(1, 0, 0, 0), false});
  return s;
}

// Standing at 90, three hops of apex 30, 20 and 10 above standing, each ending in a crouch.
Clip hops(std::vector<int>* apex_frames = nullptr) {
  Clip c;
  c.frame_time = 1.0 / 60.0;
  c.joint_count = 2;
  const float heights[3] = {30.f, 20.f, 10.f};
  std::vector<float> y;
  for (int f = 0; f < 60; ++f) y.push_back(90.f);
  for (float apex : heights) {
    for (int f = 0; f < 20; ++f)  // crouch before take-off
      y.push_back(90.f - 8.f * std::sin(std::numbers::pi_v<float> * f / 20.f));
    const int air = 40;
    if (apex_frames) apex_frames->push_back(static_cast<int>(y.size()) + air / 2);
    for (int f = 0; f <= air; ++f) y.push_back(90.f + apex * 4.f * f * (air - f) / float(air * air));
    for (int f = 0; f < 20; ++f)  // landing crouch
      y.push_back(90.f - 10.f * std::sin(std::numbers::pi_v<float> * f / 20.f));
    for (int f = 0; f < 40; ++f) y.push_back(90.f);
  }
  c.frame_count = static_cast<int>(y.size());
  for (float v : y) {
    c.rotations.push_back(glm::quat(1, 0, 0, 0));
    c.rotations.push_back(glm::quat(1, 0, 0, 0));
    c.translations.push_back(glm::vec3(0.f, v, 0.f));
    c.translations.push_back(glm::vec3(0, 10, 0));
  }
  return c;
}

TEST(Jump, ApexRaisedByTheExpectedAmount) {
  const Skeleton s = hopper();
  std::vector<int> apexes;
  const Clip clip = hops(&apexes);
  const JumpExaggeration jump = prepare_jump(s, clip);
  ASSERT_EQ(jump.root, 0);
  const float m = jump.height.median, M = jump.height.maximum;
  EXPECT_FLOAT_EQ(m, 90.f);
  EXPECT_FLOAT_EQ(M, 120.f);
  Pose pose = rest_pose(s);
  for (float C : {10.f, 25.f}) {
    for (int a : apexes) {
      sample(clip, a * clip.frame_time, pose);
      const float before = pose.translations[0].y;
      apply_jump(jump, C, a * clip.frame_time, pose);
      // x' = x + C (x - m) / (M - m): the highest hop rises by exactly C, the others in proportion.
      EXPECT_NEAR(pose.translations[0].y - before, C * (before - m) / (M - m), 1e-3f) << a;
    }
  }
}

TEST(Jump, LandingsDipAndBounce) {
  const Skeleton s = hopper();
  const Clip clip = hops();
  const JumpExaggeration jump = prepare_jump(s, clip);
  // Somewhere after each landing crouch the offset turns positive (the rebound).
  int rebounds = 0;
  for (size_t i = 1; i < jump.height.extrema.size(); ++i) {
    const int trough = jump.height.extrema[i], peak = jump.height.extrema[i - 1];
    if (clip.translation(trough, 0).y >= clip.translation(peak, 0).y) continue;
    EXPECT_LT(jump.offset[trough], 0.f);  // the landing crouch goes deeper
    const int at = trough + static_cast<int>(std::lround(0.15 / clip.frame_time));
    if (at < clip.frame_count && jump.offset[at] > 0.f) ++rebounds;
  }
  EXPECT_GE(rebounds, 3);
  // More knots than the extremes keep the arc: in the air (above the standing height) the
  // whole arc is raised, never pulled down, and more than the extremes are knots.
  for (int f = 0; f < clip.frame_count; ++f) {
    if (clip.translation(f, 0).y > 92.f) {
      EXPECT_GT(jump.offset[f], 0.f) << f;
    }
  }
}

TEST(TimeShift, KeepsTheDurationAndSlowsAtExtremes) {
  const Skeleton s = hopper();
  const Clip clip = hops();
  TimeShiftSettings settings;
  settings.amount = 0.5f;
  const TimeShift shift = prepare_time_shift(s, clip, settings);
  ASSERT_FALSE(shift.extremes.empty());
  EXPECT_NEAR(shift.duration, clip.duration(), 1e-9);
  EXPECT_NEAR(shift.source_time.back(), clip.duration(), 1e-9);
  EXPECT_EQ(shift.source_time.front(), 0.0);
  for (size_t k = 1; k < shift.source_time.size(); ++k)
    EXPECT_GE(shift.source_time[k], shift.source_time[k - 1]);
  // Playback rate (source seconds per output second) at an extreme vs. the average.
  auto rate_at = [&](double src) {
    size_t k = 0;
    while (k + 1 < shift.source_time.size() && shift.source_time[k + 1] < src) ++k;
    return (shift.source_time[std::min(k + 1, shift.source_time.size() - 1)] - shift.source_time[k]) /
           shift.frame_time;
  };
  const double at_extreme = rate_at(shift.extremes[2] * clip.frame_time);
  EXPECT_LT(at_extreme, 0.75);
  const Clip retimed = apply_time_shift(clip, shift);
  EXPECT_EQ(retimed.frame_count, static_cast<int>(shift.source_time.size()));
}

TEST(TimeShift, SpeedUpAndReportedDuration) {
  const Skeleton s = hopper();
  const Clip clip = hops();
  TimeShiftSettings slow, fast;
  slow.keep_duration = fast.keep_duration = false;
  slow.amount = 0.5f;
  fast.amount = -0.5f;
  const TimeShift a = prepare_time_shift(s, clip, slow);
  const TimeShift b = prepare_time_shift(s, clip, fast);
  EXPECT_GT(a.duration, clip.duration() * 1.02);  // slowing down lengthens the clip...
  EXPECT_LT(b.duration, clip.duration() * 0.98);  // ...speeding up (beyond the paper) shortens it
  EXPECT_NEAR(a.source_time.back(), clip.duration(), clip.frame_time);
  EXPECT_NEAR(b.source_time.back(), clip.duration(), clip.frame_time);
  EXPECT_NEAR(source_time(b, b.duration), clip.duration(), clip.frame_time);
}

TEST(CartoonFilter, StepGetsAnticipationAndFollowThrough) {
  // A smooth step from 0 to 1 between frames 100 and 130.
  const int n = 240;
  std::vector<float> x(n), offset(n);
  for (int f = 0; f < n; ++f) {
    const float u = std::clamp((f - 100) / 30.f, 0.f, 1.f);
    x[f] = u * u * (3.f - 2.f * u);
  }
  cartoon_offset(x, 1.0 / 60.0, 0.12f, offset);
  const float A = 1.f;
  float lowest = 1e9f, highest = -1e9f;
  for (int f = 0; f < n; ++f) {
    lowest = std::min(lowest, x[f] + A * offset[f]);
    highest = std::max(highest, x[f] + A * offset[f]);
  }
  EXPECT_LT(lowest, -0.05f);        // anticipation: it first moves the other way
  EXPECT_GT(highest, 1.05f);        // follow-through: it overshoots
  EXPECT_NEAR(offset[5], 0.f, 1e-6f);  // far from the change nothing happens
  EXPECT_NEAR(offset[n - 5], 0.f, 1e-6f);
  // A constant or straight-line curve is left alone (away from the held ends).
  std::vector<float> line(n), lo(n);
  for (int f = 0; f < n; ++f) line[f] = 0.5f * f;
  cartoon_offset(line, 1.0 / 60.0, 0.12f, lo);
  for (int f = 40; f < n - 40; ++f) EXPECT_NEAR(lo[f], 0.f, 1e-3f);
}

TEST(CartoonFilter, LiveAmountOnAClip) {
  const Skeleton s = hopper();
  const Clip clip = hops();
  const ExaggeratedClip e = prepare_cartoon_filter(s, clip);
  Pose pose = rest_pose(s);
  float lowest = 1e9f;
  for (int f = 0; f < clip.frame_count; ++f) {
    sample(e, 0.f, f * clip.frame_time, pose);
    EXPECT_NEAR(pose.translations[0].y, clip.translation(f, 0).y, 1e-4f);
    sample(e, 1.5f, f * clip.frame_time, pose);
    lowest = std::min(lowest, pose.translations[0].y);
  }
  EXPECT_LT(lowest, 80.f - 1.f);  // deeper crouches than the original's 80
}

}  // namespace
}  // namespace toonamp
