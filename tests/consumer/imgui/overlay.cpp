// A game's overlay: toonamp::imgui::edit_object on a live ball, driven headless. The mouse drags
// the squash & stretch strength slider from 30 % to 90 % of its width; the world must then hold
// a larger strength, every other setting as it was, and a frame without input must change nothing.
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>

#include <imgui.h>
#include <toonamp/imgui/widgets.h>
#include <toonamp/toonamp.h>

namespace {

struct Rect {
  ImVec2 min, max;
  float width = 0.f;
};

void mouse(ImVec2 at, bool down) {
  ImGuiIO& io = ImGui::GetIO();
#if IMGUI_VERSION_NUM >= 18700
  io.AddMousePosEvent(at.x, at.y);
  io.AddMouseButtonEvent(0, down);
#else
  io.MousePos = at;
  io.MouseDown[0] = down;
#endif
}

}  // namespace

int main() {
  toonamp::World world;
  toonamp::ObjectDesc ball;
  ball.sprite = toonamp::SpriteDesc{{-40.f, -40.f}, {40.f, 40.f}};
  ball.amplifiers.squash_stretch.enabled = true;
  toonamp::ObjectId id;
  if (auto s = world.create_object(ball, id); !s) {
    std::fprintf(stderr, "overlay: %s\n", s.message().c_str());
    return 1;
  }

  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = {800.f, 2000.f};
  io.DeltaTime = 1.f / 60.f;
  io.IniFilename = nullptr;
  unsigned char* pixels = nullptr;
  int w = 0, h = 0;
  io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);  // the null backend: a built atlas, no texture
  io.Fonts->SetTexID(reinterpret_cast<ImTextureID>(std::intptr_t(1)));

  std::map<std::string, Rect> placed;
  toonamp::imgui::Tracking tracking;
  tracking.on_control = [&](const char* label) {
    placed[label] = Rect{ImGui::GetItemRectMin(), ImGui::GetItemRectMax(), ImGui::CalcItemWidth()};
  };
  int changed_frames = 0;
  auto frame = [&] {
    ImGui::NewFrame();
    ImGui::SetNextWindowPos({0.f, 0.f});
    ImGui::SetNextWindowSize(io.DisplaySize);
    ImGui::Begin("juice", nullptr, ImGuiWindowFlags_NoDecoration);
    bool changed = false;
    if (auto s = toonamp::imgui::edit_object(world, id, &changed, &tracking); !s)
      std::fprintf(stderr, "overlay: %s\n", s.message().c_str());
    changed_frames += changed ? 1 : 0;
    ImGui::End();
    ImGui::Render();
    world.step(1.f / 60.f);
  };

  mouse({-100.f, -100.f}, false);
  frame();
  frame();
  const toonamp::AmplifierSettings before = *world.amplifiers(id);
  if (changed_frames != 0) return std::fprintf(stderr, "overlay: frames without input changed a setting\n"), 1;
  const std::string label = "strength##ss";
  if (!placed.count(label)) return std::fprintf(stderr, "overlay: no '%s' slider was drawn\n", label.c_str()), 1;
  const Rect r = placed[label];
  auto on_slider = [&](float f) { return ImVec2(r.min.x + f * r.width, 0.5f * (r.min.y + r.max.y)); };

  mouse(on_slider(0.3f), false);
  frame();
  mouse(on_slider(0.3f), true);
  frame();
  for (int k = 1; k <= 6; ++k) {
    mouse(on_slider(0.3f + 0.1f * float(k)), true);
    frame();
  }
  mouse(on_slider(0.9f), false);
  frame();

  const toonamp::AmplifierSettings after = *world.amplifiers(id);
  toonamp::AmplifierSettings expected = before;
  expected.squash_stretch.strength = after.squash_stretch.strength;
  std::printf("overlay: strength %.3f -> %.3f over %d changed frames\n", before.squash_stretch.strength,
              after.squash_stretch.strength, changed_frames);
  bool ok = after.squash_stretch.strength > before.squash_stretch.strength + 0.05f && changed_frames > 0 &&
            after == expected;
  ImGui::DestroyContext();
  if (!ok) return std::fprintf(stderr, "overlay: the drag did not reach the world as expected\n"), 1;
  std::printf("overlay OK\n");
  return 0;
}
