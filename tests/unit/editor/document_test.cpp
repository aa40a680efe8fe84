// The document: undo / redo by snapshots, atomic save, open with located errors, autosave, quit.

#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "editor_test_util.h"
#include "io_status.h"

namespace toonamp::editor {
namespace {

using test::drag_canvas;
using test::line;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Runs a sequence of actions covering every kind of document step; returns the scene's JSON
// after each (index 0: before any).
std::vector<std::string> author(Editor& e) {
  std::vector<std::string> states = {io::to_scene_json(e.scene())};
  auto keep = [&] { states.push_back(io::to_scene_json(e.scene())); };
  e.set_tool(Tool::pen);
  drag_canvas(e, line({100.f, 100.f}, {160.f, 100.f}));
  keep();
  drag_canvas(e, line({100.f, 130.f}, {160.f, 130.f}));
  keep();
  drag_canvas(e, line({400.f, 300.f}, {460.f, 300.f}));
  keep();
  e.set_tool(Tool::eraser);
  drag_canvas(e, line({430.f, 280.f}, {430.f, 320.f}));
  keep();
  e.set_tool(Tool::lasso);
  drag_canvas(e, test::box_loop({80.f, 80.f}, {180.f, 150.f}));
  keep();
  Motion m;
  m.kind = MotionKind::kTranslation;
  m.translation = {{0.f, {0.f, 0.f}}, {0.5f, {120.f, -40.f}}, {1.f, {240.f, 0.f}}};
  EXPECT_TRUE(e.set_motion(0, m));
  keep();
  EXPECT_TRUE(e.toggle_amplifier(Amplifier::squash_stretch));
  keep();
  EXPECT_TRUE(e.toggle_amplifier(Amplifier::follow_through));
  keep();
  EXPECT_TRUE(e.sketch_profile(0, ProfileKind::squash_stretch, line({0.f, -0.5f}, {1.f, 0.5f})));
  keep();
  EXPECT_TRUE(e.paint_brush(0, NodeRole::kRigid, line({100.f, 100.f}, {160.f, 100.f}), 10.f));
  keep();
  EXPECT_TRUE(e.add_break_point(0, 0.3f));
  keep();
  EXPECT_TRUE(e.set_anticipation_pose(0, line({90.f, 115.f}, {170.f, 110.f}, 5)));
  keep();
  AmplifierSettings a = e.scene().objects[0].desc.amplifiers;
  a.staging.enabled = true;
  a.staging.density = 9;
  EXPECT_TRUE(e.set_amplifiers(0, a));
  keep();
  return states;
}

TEST(EditorUndo, UndoToEmptyAndRedoGivesExactlyTheSameScene) {
  Editor e;
  const std::vector<std::string> states = author(e);
  ASSERT_EQ(e.undo_steps(), states.size() - 1);
  // Every step was a real change.
  for (std::size_t i = 1; i < states.size(); ++i) EXPECT_NE(states[i], states[i - 1]) << "step " << i;
  for (std::size_t i = states.size() - 1; i-- > 0;) {
    ASSERT_TRUE(e.undo());
    EXPECT_EQ(io::to_scene_json(e.scene()), states[i]) << "undo to step " << i;
  }
  EXPECT_FALSE(e.undo());
  EXPECT_EQ(e.scene(), io::Scene{});
  for (std::size_t i = 1; i < states.size(); ++i) {
    ASSERT_TRUE(e.redo());
    EXPECT_EQ(io::to_scene_json(e.scene()), states[i]) << "redo to step " << i;
  }
  EXPECT_FALSE(e.redo());
  // And the playback follows the document: the object plays with its settings.
  ASSERT_EQ(e.player()->ids().size(), 1u);
  EXPECT_EQ(*e.player()->world().amplifiers(e.player()->ids()[0]), e.scene().objects[0].desc.amplifiers);
}

TEST(EditorUndo, ANewActionDropsTheRedoBranch) {
  Editor e;
  e.add_stroke(Stroke{{{{1.f, 1.f}, 2.f}}, {}});
  e.add_stroke(Stroke{{{{2.f, 2.f}, 2.f}}, {}});
  ASSERT_TRUE(e.undo());
  EXPECT_EQ(e.redo_steps(), 1u);
  e.add_stroke(Stroke{{{{3.f, 3.f}, 2.f}}, {}});
  EXPECT_EQ(e.redo_steps(), 0u);
  EXPECT_FALSE(e.redo());
  ASSERT_EQ(e.scene().strokes.size(), 2u);
  EXPECT_EQ(e.scene().strokes[1].points[0].position, glm::vec2(3.f, 3.f));
}

TEST(EditorFile, SaveIsAtomicAndAFailedSaveLosesNothing) {
  test::TempDir dir("save");
  Editor e;
  author(e);
  const std::string file = dir.file("scene.json");
  std::string error;
  ASSERT_TRUE(e.save(file, error)) << error;
  EXPECT_FALSE(e.dirty());
  EXPECT_EQ(e.path(), file);
  EXPECT_EQ(toonamp::test::load_scene_file(file), e.scene());
  // No temporary left beside it.
  std::size_t entries = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) entries += entry.is_regular_file();
  EXPECT_EQ(entries, 1u);

