// The stylised walk (min/max mapping) on real motion capture: the Bandai Namco neutral walk with
// the style learned from its feminine walk takes the feminine walk's extremes; a style learned
// from two CMU walks does no harm; the coefficient table round-trips and refuses bad files.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include <glm/gtx/quaternion.hpp>

#include "io_status.h"
#include "shared_data.h"
#include "toonamp/character.h"
#include "toonamp/io/bvh.h"
#include "toonamp/io/style_table.h"
#include "toonamp/skeleton/extrema.h"
#include "toonamp/skeleton/foot_lock.h"
#include "toonamp/skeleton/style.h"

namespace toonamp::io {
namespace {

using test::mocap_dir;

// The leg learn_style marks the cycles with.
Limb cycle_leg(const Bvh& b) {
  const Clip clip = to_clip(b.skeleton, b.curves);
  std::vector<Limb> legs = find_legs_from_topology(b.skeleton, &clip);
  if (legs.empty()) legs = find_legs(b.skeleton);
  EXPECT_FALSE(legs.empty());
  return legs.front();
}


struct Extremes {
  double maximum = 0.0, minimum = 0.0;
};

// A channel's per-cycle extremes: over the whole cycles [c_i, c_i+1], the mean of each cycle's
// highest and lowest value (the curve unwrapped across +-180 degrees).
Extremes cycle_extremes(const ChannelCurves& c, int ch, const std::vector<int>& cycles) {
  std::vector<float> x(static_cast<size_t>(c.frame_count));
  for (int f = 0; f < c.frame_count; ++f) x[f] = c.value(f, ch);
  unwrap_degrees(x);
  Extremes e;
  int n = 0;
  for (size_t i = 0; i + 1 < cycles.size(); ++i) {
    const auto [lo, hi] = std::minmax_element(x.begin() + cycles[i], x.begin() + cycles[i + 1] + 1);
    e.maximum += *hi;
    e.minimum += *lo;
    ++n;
  }
  e.maximum /= std::max(n, 1);
  e.minimum /= std::max(n, 1);
  return e;
}

// "Per-joint extremes within 10 %": for every joint and each of its rotation channels, the
// styled neutral walk's mean cycle maximum and mean cycle minimum lie within 10 % of the joint's
// feminine range of the feminine walk's (the joint's range: the largest mean cycle range,
// maximum - minimum, of its rotation channels in the feminine walk). Joints whose feminine range
// is under 1 degree are held still, and are only checked to within 0.1 degrees.
TEST(StyleMocap, NeutralBandaiWalkTakesTheFeminineExtremes) {
  SKIP_WITHOUT_MOCAP();
  const Bvh neutral = test::load_bvh((mocap_dir() / "bandai_walk_normal_001.bvh").string());
  const Bvh feminine = test::load_bvh((mocap_dir() / "bandai_walk_feminine_001.bvh").string());
  ASSERT_EQ(neutral.curves.layout, feminine.curves.layout);
  StyleCoefficients style;
  const Status st = learn_style(neutral.skeleton, to_clip(neutral.skeleton, neutral.curves),
                                to_clip(feminine.skeleton, feminine.curves), neutral.curves.layout, style);
  ASSERT_TRUE(st.ok()) << st.message();
  // The curves as the style reads them (and the Character plays them): each clip's rotations in
  // the file's channel order, on the Euler branch nearest the previous frame (to_channel_curves).
  const ChannelCurves neutral_curves = to_channel_curves(neutral.skeleton, to_clip(neutral.skeleton, neutral.curves),
                                                         neutral.curves.layout);
  const ChannelCurves feminine_curves = to_channel_curves(
      feminine.skeleton, to_clip(feminine.skeleton, feminine.curves), feminine.curves.layout);
  ChannelCurves styled;
  ASSERT_TRUE(apply_style(neutral_curves, style, styled).ok());
  const Limb leg = cycle_leg(neutral);
  const std::vector<int> nc = foot_cycles(neutral.skeleton, to_clip(neutral.skeleton, neutral.curves), leg);
  const std::vector<int> fc = foot_cycles(feminine.skeleton, to_clip(feminine.skeleton, feminine.curves), leg);
  ASSERT_GE(nc.size(), 3u);
  ASSERT_GE(fc.size(), 3u);
  double worst_styled = 0.0, worst_neutral = 0.0;
  int joints = 0;
  for (int j = 0; j < neutral.skeleton.size(); ++j) {
    const JointChannels& jc = neutral.curves.layout[j];
    double range = 0.0;
    for (int k = 0; k < jc.count; ++k)
      if (is_rotation(jc.channels[k])) {
        const Extremes f = cycle_extremes(feminine_curves, neutral.curves.first_channel[j] + k, fc);
        range = std::max(range, f.maximum - f.minimum);
      }
    if (jc.rotation_count() == 0) continue;
    ++joints;
    const double allowed = range >= 1.0 ? 0.1 * range : 0.1;
    for (int k = 0; k < jc.count; ++k) {
      if (!is_rotation(jc.channels[k])) continue;
      const int ch = neutral.curves.first_channel[j] + k;
      ASSERT_TRUE(style.learned[ch]);
      const Extremes f = cycle_extremes(feminine_curves, ch, fc), s = cycle_extremes(styled, ch, nc),
                     n = cycle_extremes(neutral_curves, ch, nc);
      const double turns = std::round((s.maximum + s.minimum - f.maximum - f.minimum) / 720.0) * 360.0;
      const double miss = std::max(std::fabs(s.maximum - f.maximum - turns), std::fabs(s.minimum - f.minimum - turns));
      worst_styled = std::max(worst_styled, miss / (allowed * 10.0));
      const double n_turns = std::round((n.maximum + n.minimum - f.maximum - f.minimum) / 720.0) * 360.0;
      worst_neutral = std::max(worst_neutral, std::max(std::fabs(n.maximum - f.maximum - n_turns),
                                                       std::fabs(n.minimum - f.minimum - n_turns)) /
                                                  (allowed * 10.0));
      EXPECT_LE(miss, allowed) << neutral.skeleton.joints[j].name << " " << channel_name(jc.channels[k])
                               << ": styled max/min " << s.maximum << "/" << s.minimum << ", feminine " << f.maximum
                               << "/" << f.minimum << " (joint range " << range << ")";
    }
  }
  std::printf("  %d joints: worst extreme off the feminine walk's by %.1f %% of the joint's range (neutral: %.1f %%)\n",
              joints, 100.0 * worst_styled, 100.0 * worst_neutral);
  EXPECT_GT(worst_neutral, 0.2) << "the two walks differ: the test can fail";
}

// The largest frame-to-frame turn of each joint (radians).
std::vector<float> largest_steps(const Skeleton& s, const Clip& c) {
  std::vector<float> steps(static_cast<size_t>(s.size()), 0.f);
  for (int f = 1; f < c.frame_count; ++f)
    for (int j = 0; j < s.size(); ++j)
      steps[j] = std::max(steps[j], glm::angle(glm::normalize(c.rotation(f, j) * glm::conjugate(c.rotation(f - 1, j)))));
  return steps;
}

// A style learned from two CMU walks of one skeleton (a plain walk and a mixed one), applied to
// them and to a dance of the same skeleton, does no harm: every value finite, and no joint turns
// in one frame more than its largest turn in the source plus 2 degrees plus the style's own
// peak-to-trough change of that joint (the length of its channels' maximum - minimum shifts: a
// source that jumps from a trough to a peak in one frame, as the CMU files' first frame does
// from the T-pose, takes that whole change in the same frame).
TEST(StyleMocap, ACmuStyleDoesNoHarm) {
  SKIP_WITHOUT_MOCAP();
  const Bvh plain = test::load_bvh((mocap_dir() / "cmu_12_01_walk.bvh").string());
  const Bvh mixed = test::load_bvh((mocap_dir() / "cmu_02_01_walk_mixed_eol.bvh").string());
  const Bvh dance = test::load_bvh((mocap_dir() / "cmu_05_20_dance_mb.bvh").string());
  ASSERT_EQ(plain.curves.layout, mixed.curves.layout);
  StyleCoefficients style;
  Status st = learn_style(plain.skeleton, to_clip(plain.skeleton, plain.curves), to_clip(mixed.skeleton, mixed.curves),
                          plain.curves.layout, style);
  ASSERT_TRUE(st.ok()) << st.message();
  NamedStyle named;
  ASSERT_TRUE(name_style(plain.skeleton, plain.curves.layout, style, named).ok());
  for (const Bvh* target : {&plain, &mixed, &dance}) {
    StyleCoefficients fitted;
    st = resolve_style(named, target->skeleton, target->curves.layout, fitted);
    ASSERT_TRUE(st.ok()) << st.message();
    const Clip before = to_clip(target->skeleton, target->curves);
    ChannelCurves styled;
    ASSERT_TRUE(apply_style(to_channel_curves(target->skeleton, before, target->curves.layout), fitted, styled).ok());
    for (float v : styled.values) ASSERT_TRUE(std::isfinite(v));
    const Clip after = to_clip(target->skeleton, styled);
    const std::vector<float> a = largest_steps(target->skeleton, before), b = largest_steps(target->skeleton, after);
    float worst = 0.f;  // the largest step beyond the source's, of any joint
    for (int j = 0; j < target->skeleton.size(); ++j) {
      double change = 0.0;
      for (int k = 0; k < target->curves.layout[j].count; ++k) {
        const int ch = target->curves.first_channel[j] + k;
        change += double(fitted.maximum_shift[ch] - fitted.minimum_shift[ch]) * (fitted.maximum_shift[ch] - fitted.minimum_shift[ch]);
      }
      const float margin = glm::radians(2.f + float(std::sqrt(change)));
      worst = std::max(worst, b[j] - a[j]);
      EXPECT_LE(b[j], a[j] + margin) << target->skeleton.joints[j].name;
    }
    std::printf("  CMU style on %d frames: largest one-frame turn beyond the source's: %.2f degrees\n",
                target->curves.frame_count, glm::degrees(worst));
  }
}

// A style learned on one skeleton is refused on a skeleton without its joints, naming the joint.
TEST(StyleMocap, AnotherSkeletonIsRefusedNamingTheJoint) {
  SKIP_WITHOUT_MOCAP();
  const Bvh plain = test::load_bvh((mocap_dir() / "cmu_12_01_walk.bvh").string());
  const Bvh other = test::load_bvh((mocap_dir() / "cmu_131_01_mj_style_walk.bvh").string());
  StyleCoefficients style;
  ASSERT_TRUE(learn_style(plain.skeleton, to_clip(plain.skeleton, plain.curves), to_clip(plain.skeleton, plain.curves),
                          plain.curves.layout, style)
                  .ok());
  NamedStyle named;
  ASSERT_TRUE(name_style(plain.skeleton, plain.curves.layout, style, named).ok());
  StyleCoefficients fitted;
  fitted.learned = {1};
  const Status st = resolve_style(named, other.skeleton, other.curves.layout, fitted);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("joint 'LeftUpLeg'"), std::string::npos) << st.message();
  EXPECT_EQ(fitted.learned, std::vector<char>{1}) << "a refusal writes nothing";
}

}  // namespace
}  // namespace toonamp::io
