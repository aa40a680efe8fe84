#pragma once
// The editor's core: the document, the tools, undo, and the Dear ImGui panels — everything
// but the window and the GPU (engine/platform and engine/render do those). Panels are plain
// ImGui calls over this state, so tests run them with no window (ImGui's null backend).
//
// The shell (engine/app/toonamp_editor.cpp) each frame: feeds input, calls ImGui::NewFrame,
// update(dt), draw_ui(), ImGui::Render, then draws canvas_strokes()/canvas_sprites() under
// the ImGui draw data. After the frame it fulfils take_export_request() (renders the GIF with
// scene::Player over scene(), sprites resolved against scene_dir()) and closes the window when
// wants_quit().
//
// Keys: draw_ui reads io.KeysDown[] indexed by GLFW key codes (what imgui_impl_glfw 1.86 writes:
// letters are their upper-case ASCII code, space 32, Escape 256, Delete 261, F1 290) and
// io.KeyCtrl / io.KeyShift. Shortcuts are ignored while ImGui has a text field active.
//
// The document is an io::Scene; every document action below is one undo step (a snapshot of the
// Scene). Everything the panels do is also a public method here, so tests and scripts can drive
// the editor without pixels.
//
// Clips (BVH / glTF, the second paper's §3.4 curve interface): open_clip loads one
// beside the scene; the Clip tab and the three-handle curve panel set its ClipSettings, which
// are part of every undo step (Snapshot holds the scene and the clip) and are saved next to the
// scene (<scene>.clip.json, see save()). The shell draws the clip in the canvas from clip_view().

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

#include "toonamp/io/scene.h"
#include "toonamp/scene/clip.h"
#include "toonamp/scene/player.h"
#include "toonamp/stroke.h"

namespace toonamp::editor {

// A pointer event on the canvas, in window pixels (y down), with the real input timestamp.
struct PointerEvent {
  enum class Kind { down, move, up } kind = Kind::move;
  glm::vec2 position{0.f};
  double time = 0.0;       // seconds, from the window system (glfwGetTime)
  float pressure = -1.f;   // tablet pressure in [0,1]; < 0: none (the pen uses speed instead)
  int button = 0;          // 0 left, 1 right, 2 middle
};

// How the canvas maps to the window: window = (canvas - origin) * scale.
struct CanvasView {
  glm::vec2 origin{0.f};
  float scale = 1.f;
};

// The canvas tools (Tools tab). Left-button drags go to the current tool; middle or right drag,
// or a left drag with space held, pans whatever the tool.
enum class Tool {
  pen,                // draw still strokes
  eraser,             // remove the strokes the drag touches
  lasso,              // encircle still strokes: they become a new object
  select,             // click an object; its radial menu records translate / rotate, moves the pivot
  rigid_brush,        // paint the selected object's rigid region (follow-through)
  stationary_brush,   // paint the selected object's stationary region
  parent_link,        // a stroke from a child object to its parent (secondary motion)
  anticipation_pose,  // a stroke that becomes the selected object's anticipation pose
  break_point,        // click the selected object's path: an extra slow-in/out point there
};
const char* tool_name(Tool tool);

// The seven amplifier icons along the top of the canvas, in the paper's order.
enum class Amplifier {
  squash_stretch,
  arcs,
  anticipation,
  follow_through,
  secondary_motion,
  slow_in_out,
  staging,
};
inline constexpr int kAmplifierCount = 7;
const char* amplifier_name(Amplifier amplifier);

// Which motion-profile widget (bottom of the canvas).
enum class ProfileKind { velocity, squash_stretch };

// The radial menu's parts around the selected object: drag translate or rotate to record that
// motion, drag the pivot to move it; with follow-through on, two more icons pick the brushes.
enum class RadialHandle { translate, rotate, pivot, rigid_brush, stationary_brush };

// The curve panel's three arrow handles (paper §3.4, Fig. 3): on a curve whose X axis is time and
// Y axis the amount of change. amplitude (Y drag): the exaggeration coefficient C of the
// extremes; time (X drag): the time shift near the extremes (right slows down so the extreme
// pose reads, as the paper; left speeds up, which the paper could not); filter (Y drag down on the
// flank before the peak): the cartoon filter's amount A, the dip of anticipation before each
// change and the overshoot of follow-through after it.
enum class ClipHandle { amplitude, time, filter };
const char* clip_handle_name(ClipHandle handle);

// What the canvas shows while a clip is open.
enum class ClipShow { side_by_side, original, amplified, scene };

// The clip part of the document: which file, which animation, and the panel's settings.
struct ClipDocument {
  std::string path;       // "" = no clip open
  std::string animation;  // glTF: the animation played ("" = the first / BVH)
  scene::ClipSettings settings;
  friend bool operator==(const ClipDocument&, const ClipDocument&) = default;
};

// One keyboard shortcut as the help panel lists it.
struct Shortcut {
  const char* keys;    // as shown, e.g. "Ctrl+Shift+Z"
  const char* action;  // what it does
};

class Editor {
 public:
  Editor();
  ~Editor();
  Editor(const Editor&) = delete;
  Editor& operator=(const Editor&) = delete;

