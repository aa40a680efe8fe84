#pragma once
// The editor's state behind Editor (editor.h). Internal: the sources and panel tests only.

#include <cstdint>
#include <map>
#include <memory>
#include <memory_resource>
#include <optional>
#include <string>
#include <vector>

#include "toonamp/editor/editor.h"

namespace toonamp::editor {

// One undo step: the whole document (exact, simple) and a serial naming that version.
struct Snapshot {
  io::Scene scene;
  ClipDocument clip;
  std::uint64_t serial = 0;
};

// A clip file loaded and prepared (cached per file and animation, so undo never re-reads it).
struct LoadedClip {
  std::unique_ptr<scene::ClipSource> source;
  std::unique_ptr<scene::AmplifiedClip> amplified;
  std::uint64_t version = 0;
};

// Where the curve panel's widget is (window pixels); handles map to settings through it.
struct CurveLayout {
  glm::vec2 lo{0.f, 0.f}, hi{300.f, 150.f};
};

// What a left-button drag on the canvas is doing.
enum class Gesture { none, pan, sketch, translate, rotate, pivot };

struct Editor::State {
  // --- the document and its history -----------------------------------------------------------
  io::Scene doc;
  std::string path;
  std::vector<Snapshot> history;  // history[cursor] is the last committed version of doc
  std::size_t cursor = 0;
  std::uint64_t next_serial = 1;
  std::uint64_t saved_serial = 0;
  // The saved version's content: a commit that comes back to it (a toggle and its undoing by
  // hand) takes its serial, so the document is clean again.
  io::Scene saved_doc;
  ClipDocument saved_clip;
  bool live_edit = false;  // doc or clip differs from history[cursor] (a slider, control point or handle being dragged)
  ClipDocument clip;       // the clip part of the document (history[cursor].clip unless live_edit)

  // --- playback -------------------------------------------------------------------------------
  std::unique_ptr<scene::Player> player;
  std::vector<io::SceneObject> played;  // the objects as the player's world has them now
  std::string played_dir;
  std::vector<Stroke> draw;           // canvas_strokes(): the still strokes, then the rest
  std::uint64_t draw_still_serial = 0;  // the version whose still strokes head `draw`
  std::size_t draw_still_count = 0;

  // --- the clip playing (clip.cpp) ------------------------------------------------------------
  std::map<std::string, std::shared_ptr<LoadedClip>> clip_cache;
  std::shared_ptr<LoadedClip> clip_loaded;  // the one s.clip names, or null
  std::uint64_t next_clip_version = 1;
  std::uint64_t clip_settings_version = 1;
  double clip_time = 0.0;
  ClipShow clip_show = ClipShow::side_by_side;
  CurveLayout curve;
  bool curve_drawn = false;
  std::optional<ClipHandle> clip_dragging;
  glm::vec2 clip_drag_grab{0.f};  // mouse minus handle at the press
  std::optional<std::string> clip_export_request;
  Editor::Rect clip_viewport{{0.f, 0.f}, {960.f, 720.f}};

  // --- canvas ---------------------------------------------------------------------------------
  CanvasView view;
  bool view_set_by_user = false;
  glm::vec2 window_size{1280.f, 800.f};
  float content_scale = 1.f;
  Tool tool = Tool::pen;
  float pen_width = 4.f;
  Color pen_color{0.1f, 0.1f, 0.1f, 1.f};
  float brush_radius = 14.f;
  scene::Overlays overlays;
  std::optional<std::size_t> selected;
  std::map<std::string, glm::vec2> pivots;  // per object name, until a rotation records one
  bool space_held = false;

  // The gesture in progress.
  Gesture gesture = Gesture::none;
  int gesture_button = 0;
  glm::vec2 last_window{0.f};
  double last_time = 0.0;
  float smoothed_width = 4.f;
  // (The types of Stroke::points and Motion's samples, so the gestures move straight into them.)
  std::pmr::vector<StrokePoint> sketch;  // pen, eraser, lasso, brush, link, pose: canvas points
  std::pmr::vector<TranslationSample> rec_translation;
  std::pmr::vector<RotationSample> rec_rotation;
  double rec_t0 = 0.0;
  glm::vec2 rec_start{0.f};
  float rec_last_raw_angle = 0.f, rec_angle = 0.f;

