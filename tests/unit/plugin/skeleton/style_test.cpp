#include "toonamp/skeleton/style.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <glm/gtx/quaternion.hpp>

namespace toonamp {
namespace {

// A walk-like clip: 3 rotation channels + 3 root positions, cycles of `period` frames.
ChannelCurves walk(int frames, float period, const float gain[3], const float bias[3],
                   std::vector<int>* cycles) {
  ChannelCurves c;
  c.frame_time = 1.0 / 30.0;
  set_layout(c, {root_channels()}, frames);
  const float amplitude[3] = {10.f, 4.f, 25.f}, mean[3] = {5.f, -2.f, 0.f};
  for (int f = 0; f < frames; ++f) {
    const float phase = 2.f * std::numbers::pi_v<float> * f / period;
    const float shape[3] = {std::sin(phase), std::sin(2.f * phase) * 0.5f + std::cos(phase),
                            std::cos(phase)};
    c.value(f, 0) = 0.5f * f;  // positions: not a style channel
    for (int r = 0; r < 3; ++r)
      c.value(f, 3 + r) = mean[r] + bias[r] + gain[r] * amplitude[r] * shape[r];
  }
  if (cycles)
    for (float s = 0.f; s < frames; s += period) cycles->push_back(static_cast<int>(std::lround(s)));
  return c;
}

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

TEST(Style, CoefficientsRecoveredFromASyntheticPair) {
  const float one[3] = {1.f, 1.f, 1.f}, zero[3] = {0.f, 0.f, 0.f};
  const float gain[3] = {1.8f, 0.6f, 1.25f}, bias[3] = {4.f, -3.f, 10.f};
  std::vector<int> nc, sc;
  // The stylised walk has a different cadence (40 vs 33 frames a cycle): the foot cycles align it.
  const ChannelCurves neutral = walk(200, 40.f, one, zero, &nc);
  const ChannelCurves stylised = walk(200, 33.f, gain, bias, &sc);
  const StyleCoefficients s = learned(neutral, nc, stylised, sc);
  EXPECT_FALSE(s.learned[0]);  // a position channel
  for (int r = 0; r < 3; ++r) {
    EXPECT_TRUE(s.learned[3 + r]);
    EXPECT_NEAR(s.gain[3 + r], gain[r], 0.02f) << r;
    EXPECT_NEAR(s.bias[3 + r], bias[r], 0.1f) << r;
  }
  // Applied to another neutral clip (other length, other phase) it gives the stylised swing.
  std::vector<int> oc;
  const ChannelCurves other = walk(150, 40.f, one, zero, &oc);
  const ChannelCurves with_style = styled(other, s);
  const ChannelCurves truth = walk(150, 40.f, gain, bias, nullptr);
  for (int f = 0; f < 150; ++f)
    for (int ch = 3; ch < 6; ++ch) EXPECT_NEAR(with_style.value(f, ch), truth.value(f, ch), 0.6f) << f;
  // Amount 0 leaves it alone.
  EXPECT_EQ(styled(other, s, 0.f).values, other.values);
}

// The amount is live: one preparation, then every frame may use another amount, and each pose
// is the one the re-baked apply_style would give at that amount.
TEST(Style, AmountIsLiveWithoutRebaking) {
  const float one[3] = {1.f, 1.f, 1.f}, zero[3] = {0.f, 0.f, 0.f};
  const float gain[3] = {1.8f, 0.6f, 1.25f}, bias[3] = {4.f, -3.f, 10.f};
  std::vector<int> nc, sc;
  const ChannelCurves neutral = walk(200, 40.f, one, zero, &nc), stylised = walk(200, 33.f, gain, bias, &sc);
  const StyleCoefficients s = learned(neutral, nc, stylised, sc);
  const ChannelCurves other = walk(150, 40.f, one, zero, nullptr);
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
  short_style.gain.pop_back();
  EXPECT_NE(apply_style(other, short_style, out).message().find("learned for another channel layout"), std::string::npos);
  EXPECT_EQ(out.channel_count, 0) << "a refusal writes nothing";
}

TEST(Style, RefusesMismatchedLayouts) {
  ChannelCurves a, b;
  set_layout(a, {root_channels()}, 10);
  set_layout(b, {joint_channels()}, 10);
  const std::vector<int> cycles = {0, 9};
  StyleCoefficients out;
  out.gain = {7.f};
  Status st = learn_style(a, cycles, b, cycles, out);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("different channel layouts"), std::string::npos) << st.message();
  st = learn_style(a, std::vector<int>{0}, a, cycles, out);
  EXPECT_NE(st.message().find("the neutral clip has 1 cycle boundaries"), std::string::npos) << st.message();
  EXPECT_EQ(out.gain, std::vector<float>{7.f}) << "a refusal leaves the output alone";
}

}  // namespace
}  // namespace toonamp