  // Opens a scene file (replacing the document; undo history starts afresh). On failure the
  // document is unchanged and `error` says what and where (file:line:column).
  bool open(const std::string& path, std::string& error);
  // Saves atomically (temp, fsync, rename). On failure nothing is lost and `error` says why.
  bool save(const std::string& path, std::string& error);
  const std::string& path() const;  // "" for a new, never-saved document
  bool dirty() const;               // unsaved changes

  // Input the shell routes to the canvas (when ImGui does not want the mouse).
  void pointer(const PointerEvent& event);
  void scroll(glm::vec2 position, float delta);  // zoom about position
  void resize(glm::vec2 window_size, float content_scale);

  // Steps the looping animation by dt seconds (recorded motion plays at once after recording).
  // Also runs the autosave clock.
  void update(double dt);
  // Something on the canvas moves: objects play their loop, a clip plays, or a gesture or drag
  // is under way. False on an empty canvas: the shell may then wait for input.
  bool animating() const;
  // All panels and shortcuts (toolbar with Tools / Motion Controls tabs, the seven amplifier
  // icons, profile widgets, help, prompts). Call between ImGui::NewFrame and ImGui::Render.
  void draw_ui();

  // What the canvas shows now, in canvas coordinates, back to front; and how it maps to the window.
  std::span<const Stroke> canvas_strokes();
  std::span<const scene::SpriteDraw> canvas_sprites();
  CanvasView view() const;
  Color background() const;

  // Undo / redo of every document action (also Ctrl+Z, Ctrl+Shift+Z / Ctrl+Y in draw_ui).
  bool undo();
  bool redo();

  // The shell closes the window when this is true (Ctrl+Q, or quit confirmed when dirty).
  bool wants_quit() const;
  // The window's close button: asks to save if dirty (the prompt is drawn by draw_ui).
  void request_quit();

  // The document as it is now (for tests and export).
  const io::Scene& scene() const;

  // --- additions to the first contract --------------------------------------------------------

  // File.
  void new_document();                  // an empty document (undo history starts afresh)
  std::string scene_dir() const;        // folder sprite paths resolve against (the file's, or cwd)
  bool quit_prompt_open() const;        // the unsaved-changes prompt is showing
  // Answers the unsaved-changes prompt: save (to path(); fails without one), discard, or cancel.
  enum class QuitAnswer { save, discard, cancel };
  bool answer_quit_prompt(QuitAnswer answer, std::string& error);

  // Export: the editor cannot draw GPU frames; it asks the shell to. request_export queues a GIF
  // path (the Export panel and Ctrl+E do this); the shell takes it after the frame, renders
  // scene() looping with scene::Player and reports back with export_finished.
  void request_export(const std::string& gif_path);
  std::optional<std::string> take_export_request();
  void export_finished(bool ok, const std::string& message);

  // Autosave: after `interval_s` seconds of unsaved changes (default 30) the document is written
  // atomically to autosave_path(): <path>.autosave, or $XDG_CACHE_HOME/toonamp/autosave.json
  // (~/.cache/toonamp/autosave.json) for a never-saved document. autosave_now writes it at once.
  std::string autosave_path() const;
  void set_autosave_interval(double interval_s);
  bool autosave_now(std::string& error);

