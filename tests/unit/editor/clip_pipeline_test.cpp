// The clip pipeline the CLI and the editor share (scene/clip.h): the same poses as the plugin's
// own calls, live settings equal to a fresh preparation, and no allocation per frame (posing,
// the editor's clock, a handle moving).

#include <algorithm>
#include <fstream>

#include <gtest/gtest.h>

#include "../plugin/support/counting_allocator.cpp"  // counting operator new, in this binary too
#include "../plugin/support/counting_allocator.h"
#include "editor_test_util.h"
#include "toonamp/scene/clip.h"
#include "toonamp/skeleton/exaggerate.h"
#include "toonamp/skeleton/foot_lock.h"

namespace toonamp::scene {
namespace {

const std::string kWalk = std::string(TOONAMP_SOURCE_DIR) + "/assets/clips/walk.bvh";
const std::string kJump = std::string(TOONAMP_SOURCE_DIR) + "/assets/clips/jump.bvh";

void expect_same(const Pose& a, const Pose& b, const char* what) {
  for (int j = 0; j < a.size(); ++j) {
    EXPECT_EQ(a.rotations[j], b.rotations[j]) << what << " joint " << j;
    EXPECT_EQ(a.translations[j], b.translations[j]) << what << " joint " << j;
  }
}

TEST(ClipPipeline, ExaggerationIsThePluginsOwnSampling) {
  const ClipSource source = load_clip(kWalk);
  ClipSettings st;
  st.exaggerate = 25.f;
  AmplifiedClip clip(source, st);
  ExaggerateSettings es;
  es.mode = ExaggerateMode::detail_preserving;
  const ExaggeratedClip plugin = prepare_exaggeration(source.skeleton, source.clip, &*source.curves, es);
  Pose a = rest_pose(source.skeleton), b = a;
  for (double t : {0.0, 0.37, 1.5, source.clip.duration()}) {
    clip.pose_at(t, a);
    sample(plugin, 25.f, t, b);
    expect_same(a, b, "detail-preserving");
  }
  EXPECT_DOUBLE_EQ(clip.duration(), source.clip.duration());
}

TEST(ClipPipeline, LiveSettingsPoseAsAFreshPreparation) {
  const ClipSource source = load_clip(kJump);
  AmplifiedClip live(source);
  ClipSettings st;
  st.exaggerate = 40.f;
  st.mode = ExaggerateMode::paper;
  st.foot_lock = true;
  st.time_shift = 0.3f;
  st.cartoon_filter = 0.6f;
  st.jump = true;
  live.set(st);
  AmplifiedClip fresh(source, st);
  EXPECT_DOUBLE_EQ(live.duration(), fresh.duration());
  Pose a = rest_pose(source.skeleton), b = a;
  for (double t = 0.0; t <= live.duration(); t += 0.21) {
    live.pose_at(t, a);
    fresh.pose_at(t, b);
    expect_same(a, b, "live vs fresh");
  }
  // Back to the defaults: the original pipeline again (time shift off, no filter).
  live.set({});
  AmplifiedClip plain(source);
  live.pose_at(0.8, a);
  plain.pose_at(0.8, b);
  expect_same(a, b, "reset");
}

TEST(ClipPipeline, JumpLiftsTheApexWithC) {
  const ClipSource source = load_clip(kJump);
  ClipSettings st;
  st.exaggerate = 45.f;
  AmplifiedClip clip(source, st);
  ASSERT_TRUE(clip.can_jump());
  const int root = moving_root(source.skeleton, source.clip);
  ASSERT_GE(root, 0);
  auto apex = [&](bool jump) {
    ClipSettings now = st;
    now.jump = jump;
    clip.set(now);
    Pose pose = rest_pose(source.skeleton);
    float top = -1e30f;
    for (int f = 0; f < source.clip.frame_count; ++f) {
      clip.pose_at(f * source.clip.frame_time, pose);
      top = std::max(top, pose.translations[root].y);
    }
    return top;
  };
  float original_top = -1e30f;
  std::vector<float> heights;
  for (int f = 0; f < source.clip.frame_count; ++f) {
    heights.push_back(source.clip.translation(f, root).y);
    original_top = std::max(original_top, heights.back());
  }
  std::nth_element(heights.begin(), heights.begin() + heights.size() / 2, heights.end());
  const float median = heights[heights.size() / 2];
  const float without = apex(false), with = apex(true);
  EXPECT_NEAR(without, original_top, 1e-3f);  // C alone leaves the root's height
  // C = 45 lifts the highest apex by half the root's median height.
  EXPECT_NEAR(with - original_top, 0.5f * median, 0.05f * median) << "median " << median;
}

TEST(ClipPipeline, FeetTogetherNarrowsThePlantedFeetLive) {
  const ClipSource source = load_clip(kWalk);
  ClipSettings st;
  st.foot_lock = true;
  AmplifiedClip clip(source, st);
  ASSERT_TRUE(clip.has_legs());
  const FootLock measure = prepare_foot_lock(source.skeleton, source.clip, find_legs(source.skeleton));
  auto separation = [&](float amount) {
    ClipSettings now = st;
    now.feet_together = amount;
    clip.set(now);  // live: no new preparation
    return feet_lateral_separation(source.skeleton, clip.bake(), measure);
  };
  const double apart = separation(0.f), half = separation(0.5f);
  ASSERT_GT(apart, 0.0);
  EXPECT_NEAR(half / apart, 0.5, 0.05) << apart << " -> " << half;
}

TEST(ClipPipeline, BadClipsSayWhatAndWhere) {
  editor::test::TempDir dir("clip-pipeline");
  const std::string one_frame = dir.file("one.bvh");
  std::ofstream(one_frame) << "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 3 Xposition Yposition Zposition\n}\n"
                              "MOTION\nFrames: 1\nFrame Time: 0.033\n0 0 0\n";
  try {
    (void)load_clip(one_frame);
    ADD_FAILURE() << "a one-frame clip loaded";
  } catch (const ClipError& e) {
    EXPECT_NE(std::string(e.what()).find("one.bvh: the clip has fewer than 2 frames"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)load_clip(dir.file("a.txt")), ClipError);
  EXPECT_THROW((void)load_clip(kWalk, "Run"), ClipError);  // a BVH has one clip
  EXPECT_FALSE(is_clip_path("walk.json"));
  EXPECT_TRUE(is_clip_path("Walk.BVH"));
  EXPECT_TRUE(is_clip_path("fox.glb"));
}

TEST(ClipPipeline, PosingAndTheEditorsFrameAllocateNothing) {
  const ClipSource source = load_clip(kWalk);
  ClipSettings st;
  st.foot_lock = true;
  st.time_shift = 0.25f;
  st.cartoon_filter = 0.5f;
  AmplifiedClip clip(source, st);
  Pose pose = rest_pose(source.skeleton);
  clip.pose_at(0.1, pose);
  clip.original_at(0.1, pose);
  {
    test::AllocationWindow window;
    for (int i = 0; i < 200; ++i) {
      // C, A, mode and foot lock change live; the time shift's amount stays (a new one rebuilds
      // its table, which allocates).
      ClipSettings now = st;
      now.exaggerate = float(i % 60);
      now.cartoon_filter = 0.01f * float(i % 50);
      now.mode = i % 2 ? ExaggerateMode::paper : ExaggerateMode::detail_preserving;
      now.foot_lock = i % 3 != 0;
      clip.set(now);
      clip.pose_at(0.013 * i, pose);
      clip.original_at(0.013 * i, pose);
    }
    EXPECT_EQ(window.allocations(), 0u);
  }

  // The editor: its clock, the clip view and a handle moving (after the first move).
  editor::Editor e;
  std::string error;
  ASSERT_TRUE(e.open_clip(kWalk, error)) << error;
  e.handle_drag(editor::ClipHandle::amplitude, {0.f, -1.f});
  e.update(0.02);
  {
    test::AllocationWindow window;
    for (int i = 0; i < 100; ++i) {
      e.update(0.02);
      auto v = e.clip_view();
      ASSERT_TRUE(v);
      v->clip->pose_at(v->time, pose);
      e.handle_drag(editor::ClipHandle::amplitude, {0.f, i % 2 ? -1.f : 1.f});
    }
    EXPECT_EQ(window.allocations(), 0u);
  }
  e.end_clip_edit();
}

}  // namespace
}  // namespace toonamp::scene
