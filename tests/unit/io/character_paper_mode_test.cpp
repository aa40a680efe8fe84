// The Character in paper mode, as `toonamp bake --mode paper` and the C API meet it, on every
// shared motion-capture clip: it reads the file's own Euler channels (eq. 1 as the paper did in
// Maya), so C = 0 gives the source back and C = 10 keeps every extreme of every channel on its
// side. Each test prints its numbers. (In the io test binary: it reads files.)

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "toonamp/character.h"
#include "toonamp/io/bvh.h"
#include "toonamp/skeleton/extrema.h"

#include "extreme_moves.h"
#include "io_status.h"
#include "shared_data.h"

namespace toonamp::io {
namespace {

namespace fs = std::filesystem;

double angle_between(const glm::quat& a, const glm::quat& b) {
  const double d = std::min(1.0, std::fabs(double(glm::dot(glm::normalize(a), glm::normalize(b)))));
  return glm::degrees(2.0 * std::acos(d));
}

// One shared clip played by a paper-mode Character built with the file's channel curves.
struct Played {
  std::string name;
  std::shared_ptr<const Skeleton> skeleton;
  std::shared_ptr<const Clip> clip;
  std::shared_ptr<const ChannelCurves> curves;
  Character character;
};

std::vector<Played> played() {
  std::vector<Played> out;
  for (const fs::path& file : test::mocap_files()) {
    Bvh bvh = test::load_bvh(file.string());
    Played p;
    p.name = file.filename().string();
    p.clip = std::make_shared<const Clip>(to_clip(bvh.skeleton, bvh.curves));
    p.skeleton = std::make_shared<const Skeleton>(std::move(bvh.skeleton));
    p.curves = std::make_shared<const ChannelCurves>(std::move(bvh.curves));
    CharacterSettings settings;
    settings.mode = ExaggerateMode::paper;
    settings.exaggerate = 0.f;
    const Status st = Character::create(p.skeleton, p.clip, p.curves, settings, p.character);
    EXPECT_TRUE(st.ok()) << p.name << ": " << st.message();
    if (st.ok()) out.push_back(std::move(p));
  }
  return out;
}

// The Character's amplified pose at every frame of its clip, at C, as a clip.
Clip baked_at(Played& p, float C) {
  CharacterSettings settings = p.character.settings();
  settings.exaggerate = C;
  EXPECT_TRUE(p.character.set_settings(settings).ok());
  Clip out = *p.clip;
  Pose pose = rest_pose(*p.skeleton);
  for (int f = 0; f < out.frame_count; ++f) {
    p.character.amplified_pose_at(f * out.frame_time, pose);
    for (int j = 0; j < out.joint_count; ++j) {
      out.rotation(f, j) = pose.rotations[j];
      out.translation(f, j) = pose.translations[j];
    }
  }
  return out;
}

// At C = 0 every joint of every frame is within 1 degree of the source (the rotation between
// them); at C = 10, read back in the file's channels, no extreme of any rotation channel moves
// by more than 2C or changes side of its median (or its sign, where it is more than C from
// zero), and no joint turns by more than C from its C = 0 pose.
TEST(CharacterPaperMode, FaithfulOnEverySharedClip) {
  SKIP_WITHOUT_MOCAP();
  const float C = 10.f;
  long extremes = 0;
  double worst_zero = 0.0, worst_move = 0.0, worst_turn = 0.0;
  for (Played& p : played()) {
    SCOPED_TRACE(p.name);
    const Clip zero = baked_at(p, 0.f);
    double clip_zero = 0.0;
    for (int f = 0; f < zero.frame_count; ++f)
      for (int j = 0; j < zero.joint_count; ++j) {
        const double d = angle_between(zero.rotation(f, j), p.clip->rotation(f, j));
        clip_zero = std::max(clip_zero, d);
        if (d > 1.0) ADD_FAILURE() << p.skeleton->joints[j].name << " frame " << f << ": " << d << " deg at C = 0";
      }
    worst_zero = std::max(worst_zero, clip_zero);
    const Clip amplified = baked_at(p, C);
    for (int f = 0; f < zero.frame_count; ++f)
      for (int j = 0; j < zero.joint_count; ++j) {
        const double turn = angle_between(amplified.rotation(f, j), zero.rotation(f, j));
        worst_turn = std::max(worst_turn, turn);
        if (turn > C + 0.05) ADD_FAILURE() << p.skeleton->joints[j].name << " frame " << f << " turns " << turn;
      }
    const ChannelCurves& src = *p.curves;
    const ChannelCurves out = to_channel_curves(*p.skeleton, amplified, src);
    double clip_move = 0.0;
    for (const test::ExtremeMove& m : test::extreme_moves(src, out)) {
      ++extremes;
      clip_move = std::max(clip_move, m.move());
      const auto where = [&] { return test::where(m, p.skeleton->joints[m.joint].name, channel_name(src.layout[m.joint].channels[m.channel])); };
      EXPECT_LE(m.move(), 2.0 * C) << where();
      EXPECT_TRUE(m.kept_side(C)) << where();
    }
    worst_move = std::max(worst_move, clip_move);
    std::printf("  %-36s C = 0: %.3f deg; C = %.0f: largest extreme move %.2f deg\n", p.name.c_str(), clip_zero, C,
                clip_move);
  }
  std::printf("  %ld extremes; worst at C = 0 %.3f deg, largest move %.2f deg, largest turn %.2f deg\n", extremes,
              worst_zero, worst_move, worst_turn);
}

}  // namespace
}  // namespace toonamp::io
