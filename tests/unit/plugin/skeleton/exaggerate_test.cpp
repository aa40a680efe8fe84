// Exaggeration formula tests (paper eq. 1, DESIGN.md §4).

#include "toonamp/skeleton/exaggerate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "toonamp/skeleton/rotation.h"

namespace toonamp {
namespace {

// m + A sin(2π t / period) with small seeded jitter, like a mocap channel.
std::vector<float> wave(int n, float m, float amplitude, float period, float jitter,
                        unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.f, jitter);
  std::vector<float> x(n);
  for (int f = 0; f < n; ++f)
    x[f] = m + amplitude * std::sin(2.f * std::numbers::pi_v<float> * f / period) +
           (jitter > 0.f ? noise(rng) : 0.f);
  return x;
}

float median(std::vector<float> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5f * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

TEST(Extrema, NoisySineGivesOneExtremePerHalfCycle) {
  // 10 cycles of 120 frames with jitter of 1% of the amplitude (every frame a raw extreme).
  const std::vector<float> x = wave(1200, 5.f, 30.f, 120.f, 0.3f);
  int raw = 0;
  for (size_t i = 1; i + 1 < x.size(); ++i)
    raw += ((x[i] - x[i - 1]) * (x[i + 1] - x[i]) < 0.f) ? 1 : 0;
  const std::vector<int> e = find_extrema(x);
  EXPECT_GT(raw, 100);         // the jitter alone makes a hundred or more naive extremes
  EXPECT_EQ(e.size(), 20u);    // 10 peaks + 10 troughs
  for (size_t i = 0; i < e.size(); ++i) {
    // Peaks near 30 + 120k, troughs near 90 + 120k.
    const int expected = 30 + 60 * static_cast<int>(i);
    EXPECT_NEAR(e[i], expected, 8) << i;
  }
  // They alternate: peak, trough, peak, ...
  for (size_t i = 0; i + 1 < e.size(); ++i) EXPECT_NE(x[e[i]] > 5.f, x[e[i + 1]] > 5.f);
}

TEST(Extrema, FlatOrTinyChannelsHaveNone) {
  EXPECT_TRUE(find_extrema(std::vector<float>(100, 3.f)).empty());
  EXPECT_TRUE(find_extrema(wave(500, 0.f, 0.1f, 50.f, 0.05f)).empty());  // under 0.5 degrees
  EXPECT_TRUE(find_extrema(std::vector<float>{1.f, 2.f}).empty());
}

TEST(Extrema, InterpolationIsMonotoneAndExactAtKnots) {
  const std::vector<int> t = {0, 10, 25, 40};
  const std::vector<float> y = {0.f, 5.f, -3.f, 2.f};
  std::vector<float> out(41);
  interpolate_knots(t, y, out);
  for (size_t k = 0; k < t.size(); ++k) EXPECT_EQ(out[t[k]], y[k]);
  for (size_t k = 0; k + 1 < t.size(); ++k)
    for (int f = t[k]; f < t[k + 1]; ++f) {
      const float d = out[f + 1] - out[f], s = y[k + 1] - y[k];
      EXPECT_GE(d * s, -1e-6f) << f;  // never against the segment's direction: no overshoot
    }
}

// Eq. (1) at every extreme: x' = x ± C·(x − m)/(M − m), away from the median, in both modes.
TEST(Exaggerate, EquationOneExactAtEveryExtreme) {
  const std::vector<float> x = wave(900, 12.f, 25.f, 90.f, 0.4f, 3);
  for (ExaggerateMode mode : {ExaggerateMode::paper, ExaggerateMode::detail_preserving}) {
    std::vector<float> base(x.size()), offset(x.size());
    const ChannelExaggeration c = exaggerate_curve(x, mode, {}, base, offset);
    ASSERT_GE(c.extrema.size(), 18u);
    EXPECT_EQ(c.median, median(x));
    EXPECT_EQ(c.maximum, *std::max_element(x.begin(), x.end()));
    EXPECT_EQ(c.minimum, *std::min_element(x.begin(), x.end()));
    for (float C : {0.f, 5.f, 20.f, -7.f}) {
      for (int e : c.extrema) {
        const float v = x[e];
        const float M = v >= c.median ? c.maximum : c.minimum;
        const float sign = v >= c.median ? 1.f : -1.f;
        const float expected = v + sign * C * (v - c.median) / (M - c.median);
        EXPECT_NEAR(base[e] + C * offset[e], expected, 1e-4f) << "frame " << e << " C " << C;
        if (C > 0.f) {
          EXPECT_GT(std::fabs(base[e] + C * offset[e] - c.median), std::fabs(v - c.median));
        }
      }
    }
    // The global maximum (an extreme) moves by exactly C.
    const int top = static_cast<int>(std::max_element(x.begin(), x.end()) - x.begin());
    if (std::find(c.extrema.begin(), c.extrema.end(), top) != c.extrema.end()) {
      EXPECT_NEAR(offset[top], 1.f, 1e-6f);
    }
  }
}

TEST(Exaggerate, MedianUnchanged) {
  // A point at the median gets no offset, and the exaggerated curve keeps the median.
  const std::vector<float> x = wave(1200, -4.f, 20.f, 100.f, 0.2f, 5);
  std::vector<float> base(x.size()), offset(x.size());
  const ChannelExaggeration c =
      exaggerate_curve(x, ExaggerateMode::detail_preserving, {}, base, offset);
  const float C = 10.f;
  std::vector<float> out(x.size());
  for (size_t f = 0; f < x.size(); ++f) out[f] = base[f] + C * offset[f];
  EXPECT_NEAR(median(out), c.median, 0.05f * C);
  std::vector<float> flat = {1.f, 3.f, 1.f, 3.f, 2.f, 3.f, 1.f, 3.f, 1.f};
  std::vector<float> b2(flat.size()), o2(flat.size());
  ExtremaSettings tight;
  tight.minimum_prominence = 0.1f;
  tight.smoothing = 0.f;  // nine frames: every sample is an extreme
  const ChannelExaggeration c2 = exaggerate_curve(flat, ExaggerateMode::paper, tight, b2, o2);
  EXPECT_EQ(c2.median, 2.f);
  EXPECT_EQ(o2[4], 0.f);  // the extreme sitting on the median does not move
}

TEST(Exaggerate, PaperAndDetailPreservingDifferAsDesigned) {
  // A slow swing plus a fast ripple well under the prominence threshold.
  const int n = 600;
  std::vector<float> x(n);
  for (int f = 0; f < n; ++f)
    x[f] = 30.f * std::sin(2.f * std::numbers::pi_v<float> * f / 150.f) +
           2.f * std::sin(2.f * std::numbers::pi_v<float> * f / 9.f);
  std::vector<float> pb(n), po(n), db(n), dop(n);
  const ChannelExaggeration pc = exaggerate_curve(x, ExaggerateMode::paper, {}, pb, po);
  const ChannelExaggeration dc = exaggerate_curve(x, ExaggerateMode::detail_preserving, {}, db, dop);
  ASSERT_EQ(pc.extrema, dc.extrema);
  // Same offsets, same values at the extremes.
  for (int f = 0; f < n; ++f) EXPECT_EQ(po[f], dop[f]);
  for (int e : pc.extrema) EXPECT_EQ(pb[e], db[e]);
  // Detail-preserving at C = 0 is the original exactly; paper mode is the cubic rebuild through
  // the extremes and as few more knots as keep it within the rebuild tolerance (0.15 deg): at
  // C = 0 "almost no change" (the paper), yet a rebuild, not a copy.
  float worst_detail = 0.f, worst_paper = 0.f;
  for (int f = 0; f < n; ++f) {
    worst_detail = std::fmax(worst_detail, std::fabs(db[f] - x[f]));
    worst_paper = std::fmax(worst_paper, std::fabs(pb[f] - x[f]));
  }
  EXPECT_EQ(worst_detail, 0.f);
  EXPECT_LE(worst_paper, 0.15f + 1e-4f);
  EXPECT_GT(worst_paper, 0.f);
  std::vector<float> rebuilt(n);
  const std::vector<int> knots = rebuild_curve(x, pc.extrema, 0.15f, rebuilt);
  for (int f = 0; f < n; ++f) EXPECT_EQ(rebuilt[f], pb[f]);
  // The 2-degree ripple is ten times the tolerance, so it is kept: a knot at each of its
  // extremes and one or two between, still well under one per frame.
  EXPECT_LT(knots.size(), static_cast<size_t>(2 * n / 3)) << "a rebuild keys a fraction of the frames";
  // The ripple survives in detail mode at C = 10: the exaggerated curve minus the original is
  // smooth (its frame-to-frame change is far below the ripple's).
  float ripple_left = 0.f;
  for (int f = 1; f < n; ++f)
    ripple_left = std::fmax(ripple_left, std::fabs((db[f] + 10.f * dop[f] - x[f]) -
                                                   (db[f - 1] + 10.f * dop[f - 1] - x[f - 1])));
  EXPECT_LT(ripple_left, 0.8f);
}

// A turn of 180 degrees at a steady rate between two holds has no extreme inside: the rebuild
// through the end frames alone would be one cubic across the whole clip, tens of degrees off;
// the tolerance knots keep it within 0.15 with a few knots near the corners.
TEST(Exaggerate, PaperRebuildFollowsATurnWithinTolerance) {
  std::vector<float> turn(300);
  for (int f = 0; f < 300; ++f) turn[f] = 0.9f * static_cast<float>(std::clamp(f - 50, 0, 200));
  std::vector<float> out(turn.size());
  const std::vector<int> knots = rebuild_curve(turn, {}, 0.15f, out);
  float worst = 0.f;
  for (int f = 0; f < 300; ++f) worst = std::fmax(worst, std::fabs(out[f] - turn[f]));
  EXPECT_LE(worst, 0.15f);
  EXPECT_GT(knots.size(), 2u);
  EXPECT_LT(knots.size(), 60u);
  for (int f = 1; f < 300; ++f) EXPECT_GE(out[f] - out[f - 1], -1e-4f) << "monotone, as the turn: frame " << f;
  std::printf("  turn rebuilt with %zu knots, %.3f deg off at most\n", knots.size(), worst);
}

// A one-joint clip swinging about X: the live coefficient changes the next sample with no
// re-bake, and sampling at C equals the baked clip at C.
TEST(Exaggerate, LiveCoefficientNeedsNoRebake) {
  Skeleton s;
  s.joints.push_back({"hip", -1, glm::vec3(0.f), glm::quat(1, 0, 0, 0), false});
  s.joints.push_back({"knee", 0, glm::vec3(0, -1, 0), glm::quat(1, 0, 0, 0), false});
  ChannelCurves curves;
  curves.frame_time = 1.0 / 30.0;
  set_layout(curves, {root_channels(), joint_channels()}, 240);
  const std::vector<float> swing = wave(240, 10.f, 35.f, 60.f, 0.2f, 9);
  for (int f = 0; f < 240; ++f) {
    curves.value(f, 4) = swing[f];          // root Xrotation
    curves.value(f, 7) = 0.5f * swing[f];   // knee Xrotation
  }
  const Clip clip = to_clip(s, curves);
  for (RotationSpace space : {RotationSpace::rotation_vectors, RotationSpace::euler_channels}) {
    ExaggerateSettings settings;
    settings.space = space;
    const ExaggeratedClip e = prepare_exaggeration(s, clip, &curves, settings);
    Pose pose = rest_pose(s);
    // C = 0 in detail mode reproduces the clip.
    for (int f = 0; f < 240; f += 7) {
      sample(e, 0.f, f * clip.frame_time, pose);
      for (int j = 0; j < 2; ++j)
        EXPECT_GT(std::fabs(glm::dot(pose.rotations[j], clip.rotation(f, j))), 1.f - 1e-5f);
    }
    const Clip baked = bake(e, 15.f);
    float biggest_change = 0.f;
    for (int f = 0; f < 240; ++f) {
      sample(e, 15.f, f * clip.frame_time, pose);
      for (int j = 0; j < 2; ++j) {
        EXPECT_GT(std::fabs(glm::dot(pose.rotations[j], baked.rotation(f, j))), 1.f - 1e-6f);
        biggest_change = std::fmax(
            biggest_change,
            2.f * std::acos(std::fmin(1.f, std::fabs(glm::dot(pose.rotations[j], clip.rotation(f, j))))));
      }
    }
    // The swing's extremes moved by up to C (15 degrees) for the root.
    EXPECT_GT(biggest_change, glm::radians(12.f));
    EXPECT_LT(biggest_change, glm::radians(15.5f));
  }
}

TEST(Exaggerate, RotationVectorsFollowAJointPastHalfATurn) {
  // A root yawing through 300 degrees: rotation vectors about the median stay continuous.
  Skeleton s;
  s.joints.push_back({"root", -1, glm::vec3(0.f), glm::quat(1, 0, 0, 0), false});
  Clip clip;
  clip.frame_count = 300;
  clip.joint_count = 1;
  for (int f = 0; f < 300; ++f) {
    clip.rotations.push_back(glm::angleAxis(glm::radians(float(f)), glm::vec3(0, 1, 0)));
    clip.translations.push_back(glm::vec3(0.f));
  }
  const ExaggeratedClip e = prepare_exaggeration(s, clip, nullptr);
  for (int f = 1; f < 300; ++f)
    EXPECT_LT(std::fabs(e.base[f * 3 + 1] - e.base[(f - 1) * 3 + 1]), glm::radians(1.5f)) << f;
  Pose pose = rest_pose(s);
  sample(e, 0.f, 150.0 * clip.frame_time, pose);
  EXPECT_GT(std::fabs(glm::dot(pose.rotations[0], clip.rotation(150, 0))), 1.f - 1e-5f);
}

}  // namespace
}  // namespace toonamp