  const std::string saved = slurp(file);
  e.add_stroke(Stroke{{{{5.f, 5.f}, 2.f}}, {}});
  ASSERT_TRUE(e.dirty());
  const io::Scene before = e.scene();
  EXPECT_FALSE(e.save(dir.file("no/such/folder/scene.json"), error));
  EXPECT_FALSE(error.empty());
  EXPECT_EQ(e.scene(), before);
  EXPECT_TRUE(e.dirty());
  EXPECT_EQ(e.path(), file);
  EXPECT_EQ(slurp(file), saved);
  // Undo still works after the failure.
  EXPECT_TRUE(e.undo());
  EXPECT_FALSE(e.dirty());  // back at the saved version
}

// A change and its undoing by hand (an amplifier toggled on and off, a foot lock switched twice)
// bring the saved content back: the document is clean again, while the two steps stay in the
// history. A real change after them is dirty.
TEST(EditorFile, AToggleAndItsUndoingByHandLeaveTheDocumentClean) {
  test::TempDir dir("noop");
  Editor e;
  author(e);
  e.select(0);
  std::string error;
  ASSERT_TRUE(e.save(dir.file("scene.json"), error)) << error;
  ASSERT_FALSE(e.dirty());
  const std::size_t steps = e.undo_steps();
  ASSERT_TRUE(e.toggle_amplifier(Amplifier::arcs));
  EXPECT_TRUE(e.dirty());
  ASSERT_TRUE(e.toggle_amplifier(Amplifier::arcs));
  EXPECT_FALSE(e.dirty()) << "arcs on and off again";
  EXPECT_EQ(e.undo_steps(), steps + 2);
  ASSERT_TRUE(e.undo());
  EXPECT_TRUE(e.dirty()) << "undone to arcs on";
  ASSERT_TRUE(e.redo());
  EXPECT_FALSE(e.dirty());
  e.add_stroke(Stroke{{{{5.f, 5.f}, 2.f}}, {}});
  EXPECT_TRUE(e.dirty());
}

TEST(EditorFile, OpenOfAMalformedFileSaysWhereAndKeepsTheDocument) {
  test::TempDir dir("open");
  const std::string bad = dir.file("bad.json");
  std::ofstream(bad) << "{\n  \"toonamp\": 1,\n  \"strokes\": [ { \"points\": [[1, 2], [3, oops]] } ]\n}\n";
  Editor e;
  e.add_stroke(Stroke{{{{5.f, 5.f}, 2.f}}, {}});
  const io::Scene before = e.scene();
  std::string error;
  EXPECT_FALSE(e.open(bad, error));
  // file:line:column: message
  ASSERT_EQ(error.rfind(bad + ":3:", 0), 0u) << error;
  EXPECT_TRUE(std::regex_search(error.substr(bad.size()), std::regex(R"(^:3:[0-9]+: .+)"))) << error;
  EXPECT_EQ(e.scene(), before);
  EXPECT_TRUE(e.path().empty());
  EXPECT_EQ(e.undo_steps(), 1u);
}

TEST(EditorFile, OpenReplacesTheDocumentAndStartsAFreshHistory) {
  test::TempDir dir("reopen");
  const std::string file = dir.file("scene.json");
  io::Scene scene;
  scene.strokes.push_back(Stroke{{{{5.f, 5.f}, 2.f}, {{50.f, 5.f}, 2.f}}, {}});
  io::SceneObject o;
  o.name = "ball";
  o.desc.strokes.push_back(Stroke{{{{100.f, 100.f}, 3.f}, {{140.f, 120.f}, 3.f}}, {}});
  scene.objects.push_back(o);
  ASSERT_TRUE(io::save_scene(file, scene).ok());
  Editor e;
  e.add_stroke(Stroke{{{{1.f, 1.f}, 2.f}}, {}});
  std::string error;
  ASSERT_TRUE(e.open(file, error)) << error;
  EXPECT_EQ(e.scene(), scene);
  EXPECT_FALSE(e.dirty());
  EXPECT_EQ(e.undo_steps(), 0u);
  EXPECT_EQ(e.player()->ids().size(), 1u);
}

TEST(EditorFile, AutosaveWritesAfterTheDirtyInterval) {
  test::TempDir dir("autosave");
  Editor e;
  const std::string file = dir.file("scene.json");
  std::string error;
  ASSERT_TRUE(e.save(file, error)) << error;
  EXPECT_EQ(e.autosave_path(), file + ".autosave");
  e.set_autosave_interval(0.5);
  e.update(1.0);  // clean: nothing to write
  EXPECT_FALSE(std::filesystem::exists(e.autosave_path()));
  e.add_stroke(Stroke{{{{5.f, 5.f}, 2.f}}, {}});
  e.update(0.3);
  EXPECT_FALSE(std::filesystem::exists(e.autosave_path()));
  e.update(0.3);
  ASSERT_TRUE(std::filesystem::exists(e.autosave_path()));
  EXPECT_EQ(toonamp::test::load_scene_file(e.autosave_path()), e.scene());
  EXPECT_TRUE(e.dirty());  // an autosave is not a save
  EXPECT_NE(toonamp::test::load_scene_file(file), e.scene());
}

TEST(EditorFile, AutosaveOfANeverSavedDocumentGoesToTheCache) {
  test::TempDir dir("cache");
  const char* old = std::getenv("XDG_CACHE_HOME");
  const std::string keep = old ? old : "";
  setenv("XDG_CACHE_HOME", dir.path().c_str(), 1);
  Editor e;
  EXPECT_EQ(e.autosave_path(), dir.file("toonamp/autosave.json"));
  e.add_stroke(Stroke{{{{5.f, 5.f}, 2.f}}, {}});
  std::string error;
  EXPECT_TRUE(e.autosave_now(error)) << error;
  EXPECT_EQ(toonamp::test::load_scene_file(dir.file("toonamp/autosave.json")), e.scene());
  if (old) setenv("XDG_CACHE_HOME", keep.c_str(), 1);
  else unsetenv("XDG_CACHE_HOME");
}

TEST(EditorQuit, CleanQuitsAtOnceDirtyAsks) {
  Editor clean;
  clean.request_quit();
  EXPECT_TRUE(clean.wants_quit());
  EXPECT_FALSE(clean.quit_prompt_open());

  Editor e;
  e.add_stroke(Stroke{{{{5.f, 5.f}, 2.f}}, {}});
  e.request_quit();
  EXPECT_FALSE(e.wants_quit());
  EXPECT_TRUE(e.quit_prompt_open());
  std::string error;
  EXPECT_TRUE(e.answer_quit_prompt(Editor::QuitAnswer::cancel, error));
  EXPECT_FALSE(e.wants_quit());
  EXPECT_FALSE(e.quit_prompt_open());
  // Save without a file fails and does not quit.
  e.request_quit();
  EXPECT_FALSE(e.answer_quit_prompt(Editor::QuitAnswer::save, error));
  EXPECT_FALSE(error.empty());
  EXPECT_FALSE(e.wants_quit());
  EXPECT_TRUE(e.quit_prompt_open());
  EXPECT_TRUE(e.answer_quit_prompt(Editor::QuitAnswer::discard, error));
  EXPECT_TRUE(e.wants_quit());
}

TEST(EditorQuit, SaveAndQuitWritesTheFile) {
  test::TempDir dir("quit");
  Editor e;
  std::string error;
  ASSERT_TRUE(e.save(dir.file("a.json"), error));
  e.add_stroke(Stroke{{{{5.f, 5.f}, 2.f}}, {}});
  e.request_quit();
  ASSERT_TRUE(e.quit_prompt_open());
  EXPECT_TRUE(e.answer_quit_prompt(Editor::QuitAnswer::save, error)) << error;
  EXPECT_TRUE(e.wants_quit());
  EXPECT_EQ(toonamp::test::load_scene_file(dir.file("a.json")), e.scene());
}

TEST(EditorExport, ARequestIsTakenOnce) {
  Editor e;
  EXPECT_FALSE(e.take_export_request());
  e.request_export("/tmp/out.gif");
  const auto r = e.take_export_request();
  ASSERT_TRUE(r);
  EXPECT_EQ(*r, "/tmp/out.gif");
  EXPECT_FALSE(e.take_export_request());
  e.export_finished(false, "disk full");
  EXPECT_NE(e.status_message().find("disk full"), std::string::npos);
}

}  // namespace
}  // namespace toonamp::editor
