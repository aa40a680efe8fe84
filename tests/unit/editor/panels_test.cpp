// The ImGui panels run with no window: amplifier icons, shortcuts, help, profile widgets.

#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "editor_test_util.h"
#include "io_status.h"

namespace toonamp::editor {
namespace {

using test::drag_canvas;
using test::line;

// An object with a recorded back-and-forth translation, selected, playing for a while.
void playing_ball(Editor& e) {
  e.set_tool(Tool::pen);
  drag_canvas(e, line({100.f, 100.f}, {160.f, 100.f}));
  drag_canvas(e, line({100.f, 130.f}, {160.f, 130.f}));
  e.set_tool(Tool::lasso);
  drag_canvas(e, test::box_loop({80.f, 80.f}, {180.f, 150.f}));
  ASSERT_EQ(e.scene().objects.size(), 1u);
  Motion m;
  m.kind = MotionKind::kTranslation;
  m.translation = {{0.f, {0.f, 0.f}}, {0.6f, {200.f, 60.f}}, {1.2f, {400.f, 0.f}}};
  ASSERT_TRUE(e.set_motion(0, m));
  for (int i = 0; i < 40; ++i) e.update(1.0 / 60.0);
}

glm::vec2 centre(const Editor::Rect& r) { return 0.5f * (r.min + r.max); }

TEST(EditorPanels, TappingAnAmplifierIconTogglesItWithoutRestartingTheAnimation) {
  test::NullImGui gui;
  Editor e;
  playing_ball(e);
  gui.frame(e);
  scene::Player* player = e.player();
  const ObjectId id = player->ids()[0];
  const float phase = player->world().phase(id);
  const double clock = player->world().time();
  ASSERT_GT(phase, 0.3f);  // well into the loop

  const float u = player->world().path_parameter(id);
  auto tap = [&](Amplifier a) {
    const auto rect = e.amplifier_icon_rect(a);
    ASSERT_TRUE(rect) << amplifier_name(a);
    EXPECT_FALSE(e.amplifier_enabled(a));
    gui.click(e, centre(*rect));
    EXPECT_TRUE(e.amplifier_enabled(a)) << amplifier_name(a);
  };
  tap(Amplifier::squash_stretch);
  // Same world, same moment, same phase: nothing restarted.
  ASSERT_EQ(e.player(), player);
  EXPECT_TRUE(player->world().amplifiers(id)->squash_stretch.enabled);
  EXPECT_EQ(player->world().time(), clock);
  EXPECT_EQ(player->world().phase(id), phase);
  tap(Amplifier::slow_in_out);
  // Slow-in/out retimes the loop but keeps the object where it is on its path.
  ASSERT_EQ(e.player(), player);
  EXPECT_TRUE(player->world().amplifiers(id)->slow_in_out.enabled);
  EXPECT_EQ(player->world().time(), clock);
  EXPECT_NEAR(player->world().path_parameter(id), u, 1e-3f);
  EXPECT_GT(player->world().phase(id), 0.3f);
  const AmplifierSettings& doc = e.scene().objects[0].desc.amplifiers;
  EXPECT_TRUE(doc.squash_stretch.enabled);
  EXPECT_TRUE(doc.slow_in_out.enabled);
  // Playing on continues from there (the loop is 1.2 s).
  const float phase_now = player->world().phase(id);
  e.update(0.1);
  EXPECT_NEAR(player->world().phase(id), std::fmod(phase_now + 0.1f / 1.2f, 1.f), 0.01f);
  // Two toggles, two undo steps; undo turns slow-in/out off live too.
  ASSERT_TRUE(e.undo());
  EXPECT_FALSE(player->world().amplifiers(id)->slow_in_out.enabled);
  EXPECT_TRUE(player->world().amplifiers(id)->squash_stretch.enabled);
  EXPECT_EQ(e.player(), player);
}

TEST(EditorPanels, IconsAreHiddenWithoutASelection) {
  test::NullImGui gui;
  Editor e;
  gui.frame(e);
  for (int i = 0; i < kAmplifierCount; ++i) EXPECT_FALSE(e.amplifier_icon_rect(static_cast<Amplifier>(i)));
  EXPECT_FALSE(e.toggle_amplifier(Amplifier::arcs));
  EXPECT_NE(e.status_message().find("select"), std::string::npos);
}

TEST(EditorShortcuts, CtrlZUndoesCtrlShiftZAndCtrlYRedo) {
  test::NullImGui gui;
  Editor e;
  e.add_stroke(Stroke{{{{1.f, 1.f}, 2.f}}, {}});
  e.add_stroke(Stroke{{{{2.f, 2.f}, 2.f}}, {}});
  gui.frame(e);
  gui.press(e, 'Z', true);
  EXPECT_EQ(e.scene().strokes.size(), 1u);
  gui.press(e, 'Z', true);
  EXPECT_EQ(e.scene().strokes.size(), 0u);
  gui.press(e, 'Z', true, true);
  EXPECT_EQ(e.scene().strokes.size(), 1u);
  gui.press(e, 'Y', true);
  EXPECT_EQ(e.scene().strokes.size(), 2u);
  // Z without Ctrl is not undo.
  gui.press(e, 'Z');
  EXPECT_EQ(e.scene().strokes.size(), 2u);
}

TEST(EditorShortcuts, CtrlQQuitsOrAsksAndToolKeysPickTools) {
  test::NullImGui gui;
  Editor e;
  gui.frame(e);
  gui.press(e, 'L');
  EXPECT_EQ(e.tool(), Tool::lasso);
  gui.press(e, 'E');
  EXPECT_EQ(e.tool(), Tool::eraser);
  e.add_stroke(Stroke{{{{1.f, 1.f}, 2.f}}, {}});
  gui.press(e, 'Q', true);
  EXPECT_FALSE(e.wants_quit());
  EXPECT_TRUE(e.quit_prompt_open());
  ImGui::NewFrame();  // the prompt is an ImGui modal, open at the top level
  EXPECT_TRUE(ImGui::IsPopupOpen("Unsaved changes"));
  ImGui::EndFrame();
  std::string error;
  e.answer_quit_prompt(Editor::QuitAnswer::cancel, error);
  gui.frame(e);
  ASSERT_TRUE(e.undo());
  gui.press(e, 'Q', true);
  EXPECT_TRUE(e.wants_quit());
}

TEST(EditorShortcuts, CtrlSWithAFileSavesIt) {
  test::NullImGui gui;
  test::TempDir dir("ctrl-s");
  Editor e;
  std::string error;
  ASSERT_TRUE(e.save(dir.file("s.json"), error));
  e.add_stroke(Stroke{{{{1.f, 1.f}, 2.f}}, {}});
  gui.frame(e);
  gui.press(e, 'S', true);
  EXPECT_FALSE(e.dirty());
  EXPECT_EQ(toonamp::test::load_scene_file(dir.file("s.json")), e.scene());
}

TEST(EditorHelp, ListsEveryShortcutTheIssueNames) {
  const auto list = Editor::shortcuts();
  for (const char* keys : {"Ctrl+Z", "Ctrl+Shift+Z", "Ctrl+Y", "Ctrl+S", "Ctrl+O", "Ctrl+Q", "Ctrl+E"}) {
    bool found = false;
    for (const Shortcut& s : list) found = found || std::strcmp(s.keys, keys) == 0;
    EXPECT_TRUE(found) << keys;
  }
  test::NullImGui gui;
  Editor e;
  gui.press(e, 290);  // F1
  EXPECT_TRUE(e.help_shown());
  gui.press(e, 290);
  EXPECT_FALSE(e.help_shown());
}

TEST(EditorProfiles, SketchingIntoTheVelocityWidgetSetsTheProfile) {
  test::NullImGui gui;
  Editor e;
  playing_ball(e);
  ASSERT_TRUE(e.toggle_amplifier(Amplifier::slow_in_out));
  for (int i = 0; i < 3; ++i) gui.frame(e);  // auto-sized windows settle after their first frame
  const auto rect = e.profile_widget_rect(ProfileKind::velocity);
  ASSERT_TRUE(rect);
  EXPECT_FALSE(e.profile_widget_rect(ProfileKind::squash_stretch));  // squash is off
  // A flat line at 0.25 of the widget's height, away from the control point (u = 0.5, top).
  const float y = rect->max.y - 0.25f * (rect->max.y - rect->min.y);
  std::vector<glm::vec2> pts;
  for (int i = 0; i <= 10; ++i) pts.push_back({rect->min.x + 2.f + (rect->max.x - rect->min.x - 4.f) * float(i) / 10.f, y});
  const std::size_t steps = e.undo_steps();
  gui.drag(e, pts);
  const Profile& p = e.scene().objects[0].desc.amplifiers.slow_in_out.profile;
  EXPECT_NEAR(p.evaluate(0.1f), 0.25f, 0.02f);
  EXPECT_NEAR(p.evaluate(0.5f), 0.25f, 0.02f);
  EXPECT_NEAR(p.evaluate(0.9f), 0.25f, 0.02f);
  EXPECT_EQ(e.undo_steps(), steps + 1);
  EXPECT_EQ(e.player()->world().amplifiers(e.player()->ids()[0])->slow_in_out.profile, p);
}

TEST(EditorProfiles, DraggingTheYellowControlPointIsOneUndoStep) {
  test::NullImGui gui;
  Editor e;
  playing_ball(e);
  ASSERT_TRUE(e.toggle_amplifier(Amplifier::slow_in_out));
  for (int i = 0; i < 3; ++i) gui.frame(e);  // auto-sized windows settle after their first frame
  const auto rect = e.profile_widget_rect(ProfileKind::velocity);
  ASSERT_TRUE(rect);
  // The control point sits at u = 0.5 on the bell (value 1: the top).
  const float w = rect->max.x - rect->min.x;
  const glm::vec2 cp{rect->min.x + 0.5f * w, rect->min.y};
  const std::size_t steps = e.undo_steps();
  gui.drag(e, {cp, cp + glm::vec2(0.1f * w, 0.f), cp + glm::vec2(0.2f * w, 0.f), cp + glm::vec2(0.3f * w, 0.f)});
  const float u = e.scene().objects[0].desc.amplifiers.slow_in_out.control_point;
  EXPECT_NEAR(u, 0.8f, 0.02f);
  EXPECT_EQ(e.undo_steps(), steps + 1);  // the whole drag coalesced
  EXPECT_NEAR(e.player()->world().amplifiers(e.player()->ids()[0])->slow_in_out.control_point, u, 1e-6f);
  ASSERT_TRUE(e.undo());
  EXPECT_FLOAT_EQ(e.scene().objects[0].desc.amplifiers.slow_in_out.control_point, 0.5f);
}

TEST(EditorMotionControls, ASliderDragIsLiveAndOneUndoStep) {
  test::NullImGui gui;
  Editor e;
  playing_ball(e);
  scene::Player* player = e.player();
  const ObjectId id = player->ids()[0];
  e.show_tab(Editor::Tab::motion_controls);
  for (int i = 0; i < 3; ++i) gui.frame(e);
  const auto rect = e.control_rect("strength##ss");
  ASSERT_TRUE(rect);
  const float y = 0.5f * (rect->min.y + rect->max.y);
  // ImGui's label sits right of the slider; the slider's frame takes most of the item's width.
  const float x0 = rect->min.x + 4.f, x1 = rect->min.x + 0.4f * (rect->max.x - rect->min.x);
  const std::size_t steps = e.undo_steps();
  ImGuiIO& io = ImGui::GetIO();
  io.MousePos = ImVec2(x0, y);
  gui.frame(e);
  io.MouseDown[0] = true;
  float last = -1.f;
  for (int i = 0; i <= 8; ++i) {
    io.MousePos = ImVec2(x0 + (x1 - x0) * float(i) / 8.f, y);
    gui.frame(e);
    // While dragging, the world follows at once.
    const float now = player->world().amplifiers(id)->squash_stretch.strength;
    EXPECT_EQ(now, e.scene().objects[0].desc.amplifiers.squash_stretch.strength);
    EXPECT_GE(now, last);
    last = now;
  }
  io.MouseDown[0] = false;
  gui.frame(e);
  const float strength = e.scene().objects[0].desc.amplifiers.squash_stretch.strength;
  EXPECT_GT(strength, 0.36f);  // moved off the default 0.35
  EXPECT_EQ(e.undo_steps(), steps + 1);  // the whole drag is one step
  EXPECT_EQ(e.player(), player);         // and the animation was never rebuilt
  ASSERT_TRUE(e.undo());
  EXPECT_FLOAT_EQ(e.scene().objects[0].desc.amplifiers.squash_stretch.strength, 0.35f);
  EXPECT_FLOAT_EQ(player->world().amplifiers(id)->squash_stretch.strength, 0.35f);
}

TEST(EditorCanvas, StrokesShowStillDrawingObjectsAndTheSketchInProgress) {
  Editor e;
  playing_ball(e);
  e.add_stroke(Stroke{{{{500.f, 400.f}, 2.f}, {{520.f, 400.f}, 2.f}}, {}});
  const std::size_t n = e.canvas_strokes().size();
  EXPECT_EQ(n, 1u + 2u);  // one still stroke, the object's two
  EXPECT_EQ(e.canvas_strokes()[0], e.scene().strokes[0]);
  e.set_tool(Tool::pen);
  PointerEvent ev;
  ev.kind = PointerEvent::Kind::down;
  ev.position = e.to_window({300.f, 300.f});
  e.pointer(ev);
  ev.kind = PointerEvent::Kind::move;
  ev.position = e.to_window({320.f, 300.f});
  ev.time = 0.1;
  e.pointer(ev);
  EXPECT_EQ(e.canvas_strokes().size(), n + 1);
  EXPECT_EQ(e.canvas_strokes().back().points.size(), 2u);
}

}  // namespace
}  // namespace toonamp::editor