  // Tools and view.
  void set_tool(Tool tool);
  Tool tool() const;
  void set_pen(float width, Color color);  // the pen's full width (px) and colour
  void set_brush_radius(float radius_px);  // rigid / stationary brushes
  void set_overlays(const scene::Overlays& overlays);
  const scene::Overlays& overlays() const;
  // Canvas <-> window pixels through view().
  glm::vec2 to_canvas(glm::vec2 window) const;
  glm::vec2 to_window(glm::vec2 canvas) const;

  // Selection (indices into scene().objects).
  void select(std::optional<std::size_t> object);
  std::optional<std::size_t> selected() const;
  // Where a radial-menu handle of the selected object is, in window pixels (nullopt: nothing
  // selected). A left-button down there with the select tool starts that handle's drag.
  std::optional<glm::vec2> radial_handle(RadialHandle handle) const;
  // The pivot rotation recording turns the selected object about (canvas pixels).
  std::optional<glm::vec2> pivot() const;
  // True while a translate or rotate recording is in progress.
  bool recording() const;

  // Document actions (each one undo step; false with a message in status_message() if refused).
  bool add_stroke(const Stroke& stroke);  // a still stroke
  // Removes every stroke (still, or an object's at rest) within `radius` of the polyline; an
  // object left with nothing to show goes too (its children lose the link).
  bool erase(std::span<const glm::vec2> polyline, float radius);
  // The still strokes mostly (≥ 60 % of their points) inside `polygon` become a new object,
  // which is selected.
  bool make_object(std::span<const glm::vec2> polygon);
  bool delete_object(std::size_t object);
  bool set_motion(std::size_t object, const Motion& motion);  // a recording done
  // Taps an amplifier icon: toggles it on the selected object at once, animation not restarted.
  bool toggle_amplifier(Amplifier amplifier);
  bool amplifier_enabled(Amplifier amplifier) const;  // on the selected object
  // Replaces an object's settings (what a slider release commits).
  bool set_amplifiers(std::size_t object, const AmplifierSettings& settings);
  bool set_solver(std::size_t object, const SolverSettings& settings);
  // Fits a sketch in the widget's space (x = u in [0,1], y = value) and sets that profile.
  bool sketch_profile(std::size_t object, ProfileKind kind, std::span<const glm::vec2> sketch);
  bool set_control_point(std::size_t object, float u);
  // A path break-point at path parameter u: an extra slow point (velocity), or an extra squash
  // there (squash_stretch: the profile dips below the neutral line around u).
  bool add_break_point(std::size_t object, float u, ProfileKind kind = ProfileKind::velocity);
  // What the break-point tool adds (Tools tab).
  void set_break_point_kind(ProfileKind kind);
  // Paints a role on an object: `polygon` (canvas pixels at rest), or the outline of a brush
  // stroke of `radius` along `polyline` (paint_brush).
  bool paint_role(std::size_t object, NodeRole role, std::span<const glm::vec2> polygon);
  bool paint_brush(std::size_t object, NodeRole role, std::span<const glm::vec2> polyline,
                   float radius);
  // Links child to parent and turns on the child's secondary motion; refuses a cycle.
  bool link_parent(std::size_t child, std::size_t parent);
  bool set_anticipation_pose(std::size_t object, std::span<const glm::vec2> pose);
  bool set_pivot(std::size_t object, glm::vec2 pivot);  // also moves a recorded rotation's pivot
  // Imports a PNG as a sprite object centred at `centre` (canvas pixels), at its pixel size
  // (scaled down to fit the canvas). Reads the size from the PNG header unless the shell set
  // image_size.
  bool import_png(const std::string& png_path, glm::vec2 centre);
  std::function<bool(const std::string& path, int& width, int& height)> image_size;

  // The path parameter u of the selected object's path point nearest `canvas` if within
  // `tolerance` px (what the break-point tool uses).
  std::optional<float> path_parameter_at(std::size_t object, glm::vec2 canvas, float tolerance) const;

