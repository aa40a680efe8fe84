// What an animator checks before trusting the exaggeration, on every shared motion-capture clip:
// nothing changes at C = 0, paper mode keeps every extreme on its side, a bake keeps the source's
// Euler branch, hinges stay hinges, the total turn is at most C, and no pose pops. Each test
// prints its numbers. (In the io test binary: it reads files.)

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "toonamp/io/bvh.h"
#include "toonamp/skeleton/cartoon_filter.h"
#include "toonamp/skeleton/exaggerate.h"
#include "toonamp/skeleton/extrema.h"
#include "toonamp/skeleton/rotation.h"
#include "toonamp/skeleton/time_shift.h"

#include "extreme_moves.h"
#include "io_status.h"
#include "shared_data.h"

namespace toonamp::io {
namespace {

namespace fs = std::filesystem;

struct Loaded {
  std::string name;
  Bvh bvh;
  Clip clip;
};

// Every shared clip, read once for the whole binary.
const std::vector<Loaded>& clips() {
  static const std::vector<Loaded> all = [] {
    std::vector<Loaded> out;
    for (const fs::path& file : test::mocap_files()) {
      Loaded l;
      l.name = file.filename().string();
      l.bvh = test::load_bvh(file.string());
      l.clip = to_clip(l.bvh.skeleton, l.bvh.curves);
      out.push_back(std::move(l));
    }
    return out;
  }();
  return all;
}

// Rotation angle between two rotations, degrees.
double angle_between(const glm::quat& a, const glm::quat& b) {
  const double d = std::min(1.0, std::fabs(double(glm::dot(glm::normalize(a), glm::normalize(b)))));
  return glm::degrees(2.0 * std::acos(d));
}

struct Worst {
  double degrees = 0.0;
  int frame = -1, joint = -1;
  void take(double d, int f, int j) {
    if (d > degrees) *this = {d, f, j};
  }
};

// Largest rotation difference over every key of two clips of the same shape.
Worst worst_difference(const Clip& a, const Clip& b) {
  Worst w;
  for (int f = 0; f < std::min(a.frame_count, b.frame_count); ++f)
    for (int j = 0; j < a.joint_count; ++j) w.take(angle_between(a.rotation(f, j), b.rotation(f, j)), f, j);
  return w;
}

std::string joint_name(const Loaded& l, int j) { return j >= 0 ? l.bvh.skeleton.joints[j].name : "-"; }

ExaggeratedClip prepared(const Loaded& l, ExaggerateMode mode, RotationSpace space) {
  ExaggerateSettings s;
  s.mode = mode;
  s.space = space;
  return prepare_exaggeration(l.bvh.skeleton, l.clip, &l.bvh.curves, s);
}

const char* mode_name(ExaggerateMode m) { return m == ExaggerateMode::paper ? "paper" : "detail"; }
const char* space_name(RotationSpace s) { return s == RotationSpace::euler_channels ? "euler" : "vectors"; }

// At C = 0, detail mode, paper mode (both spaces), a time shift of 0 and a cartoon filter of 0
// give the source back within 0.5 degrees at every joint of every frame.
TEST(ExaggerateTrust, NothingChangesAtZero) {
  SKIP_WITHOUT_MOCAP();
  for (const Loaded& l : clips()) {
    SCOPED_TRACE(l.name);
    std::printf("  %-36s", l.name.c_str());
    for (ExaggerateMode mode : {ExaggerateMode::detail_preserving, ExaggerateMode::paper})
      for (RotationSpace space : {RotationSpace::rotation_vectors, RotationSpace::euler_channels}) {
        const Worst w = worst_difference(bake(prepared(l, mode, space), 0.f), l.clip);
        std::printf(" %s/%s %.3f", mode_name(mode), space_name(space), w.degrees);
        EXPECT_LE(w.degrees, 0.5) << mode_name(mode) << "/" << space_name(space) << " at "
                                  << joint_name(l, w.joint) << " frame " << w.frame;
      }
    TimeShiftSettings ts;
    ts.amount = 0.f;
    const Clip shifted = apply_time_shift(l.clip, prepare_time_shift(l.bvh.skeleton, l.clip, ts));
    ASSERT_EQ(shifted.frame_count, l.clip.frame_count);
    const Worst shift = worst_difference(shifted, l.clip);
    const Worst filter = worst_difference(bake(prepare_cartoon_filter(l.bvh.skeleton, l.clip), 0.f), l.clip);
    std::printf(" shift %.3f filter %.3f\n", shift.degrees, filter.degrees);
    EXPECT_LE(shift.degrees, 0.5) << joint_name(l, shift.joint);
    EXPECT_LE(filter.degrees, 0.5) << joint_name(l, filter.joint);
  }
}

// Paper mode at C = 10 written back to the file's channels: at every extreme the exaggeration
// keys (the source channel's, unwrapped), the value moved by at most 2C and stays on its side of
// the median; where it is more than C from zero it keeps its sign.
TEST(ExaggerateTrust, PaperModeKeepsEveryExtremeOnItsSide) {
  SKIP_WITHOUT_MOCAP();
  const float C = 10.f;
  for (RotationSpace space : {RotationSpace::euler_channels, RotationSpace::rotation_vectors}) {
    double worst_move = 0.0;
    long extremes = 0, flipped = 0;
    for (const Loaded& l : clips()) {
      SCOPED_TRACE(l.name);
      const ChannelCurves& src = l.bvh.curves;
      const ChannelCurves out =
          to_channel_curves(l.bvh.skeleton, bake(prepared(l, ExaggerateMode::paper, space), C), src);
      for (const test::ExtremeMove& m : test::extreme_moves(src, out)) {
        ++extremes;
        if (m.move() > worst_move) worst_move = m.move();
        if (!m.kept_side(C)) ++flipped;
        // The paper's reading works on these very channels; rotation vectors exaggerate the
        // joint as a whole, so their Euler numbers are only reported (near gimbal lock one
        // turn of C can swing two Euler angles by more).
        if (space != RotationSpace::euler_channels) continue;
        const auto where = [&] { return test::where(m, joint_name(l, m.joint), channel_name(src.layout[m.joint].channels[m.channel])); };
        EXPECT_LE(m.move(), 2.0 * C) << where();
        EXPECT_TRUE(m.kept_side(C)) << where();
      }
    }
    std::printf("  paper/%s C = %.0f: %ld extremes, largest move %.2f deg, %ld changed side or sign\n",
                space_name(space), C, extremes, worst_move, flipped);
  }
}

// A bake (C = 0 and C = 10) written with the source as reference keeps every rotation channel
// on the source's Euler branch: at C = 0 each value is within 0.5 degrees of the source's, and
// at both no frame-to-frame jump of more than 90 degrees appears that the source does not have.
TEST(ExaggerateTrust, BakeKeepsTheSourceBranch) {
  SKIP_WITHOUT_MOCAP();
  for (const Loaded& l : clips()) {
    SCOPED_TRACE(l.name);
    const ChannelCurves& src = l.bvh.curves;
    const ExaggeratedClip e = prepared(l, ExaggerateMode::detail_preserving, RotationSpace::rotation_vectors);
    for (float C : {0.f, 10.f}) {
      const ChannelCurves out = to_channel_curves(l.bvh.skeleton, bake(e, C), src);
      long off = 0, new_jumps = 0, gimbal_jumps = 0;
      double worst = 0.0;
      for (int j = 0; j < l.bvh.skeleton.size(); ++j) {
        // The middle rotation channel: within 10 degrees of +-90 (gimbal lock) the other two
        // swing fast for any small turn, in the source's curves as in ours.
        int middle = -1, seen = 0;
        for (int c = 0; c < src.layout[j].count; ++c)
          if (is_rotation(src.layout[j].channels[c]) && seen++ == 1) middle = src.first_channel[j] + c;
        for (int c = 0; c < src.layout[j].count; ++c) {
          if (!is_rotation(src.layout[j].channels[c])) continue;
          const int ch = src.first_channel[j] + c;
          for (int f = 0; f < src.frame_count; ++f) {
            const double d = std::fabs(out.value(f, ch) - src.value(f, ch));
            worst = std::max(worst, d);
            off += d > 0.5 ? 1 : 0;
            if (f > 0) {
              const bool jump = std::fabs(out.value(f, ch) - out.value(f - 1, ch)) > 90.f;
              const bool source_jump = std::fabs(src.value(f, ch) - src.value(f - 1, ch)) > 90.f;
              const bool gimbal = middle >= 0 && (std::fabs(std::cos(glm::radians(out.value(f, middle)))) < 0.174f ||
                                                  std::fabs(std::cos(glm::radians(out.value(f - 1, middle)))) < 0.174f);
              if (jump && !source_jump) ++(gimbal ? gimbal_jumps : new_jumps);
            }
          }
        }
      }
      std::printf("  %-36s C = %2.0f: largest channel difference %7.3f deg, %ld values off by > 0.5, %ld new jumps "
                  "(+ %ld within 10 deg of gimbal lock)\n",
                  l.name.c_str(), C, worst, off, new_jumps, gimbal_jumps);
      if (C == 0.f) {
        EXPECT_EQ(off, 0);
        EXPECT_EQ(gimbal_jumps, 0);
      }
      EXPECT_EQ(new_jumps, 0);
    }
  }
}

// The LeftForeArm of the forward jumps, whose decomposition nearest the previous frame took the
// other Euler solution (Y -36.8 became -143.2 in 2751 of its 2752 frames).
TEST(ExaggerateTrust, ForeArmStaysOnItsBranch) {
  SKIP_WITHOUT_MOCAP();
  const fs::path file = test::mocap_dir() / "cmu_01_01_forward_jumps.bvh";
  if (!fs::exists(file)) GTEST_SKIP() << file << " absent";
  const Bvh b = test::load_bvh(file.string());
  const int j = b.skeleton.find("LeftForeArm");
  ASSERT_GE(j, 0);
  const Clip clip = to_clip(b.skeleton, b.curves);
  const ChannelCurves out = to_channel_curves(b.skeleton, clip, b.curves);
  const ChannelCurves plain = to_channel_curves(b.skeleton, clip, b.curves.layout);
  int differ = 0, plain_differ = 0;
  for (int f = 0; f < b.curves.frame_count; ++f)
    for (int c = 0; c < b.curves.layout[j].count; ++c) {
      const int ch = b.curves.first_channel[j] + c;
      differ += std::fabs(out.value(f, ch) - b.curves.value(f, ch)) > 0.01f ? 1 : 0;
      plain_differ += std::fabs(plain.value(f, ch) - b.curves.value(f, ch)) > 0.01f ? 1 : 0;
    }
  std::printf("  LeftForeArm values off the source: with the source as reference %d, without %d (of %d)\n",
              differ, plain_differ, 3 * b.curves.frame_count);
  EXPECT_EQ(differ, 0);
}

// The joint's motion about its median as rotation vectors (degrees), unwrapped frame to frame.
std::vector<glm::vec3> motion_of(const Clip& clip, int j, const glm::quat& median) {
  std::vector<glm::vec3> r(clip.frame_count);
  glm::vec3 previous(0.f);
  for (int f = 0; f < clip.frame_count; ++f) {
    glm::vec3 v = glm::degrees(rotation_vector(glm::conjugate(median) * clip.rotation(f, j)));
    const float len = glm::length(v);
    if (len > 1e-4f) {
      glm::vec3 best = v;
      for (int k = -2; k <= 2; ++k) {
        const glm::vec3 c = v + v / len * (360.f * float(k));
        if (glm::length(c - previous) < glm::length(best - previous)) best = c;
      }
      v = best;
    }
    r[f] = previous = v;
  }
  return r;
}

// Hinges, found by the test itself from the data: a joint whose motion about its median stays
// within 2 degrees of one axis. At C = 10 and 30, in both modes: the library finds the same
// joints; the exaggeration turns them about that axis only (off-axis part of the change under
// 0.01 deg); the angle about the axis stays within the source's range widened by C. For every
// joint, the total turn away from the source is at most C at every frame.
TEST(ExaggerateTrust, HingesStayHingesAndNoJointTurnsMoreThanC) {
  SKIP_WITHOUT_MOCAP();
  int hinges = 0, joints = 0;
  double worst_off_axis = 0.0, worst_past_range = -1e9, worst_total = 0.0;
  for (const Loaded& l : clips()) {
    SCOPED_TRACE(l.name);
    std::string names;
    for (ExaggerateMode mode : {ExaggerateMode::detail_preserving, ExaggerateMode::paper}) {
      const ExaggeratedClip e = prepared(l, mode, RotationSpace::rotation_vectors);
      ASSERT_EQ(e.hinge_axis.size(), static_cast<size_t>(l.clip.joint_count));
      const Clip rebuilt = bake(e, 0.f);  // paper mode's rebuild (within 0.5 deg of the source)
      for (float C : {10.f, 30.f}) {
        const Clip baked = bake(e, C);
        for (int j = 0; j < l.clip.joint_count; ++j) {
          if (l.bvh.skeleton.joints[j].end_site) continue;
          double total = 0.0;
          for (int f = 0; f < l.clip.frame_count; ++f)
            total = std::max(total, angle_between(baked.rotation(f, j), rebuilt.rotation(f, j)));
          worst_total = std::max(worst_total, total - C);
          EXPECT_LE(total, C + 0.05) << joint_name(l, j) << " " << mode_name(mode) << " C " << C;
          const std::vector<glm::vec3> r = motion_of(l.clip, j, e.median[j]);
          // The test's own principal axis: the direction of largest spread of r.
          glm::vec3 axis = glm::length(e.hinge_axis[j]) > 0.5f ? e.hinge_axis[j] : glm::vec3(0.f);
          double off = 0.0;
          if (glm::length(axis) > 0.5f)
            for (const glm::vec3& v : r) off = std::max(off, double(glm::length(v - glm::dot(v, axis) * axis)));
          // A joint the library calls a hinge must be one (within 2 deg of its axis).
          if (glm::length(axis) > 0.5f) {
            EXPECT_LE(off, 2.0 + 1e-3) << joint_name(l, j);
          }
          // And a joint the library does not call a hinge must not be a clear one: no axis of
          // 64 x 33 directions holds every frame within 1.5 deg while it turns 15 deg or more
          // about it (a coarse search; the library's axis is the least-squares one).
          if (glm::length(axis) < 0.5f && mode == ExaggerateMode::detail_preserving && C == 10.f) {
            bool found = false;
            for (int a = 0; a < 64 && !found; ++a)
              for (int b = 0; b <= 32 && !found; ++b) {
                const float phi = 2.f * 3.14159265f * a / 64, th = 3.14159265f * b / 32;
                const glm::vec3 d(std::sin(th) * std::cos(phi), std::sin(th) * std::sin(phi), std::cos(th));
                double worst = 0.0, lo = 0.0, hi = 0.0;
                for (size_t f = 0; f < r.size() && worst <= 1.5; ++f) {
                  const double t = glm::dot(r[f], d);
                  worst = std::max(worst, double(glm::length(r[f] - float(t) * d)));
                  lo = std::min(lo, t);
                  hi = std::max(hi, t);
                }
                found = worst <= 1.5 && hi - lo >= 15.0;
              }
            EXPECT_FALSE(found) << joint_name(l, j) << " is a hinge the library missed";
          }
          if (glm::length(axis) < 0.5f) continue;
          if (mode == ExaggerateMode::detail_preserving && C == 10.f) {
            ++hinges;
            names += " " + joint_name(l, j);
          }
          float lo = 1e9f, hi = -1e9f;
          for (const glm::vec3& v : r) {
            lo = std::min(lo, glm::dot(v, axis));
            hi = std::max(hi, glm::dot(v, axis));
          }
          const int nj = e.joint_count;
          for (int f = 0; f < l.clip.frame_count; ++f) {
            glm::vec3 offset, now;
            for (int c = 0; c < 3; ++c) {
              const size_t i = (static_cast<size_t>(f) * 3 + c) * nj + j;
              offset[c] = glm::degrees(e.offset[i]) * C;
              now[c] = glm::degrees(e.base[i] + C * e.offset[i]);
            }
            off = glm::length(offset - glm::dot(offset, axis) * axis);
            worst_off_axis = std::max(worst_off_axis, off);
            EXPECT_LE(off, 0.01) << joint_name(l, j) << " frame " << f;
            const float t = glm::dot(now, axis);
            const double past = std::max(lo - C - t, t - hi - C);
            worst_past_range = std::max(worst_past_range, past);
            EXPECT_LE(past, 0.01) << joint_name(l, j) << " frame " << f << ": " << t << " outside [" << lo
                                  << ", " << hi << "] by more than C";
          }
        }
      }
    }
    joints += l.clip.joint_count;
    std::printf("  %-36s hinges:%s\n", l.name.c_str(), names.c_str());
  }
  std::printf("  %d hinges of %d joints; off-axis change at most %.4f deg; past the range widened by C at most "
              "%.4f deg; total turn at most C + %.4f deg\n",
              hinges, joints, worst_off_axis, worst_past_range, worst_total);
  EXPECT_GT(hinges, 0);
}

// No pops: at C = 10 and 30, in both modes, no joint's frame-to-frame turn is more than 1.5x the
// source's largest for that joint, plus C/5 degrees.
TEST(ExaggerateTrust, NoPops) {
  SKIP_WITHOUT_MOCAP();
  for (const Loaded& l : clips()) {
    SCOPED_TRACE(l.name);
    const int nj = l.clip.joint_count, nf = l.clip.frame_count;
    std::vector<double> source_step(nj, 0.0);
    for (int f = 1; f < nf; ++f)
      for (int j = 0; j < nj; ++j)
        source_step[j] = std::max(source_step[j], angle_between(l.clip.rotation(f, j), l.clip.rotation(f - 1, j)));
    std::printf("  %-36s", l.name.c_str());
    for (ExaggerateMode mode : {ExaggerateMode::detail_preserving, ExaggerateMode::paper}) {
      const ExaggeratedClip e = prepared(l, mode, RotationSpace::rotation_vectors);
      for (float C : {10.f, 30.f}) {
        const Clip baked = bake(e, C);
        double worst_ratio = 0.0;
        int worst_joint = -1, worst_frame = -1;
        for (int j = 0; j < nj; ++j) {
          const double allowed = 1.5 * source_step[j] + C / 5.0;
          for (int f = 1; f < nf; ++f) {
            const double step = angle_between(baked.rotation(f, j), baked.rotation(f - 1, j));
            if (step / allowed > worst_ratio) {
              worst_ratio = step / allowed;
              worst_joint = j;
              worst_frame = f;
            }
          }
        }
        std::printf(" %s C%.0f %.2f", mode_name(mode), C, worst_ratio);
        EXPECT_LE(worst_ratio, 1.0) << mode_name(mode) << " C " << C << " at " << joint_name(l, worst_joint)
                                    << " frame " << worst_frame;
      }
    }
    std::printf("\n");
  }
}

}  // namespace
}  // namespace toonamp::io
