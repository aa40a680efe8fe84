// toonamp::imgui driven headless: simulated mouse drags over the widgets change the settings in
// the direction and by the amount the pointer moved; frames without input change nothing.

#include <algorithm>
#include <set>

#include <gtest/gtest.h>

#include "headless.h"

namespace toonamp::imgui {
namespace {

using test::Headless;
using test::Placed;
using test::Recorder;

// The panel with everything a game would show, its last result kept.
struct PanelUnderTest {
  AmplifierSettings settings;
  SolverSettings solver;
  Recorder rec;
  bool changed = false;
  int changed_frames = 0;
  std::function<void()> body() {
    return [this] {
      rec.begin();
      AmplifierPanel panel;
      panel.solver = &solver;
      panel.tracking = &rec.tracking;
      changed = edit(settings, panel);
      changed_frames += changed ? 1 : 0;
    };
  }
};

TEST(ImGuiWidgets, DraggingTheSquashStrengthSliderRightRaisesItAndSaysSo) {
  Headless gui;
  PanelUnderTest p;
  for (int i = 0; i < 2; ++i) gui.frame(p.body());
  ASSERT_TRUE(p.rec.placed.count("strength##ss"));
  EXPECT_FLOAT_EQ(p.settings.squash_stretch.strength, 0.35f);
  const AmplifierSettings before = p.settings;

  // From 40 % of the slider's frame (right of the default 0.35: the press sets the value under
  // the pointer) to 80 %, in small moves.
  std::vector<ImVec2> path;
  for (int k = 0; k <= 8; ++k) path.push_back(p.rec.on_slider("strength##ss", 0.4f + 0.4f * float(k) / 8.f));
  float last = p.settings.squash_stretch.strength;
  int frames = 0;
  auto body = p.body();
  const std::set<std::string> finished = p.rec.finished_in_drag(gui, path, [&] {
    body();
    ++frames;
    const float now = p.settings.squash_stretch.strength;
    EXPECT_GE(now, last) << "frame " << frames;  // it only ever follows the pointer rightwards
    last = now;
  });
  EXPECT_NEAR(p.settings.squash_stretch.strength, 0.8f, 0.04f);  // where the pointer let go
  EXPECT_GE(p.changed_frames, 5);  // most moves changed it, and each such frame said so
  // The release ends one gesture (an undo step), the slider's.
  EXPECT_EQ(finished, std::set<std::string>{"strength##ss"});
  // Nothing else moved.
  AmplifierSettings expected = before;
  expected.squash_stretch.strength = p.settings.squash_stretch.strength;
  EXPECT_EQ(p.settings, expected);
  EXPECT_EQ(p.solver, SolverSettings{});
}

TEST(ImGuiWidgets, SlidersClampToTheirEnds) {
  Headless gui;
  PanelUnderTest p;
  for (int i = 0; i < 2; ++i) gui.frame(p.body());
  // Far past the right end, then far past the left end of the same slider.
  gui.drag({p.rec.on_slider("min speed##sio", 0.5f), p.rec.on_slider("min speed##sio", 3.f)}, p.body());
  EXPECT_FLOAT_EQ(p.settings.slow_in_out.min_speed, 1.f);
  gui.drag({p.rec.on_slider("min speed##sio", 0.5f), p.rec.on_slider("min speed##sio", -3.f)}, p.body());
  EXPECT_FLOAT_EQ(p.settings.slow_in_out.min_speed, 0.01f);
}

TEST(ImGuiWidgets, FramesWithoutAPressChangeNothingEvenOverASliderOrOutOfRange) {
  Headless gui;
  PanelUnderTest p;
  // Values a slider cannot reach stay as they are until that slider is moved.
  p.settings.staging.enabled = true;
  p.settings.staging.threshold = 5000.f;     // slider: 0 .. 2000
  p.settings.squash_stretch.strength = -2.f;  // slider: 0 .. 1
  p.settings.slow_in_out.slow_points = {{0.3f, 0.5f, 0.1f}};
  p.settings.anticipation.pose = {{0.f, 0.f}, {10.f, 0.f}};
  p.solver.damping = 3.f;
  const AmplifierSettings before = p.settings;
  const SolverSettings solver_before = p.solver;
  gui.frame(p.body());
  ASSERT_TRUE(p.rec.placed.count("strength##ss"));
  ASSERT_TRUE(p.rec.placed.count("threshold##stg"));
  // Hover over a slider, then over the profile widget, many frames: no press.
  for (const ImVec2 at : {p.rec.on_slider("strength##ss", 0.5f), p.rec.placed.at("threshold##stg").centre(),
                          p.rec.placed.at("profile##ss").centre()}) {
    Headless::mouse_at(at);
    for (int i = 0; i < 4; ++i) {
      gui.frame(p.body());
      EXPECT_FALSE(p.changed);
      EXPECT_FALSE(p.rec.tracking.finished);
    }
  }
  EXPECT_EQ(p.changed_frames, 0);
  EXPECT_EQ(p.settings, before);
  EXPECT_EQ(p.solver, solver_before);
}

TEST(ImGuiWidgets, EverySectionDrawsEverySettingWhenOpen) {
  Headless gui;
  PanelUnderTest p;
  // Every amplifier on: every section but time warp starts open.
  AmplifierSettings& a = p.settings;
  a.squash_stretch.enabled = a.slow_in_out.enabled = a.follow_through.enabled = a.arcs.enabled = true;
  a.secondary_motion.enabled = a.anticipation.enabled = a.staging.enabled = true;
  for (int i = 0; i < 2; ++i) gui.frame(p.body());
  const std::set<std::string> drawn(p.rec.order.begin(), p.rec.order.end());
  for (const char* label :
       {"on##ss", "strength##ss", "full stretch at##ss", "profile##ss", "on##sio", "min speed##sio",
        "control point##sio", "profile##sio", "on##ft", "stiffness##ft", "region width##solver",
        "damping##solver", "fold guard##solver", "top speed##solver", "on##arcs", "strength##arcs",
        "on##sec", "on##ant", "strength##ant", "distance##ant", "angle##ant", "lead##ant", "on##stg",
        "threshold##stg", "density##stg", "length##stg", "width##stg", "jitter##stg", "seed##stg"})
    EXPECT_TRUE(drawn.count(label)) << label;
  EXPECT_FALSE(drawn.count("lag##tw"));  // time warp starts closed
  // Its header opens it.
  ASSERT_TRUE(p.rec.placed.count("Time warp"));
  gui.click(p.rec.placed.at("Time warp").centre(), p.body());
  gui.frame(p.body());
  const std::set<std::string> after(p.rec.order.begin(), p.rec.order.end());
  EXPECT_TRUE(after.count("on##tw"));
  EXPECT_TRUE(after.count("lag##tw"));
  EXPECT_EQ(p.changed_frames, 0);  // opening a section is not an edit
}

// The caller's own lines come at the end of each open section, after its last control, and
// never for a closed one.
TEST(ImGuiWidgets, TheCallersExtrasEndEachOpenSection) {
  Headless gui;
  AmplifierSettings a;
  a.arcs.enabled = true;  // open at first, as squash & stretch and slow-in / slow-out always are
  Recorder rec;
  std::vector<std::pair<Section, std::string>> extras;  // each section, and the control before it
  auto body = [&] {
    rec.begin();
    extras.clear();
    AmplifierPanel panel;
    panel.tracking = &rec.tracking;
    panel.profiles = false;  // each section then ends with a slider of its own
    panel.more = [&](Section which) { extras.emplace_back(which, rec.order.back()); };
    edit(a, panel);
  };
  for (int i = 0; i < 2; ++i) gui.frame(body);
  const std::vector<std::pair<Section, std::string>> expected{{Section::squash_stretch, "full stretch at##ss"},
                                                              {Section::slow_in_out, "control point##sio"},
                                                              {Section::arcs, "strength##arcs"}};
  EXPECT_EQ(extras, expected);
}

TEST(ImGuiWidgets, ClickingTheOnBoxTogglesTheAmplifier) {
  Headless gui;
  PanelUnderTest p;
  for (int i = 0; i < 2; ++i) gui.frame(p.body());
  ASSERT_FALSE(p.settings.squash_stretch.enabled);
  const ImVec2 box = p.rec.placed.at("on##ss").centre();
  bool finished = false;
  auto body = p.body();
  gui.click(box, [&] {
    body();
    finished = finished || p.rec.tracking.finished;
  });
  EXPECT_TRUE(p.settings.squash_stretch.enabled);
  EXPECT_EQ(p.changed_frames, 1);
  EXPECT_TRUE(finished);
  gui.click(box, p.body());
  EXPECT_FALSE(p.settings.squash_stretch.enabled);
  EXPECT_EQ(p.changed_frames, 2);
}

TEST(ImGuiWidgets, IntegerSlidersReachTheirLimits) {
  Headless gui;
  StagingSettings staging;
  LatticeSettings lattice;
  SolverSettings solver;
  Recorder rec;
  auto body = [&] {
    rec.begin();
    edit(staging, &rec.tracking);
    edit(lattice, &rec.tracking);
    edit(solver, &rec.tracking);
  };
  for (int i = 0; i < 2; ++i) gui.frame(body);
  gui.drag({rec.on_slider("density##stg", 0.1f), rec.on_slider("density##stg", 2.f)}, body);
  EXPECT_EQ(staging.density, kMaxTrails);
  gui.drag({rec.on_slider("resolution##lattice", 0.5f), rec.on_slider("resolution##lattice", -1.f)}, body);
  EXPECT_EQ(lattice.resolution, 2);
  gui.drag({rec.on_slider("region width##solver", 0.1f), rec.on_slider("region width##solver", 2.f)}, body);
  EXPECT_EQ(solver.region_half_width, kMaxRegionHalfWidth);
  EXPECT_EQ(staging.length, StagingSettings{}.length);  // the others untouched
  EXPECT_EQ(lattice.margin, LatticeSettings{}.margin);
}

TEST(ImGuiWidgets, BreakPointsCanBeEditedAndCleared) {
  Headless gui;
  SlowInOutSettings s;
  s.slow_points = {{0.3f, 0.5f, 0.1f}, {0.7f, 0.5f, 0.1f}};
  Recorder rec;
  auto body = [&] {
    rec.begin();
    edit(s, &rec.tracking, false);
  };
  for (int i = 0; i < 2; ++i) gui.frame(body);
  EXPECT_FALSE(rec.placed.count("depth##sp"));  // the list starts closed
  gui.click(rec.placed.at("break-points##sio").centre(), body);
  gui.frame(body);
  ASSERT_TRUE(rec.placed.count("depth##sp"));
  // Both points' sliders share a label (under their own IDs): the second one is recorded last.
  gui.drag({rec.on_slider("depth##sp", 0.5f), rec.on_slider("depth##sp", 2.f)}, body);
  ASSERT_EQ(s.slow_points.size(), 2u);
  EXPECT_FLOAT_EQ(s.slow_points[1].depth, 1.f);
  EXPECT_FLOAT_EQ(s.slow_points[0].depth, 0.5f);
  gui.click(rec.placed.at("clear##sio").centre(), body);
  EXPECT_TRUE(s.slow_points.empty());
}

// --- the profile widget -----------------------------------------------------------------------

struct ProfileUnderTest {
  Profile profile = Profile::bell();
  float control_point = 0.5f;
  bool with_control_point = false;
  float lowest = -1.f;
  Recorder rec;
  int changed_frames = 0;
  std::function<void()> body() {
    return [this] {
      rec.begin();
      ProfileOptions o;
      o.id = "curve";
      o.size = ImVec2(300.f, 120.f);
      o.lowest = lowest;
      o.control_point = with_control_point ? &control_point : nullptr;
      o.tracking = &rec.tracking;
      changed_frames += edit(profile, o) ? 1 : 0;
    };
  }
  // The plot's screen point of (u, value): u left to right, value from `lowest` (bottom) to 1.
  ImVec2 at(float u, float v) const {
    const test::Placed& p = rec.placed.at("curve");
    return {p.min.x + u * (p.max.x - p.min.x), p.max.y - (v - lowest) / (1.f - lowest) * (p.max.y - p.min.y)};
  }
};

TEST(ImGuiProfile, DraggingAKnotDownLowersTheCurveThere) {
  Headless gui;
  ProfileUnderTest p;
  for (int i = 0; i < 2; ++i) gui.frame(p.body());
  ASSERT_TRUE(p.rec.placed.count("curve"));
  const Placed& plot = p.rec.placed.at("curve");
  EXPECT_FLOAT_EQ(plot.max.x - plot.min.x, 300.f);
  EXPECT_FLOAT_EQ(plot.max.y - plot.min.y, 120.f);
  const Profile bell = Profile::bell();
  ASSERT_EQ(bell.knots.size(), 9u);
  const ProfileKnot k = bell.knots[2];  // u = 0.25, value 0.5
  EXPECT_EQ(p.changed_frames, 0);
  // Down by a quarter of the plot's height: value 0.5 - 0.25 * 2 = 0.
  std::vector<ImVec2> path;
  for (int s = 0; s <= 5; ++s) path.push_back(p.at(k.u, k.value - 0.5f * float(s) / 5.f));
  const std::set<std::string> finished = p.rec.finished_in_drag(gui, path, p.body());
  EXPECT_EQ(finished, std::set<std::string>{"knot moved"});
  ASSERT_EQ(p.profile.knots.size(), 9u);
  EXPECT_NEAR(p.profile.knots[2].value, 0.f, 1e-3f);
  EXPECT_NEAR(p.profile.knots[2].u, 0.25f, 1e-3f);  // straight down: u kept
  for (std::size_t j = 0; j < 9; ++j) {
    if (j == 2) continue;
    EXPECT_EQ(p.profile.knots[j], bell.knots[j]) << j;
  }
  EXPECT_NEAR(p.profile.evaluate(0.25f), 0.f, 1e-3f);
  EXPECT_LT(p.profile.evaluate(0.2f), bell.evaluate(0.2f));
  EXPECT_GE(p.changed_frames, 4);
  // A second, empty frame: nothing more.
  const Profile after = p.profile;
  const int frames = p.changed_frames;
  gui.frame(p.body());
  EXPECT_EQ(p.profile, after);
  EXPECT_EQ(p.changed_frames, frames);
}

TEST(ImGuiProfile, AMiddleKnotStaysBetweenItsNeighboursAndTheEndsKeepTheirPlace) {
  Headless gui;
  ProfileUnderTest p;
  for (int i = 0; i < 2; ++i) gui.frame(p.body());
  const Profile bell = Profile::bell();
  // Knot 2 dragged far right: it stops short of knot 3 (u = 0.375).
  gui.drag({p.at(bell.knots[2].u, bell.knots[2].value), p.at(0.9f, bell.knots[2].value)}, p.body());
  EXPECT_GT(p.profile.knots[2].u, 0.3f);
  EXPECT_LT(p.profile.knots[2].u, bell.knots[3].u);
  // The last knot (u = 1, on the plot's right edge: pressed just inside) dragged left and up:
  // only its value changes, clamped to the top.
  gui.drag({ImVec2(p.at(1.f, 0.f).x - 1.5f, p.at(1.f, 0.f).y), p.at(0.8f, 1.5f)}, p.body());
  EXPECT_FLOAT_EQ(p.profile.knots[8].u, 1.f);
  EXPECT_FLOAT_EQ(p.profile.knots[8].value, 1.f);
}

TEST(ImGuiProfile, SketchingALineSetsAFlatCurveThere) {
  Headless gui;
  ProfileUnderTest p;
  for (int i = 0; i < 2; ++i) gui.frame(p.body());
  std::vector<ImVec2> line;
  for (int s = 0; s <= 20; ++s) line.push_back(p.at(0.02f + 0.96f * float(s) / 20.f, 0.5f));
  const std::set<std::string> finished = p.rec.finished_in_drag(gui, line, p.body());
  EXPECT_EQ(p.changed_frames, 1);  // the fit happens once, at the release
  EXPECT_EQ(finished, std::set<std::string>{"profile sketched"});
  for (float u : {0.f, 0.1f, 0.5f, 0.9f, 1.f}) EXPECT_NEAR(p.profile.evaluate(u), 0.5f, 0.02f) << u;
}

TEST(ImGuiProfile, TheControlPointDragsAlongTheCurveBeforeAnyKnot) {
  Headless gui;
  ProfileUnderTest p;
  p.with_control_point = true;
  p.lowest = 0.f;  // a speed
  for (int i = 0; i < 2; ++i) gui.frame(p.body());
  // It sits on the bell's top (u = 0.5, value 1), where a knot is too: the control point wins.
  std::vector<ImVec2> path;
  for (int s = 0; s <= 3; ++s) path.push_back(p.at(0.5f + 0.1f * float(s), 1.f));
  const std::set<std::string> finished = p.rec.finished_in_drag(gui, path, p.body());
  EXPECT_NEAR(p.control_point, 0.8f, 1e-3f);
  EXPECT_EQ(p.profile, Profile::bell());
  EXPECT_EQ(finished, std::set<std::string>{"control point moved"});
}

TEST(ImGuiProfile, ShapeButtonsSetTheBuiltInShapes) {
  Headless gui;
  ProfileUnderTest p;
  for (int i = 0; i < 2; ++i) gui.frame(p.body());
  gui.click(p.rec.placed.at("flat").centre(), p.body());
  EXPECT_EQ(p.profile, Profile::flat(1.f));
  EXPECT_EQ(p.changed_frames, 1);
  gui.click(p.rec.placed.at("ramp").centre(), p.body());
  EXPECT_EQ(p.profile, Profile::ramp(0.f, 1.f));
  gui.click(p.rec.placed.at("bell").centre(), p.body());
  EXPECT_EQ(p.profile, Profile::bell());
  EXPECT_EQ(p.changed_frames, 3);
  gui.click(p.rec.placed.at("bell").centre(), p.body());  // already a bell: no change
  EXPECT_EQ(p.changed_frames, 3);
}

// --- a live object ----------------------------------------------------------------------------

TEST(ImGuiObject, EditObjectHandsTheChangesToTheWorld) {
  Headless gui;
  World world;
  ObjectDesc desc;
  desc.amplifiers.follow_through.enabled = true;  // its section (and the solver's) open
  ObjectId id;
  ASSERT_TRUE(world.create_object(desc, id).ok());
  Recorder rec;
  Status status;
  bool changed = false;
  int changed_frames = 0;
  auto body = [&] {
    rec.begin();
    status = edit_object(world, id, &changed, &rec.tracking);
    changed_frames += changed ? 1 : 0;
  };
  for (int i = 0; i < 2; ++i) gui.frame(body);
  EXPECT_TRUE(status.ok());
  EXPECT_EQ(changed_frames, 0);
  EXPECT_EQ(*world.amplifiers(id), desc.amplifiers);
  gui.drag({rec.on_slider("strength##ss", 0.35f), rec.on_slider("strength##ss", 1.5f)}, body);
  EXPECT_FLOAT_EQ(world.amplifiers(id)->squash_stretch.strength, 1.f);
  EXPECT_GE(changed_frames, 1);
  gui.drag({rec.on_slider("damping##solver", 0.2f), rec.on_slider("damping##solver", -1.f)}, body);
  EXPECT_FLOAT_EQ(world.solver(id)->damping, 0.f);
  EXPECT_TRUE(status.ok());
  // The world steps on with them.
  world.step(1.f / 60.f);
  EXPECT_FLOAT_EQ(world.amplifiers(id)->squash_stretch.strength, 1.f);

  // A handle that names nothing: kNotFound, and the world is untouched.
  ASSERT_TRUE(world.destroy_object(id).ok());
  gui.frame(body);
  EXPECT_EQ(status.code(), StatusCode::kNotFound);
  EXPECT_NE(status.message().find("edit_object"), std::string::npos);
  EXPECT_FALSE(changed);
  gui.frame([&] { status = edit_object(world, ObjectId{}); });
  EXPECT_EQ(status.code(), StatusCode::kNotFound);
}

}  // namespace
}  // namespace toonamp::imgui