  // --- panels ---------------------------------------------------------------------------------
  std::string status;
  bool help = false;
  bool quit_prompt = false;
  bool quit = false;
  std::optional<std::string> export_request;
  double autosave_interval = 30.0;
  double dirty_time = 0.0;
  enum class FilePopup { none, open, save_as, export_gif, import_png, open_clip, bake_clip, export_clip_gif } file_popup = FilePopup::none;
  bool file_popup_pending = false;  // OpenPopup on the next draw_ui
  char path_buffer[1024] = {};
  // The Clip tab's style picker: the reference, neutral and table paths as typed, and the
  // settings' paths they were last filled from (a new clip or an undo fills them again).
  char style_paths[3][1024] = {};
  std::string style_paths_from[3];
  std::optional<Editor::Rect> icon_rects[kAmplifierCount];
  std::optional<Editor::Rect> profile_rects[2];
  std::map<std::string, Editor::Rect> control_rects;
  std::optional<Editor::Tab> show_tab;
  bool quit_after_save = false;  // the quit prompt's Save as: quit once saved
  ProfileKind break_point_kind = ProfileKind::velocity;
};

}  // namespace toonamp::editor

#include "geometry.h"

namespace toonamp::editor::detail {

using State = Editor::State;

// Makes `candidate` the document (one undo step named `what`): the playback follows — live
// (World::set_amplifiers / set_solver / set_motion / paint_roles, the animation keeps its phase)
// when only settings, motions or added paint changed, else rebuilt. Refused (document unchanged,
// status says why) if the runtime refuses the scene.
bool commit(State& s, io::Scene candidate, const std::string& what);
// Pushes the live-edited document (slider drag, control point drag) as one undo step.
void commit_live(State& s);
// Brings the playback to `target` (see commit). False with `error` if it cannot be built.
bool sync_player(State& s, const io::Scene& target, std::string& error);
// Sends object i's settings to the live world now (a slider moving).
void apply_live(State& s, std::size_t object);
// Starts a fresh history at the current document (open, new).
void reset_history(State& s);
// Brings the playing clip to `target` (loading it, or from the cache). False with `error`
// (file:line:column for a malformed file) and nothing changed if it cannot be loaded.
bool sync_clip(State& s, const ClipDocument& target, std::string& error);
// Makes `candidate` the clip document (one undo step named `what`); refused if it cannot load.
bool commit_clip(State& s, ClipDocument candidate, const std::string& what);
// What the reader accepted in a clip but the user should hear, for the status line: "" or
// "; file:line: warning: what" (the first, and how many more).
std::string warnings_note(const scene::ClipSource& source);
// The status bar along the bottom of the window (pixels): the canvas and the panels end above
// it, so a status message never moves anything.
constexpr float kStatusBarHeight = 22.f;

// The GIF export's default name for a scene saved at `scene_path`: the scene's own name with
// .gif for its extension (scene.json -> scene.gif); "scene.gif" for a never-saved document.
std::string export_gif_path(const std::string& scene_path);
// The clip sidecar saved beside a scene file: <scene>.clip.json.
std::string clip_sidecar_path(const std::string& scene_path);
// Writes / reads the sidecar ({"toonamp_clip": 1, ...}); with no clip (empty path) write removes
// any sidecar instead, and throws std::runtime_error naming the file when it cannot write. read
// gives nullopt when there is none, and fails with the kParse Status (file:line:column) of a bad
// one or the kIo Status of one that cannot be read.
void write_clip_sidecar(const std::string& scene_path, const ClipDocument& clip);
Status read_clip_sidecar(const std::string& scene_path, std::optional<ClipDocument>& out);

// The object's box at rest (strokes and sprite), canvas pixels.
Box rest_box(const io::SceneObject& object);
// Where the object's lattice is now (falls back to the rest box).
Box current_box(const State& s, std::size_t object);
// The topmost object under a canvas point.
std::optional<std::size_t> object_at(const State& s, glm::vec2 canvas);
// A fresh object name ("object 1", "ball 2" ...) no object has.
std::string unique_name(const io::Scene& scene, const std::string& stem);

}  // namespace toonamp::editor::detail