  // Feedback for the user (refusals, errors, saves), shown in the status bar.
  const std::string& status_message() const;
  // The shell's own feedback (e.g. a clip whose meshes cannot be drawn) in the same status bar.
  void set_status_message(const std::string& message);
  // Undo depth, for tests.
  std::size_t undo_steps() const;
  std::size_t redo_steps() const;

  // Panels.
  void show_help(bool show);
  bool help_shown() const;
  // Every shortcut draw_ui handles, as the help panel lists them.
  static std::span<const Shortcut> shortcuts();
  // Where an amplifier icon was drawn by the last draw_ui (screen pixels; nullopt if hidden).
  struct Rect {
    glm::vec2 min{0.f}, max{0.f};
  };
  std::optional<Rect> amplifier_icon_rect(Amplifier amplifier) const;
  std::optional<Rect> profile_widget_rect(ProfileKind kind) const;
  // Where a toolbar control (its ImGui label, e.g. "strength##ss") was drawn by the last draw_ui.
  std::optional<Rect> control_rect(const std::string& label) const;
  // Brings a toolbar tab to the front on the next draw_ui.
  enum class Tab { tools, motion_controls, clip };
  void show_tab(Tab tab);

  // The live playback (for tests: the phase must survive toggles).
  scene::Player* player();

  // --- clips ----------------------------------------------------------------------------------

  // Opens a .bvh / .gltf / .glb clip (one undo step; the scene stays). On failure nothing
  // changes and `error` (also the status) says what and where (file:line:column).
  bool open_clip(const std::string& path, std::string& error, const std::string& animation = "");
  bool close_clip();  // one undo step
  // The clip picker (glTF with several animations): one undo step.
  bool set_clip_animation(const std::string& animation);
  // Replaces the clip's settings (one undo step; what a handle's or a slider's release commits).
  bool set_clip_settings(const scene::ClipSettings& settings);
  // The same while a handle or slider moves: the preview follows on the next frame, no undo step
  // until end_clip_edit() (or any other action) commits it.
  void edit_clip_settings(const scene::ClipSettings& settings);
  void end_clip_edit();
  bool toggle_foot_lock();  // one undo step
  const ClipDocument& clip() const;
  // The animations of the open glTF clip (empty for a BVH or none).
  std::vector<std::string> clip_animations() const;
  // Bakes the amplified clip to a BVH (atomic write). False with `error` for a glTF clip, a
  // path not ending in .bvh, or a failed write (the old file is then untouched).
  bool bake_clip(const std::string& bvh_path, std::string& error);
  // Asks the shell to export the clip as original | amplified GIF (like request_export).
  void request_clip_export(const std::string& gif_path);
  std::optional<std::string> take_clip_export_request();
  bool clip_export_requested() const;

  // The curve panel's handles. handle_drag moves one by a drag of `delta` window pixels, as the
  // panel does while the mouse holds it (live, like edit_clip_settings); the panel's layout maps
  // pixels to values (clip_curve.h). Where a handle was drawn by the last draw_ui (window pixels;
  // nullopt when the panel is hidden).
  void handle_drag(ClipHandle handle, glm::vec2 delta);
  std::optional<glm::vec2> clip_handle_position(ClipHandle handle) const;
  std::optional<Rect> clip_curve_rect() const;

  // What the canvas shows while a clip is open, and the playback clock (looping).
  void set_clip_show(ClipShow show);
  ClipShow clip_show() const;
  double clip_time() const;
  // For the shell: the prepared clip to draw now (show == scene: the scene covers the canvas), or
  // nullopt without a clip.
  struct ClipView {
    const scene::ClipSource* source = nullptr;
    scene::AmplifiedClip* clip = nullptr;  // its settings are the document's (live while dragging)
    double time = 0.0;                     // seconds into the loop
    ClipShow show = ClipShow::side_by_side;
    std::uint64_t source_version = 0;      // changes when another file / animation is loaded
    std::uint64_t settings_version = 0;    // changes when settings are committed (re-frame then)
    Rect viewport;                         // window pixels the characters are framed in
  };
  std::optional<ClipView> clip_view();

  struct State;  // defined in the sources; tests of panels may reach in through editor_state.h

 private:
  std::unique_ptr<State> state_;
};

}  // namespace toonamp::editor
