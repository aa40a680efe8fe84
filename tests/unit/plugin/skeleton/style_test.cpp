#include "toonamp/skeleton/style.h"
#include "toonamp/skeleton/extrema.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include <glm/gtx/quaternion.hpp>

namespace toonamp {
namespace {

// A walk-like clip: 3 rotation channels + 3 root positions, cycles of `period` frames starting at
// `phase` (radians): channel r is mean[r] + bias[r] + gain[r] * amplitude[r] * sin(phase + r).
ChannelCurves walk(int frames, float period, const float gain[3], const float bias[3], std::vector<int>* cycles,
                   float phase = 0.f) {
  ChannelCurves c;
  c.frame_time = 1.0 / 30.0;
  set_layout(c, {root_channels()}, frames);
  const float amplitude[3] = {10.f, 4.f, 25.f}, mean[3] = {5.f, -2.f, 0.f};
  for (int f = 0; f < frames; ++f) {
    const float p = 2.f * std::numbers::pi_v<float> * f / period + phase;
    c.value(f, 0) = 0.5f * f;  // positions: not a style channel
    for (int r = 0; r < 3; ++r) c.value(f, 3 + r) = mean[r] + bias[r] + gain[r] * amplitude[r] * std::sin(p + r);
  }
  if (cycles)
    for (float s = 0.f; s < frames; s += period) cycles->push_back(static_cast<int>(std::lround(s)));
  return c;
}

constexpr float kOne[3] = {1.f, 1.f, 1.f}, kZero[3] = {0.f, 0.f, 0.f};
constexpr float kGain[3] = {1.8f, 0.6f, 1.25f}, kBias[3] = {4.f, -3.f, 10.f};
constexpr float kAmplitude[3] = {10.f, 4.f, 25.f};

StyleCoefficients learned(const ChannelCurves& neutral, const std::vector<int>& nc, const ChannelCurves& stylised,
                          const std::vector<int>& sc) {
  StyleCoefficients s;
  const Status st = learn_style(neutral, nc, stylised, sc, s);
  EXPECT_TRUE(st.ok()) << st.message();
  return s;
}

ChannelCurves styled(const ChannelCurves& curves, const StyleCoefficients& s, float amount = 1.f) {
  ChannelCurves out;
  const Status st = apply_style(curves, s, out, amount);
  EXPECT_TRUE(st.ok()) << st.message();
  return out;
}

// The paper's min/max mapping on two made-up walks whose extremes differ: each channel learns how
// far the stylised walk's cycle maximum and minimum lie from the neutral one's, and applying that
// to a neutral walk puts its peaks and troughs where the stylised walk has them.
TEST(Style, MovesTheNeutralExtremaOntoTheStylisedOnes) {
  std::vector<int> nc, sc;
  // Another cadence (40 vs 33 frames a cycle) and phase: the foot cycles align them.
  const ChannelCurves neutral = walk(200, 40.f, kOne, kZero, &nc);
  const ChannelCurves stylised = walk(200, 33.f, kGain, kBias, &sc, 1.1f);
  const StyleCoefficients s = learned(neutral, nc, stylised, sc);
  EXPECT_FALSE(s.learned[0]);  // a position channel
  for (int r = 0; r < 3; ++r) {
    ASSERT_TRUE(s.learned[3 + r]);
    // Peak moves by bias + (gain - 1) * amplitude, trough by bias - (gain - 1) * amplitude (to the
    // frame sampling: 0.5 % of the amplitude at 33 frames a cycle).
    const float swing = (kGain[r] - 1.f) * kAmplitude[r], tolerance = 0.01f * (kGain[r] + 1.f) * kAmplitude[r];
    EXPECT_NEAR(s.maximum_shift[3 + r], kBias[r] + swing, tolerance) << r;
    EXPECT_NEAR(s.minimum_shift[3 + r], kBias[r] - swing, tolerance) << r;
  }
  // Applied to another neutral walk (other length and phase) every peak and trough lands on the
  // stylised walk's, and the curve between them follows the stylised sine to within 5 % of the
  // change of swing: 1 % because the cubic between extremes is a smoothstep, not a half sine, and
  // 4 % because the extremes sit on whole frames, up to half a frame off the sine's (half a
  // frame of the change's steepest slope, pi / 40 of half the change at 40 frames a cycle).
  const ChannelCurves other = walk(150, 40.f, kOne, kZero, nullptr, 0.4f);
  const ChannelCurves with_style = styled(other, s);
  const ChannelCurves truth = walk(150, 40.f, kGain, kBias, nullptr, 0.4f);
  for (int r = 0; r < 3; ++r) {
    const int ch = 3 + r;
    std::vector<float> x(150);
    for (int f = 0; f < 150; ++f) x[f] = other.value(f, ch);
    const std::vector<int> extrema = find_extrema(x, ExtremaSettings{}, other.frame_time);
    ASSERT_GE(extrema.size(), 6u) << r;
    const float stylised_peak = kBias[r] + (kGain[r] - 1.f) * kAmplitude[r];
    for (int e : extrema) {
      const bool peak = x[e] > 0.f + (r == 0 ? 5.f : r == 1 ? -2.f : 0.f);
      EXPECT_NEAR(with_style.value(e, ch) - x[e], peak ? stylised_peak : 2.f * kBias[r] - stylised_peak,
                  0.01f * (kGain[r] + 1.f) * kAmplitude[r])
          << "channel " << r << " frame " << e;
    }
    const float change = 2.f * std::fabs(kGain[r] - 1.f) * kAmplitude[r];
    for (int f = extrema.front(); f <= extrema.back(); ++f)
      EXPECT_NEAR(with_style.value(f, ch), truth.value(f, ch), 0.05f * change + 0.05f) << r << " " << f;
  }
  // Positions are not style channels: untouched.
  for (int f = 0; f < 150; ++f) EXPECT_EQ(with_style.value(f, 0), other.value(f, 0));
  // Amount 0 gives the clip back exactly; 0.5 goes halfway at every frame.
  EXPECT_EQ(styled(other, s, 0.f).values, other.values);
  const ChannelCurves half = styled(other, s, 0.5f);
  for (int f = 0; f < 150; ++f)
    for (int ch = 3; ch < 6; ++ch)
      EXPECT_NEAR(half.value(f, ch), 0.5f * (other.value(f, ch) + with_style.value(f, ch)), 1e-4f) << f;
}

// A channel with no peak or trough (held, or turning steadily) has nothing to move: it is shifted
// by the mean of its two moves at every frame, with no gain to blow up a flat curve.
TEST(Style, AChannelWithoutExtremesMovesByTheMeanShift) {
  ChannelCurves c;
  set_layout(c, {root_channels()}, 90);
  for (int f = 0; f < 90; ++f) {
    c.value(f, 3) = 7.f;             // held
    c.value(f, 4) = -20.f + 0.5f * f;  // turning steadily
    c.value(f, 5) = 3.f * std::sin(f * 0.3f);
  }
  StyleCoefficients s;
  s.maximum_shift = {0, 0, 0, 6.f, 2.f, 0.f};
  s.minimum_shift = {0, 0, 0, -2.f, 8.f, 0.f};
  s.learned = {0, 0, 0, 1, 1, 1};
  const ChannelCurves out = styled(c, s);
  for (int f = 0; f < 90; ++f) {
    EXPECT_FLOAT_EQ(out.value(f, 3), 7.f + 2.f) << f;
    EXPECT_FLOAT_EQ(out.value(f, 4), c.value(f, 4) + 5.f) << f;
    EXPECT_EQ(out.value(f, 5), c.value(f, 5)) << "zero shifts change nothing";
  }
}

// The offset is found on the unwrapped curve and written on the source's Euler branch: a channel
// that the exporter wrapped at +-180 degrees keeps its wrap, and moves by the learned shift only.
TEST(Style, KeepsTheSourcesEulerBranch) {
  ChannelCurves c;
  set_layout(c, {root_channels()}, 120);
  for (int f = 0; f < 120; ++f) {
    float v = 170.f + 20.f * std::sin(f * 2.f * std::numbers::pi_v<float> / 40.f);
    if (v > 180.f) v -= 360.f;
    c.value(f, 3) = v;
  }
  StyleCoefficients s;
  s.maximum_shift = {0, 0, 0, 5.f, 0, 0};
  s.minimum_shift = {0, 0, 0, -5.f, 0, 0};
  s.learned = {0, 0, 0, 1, 0, 0};
  const ChannelCurves out = styled(c, s);
  for (int f = 0; f < 120; ++f) ASSERT_LE(std::fabs(out.value(f, 3) - c.value(f, 3)), 5.f + 1e-3f) << f;
  // The peak (190 degrees, written -170) moved 5 degrees further: -165.
  EXPECT_NEAR(out.value(10, 3), -165.f, 0.05f);
  EXPECT_NEAR(out.value(30, 3), 145.f, 0.05f);
}

// The amount is live: one preparation, then every frame may use another amount, and each pose
// is the one the re-baked apply_style would give at that amount.
TEST(Style, AmountIsLiveWithoutRebaking) {
  std::vector<int> nc, sc;
  const ChannelCurves neutral = walk(200, 40.f, kOne, kZero, &nc), stylised = walk(200, 33.f, kGain, kBias, &sc);
  const StyleCoefficients s = learned(neutral, nc, stylised, sc);
  const ChannelCurves other = walk(150, 40.f, kOne, kZero, nullptr);
  Skeleton skeleton;
  skeleton.joints.push_back({"Hips", -1, glm::vec3(0.f), glm::quat(1, 0, 0, 0), false});
  ExaggeratedClip live;
  ASSERT_TRUE(prepare_style(skeleton, other, s, live).ok());
  Pose pose = rest_pose(skeleton), truth = rest_pose(skeleton);
  const float amounts[] = {0.f, 1.f, 0.35f, 1.5f, -0.5f};
  float turned = 0.f;
  for (int f = 0; f < 150; ++f) {
    const float amount = amounts[f % 5];  // changes every frame
    const double t = f * other.frame_time;
    sample(live, amount, t, pose);
    sample(to_clip(skeleton, styled(other, s, amount)), t, truth);
    ASSERT_GT(std::fabs(glm::dot(pose.rotations[0], truth.rotations[0])), 1.f - 1e-6f) << f << " amount " << amount;
    ASSERT_NEAR(glm::length(pose.translations[0] - truth.translations[0]), 0.f, 1e-5f) << f;
    sample(to_clip(skeleton, other), t, truth);
    turned = std::max(turned, glm::angle(pose.rotations[0] * glm::conjugate(truth.rotations[0])));
  }
  EXPECT_GT(turned, 0.1f);  // the style does turn the hips
  // bake gives the plain clip at one amount.
  const Clip baked = bake(live, 1.f), rebaked = to_clip(skeleton, styled(other, s, 1.f));
  for (int f = 0; f < 150; ++f)
    EXPECT_GT(std::fabs(glm::dot(baked.rotation(f, 0), rebaked.rotation(f, 0))), 1.f - 1e-6f) << f;
  Skeleton two = skeleton;
  two.joints.push_back({"Spine", 0, glm::vec3(0.f, 0.1f, 0.f), glm::quat(1, 0, 0, 0), false});
  const Status st = prepare_style(two, other, s, live);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("the curves have 1 joints' channels; the skeleton has 2 joints"), std::string::npos)
      << st.message();
  ChannelCurves out;
  StyleCoefficients short_style = s;
  short_style.maximum_shift.pop_back();
  EXPECT_NE(apply_style(other, short_style, out).message().find("learned for another channel layout"), std::string::npos);
  EXPECT_EQ(out.channel_count, 0) << "a refusal writes nothing";
}

TEST(Style, RefusesMismatchedLayouts) {
  ChannelCurves a, b;
  set_layout(a, {root_channels()}, 10);
  set_layout(b, {joint_channels()}, 10);
  const std::vector<int> cycles = {0, 9};
  StyleCoefficients out;
  out.maximum_shift = {7.f};
  Status st = learn_style(a, cycles, b, cycles, out);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("different channel layouts"), std::string::npos) << st.message();
  st = learn_style(a, std::vector<int>{0}, a, cycles, out);
  EXPECT_NE(st.message().find("the neutral clip has 1 cycle boundaries"), std::string::npos) << st.message();
  st = learn_style(a, std::vector<int>{5, 20}, a, cycles, out);
  EXPECT_NE(st.message().find("the neutral clip's cycle boundaries make no whole cycle"), std::string::npos)
      << st.message();
  EXPECT_EQ(out.maximum_shift, std::vector<float>{7.f}) << "a refusal leaves the output alone";
}

}  // namespace
}  // namespace toonamp
