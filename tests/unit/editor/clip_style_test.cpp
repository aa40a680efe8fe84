// The stylised walk on a clip in the editor: the style's two walks (or a table) as one undo step,
// the amount live and one undo step on release, the sidecar keeping them, and what cannot load
// refused with the reason in the status bar.

#include <cmath>
#include <fstream>

#include <glm/gtc/quaternion.hpp>

#include <gtest/gtest.h>

#include "editor_test_util.h"
#include "toonamp/io/bvh.h"
#include "toonamp/scene/clip.h"

namespace toonamp::editor {
namespace {

const std::string kWalk = std::string(TOONAMP_SOURCE_DIR) + "/assets/clips/walk.bvh";

float angle_between(const glm::quat& a, const glm::quat& b) {
  const glm::quat d = glm::inverse(glm::normalize(a)) * glm::normalize(b);
  return 2.f * std::atan2(glm::length(glm::vec3(d.x, d.y, d.z)), std::fabs(d.w));
}

// The walk with its spine's twist (its third channel, Yrotation) swinging twice as far about 0 and
// turned 4 degrees further: its peaks move 6.4 degrees, its troughs 1.6.
std::string write_stylised_walk(const test::TempDir& dir) {
  io::Bvh walk;
  EXPECT_TRUE(io::read_bvh(kWalk, walk).ok());
  const int spine = walk.skeleton.find("Spine");
  EXPECT_GE(spine, 0);
  const int ch = walk.curves.first_channel[spine] + 2;
  EXPECT_EQ(walk.curves.layout[spine].channels[2], Channel::y_rotation);
  for (int f = 0; f < walk.curves.frame_count; ++f) {
    float& v = walk.curves.value(f, ch);
    v = 2.f * v + 4.f;
  }
  const std::string path = dir.file("swagger.bvh");
  EXPECT_TRUE(io::write_bvh(path, walk.skeleton, walk.curves).ok());
  return path;
}

float spine_turn(Editor& e, double t) {
  auto v = e.clip_view();
  const int spine = v->source->skeleton.find("Spine");
  Pose a = rest_pose(v->source->skeleton), b = a;
  v->clip->pose_at(t, a);
  v->clip->original_at(t, b);
  return angle_between(a.rotations[spine], b.rotations[spine]);
}

TEST(ClipStyle, TheStyleIsAnUndoStepAndItsAmountIsLive) {
  test::TempDir dir("clip-style");
  const std::string swagger = write_stylised_walk(dir);
  Editor e;
  std::string error;
  ASSERT_TRUE(e.open_clip(kWalk, error)) << error;
  scene::ClipSettings st = e.clip().settings;
  st.exaggerate = 0.f;
  ASSERT_TRUE(e.set_clip_settings(st));
  const float plain = spine_turn(e, 0.5);
  EXPECT_LT(plain, 1e-4f);
  const std::size_t steps = e.undo_steps();
  st.style_reference = swagger;
  st.style_neutral = kWalk;
  ASSERT_TRUE(e.set_clip_settings(st)) << e.status_message();
  EXPECT_EQ(e.undo_steps(), steps + 1);
  float styled = 0.f;
  for (double t = 0.0; t < 1.0; t += 0.05) styled = std::max(styled, spine_turn(e, t));
  EXPECT_GT(styled, glm::radians(5.f)) << "the learned swing turns the spine";
  // The amount moves live (no undo step while it moves), one step on release.
  scene::ClipSettings half = e.clip().settings;
  half.style_amount = 0.5f;
  e.edit_clip_settings(half);
  half.style_amount = 0.25f;
  e.edit_clip_settings(half);
  float quarter = 0.f;
  for (double t = 0.0; t < 1.0; t += 0.05) quarter = std::max(quarter, spine_turn(e, t));
  EXPECT_NEAR(quarter, 0.25f * styled, 0.1f * styled);
  e.end_clip_edit();
  EXPECT_EQ(e.undo_steps(), steps + 2);
  ASSERT_TRUE(e.undo());
  EXPECT_EQ(e.clip().settings.style_amount, 1.f);
  ASSERT_TRUE(e.undo());
  EXPECT_FALSE(e.clip().settings.has_style());
  EXPECT_LT(spine_turn(e, 0.5), 1e-4f);
}

TEST(ClipStyle, WhatCannotLoadIsRefusedWithTheReason) {
  test::TempDir dir("clip-style-bad");
  Editor e;
  std::string error;
  ASSERT_TRUE(e.open_clip(kWalk, error)) << error;
  scene::ClipSettings st = e.clip().settings;
  st.style_reference = kWalk;  // no neutral walk
  EXPECT_FALSE(e.set_clip_settings(st));
  EXPECT_NE(e.status_message().find("needs the neutral walk"), std::string::npos) << e.status_message();
  st.style_reference.clear();
  st.style_table = dir.file("table.json");
  std::ofstream(st.style_table) << "{\"toonamp_style\": 1, \"joints\": {\"Tail\": {\"Xrotation\": "
                                   "{\"maximum\": 1, \"minimum\": 0}}}}";
  EXPECT_FALSE(e.set_clip_settings(st));
  EXPECT_NE(e.status_message().find("'Tail'"), std::string::npos) << e.status_message();
  EXPECT_FALSE(e.clip().settings.has_style()) << "the clip keeps its settings";
}

TEST(ClipStyle, TheSidecarKeepsTheStyle) {
  test::TempDir dir("clip-style-sidecar");
  const std::string swagger = write_stylised_walk(dir);
  const std::string scene_path = dir.file("walk.json");
  ClipDocument saved;
  std::string error;
  {
    Editor e;
    ASSERT_TRUE(e.open_clip(kWalk, error)) << error;
    scene::ClipSettings st = e.clip().settings;
    st.style_reference = swagger;
    st.style_neutral = kWalk;
    st.style_amount = 0.75f;
    ASSERT_TRUE(e.set_clip_settings(st)) << e.status_message();
    ASSERT_TRUE(e.save(scene_path, error)) << error;
    saved = e.clip();
  }
  Editor e;
  ASSERT_TRUE(e.open(scene_path, error)) << error;
  EXPECT_EQ(e.clip(), saved);
  ASSERT_TRUE(e.clip_view());
  EXPECT_EQ(e.clip_view()->clip->settings(), saved.settings);
}

}  // namespace
}  // namespace toonamp::editor
