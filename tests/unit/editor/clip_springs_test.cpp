// Spring chains and bone squash on a clip: the shared pipeline plays them as a game steps the
// Character (scene::AmplifiedClip::play_to), the Clip tab ticks joints and moves their sliders
// as undo steps, and the sidecar keeps them (older sidecars load without them).

#include <cmath>
#include <cstdio>
#include <fstream>

#include <glm/gtc/quaternion.hpp>

#include <gtest/gtest.h>

#include "../plugin/support/counting_allocator.h"
#include "editor_test_util.h"
#include "toonamp/scene/clip.h"

namespace toonamp::editor {
namespace {

const std::string kWalk = std::string(TOONAMP_SOURCE_DIR) + "/assets/clips/walk.bvh";
const std::string kJump = std::string(TOONAMP_SOURCE_DIR) + "/assets/clips/jump.bvh";

float angle_between(const glm::quat& a, const glm::quat& b) {
  const glm::quat d = glm::inverse(glm::normalize(a)) * glm::normalize(b);
  return 2.f * std::atan2(glm::length(glm::vec3(d.x, d.y, d.z)), std::fabs(d.w));
}

void settle(test::NullImGui& gui, Editor& e) {
  for (int i = 0; i < 3; ++i) gui.frame(e);
}

TEST(ClipSprings, PlayingWithoutSpringsIsPosingBitForBit) {
  const scene::ClipSource source = scene::load_clip(kWalk);
  scene::ClipSettings st;
  st.exaggerate = 25.f;
  st.foot_lock = true;
  scene::AmplifiedClip clip(source, st);
  EXPECT_FALSE(clip.has_springs());
  Pose a = rest_pose(source.skeleton), b = a;
  for (double t : {0.0, 0.4, 1.7, 0.2, clip.duration()}) {
    clip.pose_at(t, a);
    clip.play_to(t, 1.0 / 25.0, b);
    for (int j = 0; j < a.size(); ++j) {
      EXPECT_EQ(a.rotations[j], b.rotations[j]) << t;
      EXPECT_EQ(a.translations[j], b.translations[j]) << t;
    }
  }
}

// Springs on the arms and neck: only those chains' joints turn (the rest of the pose is the
// amplified clip's), they swing visibly, a frame played alone after rewind is that frame of the
// sequence, and playing allocates nothing.
TEST(ClipSprings, PlayToSwingsTheChainsOnlyAndIsTheSameFramePlayedAlone) {
  const scene::ClipSource source = scene::load_clip(kWalk);
  const Skeleton& s = source.skeleton;
  scene::ClipSettings st;
  st.exaggerate = 20.f;
  st.springs = {"LeftArm", "RightArm", "Neck:Head"};
  st.spring_stiffness = 1.5f;
  scene::AmplifiedClip clip(source, st);
  ASSERT_TRUE(clip.has_springs());
  const double frame = 1.0 / 25.0;
  const int frames = static_cast<int>(std::lround(clip.duration() / frame));
  std::vector<Pose> played(static_cast<size_t>(frames), rest_pose(s));
  Pose posed = rest_pose(s);
  const int turned[] = {s.find("LeftArm"), s.find("LeftForeArm"), s.find("LeftHand"), s.find("RightArm"),
                        s.find("RightForeArm"), s.find("RightHand"), s.find("Neck")};
  float swing = 0.f, elsewhere = 0.f;
  clip.rewind();
  for (int i = 0; i < frames; ++i) {
    clip.play_to(i * frame, frame, played[static_cast<size_t>(i)]);
    clip.pose_at(i * frame, posed);
    for (int j = 0; j < s.size(); ++j) {
      const float d = angle_between(played[static_cast<size_t>(i)].rotations[j], posed.rotations[j]);
      if (std::find(std::begin(turned), std::end(turned), j) != std::end(turned)) swing = std::max(swing, d);
      else elsewhere = std::max(elsewhere, d);
    }
  }
  // The loop joins: played on through the seam, its first frame comes back as it was.
  Pose again = rest_pose(s);
  clip.play_to(0.0, frame, again);
  float seam = 0.f;
  for (int j = 0; j < s.size(); ++j) seam = std::max(seam, angle_between(again.rotations[j], played[0].rotations[j]));
  std::printf("  springs swing up to %.3f rad; the loop's first frame comes back within %.3g rad\n", swing, seam);
  EXPECT_LT(seam, 0.01f);
  EXPECT_GT(swing, 0.05f) << "the springs do not swing";
  // Outside the chains only the Character's clock (a sum of float frames) can differ.
  EXPECT_LT(elsewhere, 1e-4f) << "a joint outside the chains moved";
  for (int i : {0, 7, frames / 2, frames - 1}) {
    clip.rewind();
    Pose alone = rest_pose(s);
    clip.play_to(i * frame, frame, alone);
    for (int j = 0; j < s.size(); ++j) EXPECT_EQ(alone.rotations[j], played[static_cast<size_t>(i)].rotations[j]) << i;
  }
  // Playing on, through the loop seam, allocates nothing.
  Pose p = rest_pose(s);
  clip.play_to(0.0, frame, p);
  toonamp::test::AllocationWindow window;
  for (int i = 1; i < 3 * frames; ++i) clip.play_to(std::fmod(i * frame, clip.duration()), frame, p);
  EXPECT_EQ(window.allocations(), 0u);
}

TEST(ClipSprings, BadJointsAreRefusedNamingTheJoint) {
  const scene::ClipSource source = scene::load_clip(kWalk);
  scene::ClipSettings st;
  st.springs = {"Nekc"};
  EXPECT_NE(scene::check_clip_joints(source.skeleton, st).find("no joint named 'Nekc' (close names: Neck"), std::string::npos)
      << scene::check_clip_joints(source.skeleton, st);
  try {
    scene::AmplifiedClip clip(source, st);
    ADD_FAILURE() << "an unknown joint was taken";
  } catch (const scene::ClipError& e) {
    EXPECT_NE(std::string(e.what()).find("Nekc"), std::string::npos) << e.what();
  }
  scene::AmplifiedClip clip(source);
  st.springs = {"LeftArm", "LeftHand"};  // LeftHand is in LeftArm's chain
  std::string error;
  EXPECT_FALSE(clip.set(st, &error));
  EXPECT_NE(error.find("overlaps another chain at 'LeftHand'"), std::string::npos) << error;
  EXPECT_TRUE(clip.settings().springs.empty());
  st.springs.clear();
  st.bone_squash = {"Head_End"};  // an End Site has no bone
  EXPECT_FALSE(clip.set(st, &error));
  EXPECT_NE(error.find("'Head_End' has no bone"), std::string::npos) << error;
}

// The Clip tab: a tick on a joint's box is one undo step that starts a chain there; a second
// tick inside that chain is refused and says why; the stiffness slider moves live and commits
// once; undo takes each back. (The tab's layout settles a frame after a change: each control is
// looked up after that.)
TEST(ClipSprings, TheClipTabTicksJointsAndMovesTheirSliders) {
  test::NullImGui gui;
  Editor e;
  std::string error;
  ASSERT_TRUE(e.open_clip(kWalk, error)) << error;
  settle(gui, e);
  const std::size_t steps = e.undo_steps();
  const auto neck = e.control_rect("Neck##spring");
  ASSERT_TRUE(neck) << "no tick box for Neck";
  gui.click(e, neck->min + glm::vec2(6.f, 6.f));
  EXPECT_EQ(e.clip().settings.springs, std::vector<std::string>{"Neck"});
  EXPECT_EQ(e.undo_steps(), steps + 1);
  auto v = e.clip_view();
  ASSERT_TRUE(v);
  EXPECT_TRUE(v->clip->has_springs());

  settle(gui, e);
  const auto arm = e.control_rect("LeftArm##spring");
  ASSERT_TRUE(arm);
  gui.click(e, arm->min + glm::vec2(6.f, 6.f));
  settle(gui, e);
  const auto fore = e.control_rect("LeftForeArm##spring");
  ASSERT_TRUE(fore);
  gui.click(e, fore->min + glm::vec2(6.f, 6.f));
  EXPECT_EQ(e.clip().settings.springs, (std::vector<std::string>{"Neck", "LeftArm"}));
  EXPECT_NE(e.status_message().find("overlaps another chain"), std::string::npos) << e.status_message();
  EXPECT_EQ(e.undo_steps(), steps + 2);

  settle(gui, e);
  const auto squash = e.control_rect("Spine##squash");
  ASSERT_TRUE(squash);
  gui.click(e, squash->min + glm::vec2(6.f, 6.f));
  EXPECT_EQ(e.clip().settings.bone_squash, std::vector<std::string>{"Spine"});
  EXPECT_EQ(e.undo_steps(), steps + 3);

  settle(gui, e);
  const auto slider = e.control_rect("spring stiffness##clip");
  ASSERT_TRUE(slider);
  const float before = e.clip().settings.spring_stiffness;
  gui.drag(e, {slider->min + glm::vec2(8.f, 6.f), slider->min + glm::vec2(40.f, 6.f), slider->max - glm::vec2(4.f, 6.f)});
  EXPECT_GT(e.clip().settings.spring_stiffness, before);
  EXPECT_EQ(e.undo_steps(), steps + 4);

  ASSERT_TRUE(e.undo());
  EXPECT_EQ(e.clip().settings.spring_stiffness, before);
  ASSERT_TRUE(e.undo());
  EXPECT_TRUE(e.clip().settings.bone_squash.empty());
  ASSERT_TRUE(e.undo());
  ASSERT_TRUE(e.undo());
  EXPECT_TRUE(e.clip().settings.springs.empty());
  v = e.clip_view();
  ASSERT_TRUE(v);
  EXPECT_FALSE(v->clip->has_springs());
}

TEST(ClipSprings, TheSidecarKeepsThemAndOlderSidecarsLoadWithout) {
  test::TempDir dir("clip-springs");
  const std::string scene_path = dir.file("walk.json");
  ClipDocument saved;
  std::string error;
  {
    Editor e;
    ASSERT_TRUE(e.open_clip(kWalk, error)) << error;
    scene::ClipSettings st = e.clip().settings;
    st.springs = {"LeftArm", "Neck:Head"};
    st.spring_stiffness = 4.25f;
    st.spring_damping = 0.8f;
    st.bone_squash = {"Spine", "Chest"};
    st.squash_strength = 0.125f;
    ASSERT_TRUE(e.set_clip_settings(st));
    ASSERT_TRUE(e.save(scene_path, error)) << error;
    saved = e.clip();
  }
  {
    Editor e;
    ASSERT_TRUE(e.open(scene_path, error)) << error;
    EXPECT_EQ(e.clip(), saved);
    ASSERT_TRUE(e.clip_view());
    EXPECT_EQ(e.clip_view()->clip->settings(), saved.settings);
  }
  // A sidecar written before springs existed: none, and the defaults for their numbers.
  std::ofstream(scene_path + ".clip.json") << "{\n  \"toonamp_clip\": 1,\n  \"path\": \"" << kWalk
                                           << "\",\n  \"exaggerate\": 12\n}\n";
  {
    Editor e;
    ASSERT_TRUE(e.open(scene_path, error)) << error;
    EXPECT_EQ(e.clip().settings.exaggerate, 12.f);
    EXPECT_TRUE(e.clip().settings.springs.empty());
    EXPECT_TRUE(e.clip().settings.bone_squash.empty());
    EXPECT_EQ(e.clip().settings.spring_stiffness, scene::ClipSettings{}.spring_stiffness);
  }
  // A bad entry is named by line and column.
  std::ofstream(scene_path + ".clip.json") << "{\n  \"toonamp_clip\": 1,\n  \"path\": \"" << kWalk
                                           << "\",\n  \"springs\": [\"Neck\", 7]\n}\n";
  {
    Editor e;
    ASSERT_TRUE(e.open(scene_path, error)) << error;
    EXPECT_TRUE(e.clip().path.empty());
    EXPECT_NE(e.status_message().find("walk.json.clip.json:4:"), std::string::npos) << e.status_message();
  }
}

// Opening another clip keeps the handles' numbers but not the joints (another skeleton's).
TEST(ClipSprings, AnotherClipDropsTheJoints) {
  Editor e;
  std::string error;
  ASSERT_TRUE(e.open_clip(kWalk, error)) << error;
  scene::ClipSettings st = e.clip().settings;
  st.springs = {"Neck"};
  st.bone_squash = {"Spine"};
  st.spring_stiffness = 6.f;
  ASSERT_TRUE(e.set_clip_settings(st));
  ASSERT_TRUE(e.open_clip(kJump, error)) << error;
  EXPECT_TRUE(e.clip().settings.springs.empty());
  EXPECT_TRUE(e.clip().settings.bone_squash.empty());
  EXPECT_EQ(e.clip().settings.spring_stiffness, 6.f);
}

}  // namespace
}  // namespace toonamp::editor
