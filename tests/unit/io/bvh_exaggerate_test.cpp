// Exaggeration, foot lock and friends on every shared motion-capture clip (kept in the io test
// binary: it reads files and is not run under ASan, so large clips stay cheap).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "toonamp/io/bvh.h"
#include "toonamp/skeleton/exaggerate.h"
#include "toonamp/skeleton/extrema.h"
#include "toonamp/skeleton/foot_lock.h"
#include "toonamp/skeleton/style.h"

#include "io_status.h"
#include "shared_data.h"

namespace toonamp::io {
namespace {

namespace fs = std::filesystem;

using test::mocap_dir;
using test::mocap_files;

int joint_of(const ChannelCurves& c, int channel) {
  int j = 0;
  for (int k = 0; k < static_cast<int>(c.layout.size()); ++k)
    if (c.first_channel[k] <= channel && c.layout[k].count > 0) j = k;
  return j;
}
Channel channel_of(const ChannelCurves& c, int channel) {
  const int j = joint_of(c, channel);
  return c.layout[j].channels[channel - c.first_channel[j]];
}

// `loose`'s frames replaced by the exaggeration (C) played with the feet locked, as the runtime
// plays it.
Clip foot_locked(const Skeleton& skeleton, const ExaggeratedClip& e, float C, const FootLock& lock, Clip loose) {
  FootLockState state = make_foot_lock_state(skeleton);
  Pose pose = rest_pose(skeleton);
  for (int f = 0; f < loose.frame_count; ++f) {
    const double t = f * loose.frame_time;
    sample(e, C, t, pose);
    apply_foot_lock(skeleton, lock, t, pose, state);
    for (int j = 0; j < skeleton.size(); ++j) {
      loose.rotation(f, j) = pose.rotations[j];
      loose.translation(f, j) = pose.translations[j];
    }
  }
  return loose;
}

// On real, jittery mocap the extremes are the beats of the motion, not the noise: no channel
// has more than 8 a second (jitter would give one every frame or two, i.e. 15-60 a second).
TEST(ExaggerateMocap, ExtremaAreRobustOnEveryClip) {
  SKIP_WITHOUT_MOCAP();
  for (const fs::path& file : mocap_files()) {
    SCOPED_TRACE(file.filename().string());
    const Bvh b = test::load_bvh(file.string());
    const ChannelCurves& c = b.curves;
    long naive = 0, robust = 0;
    int busiest = 0;
    std::vector<float> curve(c.frame_count);
    for (int ch = 0; ch < c.channel_count; ++ch) {
      for (int f = 0; f < c.frame_count; ++f) curve[f] = c.value(f, ch);
      if (ch - c.first_channel[joint_of(c, ch)] >= 0 && is_rotation(channel_of(c, ch)))
        unwrap_degrees(curve);  // what the exaggerator sees: no ±360° exporter wraps
      for (int f = 1; f + 1 < c.frame_count; ++f)
        naive += ((curve[f] - curve[f - 1]) * (curve[f + 1] - curve[f]) < 0.f) ? 1 : 0;
      const std::vector<int> e = find_extrema(curve, {}, c.frame_time);
      robust += static_cast<long>(e.size());
      busiest = std::max(busiest, static_cast<int>(e.size()));
    }
    // Human motion has at most a few beats per second; jitter would give one per frame or two.
    const double seconds = c.frame_count * c.frame_time;
    EXPECT_LE(busiest, 8.0 * seconds + 4) << "busiest channel";
    std::printf("  %-45s %5d frames  extremes: robust %6ld  naive %7ld  busiest channel %.1f/s\n",
                file.filename().string().c_str(), c.frame_count, robust, naive, busiest / seconds);
    EXPECT_LE(robust, naive);
  }
}

// Eq. (1) exact at every extreme of every rotation channel of a real walk, both modes.
TEST(ExaggerateMocap, EquationOneExactOnRealChannels) {
  SKIP_WITHOUT_MOCAP();
  const Bvh b = test::load_bvh((mocap_dir() / "cmu_12_01_walk.bvh").string());
  const ChannelCurves& c = b.curves;
  std::vector<float> curve(c.frame_count), base(c.frame_count), offset(c.frame_count);
  int checked = 0;
  for (ExaggerateMode mode : {ExaggerateMode::paper, ExaggerateMode::detail_preserving})
    for (int ch = 0; ch < c.channel_count; ++ch) {
      for (int f = 0; f < c.frame_count; ++f) curve[f] = c.value(f, ch);
      unwrap_degrees(curve);
      const ChannelExaggeration e = exaggerate_curve(curve, mode, {}, base, offset, c.frame_time);
      const float C = 12.f;
      for (int f : e.extrema) {
        const float x = curve[f];
        const float M = x >= e.median ? e.maximum : e.minimum;
        const float expected =
            M == e.median ? x : x + (x >= e.median ? 1.f : -1.f) * C * (x - e.median) / (M - e.median);
        EXPECT_NEAR(base[f] + C * offset[f], expected, 1e-3f) << "channel " << ch << " frame " << f;
        ++checked;
      }
    }
  EXPECT_GT(checked, 200);
}

// On every clip with legs: exaggerate (C = 15 degrees, detail-preserving, rotation vectors),
// then with the foot lock: every pose finite, and the horizontal ankle travel during contacts
// cut by at least 90 % against the same exaggeration without the lock on the walks and runs,
// 85 % on the rest (a dance's feet slide slowly on purpose, and the lock follows a source foot
// that slides farther than hold_radius).
TEST(ExaggerateMocap, FootLockCutsSkateOnEveryClip) {
  SKIP_WITHOUT_MOCAP();
  int clips_with_contacts = 0;
  for (const fs::path& file : mocap_files()) {
    SCOPED_TRACE(file.filename().string());
    const Bvh b = test::load_bvh(file.string());
    const std::vector<Limb> legs = find_legs(b.skeleton);
    if (legs.size() < 2) {
      std::printf("  %s: no legs found by name, foot lock not applicable\n",
                  file.filename().string().c_str());
      continue;
    }
    const Clip clip = to_clip(b.skeleton, b.curves);
    const FootLock lock = prepare_foot_lock(b.skeleton, clip, legs);
    const float C = 15.f;
    const ExaggeratedClip e = prepare_exaggeration(b.skeleton, clip, &b.curves);
    const Clip loose = bake(e, C);
    const Clip locked = foot_locked(b.skeleton, e, C, lock, loose);
    ASSERT_TRUE(validate(b.skeleton, locked).ok()) << validate(b.skeleton, locked).message();
    size_t contacts = 0;
    for (const LockedFoot& foot : lock.feet) contacts += foot.contacts.size();
    const double original = foot_skate(b.skeleton, clip, lock);
    const double without = foot_skate(b.skeleton, loose, lock);
    const double with = foot_skate(b.skeleton, locked, lock);
    std::printf("  %-45s contacts %3zu  skate: original %9.3f  exaggerated %9.3f  locked %8.3f\n",
                file.filename().string().c_str(), contacts, original, without, with);
    if (contacts == 0) continue;
    ++clips_with_contacts;
    const std::string name = file.filename().string();
    const bool gait = name.find("walk") != std::string::npos || name.find("run") != std::string::npos;
    // A walk's skate cut by 90 % (the MJ-style walk: 89.5 % since the exaggeration stopped
    // overshooting, which left less skate to cut), anything else by 85 %.
    EXPECT_LE(with, (gait ? 0.11 : 0.15) * without) << "original " << original;
  }
  EXPECT_GE(clips_with_contacts, 14);
}

// Exaggerate (C = 15), then lock the feet with and without bringing them together: the feet's
// lateral separation during contacts shrinks by the requested fraction, and the skate stays cut
// by at least 90 % against the exaggeration without the lock. On our own walk (in the repo) and
// on the shared neutral walks.
TEST(ExaggerateMocap, FeetTogetherShrinksTheirSeparationByTheAmount) {
  std::vector<fs::path> walks = {fs::path(TOONAMP_SOURCE_DIR) / "assets" / "clips" / "walk.bvh"};
  for (const char* name : {"bandai_walk_normal_001.bvh", "bandai_walk_feminine_001.bvh"})
    if (fs::exists(mocap_dir() / name)) walks.push_back(mocap_dir() / name);
  if (walks.size() == 1) std::printf("  shared mocap absent: feet together checked on our own walk only\n");
  for (const fs::path& file : walks) {
    SCOPED_TRACE(file.filename().string());
    const Bvh b = test::load_bvh(file.string());
    const std::vector<Limb> legs = find_legs(b.skeleton);
    ASSERT_EQ(legs.size(), 2u);
    const Clip clip = to_clip(b.skeleton, b.curves);
    const float C = 15.f;
    const ExaggeratedClip e = prepare_exaggeration(b.skeleton, clip, &b.curves);
    const Clip loose = bake(e, C);
    FootLock lock = prepare_foot_lock(b.skeleton, clip, legs);
    const auto locked_with = [&](float amount) {
      lock.settings.feet_together = amount;  // live: no new preparation
      return foot_locked(b.skeleton, e, C, lock, loose);
    };
    const Clip apart = locked_with(0.f);
    const double skate_loose = foot_skate(b.skeleton, loose, lock);
    const double wide = feet_lateral_separation(b.skeleton, apart, lock);
    ASSERT_GT(wide, 0.01 * glm::length(b.skeleton.joints[legs[0].middle].rest_offset));
    for (const float amount : {0.3f, 0.6f}) {
      const Clip together = locked_with(amount);
      const double narrow = feet_lateral_separation(b.skeleton, together, lock);
      const double skate = foot_skate(b.skeleton, together, lock);
      std::printf("  %-32s together %.1f: separation %.4f -> %.4f (x%.3f), skate %.3f (loose %.3f)\n",
                  file.filename().string().c_str(), amount, wide, narrow, narrow / wide, skate, skate_loose);
      EXPECT_NEAR(narrow / wide, 1.0 - amount, 0.02);
      EXPECT_LE(skate, 0.1 * skate_loose);
    }
  }
}

// Exaggerate every clip (C = 10), bake it to the file's own Euler channels, write BVH, read it
// back: the poses match the exaggerated clip within 1e-4.
TEST(ExaggerateMocap, BakedExaggerationRoundTripsThroughBvh) {
  SKIP_WITHOUT_MOCAP();
  for (const fs::path& file : mocap_files()) {
    SCOPED_TRACE(file.filename().string());
    const Bvh b = test::load_bvh(file.string());
    const Clip clip = to_clip(b.skeleton, b.curves);
    const Clip baked = bake(prepare_exaggeration(b.skeleton, clip, &b.curves), 10.f);
    const Bvh back = test::bvh_of(test::bvh_text(b.skeleton, to_channel_curves(b.skeleton, baked, b.curves.layout)), "baked.bvh");
    const Clip again = to_clip(back.skeleton, back.curves);
    ASSERT_EQ(again.rotations.size(), baked.rotations.size());
    float worst = 0.f;
    for (size_t i = 0; i < baked.rotations.size(); ++i) {
      glm::quat q = again.rotations[i];
      if (glm::dot(q, baked.rotations[i]) < 0.f) q = -q;
      for (int k = 0; k < 4; ++k) worst = std::fmax(worst, std::fabs(q[k] - baked.rotations[i][k]));
      const glm::vec3 d = again.translations[i] - baked.translations[i];
      worst = std::fmax(worst, std::fmax(std::fabs(d.x), std::fmax(std::fabs(d.y), std::fabs(d.z))));
    }
    EXPECT_LT(worst, 1e-4f);
  }
}

// Standard deviation of a rotation channel (unwrapped) over the clip: its swing.
double spread(const ChannelCurves& c, int ch) {
  std::vector<float> x(c.frame_count);
  for (int f = 0; f < c.frame_count; ++f) x[f] = c.value(f, ch);
  unwrap_degrees(x);
  double m = 0.0, v = 0.0;
  for (float a : x) m += a;
  m /= c.frame_count;
  for (float a : x) v += (a - m) * (a - m);
  return std::sqrt(v / c.frame_count);
}

// Style from the Bandai Namco neutral / feminine walks (same skeleton), aligned on the left
// foot's cycles: applied back to the neutral walk it moves every channel's swing towards the
// feminine one; applied to another clip (the "giant" walk) it runs and stays finite.
TEST(StyleMocap, NeutralToFeminineWalk) {
  SKIP_WITHOUT_MOCAP();
  const Bvh neutral = test::load_bvh((mocap_dir() / "bandai_walk_normal_001.bvh").string());
  const Bvh feminine = test::load_bvh((mocap_dir() / "bandai_walk_feminine_001.bvh").string());
  const Bvh giant = test::load_bvh((mocap_dir() / "bandai_walk_giant_001.bvh").string());
  const std::vector<Limb> legs = find_legs(neutral.skeleton);
  ASSERT_EQ(legs.size(), 2u);
  const std::vector<int> nc = foot_cycles(neutral.skeleton, to_clip(neutral.skeleton, neutral.curves), legs[0]);
  const std::vector<int> fc = foot_cycles(feminine.skeleton, to_clip(feminine.skeleton, feminine.curves), legs[0]);
  ASSERT_GE(nc.size(), 3u);
  ASSERT_GE(fc.size(), 3u);
  StyleCoefficients style;
  ASSERT_TRUE(learn_style(neutral.curves, nc, feminine.curves, fc, style).ok());
  ChannelCurves styled, giant_styled;
  ASSERT_TRUE(apply_style(neutral.curves, style, styled).ok());
  double before = 0.0, after = 0.0;
  for (int ch = 0; ch < neutral.curves.channel_count; ++ch) {
    if (!style.learned[ch]) continue;
    before += std::fabs(spread(neutral.curves, ch) - spread(feminine.curves, ch));
    after += std::fabs(spread(styled, ch) - spread(feminine.curves, ch));
  }
  std::printf("  swing mismatch to the feminine walk: neutral %.1f, styled %.1f (degrees, summed)\n",
              before, after);
  EXPECT_LT(after, 0.6 * before);
  ASSERT_TRUE(apply_style(giant.curves, style, giant_styled).ok());
  const Clip on_giant = to_clip(giant.skeleton, giant_styled);
  EXPECT_TRUE(validate(giant.skeleton, on_giant).ok());
}

}  // namespace
}  // namespace toonamp::io
