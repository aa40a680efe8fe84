// The shell's scene viewer: what toonamp-editor shows when it is built without the editor core
// (toonamp::editor). It plays a scene on scene::Player with pan (any drag) and zoom (wheel), and
// an empty toolbar, so the window, swapchain and canvas path can be run on their own.

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>

#include "editor_shell.h"
#include "toonamp/scene/file_error.h"

namespace toonamp::app {

namespace {

class Viewer final : public ShellContent {
 public:
  explicit Viewer(const ShellOptions& options) : path_(options.scene) {
    if (!path_.empty()) {
      scene::check_read(io::load_scene(path_, scene_));
      const auto dir = std::filesystem::path(path_).parent_path();
      player_.emplace(scene_, dir.empty() ? "." : dir.string());
    }
  }

  void pointer(const editor::PointerEvent& e) override {
    if (e.kind == editor::PointerEvent::Kind::down) {
      dragging_ = true;
      last_ = e.position;
    } else if (e.kind == editor::PointerEvent::Kind::up) {
      dragging_ = false;
    } else if (dragging_) {
      view_.origin -= (e.position - last_) / view_.scale;
      last_ = e.position;
    }
  }

  void scroll(glm::vec2 at, float delta) override {
    const glm::vec2 canvas = at / view_.scale + view_.origin;
    view_.scale = std::clamp(view_.scale * std::pow(1.1f, delta), 0.05f, 40.f);
    view_.origin = canvas - at / view_.scale;
  }

  void resize(glm::vec2 window, float) override {
    if (fitted_ || window.x <= 0 || window.y <= 0) return;
    // Fit the canvas under the toolbar, centred.
    const float top = kToolbarHeight;
    const float s = std::min(window.x / float(scene_.canvas.width), (window.y - top) / float(scene_.canvas.height));
    view_.scale = std::max(s, 0.05f);
    view_.origin = {-(window.x - scene_.canvas.width * view_.scale) * 0.5f / view_.scale,
                    -(top + (window.y - top - scene_.canvas.height * view_.scale) * 0.5f) / view_.scale};
    fitted_ = true;
  }

  void update(double dt) override {
    if (player_) player_->step(float(dt));
  }

  void draw_ui() override {
    ImGui::SetNextWindowPos(ImVec2(0, 0));
    ImGui::SetNextWindowSize(ImVec2(ImGui::GetIO().DisplaySize.x, kToolbarHeight));
    ImGui::Begin("Toolbar", nullptr,
                 ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove |
                     ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings);
    if (ImGui::BeginTabBar("tabs")) {
      if (ImGui::BeginTabItem("Tools")) {
        ImGui::TextUnformatted("viewer: built without the editor core (toonamp::editor); drag to pan, wheel to zoom");
        ImGui::EndTabItem();
      }
      if (ImGui::BeginTabItem("Motion Controls")) {
        ImGui::Checkbox("lattice", &overlays_.lattice);
        ImGui::SameLine();
        ImGui::Checkbox("path", &overlays_.path);
        ImGui::SameLine();
        ImGui::Checkbox("line of action", &overlays_.line_of_action);
        ImGui::SameLine();
        ImGui::Checkbox("control point", &overlays_.control_point);
        ImGui::EndTabItem();
      }
      ImGui::EndTabBar();
    }
    ImGui::End();
  }

  std::span<const Stroke> strokes() override {
    if (!player_) return {};
    return player_->strokes(overlays_);
  }
  editor::CanvasView view() const override { return view_; }
  Color background() const override { return scene_.canvas.background; }
  bool wants_quit() const override { return quit_; }
  void request_quit() override { quit_ = true; }
  void set_overlays(const scene::Overlays& o) override { overlays_ = o; }
  std::string title() const override {
    return "toonamp viewer - " + (path_.empty() ? std::string("untitled") : std::filesystem::path(path_).filename().string());
  }
  bool is_editor() const override { return false; }

 private:
  static constexpr float kToolbarHeight = 56.f;
  std::string path_;
  io::Scene scene_;
  std::optional<scene::Player> player_;
  scene::Overlays overlays_;
  editor::CanvasView view_;
  bool fitted_ = false, quit_ = false, dragging_ = false;
  glm::vec2 last_{0.f};
};

}  // namespace

std::unique_ptr<ShellContent> make_viewer_content(const ShellOptions& options) {
  return std::make_unique<Viewer>(options);
}

}  // namespace toonamp::app
