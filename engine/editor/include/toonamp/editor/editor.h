#pragma once
// The editor's core: the document, the tools, undo, and the Dear ImGui panels — everything
// but the window and the GPU (engine/platform and engine/render do those). Panels are plain
// ImGui calls over this state, so tests run them with no window (ImGui's null backend).
//
// The shell (engine/app/toonamp_editor.cpp) each frame: feeds input, calls ImGui::NewFrame,
// update(dt), draw_ui(), ImGui::Render, then draws canvas_strokes()/canvas_sprites() under
// the ImGui draw data.

#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include <glm/vec2.hpp>

#include "toonamp/io/scene.h"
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
  void update(double dt);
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

  struct State;  // defined in the sources; tests of panels may reach in through editor_state.h

 private:
  std::unique_ptr<State> state_;
};

}  // namespace toonamp::editor