namespace toonamp::editor {
namespace {

// The status line lives in a bar along the bottom of the window: a message that appears, wraps
// or goes away moves no control (the Bake button stays where it was, to the pixel), the bar
// shows the message, and the canvas and the toolbar end above the bar.
TEST(EditorPanels, AStatusMessageMovesNothing) {
  test::NullImGui gui({1280.f, 720.f});
  Editor e;
  e.resize({1280.f, 720.f}, 1.f);
  std::string error;
  ASSERT_TRUE(e.open_clip(std::string(TOONAMP_SOURCE_DIR) + "/assets/clips/walk.bvh", error)) << error;
  const auto bake_at = [&](const std::string& message) {
    e.set_status_message(message);
    for (int i = 0; i < 3; ++i) gui.frame(e);  // auto-sized windows settle a frame later
    const auto r = e.control_rect("Bake BVH... (Ctrl+B)");
    EXPECT_TRUE(r) << "no Bake button";
    return r ? *r : Editor::Rect{};
  };
  const Editor::Rect before = bake_at("");
  const std::string long_message(600, 'x');
  for (const std::string& m : {std::string("opened clip walk.bvh"), long_message, std::string("foot lock on"), std::string()}) {
    const Editor::Rect now = bake_at(m);
    EXPECT_EQ(now.min, before.min) << "after the status \"" << m.substr(0, 40) << "\"";
    EXPECT_EQ(now.max, before.max);
  }
  e.set_status_message("foot lock on");
  gui.frame(e);
  const auto bar = e.control_rect("##status");
  ASSERT_TRUE(bar);
  EXPECT_GE(bar->min.y, 720.f - 22.f);
  EXPECT_LE(bar->max.y, 720.f);
  EXPECT_LT(before.max.y, 720.f - 22.f) << "the toolbar ends above the bar";
}

}  // namespace
}  // namespace toonamp::editor
