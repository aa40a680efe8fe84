// The canvas tools driven by pointer events, as the shell feeds them.

#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "editor_test_util.h"

namespace toonamp::editor {
namespace {

using test::drag_canvas;
using test::line;

// Draws a stroke with the pen along canvas points; returns the stroke the document got.
Stroke pen(Editor& e, const std::vector<glm::vec2>& pts, double t0 = 1.0) {
  e.set_tool(Tool::pen);
  drag_canvas(e, pts, t0);
  return e.scene().strokes.back();
}

TEST(EditorPen, DrawsAStrokeThroughThePointerPositions) {
  Editor e;
  const auto pts = line({100.f, 100.f}, {200.f, 120.f});
  const Stroke s = pen(e, pts);
  ASSERT_EQ(e.scene().strokes.size(), 1u);
  ASSERT_EQ(s.points.size(), pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_NEAR(s.points[i].position.x, pts[i].x, 1e-3f);
    EXPECT_NEAR(s.points[i].position.y, pts[i].y, 1e-3f);
  }
}

TEST(EditorPen, WidthFollowsPressureWhenPresent) {
  Editor e;
  e.set_pen(10.f, Color{});
  e.set_tool(Tool::pen);
  std::vector<glm::vec2> w;
  for (glm::vec2 p : line({100.f, 100.f}, {300.f, 100.f})) w.push_back(e.to_window(p));
  test::drag(e, w, 1.0, 1.0 / 60.0, 1.f);
  for (const StrokePoint& p : e.scene().strokes.back().points) EXPECT_FLOAT_EQ(p.width, 10.f);
  test::drag(e, w, 2.0, 1.0 / 60.0, 0.f);
  for (const StrokePoint& p : e.scene().strokes.back().points) EXPECT_NEAR(p.width, 1.5f, 1e-5f);
}

TEST(EditorPen, FasterStrokesAreThinnerWithoutPressure) {
  Editor e;
  e.set_pen(10.f, Color{});
  e.set_tool(Tool::pen);
  const auto pts = line({100.f, 100.f}, {400.f, 100.f}, 30);
  drag_canvas(e, pts, 1.0, 0.2);      // ~50 px/s: slow
  const Stroke slow = e.scene().strokes.back();
  drag_canvas(e, pts, 10.0, 0.002);   // ~5000 px/s: fast
  const Stroke fast = e.scene().strokes.back();
  EXPECT_GT(slow.points.back().width, 9.f);
  EXPECT_LT(fast.points.back().width, 5.f);
  // Smoothed: no step between neighbours larger than a third of the range.
  for (std::size_t i = 1; i < fast.points.size(); ++i)
    EXPECT_LT(std::abs(fast.points[i].width - fast.points[i - 1].width), 3.f);
}

TEST(EditorLasso, EncircledStrokesBecomeAnObject) {
  Editor e;
  const Stroke a = pen(e, line({100.f, 100.f}, {180.f, 100.f}));
  const Stroke b = pen(e, line({100.f, 140.f}, {180.f, 160.f}));
  const Stroke outside = pen(e, line({400.f, 300.f}, {480.f, 300.f}));
  e.set_tool(Tool::lasso);
  drag_canvas(e, test::box_loop({80.f, 80.f}, {200.f, 180.f}));
  ASSERT_EQ(e.scene().objects.size(), 1u);
  const io::SceneObject& o = e.scene().objects[0];
  ASSERT_EQ(o.desc.strokes.size(), 2u);
  EXPECT_EQ(o.desc.strokes[0], a);
  EXPECT_EQ(o.desc.strokes[1], b);
  ASSERT_EQ(e.scene().strokes.size(), 1u);
  EXPECT_EQ(e.scene().strokes[0], outside);
  EXPECT_EQ(e.selected(), std::optional<std::size_t>(0));
  EXPECT_FALSE(o.name.empty());
  // The object is playing: the player has it.
  ASSERT_NE(e.player(), nullptr);
  EXPECT_EQ(e.player()->ids().size(), 1u);
}

TEST(EditorLasso, AnEmptyLassoIsRefusedWithAMessage) {
  Editor e;
  pen(e, line({400.f, 300.f}, {480.f, 300.f}));
  e.set_tool(Tool::lasso);
  drag_canvas(e, test::box_loop({80.f, 80.f}, {200.f, 180.f}));
  EXPECT_TRUE(e.scene().objects.empty());
  EXPECT_NE(e.status_message().find("no still strokes"), std::string::npos);
}

TEST(EditorEraser, RemovesOnlyTheStrokesItTouches) {
  Editor e;
  pen(e, line({100.f, 100.f}, {200.f, 100.f}));
  const Stroke keep = pen(e, line({100.f, 300.f}, {200.f, 300.f}));
  e.set_tool(Tool::eraser);
  drag_canvas(e, line({150.f, 60.f}, {150.f, 140.f}));
  ASSERT_EQ(e.scene().strokes.size(), 1u);
  EXPECT_EQ(e.scene().strokes[0], keep);
}

TEST(EditorEraser, ErasingAnObjectsLastStrokeRemovesItAndUnlinksItsChildren) {
  Editor e;
  pen(e, line({100.f, 100.f}, {160.f, 100.f}));
  e.set_tool(Tool::lasso);
  drag_canvas(e, test::box_loop({80.f, 80.f}, {180.f, 120.f}));
  pen(e, line({300.f, 100.f}, {360.f, 100.f}));
  e.set_tool(Tool::lasso);
  drag_canvas(e, test::box_loop({280.f, 80.f}, {380.f, 120.f}));
  ASSERT_TRUE(e.link_parent(1, 0));
  e.set_tool(Tool::eraser);
  drag_canvas(e, line({130.f, 80.f}, {130.f, 120.f}));
  ASSERT_EQ(e.scene().objects.size(), 1u);
  EXPECT_EQ(e.scene().objects[0].name, "object 2");
  EXPECT_TRUE(e.scene().objects[0].parent.empty());
  EXPECT_EQ(e.player()->ids().size(), 1u);
  ASSERT_TRUE(e.undo());
  EXPECT_EQ(e.scene().objects.size(), 2u);
  EXPECT_EQ(e.scene().objects[1].parent, "object 1");
}

// A scene with one object made by the lasso, selected, with the select tool on.
void make_ball(Editor& e) {
  pen(e, line({100.f, 100.f}, {160.f, 100.f}));
  pen(e, line({100.f, 130.f}, {160.f, 130.f}));
  e.set_tool(Tool::lasso);
  drag_canvas(e, test::box_loop({80.f, 80.f}, {180.f, 150.f}));
  ASSERT_EQ(e.scene().objects.size(), 1u);
  e.set_tool(Tool::select);
}

TEST(EditorRecording, TranslationSamplesKeepTheRealTimestamps) {
  Editor e;
  make_ball(e);
  const auto handle = e.radial_handle(RadialHandle::translate);
  ASSERT_TRUE(handle);
  // Uneven, real-looking event times.
  const std::vector<double> times = {100.0, 100.013, 100.031, 100.052, 100.09, 100.2, 100.41};
  std::vector<glm::vec2> positions;
  for (std::size_t i = 0; i < times.size(); ++i) {
    PointerEvent ev;
    ev.kind = i == 0 ? PointerEvent::Kind::down
                     : (i + 1 == times.size() ? PointerEvent::Kind::up : PointerEvent::Kind::move);
    ev.position = *handle + glm::vec2(30.f * float(i), 10.f * float(i * i));
    ev.time = times[i];
    positions.push_back(e.to_canvas(ev.position));
    e.pointer(ev);
    if (i == 2) {
      EXPECT_TRUE(e.recording());
    }
  }
  EXPECT_FALSE(e.recording());
  const Motion& m = e.scene().objects[0].desc.motion;
  ASSERT_EQ(m.kind, MotionKind::kTranslation);
  ASSERT_EQ(m.translation.size(), times.size());
  for (std::size_t i = 0; i < times.size(); ++i) {
    EXPECT_NEAR(m.translation[i].t, times[i] - times[0], 1e-6);
    EXPECT_NEAR(m.translation[i].position.x, positions[i].x, 1e-3f);
    EXPECT_NEAR(m.translation[i].position.y, positions[i].y, 1e-3f);
  }
  // It loops at once: after a while the object is away from its rest place.
  const ObjectId id = e.player()->ids()[0];
  const glm::vec2 rest = e.player()->world().lattice(id).grid.centre();
  e.update(0.2);
  const LatticeView v = e.player()->world().lattice(id);
  const int c = v.grid.index(v.grid.nx / 2, v.grid.ny / 2);
  EXPECT_GT(std::abs(v.x[c] - rest.x) + std::abs(v.y[c] - rest.y), 5.f);
  // The recording is one undo step.
  EXPECT_TRUE(e.undo());
  EXPECT_EQ(e.scene().objects[0].desc.motion.kind, MotionKind::kNone);
}

TEST(EditorRecording, RotationTurnsAboutThePivot) {
  Editor e;
  make_ball(e);
  const glm::vec2 pivot{130.f, 200.f};
  ASSERT_TRUE(e.set_pivot(0, pivot));
  const auto handle = e.radial_handle(RadialHandle::rotate);
  ASSERT_TRUE(handle);
  // Drag around the pivot: a quarter turn clockwise on screen (positive angle, y down).
  const glm::vec2 start = e.to_canvas(*handle);
  const float r = std::hypot(start.x - pivot.x, start.y - pivot.y);
  const float a0 = std::atan2(start.y - pivot.y, start.x - pivot.x);
  std::vector<glm::vec2> pts;
  for (int i = 0; i <= 10; ++i) {
    const float a = a0 + 0.157f * float(i);
    pts.push_back(pivot + r * glm::vec2(std::cos(a), std::sin(a)));
  }
  drag_canvas(e, pts, 5.0, 0.05);
  const Motion& m = e.scene().objects[0].desc.motion;
  ASSERT_EQ(m.kind, MotionKind::kRotation);
  EXPECT_EQ(m.pivot, pivot);
  ASSERT_EQ(m.rotation.size(), pts.size());
  EXPECT_NEAR(m.rotation.back().angle, 1.57f, 1e-3f);
  EXPECT_NEAR(m.rotation.back().t, 0.5f, 1e-6f);
}

TEST(EditorRecording, DraggingThePivotMovesItAndARotationTurnsAboutIt) {
  Editor e;
  make_ball(e);
  const auto handle = e.radial_handle(RadialHandle::pivot);
  ASSERT_TRUE(handle);
  const glm::vec2 target{130.f, 250.f};
  test::drag(e, {*handle, e.to_window({130.f, 200.f}), e.to_window(target)});
  ASSERT_TRUE(e.pivot());
  EXPECT_NEAR(e.pivot()->x, target.x, 1e-3f);
  EXPECT_NEAR(e.pivot()->y, target.y, 1e-3f);
  EXPECT_EQ(e.scene().objects[0].desc.motion.kind, MotionKind::kNone);  // nothing recorded
  const auto rotate = e.radial_handle(RadialHandle::rotate);
  test::drag(e, {*rotate, *rotate + glm::vec2(40.f, 10.f), *rotate + glm::vec2(80.f, 40.f)}, 3.0, 0.1);
  const Motion& m = e.scene().objects[0].desc.motion;
  ASSERT_EQ(m.kind, MotionKind::kRotation);
  EXPECT_NEAR(m.pivot.x, target.x, 1e-3f);
  EXPECT_NEAR(m.pivot.y, target.y, 1e-3f);
  EXPECT_GT(m.rotation.back().angle, 0.1f);  // dragged clockwise on screen
  // With a rotation recorded, moving the pivot is an undoable document change.
  const std::size_t steps = e.undo_steps();
  const auto moved = e.radial_handle(RadialHandle::pivot);
  test::drag(e, {*moved, *moved + glm::vec2(0.f, -30.f)});
  EXPECT_EQ(e.undo_steps(), steps + 1);
  EXPECT_NEAR(e.scene().objects[0].desc.motion.pivot.y, target.y - 30.f / e.view().scale, 1e-3f);
}

TEST(EditorRecording, FollowThroughAddsTheBrushIconsToTheRadialMenu) {
  Editor e;
  make_ball(e);
  EXPECT_FALSE(e.radial_handle(RadialHandle::rigid_brush));
  ASSERT_TRUE(e.toggle_amplifier(Amplifier::follow_through));
  const auto rigid = e.radial_handle(RadialHandle::rigid_brush);
  const auto stationary = e.radial_handle(RadialHandle::stationary_brush);
  ASSERT_TRUE(rigid);
  ASSERT_TRUE(stationary);
  test::drag(e, {*stationary, *stationary});
  EXPECT_EQ(e.tool(), Tool::stationary_brush);
  e.set_tool(Tool::select);
  test::drag(e, {*rigid, *rigid});
  EXPECT_EQ(e.tool(), Tool::rigid_brush);
}

TEST(EditorRecording, ATapOnTheHandleRecordsNothing) {
  Editor e;
  make_ball(e);
  const auto handle = e.radial_handle(RadialHandle::translate);
  test::drag(e, {*handle, *handle}, 1.0, 0.0);
  EXPECT_EQ(e.scene().objects[0].desc.motion.kind, MotionKind::kNone);
  EXPECT_EQ(e.player()->world().motion(e.player()->ids()[0])->kind, MotionKind::kNone);
}

TEST(EditorSelect, ClickSelectsTheObjectAndEmptySpaceDeselects) {
  Editor e;
  make_ball(e);
  e.select(std::nullopt);
  drag_canvas(e, {{130.f, 115.f}, {130.f, 115.f}});
  EXPECT_EQ(e.selected(), std::optional<std::size_t>(0));
  drag_canvas(e, {{500.f, 400.f}, {500.f, 400.f}});
  EXPECT_FALSE(e.selected());
}

TEST(EditorBrushes, RigidAndStationaryPaintRolesOnTheLattice) {
  Editor e;
  make_ball(e);
  e.set_tool(Tool::rigid_brush);
  e.set_brush_radius(12.f);
  drag_canvas(e, line({100.f, 100.f}, {160.f, 100.f}));
  e.set_tool(Tool::stationary_brush);
  drag_canvas(e, line({100.f, 130.f}, {160.f, 130.f}));
  const auto& roles = e.scene().objects[0].roles;
  ASSERT_EQ(roles.size(), 2u);
  EXPECT_EQ(roles[0].role, NodeRole::kRigid);
  EXPECT_EQ(roles[1].role, NodeRole::kStationary);
  // The world has them: some node of each role.
  const LatticeView v = e.player()->world().lattice(e.player()->ids()[0]);
  int rigid = 0, stationary = 0;
  for (NodeRole r : v.roles) {
    rigid += r == NodeRole::kRigid;
    stationary += r == NodeRole::kStationary;
  }
  EXPECT_GT(rigid, 0);
  EXPECT_GT(stationary, 0);
}

TEST(EditorParentLink, LinksChildToParentAndRefusesACycle) {
  Editor e;
  pen(e, line({100.f, 100.f}, {160.f, 100.f}));
  e.set_tool(Tool::lasso);
  drag_canvas(e, test::box_loop({80.f, 80.f}, {180.f, 120.f}));
  pen(e, line({300.f, 100.f}, {360.f, 100.f}));
  e.set_tool(Tool::lasso);
  drag_canvas(e, test::box_loop({280.f, 80.f}, {380.f, 120.f}));
  ASSERT_EQ(e.scene().objects.size(), 2u);
  e.set_tool(Tool::parent_link);
  drag_canvas(e, line({130.f, 100.f}, {330.f, 100.f}));  // child 0 -> parent 1
  EXPECT_EQ(e.scene().objects[0].parent, e.scene().objects[1].name);
  EXPECT_TRUE(e.scene().objects[0].desc.amplifiers.secondary_motion.enabled);
  const std::size_t steps = e.undo_steps();
  drag_canvas(e, line({330.f, 100.f}, {130.f, 100.f}));  // 1 -> 0 would be a cycle
  EXPECT_TRUE(e.scene().objects[1].parent.empty());
  EXPECT_EQ(e.undo_steps(), steps);
  EXPECT_NE(e.status_message().find("cycle"), std::string::npos);
}

TEST(EditorAnticipation, APoseStrokeBecomesThePose) {
  Editor e;
  make_ball(e);
  e.set_tool(Tool::anticipation_pose);
  const auto pts = line({90.f, 120.f}, {170.f, 100.f}, 8);
  drag_canvas(e, pts);
  const auto& pose = e.scene().objects[0].desc.amplifiers.anticipation.pose;
  ASSERT_EQ(pose.size(), pts.size());
  EXPECT_NEAR(pose.front().x, 90.f, 1e-3f);
  EXPECT_NEAR(pose.back().y, 100.f, 1e-3f);
}

TEST(EditorBreakPoint, ClickingThePathAddsASlowPointThere) {
  Editor e;
  make_ball(e);
  Motion m;
  m.kind = MotionKind::kTranslation;
  m.translation = {{0.f, {0.f, 0.f}}, {1.f, {200.f, 0.f}}};
  ASSERT_TRUE(e.set_motion(0, m));
  const auto path = e.player()->world().path(e.player()->ids()[0]);
  ASSERT_GE(path.size(), 2u);
  const glm::vec2 mid = 0.5f * (path.front() + path.back());
  e.set_tool(Tool::break_point);
  drag_canvas(e, {mid, mid});
  const auto& sio = e.scene().objects[0].desc.amplifiers.slow_in_out;
  ASSERT_EQ(sio.slow_points.size(), 1u);
  EXPECT_NEAR(sio.slow_points[0].u, 0.5f, 0.05f);
  EXPECT_TRUE(sio.enabled);
  // Away from the path: nothing.
  drag_canvas(e, {mid + glm::vec2(0.f, 200.f), mid + glm::vec2(0.f, 200.f)});
  EXPECT_EQ(e.scene().objects[0].desc.amplifiers.slow_in_out.slow_points.size(), 1u);
}

TEST(EditorBreakPoint, ASquashBreakPointDipsTheSquashProfileThere) {
  Editor e;
  make_ball(e);
  ASSERT_TRUE(e.add_break_point(0, 0.3f, ProfileKind::squash_stretch));
  const auto& ss = e.scene().objects[0].desc.amplifiers.squash_stretch;
  EXPECT_TRUE(ss.enabled);
  EXPECT_LT(ss.profile.evaluate(0.3f), -0.5f);                              // squash at the point
  EXPECT_NEAR(ss.profile.evaluate(0.5f), Profile::bell().evaluate(0.5f), 1e-3f);  // bell elsewhere
  EXPECT_NEAR(ss.profile.evaluate(0.1f), Profile::bell().evaluate(0.1f), 0.02f);
  EXPECT_GT(ss.profile.evaluate(0.2f), 0.f);  // back above the neutral line beside it
}

TEST(EditorImport, APngBecomesASpriteObjectAtItsPixelSize) {
  test::TempDir dir("import");
  const std::string png = dir.file("ball.png");
  {
    // Signature and IHDR: 40 x 30.
    const unsigned char bytes[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R',
                                   0, 0, 0, 40, 0, 0, 0, 30, 8, 6, 0, 0, 0, 0, 0, 0, 0};
    std::ofstream(png, std::ios::binary).write(reinterpret_cast<const char*>(bytes), sizeof bytes);
  }
  Editor e;
  ASSERT_TRUE(e.import_png(png, {200.f, 100.f})) << e.status_message();
  ASSERT_EQ(e.scene().objects.size(), 1u);
  const auto& sprite = e.scene().objects[0].desc.sprite;
  ASSERT_TRUE(sprite);
  EXPECT_EQ(sprite->min, glm::vec2(180.f, 85.f));
  EXPECT_EQ(sprite->max, glm::vec2(220.f, 115.f));
  ASSERT_EQ(e.canvas_sprites().size(), 1u);
  EXPECT_EQ(e.canvas_sprites()[0].image, std::filesystem::path(png).lexically_normal().string());
  // Not a PNG: refused, named.
  const std::string bad = dir.file("bad.png");
  std::ofstream(bad) << "hello, this is text";
  EXPECT_FALSE(e.import_png(bad, {0.f, 0.f}));
  EXPECT_NE(e.status_message().find("bad.png"), std::string::npos);
  EXPECT_EQ(e.scene().objects.size(), 1u);
}

TEST(EditorView, ScrollZoomsAboutTheCursorAndRightDragPans) {
  Editor e;
  const glm::vec2 at{300.f, 200.f};
  const glm::vec2 before = e.to_canvas(at);
  e.scroll(at, 2.f);
  EXPECT_GT(e.view().scale, 1.2f * 0.9f);
  const glm::vec2 after = e.to_canvas(at);
  EXPECT_NEAR(after.x, before.x, 1e-3f);
  EXPECT_NEAR(after.y, before.y, 1e-3f);
  const glm::vec2 origin = e.view().origin;
  PointerEvent ev;
  ev.button = 1;
  ev.kind = PointerEvent::Kind::down;
  ev.position = {100.f, 100.f};
  e.pointer(ev);
  ev.kind = PointerEvent::Kind::up;
  ev.position = {150.f, 100.f};
  e.pointer(ev);
  EXPECT_NEAR(e.view().origin.x, origin.x - 50.f / e.view().scale, 1e-3f);
  EXPECT_TRUE(e.scene().strokes.empty());  // panning drew nothing
}

}  // namespace
}  // namespace toonamp::editor
