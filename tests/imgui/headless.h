#pragma once
// Dear ImGui with no window and no renderer (the null backend): a context, a built font atlas
// with a dummy texture, frames run by hand, and the mouse moved and pressed frame by frame.

#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <imgui.h>

#include "toonamp/imgui/widgets.h"

namespace toonamp::imgui::test {

class Headless {
 public:
  explicit Headless(ImVec2 display = {900.f, 2400.f}) {
    context_ = ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.DisplaySize = display;
    io.DeltaTime = 1.f / 60.f;
    io.IniFilename = nullptr;
    unsigned char* pixels = nullptr;
    int w = 0, h = 0;
    io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
    io.Fonts->SetTexID(reinterpret_cast<ImTextureID>(std::intptr_t(1)));
    mouse_at({-100.f, -100.f});
  }
  ~Headless() { ImGui::DestroyContext(context_); }
  Headless(const Headless&) = delete;
  Headless& operator=(const Headless&) = delete;

  // One frame: `body` inside a window filling the display, sliders 200 px wide.
  void frame(const std::function<void()>& body) {
    ImGui::NewFrame();
    ImGui::SetNextWindowPos(ImVec2(0.f, 0.f));
    ImGui::SetNextWindowSize(ImGui::GetIO().DisplaySize);
    ImGui::Begin("widgets", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoMove);
    ImGui::PushItemWidth(kItemWidth);
    body();
    ImGui::PopItemWidth();
    ImGui::End();
    ImGui::Render();
  }

  // Input for the next frame.
  static void mouse_at(ImVec2 p) {
#if IMGUI_VERSION_NUM >= 18700
    ImGui::GetIO().AddMousePosEvent(p.x, p.y);
#else
    ImGui::GetIO().MousePos = p;
#endif
  }
  static void mouse_down(bool down) {
#if IMGUI_VERSION_NUM >= 18700
    ImGui::GetIO().AddMouseButtonEvent(0, down);
#else
    ImGui::GetIO().MouseDown[0] = down;
#endif
  }

  // A left-button drag through `points`: a frame hovering the first, a frame pressing there, a
  // frame at each of the others, a frame releasing at the last. `body` runs every frame.
  void drag(const std::vector<ImVec2>& points, const std::function<void()>& body) {
    mouse_at(points.front());
    frame(body);
    mouse_down(true);
    frame(body);
    for (std::size_t i = 1; i < points.size(); ++i) {
      mouse_at(points[i]);
      frame(body);
    }
    mouse_down(false);
    frame(body);
  }
  void click(ImVec2 at, const std::function<void()>& body) { drag({at}, body); }

  static constexpr float kItemWidth = 200.f;

 private:
  ImGuiContext* context_ = nullptr;
};

// Where each control was drawn in the last frame, through Tracking::on_control.
struct Placed {
  ImVec2 min, max;
  float item_width = 0.f;  // a slider's frame starts at min.x and is this wide (its label follows)
  ImVec2 centre() const { return {0.5f * (min.x + max.x), 0.5f * (min.y + max.y)}; }
};

// A Tracking that records every control's place; `finished` and `what` are cleared by begin().
struct Recorder {
  Tracking tracking;
  std::map<std::string, Placed> placed;
  std::vector<std::string> order;  // labels in drawing order, last frame
  Recorder() {
    tracking.on_control = [this](const char* label) {
      placed[label] = Placed{ImGui::GetItemRectMin(), ImGui::GetItemRectMax(), ImGui::CalcItemWidth()};
      order.push_back(label);
    };
  }
  // Call at the start of each frame's body.
  void begin() {
    tracking.finished = false;
    tracking.what.clear();
    order.clear();
  }
  // Runs `body` (which calls begin()) over gui.drag(points, ...) and returns what the gestures
  // that finished meanwhile said they were, each once: empty when none finished.
  std::set<std::string> finished_in_drag(Headless& gui, const std::vector<ImVec2>& points,
                                         const std::function<void()>& body) {
    std::set<std::string> finished;
    gui.drag(points, [&] {
      body();
      if (tracking.finished) finished.insert(tracking.what);
    });
    return finished;
  }
  // A point on a slider's frame at fraction f of its width (its middle row).
  ImVec2 on_slider(const std::string& label, float f) const {
    const Placed& p = placed.at(label);
    return {p.min.x + f * p.item_width, 0.5f * (p.min.y + p.max.y)};
  }
};

}  // namespace toonamp::imgui::test
