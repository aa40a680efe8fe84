// The zigzag sample (a comet on 150° turns, every amplifier on) reads as well as the smooth
// samples: its line of action stays within a quarter of its size of the path, and the kink figure
// of its outline (the largest turning angle between successive deformed stroke segments, less the
// turning there at rest) is no higher than the smooth samples' (each with its own settings). Every
// scene in assets/scenes is measured, a new one too.
//
// Before arcs rounded the corners and the time warp followed the path, the zigzag's line of action
// strayed 0.80 sizes and its kink figure was 130°.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

#include "io_status.h"
#include "outline_measures.h"
#include "toonamp/io/scene.h"

namespace toonamp::io {
namespace {

struct Reading {
  float kink = 0.f;   // degrees, the worst object's
  float stray = 0.f;  // object sizes, over the objects arcs lays along a path
};

// Three loops after one, at 60 Hz.
Reading read(const std::filesystem::path& file) {
  const Scene scene = toonamp::test::load_scene_file(file.string());
  World w;
  std::vector<ObjectId> ids;
  build_world(scene, w, ids);
  std::vector<test::KinkFigure> kinks;
  for (const ObjectId id : ids) kinks.emplace_back(w, id);
  const int frames = int(std::lround(4.f * loop_seconds(scene) * 60.f));
  Reading r;
  for (int f = 0; f < frames; ++f) {
    w.step(1.f / 60.f);
    if (f < frames / 4) continue;
    for (std::size_t i = 0; i < ids.size(); ++i) {
      kinks[i].record(w);
      if (w.amplifiers(ids[i])->arcs.enabled && !w.path(ids[i]).empty())
        r.stray = std::max(r.stray, test::line_of_action_stray(w, ids[i]));
    }
  }
  for (const test::KinkFigure& k : kinks) r.kink = std::max(r.kink, k.degrees());
  return r;
}

TEST(SampleTurns, TheZigzagReadsAsWellAsTheSmoothSamples) {
  const std::filesystem::path dir = std::filesystem::path(TOONAMP_SOURCE_DIR) / "assets" / "scenes";
  const Scene zigzag = toonamp::test::load_scene_file((dir / "zigzag.json").string());
  ASSERT_EQ(zigzag.objects.size(), 2u);
  const AmplifierSettings& a = zigzag.objects[0].desc.amplifiers;
  EXPECT_TRUE(a.slow_in_out.enabled && a.squash_stretch.enabled && a.follow_through.enabled && a.arcs.enabled &&
              a.anticipation.enabled && a.staging.enabled && a.time_warp.enabled)
      << "every amplifier on the comet";
  EXPECT_TRUE(zigzag.objects[1].desc.amplifiers.secondary_motion.enabled && zigzag.objects[1].parent == "comet");

  std::map<std::string, Reading> smooth;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().extension() == ".json" && entry.path().stem() != "zigzag")
      smooth[entry.path().stem().string()] = read(entry.path());
  const Reading z = read(dir / "zigzag.json");
  float worst_smooth = 0.f;
  for (const auto& [name, r] : smooth) {
    std::printf("%-14s kink %5.1f°  stray %.3f\n", name.c_str(), r.kink, r.stray);
    worst_smooth = std::max(worst_smooth, r.kink);
    EXPECT_LT(r.stray, 0.05f) << name;
  }
  std::printf("%-14s kink %5.1f°  stray %.3f\n", "zigzag", z.kink, z.stray);
  EXPECT_LT(z.stray, 0.25f) << "the line of action within a quarter of the comet's size of its path";
  EXPECT_LE(z.kink, worst_smooth) << "no crumpled outline";
  EXPECT_LT(z.kink, 30.f);
  EXPECT_GE(smooth.size(), 8u);
}

}  // namespace
}  // namespace toonamp::io
