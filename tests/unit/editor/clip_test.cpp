// Clips in the editor with no window: open, the curve panel's handles, foot lock, mode, bake,
// undo / redo of each, the sidecar saved beside the scene, bad files.

#include <algorithm>
#include <cmath>
#include <fstream>

#include <glm/gtc/quaternion.hpp>

#include <gtest/gtest.h>

#include "../../../engine/editor/src/clip_curve.h"  // the handle mapping (internal)
#include "editor_test_util.h"
#include "toonamp/io/bvh.h"
#include "toonamp/skeleton/clip.h"
#include "io_status.h"

namespace toonamp::editor {
namespace {

const std::string kWalk = std::string(TOONAMP_SOURCE_DIR) + "/assets/clips/walk.bvh";
const std::string kJump = std::string(TOONAMP_SOURCE_DIR) + "/assets/clips/jump.bvh";
const std::string kFox = std::string(TOONAMP_SHARED_DIR) + "/data/gltf/Fox.glb";

// The largest joint rotation difference (radians) between two poses.
float pose_difference(const Pose& a, const Pose& b) {
  float d = 0.f;
  for (int j = 0; j < a.size(); ++j) d = std::max(d, glm::angle(glm::normalize(glm::inverse(a.rotations[j]) * b.rotations[j])));
  return d;
}

// Auto-sized ImGui windows take their size (and so their place) a frame after they appear, and a
// tab brought to the front shows on the next frame.
void settle(test::NullImGui& gui, Editor& e) {
  for (int i = 0; i < 3; ++i) gui.frame(e);
}

Pose amplified_pose(Editor& e, double t) {
  auto v = e.clip_view();
  EXPECT_TRUE(v);
  Pose p = rest_pose(v->source->skeleton);
  v->clip->pose_at(t, p);
  return p;
}

TEST(EditorClip, OpensABvhAsOneUndoStepAndPlaysItInALoop) {
  Editor e;
  std::string error;
  ASSERT_TRUE(e.open_clip(kWalk, error)) << error;
  EXPECT_NE(e.clip().path.find("walk.bvh"), std::string::npos);
  EXPECT_EQ(e.undo_steps(), 1u);
  auto v = e.clip_view();
  ASSERT_TRUE(v);
  EXPECT_GT(v->source->clip.frame_count, 10);
  EXPECT_EQ(v->show, ClipShow::side_by_side);
  // The clock loops over the clip.
  const double duration = v->source->clip.duration();
  for (int i = 0; i < 200; ++i) e.update(0.02);
  EXPECT_GE(e.clip_time(), 0.0);
  EXPECT_LT(e.clip_time(), duration + 1e-9);
  EXPECT_NEAR(e.clip_time(), std::fmod(4.0, duration), 1e-6);
  // Undo closes it, redo brings it back (from the cache: the same prepared clip).
  scene::AmplifiedClip* prepared = v->clip;
  ASSERT_TRUE(e.undo());
  EXPECT_TRUE(e.clip().path.empty());
  EXPECT_FALSE(e.clip_view());
  ASSERT_TRUE(e.redo());
  ASSERT_TRUE(e.clip_view());
  EXPECT_EQ(e.clip_view()->clip, prepared);
  // Showing the scene hides the preview without closing the clip.
  e.set_clip_show(ClipShow::scene);
  EXPECT_EQ(e.clip_view()->show, ClipShow::scene);
  EXPECT_FALSE(e.clip().path.empty());
}

TEST(EditorClip, BadFilesGetFileLineColumnAndChangeNothing) {
  test::TempDir dir("clip-bad");
  const std::string truncated = dir.file("truncated.bvh");
  {
    std::ifstream in(kWalk);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(truncated) << text.substr(0, 2000);
  }
  const std::string bad_channel = dir.file("bad_channel.bvh");
  std::ofstream(bad_channel) << "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 3 Xposition Yposition Wrotation\n}\n";
  const std::string garbage = dir.file("garbage.glb");
  std::ofstream(garbage) << "not a glb at all";
  Editor e;
  std::string error;
  ASSERT_TRUE(e.open_clip(kWalk, error));
  const ClipDocument before = e.clip();
  const std::size_t steps = e.undo_steps();
  auto refused = [&](const std::string& path, const std::string& where) {
    std::string err;
    EXPECT_FALSE(e.open_clip(path, err)) << path;
    EXPECT_NE(err.find(where), std::string::npos) << err;
    EXPECT_EQ(e.status_message(), err);
    EXPECT_EQ(e.clip(), before);
    EXPECT_EQ(e.undo_steps(), steps);
    ASSERT_TRUE(e.clip_view());
  };
  refused(truncated, "truncated.bvh:");
  refused(bad_channel, "bad_channel.bvh:5:");
  refused(garbage, "garbage.glb:1:1: ");
  refused(dir.file("missing.bvh"), "missing.bvh: cannot open");
  refused(dir.file("walk.txt"), "expected a .bvh, .gltf or .glb");
  // The first error's line and column are those of the reader.
  std::string err;
  ASSERT_FALSE(e.open_clip(bad_channel, err));
  EXPECT_NE(err.find("Wrotation"), std::string::npos) << err;
}

// A BVH with more data rows than its Frames line says opens (every row read), and the reader's
// warning, naming the first extra row's line, is in the status line.
TEST(EditorClip, AClipsWarningsAreInTheStatus) {
  test::TempDir dir("clip-warn");
  const std::string extra = dir.file("extra_row.bvh");
  std::ifstream in(kWalk);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_EQ(text.back(), '\n');
  const std::size_t last_row = text.rfind('\n', text.size() - 2) + 1;
  const int rows_line = static_cast<int>(std::count(text.begin(), text.end(), '\n')) + 1;
  std::ofstream(extra) << text << text.substr(last_row);
  Editor e;
  std::string error;
  ASSERT_TRUE(e.open_clip(extra, error)) << error;
  EXPECT_NE(e.status_message().find("opened clip extra_row.bvh; "), std::string::npos) << e.status_message();
  EXPECT_NE(e.status_message().find("extra_row.bvh:" + std::to_string(rows_line) + ": warning"), std::string::npos)
      << e.status_message();
  ASSERT_TRUE(e.clip_view());
  const io::Bvh walk = toonamp::test::load_bvh(kWalk);
  EXPECT_EQ(e.clip_view()->source->clip.frame_count, walk.curves.frame_count + 1);
  // A clean file says nothing more.
  ASSERT_TRUE(e.open_clip(kWalk, error)) << error;
  EXPECT_EQ(e.status_message(), "opened clip walk.bvh");
}

TEST(EditorClip, DraggingTheAmplitudeHandleSetsCLiveAndCommitsOnRelease) {
  test::NullImGui gui;
  Editor e;
  std::string error;
  ASSERT_TRUE(e.open_clip(kWalk, error));
  settle(gui, e);
  const auto rect = e.clip_curve_rect();
  ASSERT_TRUE(rect);
  const auto handle = e.clip_handle_position(ClipHandle::amplitude);
  ASSERT_TRUE(handle);
  const float c0 = e.clip().settings.exaggerate;
  scene::AmplifiedClip* prepared = e.clip_view()->clip;
  const Pose before = amplified_pose(e, 0.5);
  const std::size_t steps = e.undo_steps();
  // Up by 30 px: C grows by 30 px over the rest amplitude (a quarter of the widget) times 45 deg.
  const glm::vec2 to = *handle - glm::vec2(0.f, 30.f);
  gui.drag(e, test::line(*handle, to, 6));
  const float height = rect->max.y - rect->min.y;
  EXPECT_NEAR(e.clip().settings.exaggerate, c0 + 30.f / (0.25f * height) * 45.f, 0.05f);
  EXPECT_EQ(e.undo_steps(), steps + 1);  // one step for the whole drag
  // Live: the same prepared clip poses with the new C (no re-bake).
  ASSERT_EQ(e.clip_view()->clip, prepared);
  EXPECT_EQ(prepared->settings().exaggerate, e.clip().settings.exaggerate);
  EXPECT_GT(pose_difference(before, amplified_pose(e, 0.5)), 1e-3f);
  // The handle follows the value.
  EXPECT_NEAR(e.clip_handle_position(ClipHandle::amplitude)->y, to.y, 0.01f);
  ASSERT_TRUE(e.undo());
  EXPECT_EQ(e.clip().settings.exaggerate, c0);
  EXPECT_EQ(prepared->settings().exaggerate, c0);
  EXPECT_LT(pose_difference(before, amplified_pose(e, 0.5)), 1e-6f);
  ASSERT_TRUE(e.redo());
  EXPECT_NEAR(e.clip().settings.exaggerate, c0 + 30.f / (0.25f * height) * 45.f, 0.05f);
}

TEST(EditorClip, TheTimeAndFilterHandlesSetTheTimeShiftAndTheCartoonFilter) {
  test::NullImGui gui;
  Editor e;
  std::string error;
  ASSERT_TRUE(e.open_clip(kJump, error));
  settle(gui, e);
  const auto rect = e.clip_curve_rect();
  ASSERT_TRUE(rect);
  const float width = rect->max.x - rect->min.x, height = rect->max.y - rect->min.y;
  // Time: right by 20 px slows the clip near its extremes (time shift 20 / (0.2 * width)).
  const glm::vec2 t = *e.clip_handle_position(ClipHandle::time);
  gui.drag(e, test::line(t, t + glm::vec2(20.f, 0.f), 5));
  EXPECT_NEAR(e.clip().settings.time_shift, 20.f / (0.2f * width), 1e-3f);
  EXPECT_EQ(e.clip_view()->clip->settings().time_shift, e.clip().settings.time_shift);
  // Left past the rest place speeds it up.
  const glm::vec2 t2 = *e.clip_handle_position(ClipHandle::time);
  gui.drag(e, test::line(t2, t2 - glm::vec2(40.f, 0.f), 5));
  EXPECT_NEAR(e.clip().settings.time_shift, -20.f / (0.2f * width), 1e-3f);
  // Filter: down by 15 px is A = 15 / (0.1 * height).
  const glm::vec2 f = *e.clip_handle_position(ClipHandle::filter);
  const Pose before = amplified_pose(e, 0.4);
  gui.drag(e, test::line(f, f + glm::vec2(0.f, 15.f), 5));
  EXPECT_NEAR(e.clip().settings.cartoon_filter, 15.f / (0.1f * height), 1e-3f);
  EXPECT_GT(pose_difference(before, amplified_pose(e, 0.4)), 1e-4f);
  // Each handle is clamped to its range, and a press away from every handle moves nothing.
  const ClipDocument now = e.clip();
  gui.drag(e, test::line(rect->min + glm::vec2(5.f, 5.f), rect->min + glm::vec2(60.f, 60.f), 5));
  EXPECT_EQ(e.clip(), now);
  e.handle_drag(ClipHandle::amplitude, {0.f, -10000.f});
  e.end_clip_edit();
  EXPECT_EQ(e.clip().settings.exaggerate, detail::kCurveMaxC);
  // Three drags and a handle_drag, four undo steps back to the opened clip.
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(e.undo());
  EXPECT_EQ(e.clip().settings, scene::ClipSettings{});
}

TEST(EditorClip, HandleMappingRoundTrips) {
  CurveLayout l{{10.f, 20.f}, {310.f, 170.f}};
  scene::ClipSettings st;
  st.exaggerate = 33.f;
  st.time_shift = -0.4f;
  st.cartoon_filter = 1.25f;
  for (ClipHandle h : {ClipHandle::amplitude, ClipHandle::time, ClipHandle::filter}) {
    // From the settings with this handle's own value cleared (the amplitude handle rides on the
    // peak the filter lifts, so the others stay).
    scene::ClipSettings cleared = st;
    (h == ClipHandle::amplitude ? cleared.exaggerate : h == ClipHandle::time ? cleared.time_shift : cleared.cartoon_filter) = 0.f;
    const scene::ClipSettings back = detail::settings_from_handle(l, h, detail::handle_position(l, h, st), cleared);
    const float want = h == ClipHandle::amplitude ? st.exaggerate : h == ClipHandle::time ? st.time_shift : st.cartoon_filter;
    const float got = h == ClipHandle::amplitude ? back.exaggerate : h == ClipHandle::time ? back.time_shift : back.cartoon_filter;
    EXPECT_NEAR(got, want, 1e-4f) << clip_handle_name(h);
  }
  // The red curve is the grey one at C = 0, A = 0, no time shift, and higher with C.
  scene::ClipSettings rest;
  rest.exaggerate = 0.f;
  EXPECT_GT(detail::curve_height(l, st, 0.5f), detail::curve_height(l, rest, 0.5f));
  // The amplitude handle sits on the red peak, whatever the filter.
  EXPECT_NEAR(detail::handle_position(l, ClipHandle::amplitude, st).y, detail::curve_baseline(l) - detail::curve_height(l, st, 0.5f), 1e-3f);
}

TEST(EditorClip, FootLockToggleAndModeSwitchAreUndoSteps) {
  test::NullImGui gui;
  Editor e;
  std::string error;
  ASSERT_TRUE(e.open_clip(kWalk, error));
  const std::size_t steps = e.undo_steps();
  ASSERT_TRUE(e.toggle_foot_lock());
  EXPECT_TRUE(e.clip().settings.foot_lock);
  EXPECT_TRUE(e.clip_view()->clip->settings().foot_lock);
  EXPECT_EQ(e.undo_steps(), steps + 1);
  // The F key toggles it too.
  gui.press(e, 'F');
  EXPECT_FALSE(e.clip().settings.foot_lock);
  scene::ClipSettings paper = e.clip().settings;
  paper.mode = ExaggerateMode::paper;
  const Pose detail_pose = amplified_pose(e, 0.6);
  ASSERT_TRUE(e.set_clip_settings(paper));
  EXPECT_GT(pose_difference(detail_pose, amplified_pose(e, 0.6)), 1e-4f);
  EXPECT_EQ(e.undo_steps(), steps + 3);
  ASSERT_TRUE(e.undo());
  EXPECT_EQ(e.clip().settings.mode, ExaggerateMode::detail_preserving);
  ASSERT_TRUE(e.undo());
  EXPECT_TRUE(e.clip().settings.foot_lock);
  ASSERT_TRUE(e.undo());
  EXPECT_FALSE(e.clip().settings.foot_lock);
  ASSERT_TRUE(e.redo());
  EXPECT_TRUE(e.clip_view()->clip->settings().foot_lock);
}

TEST(EditorClip, BakeWritesABvhThatReadsBackAsTheAmplifiedClip) {
  test::TempDir dir("clip-bake");
  Editor e;
  std::string error;
  ASSERT_TRUE(e.open_clip(kWalk, error));
  scene::ClipSettings st = e.clip().settings;
  st.exaggerate = 40.f;
  st.foot_lock = true;
  ASSERT_TRUE(e.set_clip_settings(st));
  const std::string out = dir.file("walk_amplified.bvh");
  ASSERT_TRUE(e.bake_clip(out, error)) << error;
  const io::Bvh baked = toonamp::test::load_bvh(out);
  const Clip clip = to_clip(baked.skeleton, baked.curves);
  auto v = e.clip_view();
  ASSERT_EQ(clip.frame_count, v->source->clip.frame_count);
  Pose expected = rest_pose(v->source->skeleton), got = expected;
  for (int f : {0, clip.frame_count / 3, clip.frame_count - 1}) {
    v->clip->pose_at(f * clip.frame_time, expected);
    sample(clip, f * clip.frame_time, got);
    EXPECT_LT(pose_difference(expected, got), 1e-4f) << "frame " << f;
  }
  // And it is not the original.
  Pose original = expected;
  v->clip->original_at(clip.frame_count / 3 * clip.frame_time, original);
  sample(clip, clip.frame_count / 3 * clip.frame_time, got);
  EXPECT_GT(pose_difference(original, got), 1e-3f);
  // Refused: not .bvh, a folder that does not exist; the old file is untouched.
  EXPECT_FALSE(e.bake_clip(dir.file("walk.txt"), error));
  EXPECT_NE(error.find("must end in .bvh"), std::string::npos);
  error.clear();
  EXPECT_FALSE(e.bake_clip(dir.file("no/such/walk.bvh"), error));
  EXPECT_FALSE(error.empty());
  EXPECT_NE(e.status_message().find("bake failed"), std::string::npos);
}

TEST(EditorClip, TheClipIsSavedBesideTheSceneAndComesBack) {
  test::TempDir dir("clip-save");
  const std::string scene_path = dir.file("walk.json");
  ClipDocument saved;
  {
    Editor e;
    std::string error;
    ASSERT_TRUE(e.open_clip(kWalk, error));
    scene::ClipSettings st = e.clip().settings;
    st.exaggerate = 27.5f;
    st.time_shift = 0.25f;
    st.cartoon_filter = 0.75f;
    st.foot_lock = true;
    st.feet_together = 0.4f;
    st.jump = true;
    st.mode = ExaggerateMode::paper;
    ASSERT_TRUE(e.set_clip_settings(st));
    EXPECT_TRUE(e.dirty());
    ASSERT_TRUE(e.save(scene_path, error)) << error;
    EXPECT_FALSE(e.dirty());
    saved = e.clip();
  }
  EXPECT_TRUE(std::filesystem::exists(scene_path + ".clip.json"));
  {
    Editor e;
    std::string error;
    ASSERT_TRUE(e.open(scene_path, error)) << error;
    EXPECT_EQ(e.clip(), saved);
    ASSERT_TRUE(e.clip_view());
    EXPECT_EQ(e.clip_view()->clip->settings(), saved.settings);
    EXPECT_FALSE(e.dirty());
    // Closing the clip and saving removes the sidecar: it does not come back.
    ASSERT_TRUE(e.close_clip());
    ASSERT_TRUE(e.save(scene_path, error));
    EXPECT_FALSE(std::filesystem::exists(scene_path + ".clip.json"));
  }
  // The autosave carries the clip the same way.
  {
    Editor e;
    std::string error;
    ASSERT_TRUE(e.open(scene_path, error)) << error;
    ASSERT_TRUE(e.open_clip(kJump, error)) << error;
    ASSERT_TRUE(e.autosave_now(error)) << error;
    Editor back;
    ASSERT_TRUE(back.open(e.autosave_path(), error)) << error;
    EXPECT_EQ(back.clip(), e.clip());
    std::filesystem::remove(e.autosave_path() + ".clip.json");
    std::filesystem::remove(e.autosave_path());
  }
  // A scene without a sidecar (every older file) opens as before.
  {
    Editor e;
    std::string error;
    ASSERT_TRUE(e.open(scene_path, error)) << error;
    EXPECT_TRUE(e.clip().path.empty());
  }
  // A bad sidecar: the scene opens, the status names the sidecar's line and column.
  std::ofstream(scene_path + ".clip.json") << "{\n  \"toonamp_clip\": 1,\n  \"path\": 3\n}\n";
  {
    Editor e;
    std::string error;
    ASSERT_TRUE(e.open(scene_path, error)) << error;
    EXPECT_TRUE(e.clip().path.empty());
    EXPECT_NE(e.status_message().find("walk.json.clip.json:3:"), std::string::npos) << e.status_message();
  }
}

TEST(EditorClip, TheClipPickerSwitchesGltfAnimations) {
  if (!std::filesystem::exists(kFox)) GTEST_SKIP() << kFox << " absent (shared data)";
  Editor e;
  std::string error;
  ASSERT_TRUE(e.open_clip(kFox, error)) << error;
  const std::vector<std::string> names = e.clip_animations();
  ASSERT_GE(names.size(), 2u);
  EXPECT_EQ(e.clip().animation, names.front());
  const double first = e.clip_view()->source->clip.duration();
  ASSERT_TRUE(e.set_clip_animation(names[1]));
  EXPECT_EQ(e.clip().animation, names[1]);
  EXPECT_NE(e.clip_view()->source->clip.duration(), first);
  ASSERT_TRUE(e.undo());
  EXPECT_EQ(e.clip().animation, names.front());
  EXPECT_FALSE(e.set_clip_animation("Dance"));
  EXPECT_NE(e.status_message().find("no such animation"), std::string::npos);
  // A glTF clip does not bake (bake reads a BVH).
  EXPECT_FALSE(e.bake_clip(std::filesystem::temp_directory_path() / "fox.bvh", error));
}

TEST(EditorClip, ThePanelShowsTheClipTabAndTheCurveOnlyWithAClip) {
  test::NullImGui gui;
  Editor e;
  gui.frame(e);
  EXPECT_FALSE(e.clip_curve_rect());
  EXPECT_FALSE(e.clip_handle_position(ClipHandle::amplitude));
  std::string error;
  ASSERT_TRUE(e.open_clip(kWalk, error));
  settle(gui, e);
  ASSERT_TRUE(e.clip_curve_rect());
  // The Clip tab is in front after opening: its controls were drawn.
  EXPECT_TRUE(e.control_rect("foot lock (F)"));
  EXPECT_TRUE(e.control_rect("amplitude C##clip"));
  // The canvas tools do nothing while the clip covers the canvas.
  test::drag(e, test::line({100.f, 100.f}, {200.f, 120.f}));
  EXPECT_TRUE(e.scene().strokes.empty());
  EXPECT_NE(e.status_message().find("the clip covers the canvas"), std::string::npos);
  e.set_clip_show(ClipShow::scene);
  test::drag(e, test::line({100.f, 100.f}, {200.f, 120.f}));
  EXPECT_EQ(e.scene().strokes.size(), 1u);
}

}  // namespace
}  // namespace toonamp::editor

namespace toonamp::editor {
namespace {

// The shell idles (waits for events) only when nothing on the canvas moves: an empty canvas
// does not animate; a clip or a scene with objects does.
TEST(EditorIdle, AnimatesOnlyWhenSomethingMoves) {
  Editor e;
  EXPECT_FALSE(e.animating()) << "an empty canvas";
  std::string error;
  ASSERT_TRUE(e.open_clip(kWalk, error)) << error;
  EXPECT_TRUE(e.animating()) << "a clip plays";
  ASSERT_TRUE(e.close_clip());
  EXPECT_FALSE(e.animating());
  ASSERT_TRUE(e.open(std::string(TOONAMP_SOURCE_DIR) + "/assets/scenes/bouncing_ball.json", error)) << error;
  EXPECT_TRUE(e.animating()) << "a scene's objects play their loop";
}

}  // namespace
}  // namespace toonamp::editor
