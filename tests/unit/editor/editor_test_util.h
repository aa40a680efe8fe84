#pragma once
// Helpers for the editor's tests: an ImGui context with no window (the null backend), pointer
// drags with explicit timestamps, and temporary folders.

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include <imgui.h>

#include "toonamp/editor/editor.h"

namespace toonamp::editor::test {

// A Dear ImGui context with no renderer: fonts built once, frames run by hand.
class NullImGui {
 public:
  explicit NullImGui(glm::vec2 display = {1280.f, 800.f}) {
    ctx_ = ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.DisplaySize = ImVec2(display.x, display.y);
    io.DeltaTime = 1.f / 60.f;
    io.IniFilename = nullptr;
    unsigned char* pixels = nullptr;
    int w = 0, h = 0;
    io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
  }
  ~NullImGui() { ImGui::DestroyContext(ctx_); }
  NullImGui(const NullImGui&) = delete;
  NullImGui& operator=(const NullImGui&) = delete;

  // One frame: NewFrame, the editor's panels, Render.
  void frame(Editor& editor) {
    ImGui::NewFrame();
    editor.draw_ui();
    ImGui::Render();
  }
  // Presses a key with modifiers for one frame, then releases it (another frame).
  void press(Editor& editor, int key, bool ctrl = false, bool shift = false) {
    ImGuiIO& io = ImGui::GetIO();
    io.KeyCtrl = ctrl;
    io.KeyShift = shift;
    io.KeysDown[key] = true;
    frame(editor);
    io.KeysDown[key] = false;
    io.KeyCtrl = io.KeyShift = false;
    frame(editor);
  }
  // Clicks the left mouse button at a screen point (hover frame, down frame, up frame).
  void click(Editor& editor, glm::vec2 at) {
    ImGuiIO& io = ImGui::GetIO();
    io.MousePos = ImVec2(at.x, at.y);
    frame(editor);
    io.MouseDown[0] = true;
    frame(editor);
    io.MouseDown[0] = false;
    frame(editor);
  }
  // Drags the left mouse button through screen points, one frame per point.
  void drag(Editor& editor, const std::vector<glm::vec2>& points) {
    ImGuiIO& io = ImGui::GetIO();
    io.MousePos = ImVec2(points.front().x, points.front().y);
    frame(editor);
    io.MouseDown[0] = true;
    for (const glm::vec2 p : points) {
      io.MousePos = ImVec2(p.x, p.y);
      frame(editor);
    }
    io.MouseDown[0] = false;
    frame(editor);
  }

 private:
  ImGuiContext* ctx_ = nullptr;
};

// A left-button drag on the canvas through window points, `dt` seconds apart from `t0`.
inline void drag(Editor& editor, const std::vector<glm::vec2>& window_points, double t0 = 1.0,
                 double dt = 1.0 / 60.0, float pressure = -1.f) {
  for (std::size_t i = 0; i < window_points.size(); ++i) {
    PointerEvent e;
    e.kind = i == 0 ? PointerEvent::Kind::down
                    : (i + 1 == window_points.size() ? PointerEvent::Kind::up : PointerEvent::Kind::move);
    e.position = window_points[i];
    e.time = t0 + dt * double(i);
    e.pressure = pressure;
    editor.pointer(e);
  }
}

// A drag on the canvas given in canvas coordinates.
inline void drag_canvas(Editor& editor, const std::vector<glm::vec2>& canvas_points, double t0 = 1.0,
                        double dt = 1.0 / 60.0, float pressure = -1.f) {
  std::vector<glm::vec2> w;
  for (const glm::vec2 p : canvas_points) w.push_back(editor.to_window(p));
  drag(editor, w, t0, dt, pressure);
}

// A horizontal line of n points from a to b.
inline std::vector<glm::vec2> line(glm::vec2 a, glm::vec2 b, int n = 12) {
  std::vector<glm::vec2> out;
  for (int i = 0; i < n; ++i) out.push_back(a + (b - a) * (float(i) / float(n - 1)));
  return out;
}

// A closed rectangle loop (for the lasso), counter-clockwise, densely sampled.
inline std::vector<glm::vec2> box_loop(glm::vec2 lo, glm::vec2 hi) {
  std::vector<glm::vec2> out;
  for (auto& seg : {line(lo, {hi.x, lo.y}), line({hi.x, lo.y}, hi), line(hi, {lo.x, hi.y}), line({lo.x, hi.y}, lo)})
    out.insert(out.end(), seg.begin(), seg.end());
  return out;
}

// A fresh empty folder under the system temp directory, removed at destruction.
class TempDir {
 public:
  explicit TempDir(const std::string& name) {
    path_ = std::filesystem::temp_directory_path() /
            ("toonamp-editor-" + name + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace toonamp::editor::test
