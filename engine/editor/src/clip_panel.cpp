// The Clip tab of the toolbar and the three-handle curve panel (paper §3.4, Fig. 3 and 4): the
// curve on the left of the canvas, the characters in the middle, the dialog on the right.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string_view>
#include <vector>

#include <imgui.h>

#include "clip_curve.h"
#include "editor_state.h"

namespace toonamp::editor::detail {

namespace {

ImU32 rgba(float r, float g, float b, float a = 1.f) { return ImGui::ColorConvertFloat4ToU32(ImVec4(r, g, b, a)); }
ImVec2 iv(glm::vec2 v) { return {v.x, v.y}; }

constexpr float kHandleRadius = 9.f;
constexpr float kGrabRadius = 16.f;  // a press this close to a handle drags it

ImU32 handle_colour(ClipHandle h) {
  switch (h) {
    case ClipHandle::amplitude: return rgba(0.9f, 0.2f, 0.2f);
    case ClipHandle::time: return rgba(0.95f, 0.6f, 0.1f);
    case ClipHandle::filter: return rgba(0.6f, 0.35f, 0.9f);
  }
  return rgba(1, 1, 1);
}

// A handle as the paper's arrow control: a disc with arrowheads along its free axis.
void draw_handle(ImDrawList* dl, glm::vec2 p, ClipHandle h, bool hot) {
  const ImU32 c = handle_colour(h);
  const bool vertical = h != ClipHandle::time;
  const glm::vec2 axis = vertical ? glm::vec2(0.f, 1.f) : glm::vec2(1.f, 0.f);
  const glm::vec2 side(axis.y, axis.x);
  for (float sign : {-1.f, 1.f}) {
    const glm::vec2 tip = p + axis * sign * (kHandleRadius + 9.f);
    const glm::vec2 base = p + axis * sign * (kHandleRadius + 2.f);
    dl->AddTriangleFilled(iv(tip), iv(base + side * 5.f), iv(base - side * 5.f), c);
  }
  dl->AddCircleFilled(iv(p), kHandleRadius, c, 20);
  dl->AddCircle(iv(p), kHandleRadius, hot ? rgba(1, 1, 1) : rgba(0.1f, 0.1f, 0.1f), 20, hot ? 2.5f : 1.5f);
}

std::string file_name(const std::string& path) { return std::filesystem::path(path).filename().string(); }

bool has_child(const Skeleton& skeleton, int j) {
  for (int k = j + 1; k < skeleton.size(); ++k)
    if (skeleton.joints[k].parent == j) return true;
  return false;
}

// The joint a springs entry starts at ("NAME" or "NAME:TIP").
std::string_view chain_base(const std::string& entry) { return std::string_view(entry).substr(0, entry.find(':')); }

// The skeleton's joints below a root that have a bone, a tick box each, in a scrolled box: the
// setting `field` holds the ticked ones (`name_of` gives an entry's joint). A tick is one undo
// step: the settings with the joint added to or removed from `field` go to set_clip_settings,
// which refuses (the status bar says why) a joint that cannot carry it.
template <class NameOf>
void joint_ticks(Editor& e, State& s, const char* id, const char* label_prefix, const std::vector<std::string>& picked,
                 std::vector<std::string> scene::ClipSettings::*field, NameOf name_of,
                 const std::function<void(const char*)>& remember) {
  const Skeleton& skeleton = s.clip_loaded->source->skeleton;
  ImGui::BeginChild(id, ImVec2(150.f, 6.f * ImGui::GetFrameHeightWithSpacing()), true, ImGuiWindowFlags_HorizontalScrollbar);
  std::string label;
  for (int j = 0; j < skeleton.size(); ++j) {
    const Joint& joint = skeleton.joints[j];
    if (joint.parent < 0 || joint.end_site || !has_child(skeleton, j)) continue;
    auto at = std::find_if(picked.begin(), picked.end(), [&](const std::string& p) { return name_of(p) == joint.name; });
    bool on = at != picked.end();
    label.assign(joint.name).append("##").append(label_prefix);
    if (ImGui::Checkbox(label.c_str(), &on)) {
      scene::ClipSettings next = s.clip.settings;
      std::vector<std::string>& list = next.*field;
      if (on) list.push_back(joint.name);
      else list.erase(list.begin() + (at - picked.begin()));
      if (!e.set_clip_settings(next)) break;  // refused: the status bar says why
    }
    remember(label.c_str());
  }
  ImGui::EndChild();
}

// A slider of the clip settings, live while it moves and one undo step on release.
void clip_slider(Editor& e, State& s, const char* label, float scene::ClipSettings::*field, float lo, float hi,
                 const char* format, ImGuiSliderFlags flags, const std::function<void(const char*)>& remember) {
  scene::ClipSettings next = s.clip.settings;
  const bool moved = ImGui::SliderFloat(label, &(next.*field), lo, hi, format, flags);
  remember(label);
  if (moved) e.edit_clip_settings(next);
  if (ImGui::IsItemDeactivatedAfterEdit()) e.end_clip_edit();
}

// Springs (follow-through) and bone squash on joints picked from the skeleton, side by side,
// and their sliders.
void draw_pose_amplifiers(Editor& e, State& s, const std::function<void(const char*)>& remember) {
  if (!s.clip_loaded) return;
  ImGui::TextUnformatted("springs from:");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Follow-through: a chain from each ticked joint down lags behind the body, overshoots when it "
                      "stops, then settles");
  ImGui::SameLine(165.f);
  ImGui::TextUnformatted("bone squash on:");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Each ticked bone stretches with its speed and squashes when it stops");
  joint_ticks(e, s, "##spring_joints", "spring", s.clip.settings.springs, &scene::ClipSettings::springs, chain_base, remember);
  ImGui::SameLine();
  joint_ticks(e, s, "##squash_joints", "squash", s.clip.settings.bone_squash, &scene::ClipSettings::bone_squash,
              [](const std::string& name) { return std::string_view(name); }, remember);
  ImGui::PushItemWidth(150.f);
  clip_slider(e, s, "spring stiffness##clip", &scene::ClipSettings::spring_stiffness, scene::kMinSpringStiffness,
              scene::kMaxSpringStiffness, "%.2f Hz", ImGuiSliderFlags_Logarithmic, remember);
  clip_slider(e, s, "spring damping##clip", &scene::ClipSettings::spring_damping, 0.f, scene::kMaxSpringDamping, "%.2f",
              ImGuiSliderFlags_None, remember);
  clip_slider(e, s, "squash strength##clip", &scene::ClipSettings::squash_strength, 0.f, scene::kMaxSquashStrength, "%.3f",
              ImGuiSliderFlags_Logarithmic, remember);
  ImGui::PopItemWidth();
}

// The stylised walk (paper §3.3.3): pick a stylised (reference) and a neutral walk of one
// skeleton, or a saved table; Apply learns it (one undo step; a refusal says why in the status
// bar). The amount slider is live, one undo step on release.
void draw_style(Editor& e, State& s, const std::function<void(const char*)>& remember) {
  if (!s.clip_loaded) return;
  const scene::ClipSettings& st = s.clip.settings;
  const std::string* paths[3] = {&st.style_reference, &st.style_neutral, &st.style_table};
  for (int k = 0; k < 3; ++k)
    if (s.style_paths_from[k] != *paths[k]) {
      s.style_paths_from[k] = *paths[k];
      std::snprintf(s.style_paths[k], sizeof s.style_paths[k], "%s", paths[k]->c_str());
    }
  ImGui::TextUnformatted("style (stylised walk):");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Each joint's peaks and troughs move as far as they lie from the neutral walk's in the "
                      "stylised one (paper section 3.3.3); or load a table saved with toonamp style");
  const char* labels[3] = {"stylised .bvh##style", "neutral .bvh##style", "or table .json##style"};
  ImGui::PushItemWidth(190.f);
  for (int k = 0; k < 3; ++k) {
    ImGui::InputText(labels[k], s.style_paths[k], sizeof s.style_paths[k]);
    remember(labels[k]);
  }
  ImGui::PopItemWidth();
  if (ImGui::Button("Apply style")) {
    scene::ClipSettings next = st;
    next.style_reference = s.style_paths[0];
    next.style_neutral = s.style_paths[1];
    next.style_table = s.style_paths[2];
    if (next.style_reference.empty() != next.style_neutral.empty() && next.style_table.empty())
      s.status = "a style needs both walks: the stylised one and the neutral one (or a table)";
    else e.set_clip_settings(next);  // refused: the status bar says why
  }
  remember("Apply style");
  if (st.has_style()) {
    ImGui::SameLine();
    if (ImGui::Button("No style")) {
      scene::ClipSettings next = st;
      next.style_reference.clear();
      next.style_neutral.clear();
      next.style_table.clear();
      e.set_clip_settings(next);
    }
    remember("No style");
    ImGui::PushItemWidth(150.f);
    clip_slider(e, s, "style amount##clip", &scene::ClipSettings::style_amount, -scene::kMaxStyleAmount,
                scene::kMaxStyleAmount, "%.2f", ImGuiSliderFlags_None, remember);
    ImGui::PopItemWidth();
  }
}

}  // namespace

void open_bake_prompt(State& s) {
  if (s.clip.path.empty()) {
    s.status = "no clip open: open a .bvh first (Ctrl+O)";
    return;
  }
  s.file_popup = State::FilePopup::bake_clip;
  s.file_popup_pending = true;
  const std::filesystem::path p(s.clip.path);
  std::snprintf(s.path_buffer, sizeof s.path_buffer, "%s",
                (p.parent_path() / (p.stem().string() + "_amplified.bvh")).string().c_str());
}

void open_clip_export_prompt(State& s) {
  s.file_popup = State::FilePopup::export_clip_gif;
  s.file_popup_pending = true;
  const std::filesystem::path p(s.clip.path);
  std::snprintf(s.path_buffer, sizeof s.path_buffer, "%s",
                (p.parent_path() / (p.stem().string() + "_amplified.gif")).string().c_str());
}

void draw_clip_tab(Editor& e, State& s, const std::function<void(const char*)>& remember) {
  if (ImGui::Button("Open clip...")) {
    s.file_popup = State::FilePopup::open_clip;
    s.file_popup_pending = true;
    std::snprintf(s.path_buffer, sizeof s.path_buffer, "%s", s.clip.path.c_str());
  }
  remember("Open clip...");
  if (s.clip.path.empty()) {
    ImGui::TextWrapped("Open a .bvh, .gltf or .glb clip (or give it on the command line). The curve "
                       "panel's three handles then amplify it, live.");
    return;
  }
  ImGui::SameLine();
  if (ImGui::Button("Close clip")) e.close_clip();
  ImGui::TextWrapped("%s", file_name(s.clip.path).c_str());
  if (s.clip_loaded) {
    const scene::ClipSource& src = *s.clip_loaded->source;
    ImGui::Text("%d joints, %d frames, %.2f s", src.skeleton.size(), src.clip.frame_count, src.clip.duration());
  }
  const std::vector<std::string> names = e.clip_animations();
  if (names.size() > 1) {
    const std::string current = s.clip.animation.empty() ? "(unnamed)" : s.clip.animation;
    if (ImGui::BeginCombo("animation##clip", current.c_str())) {
      for (std::size_t i = 0; i < names.size(); ++i) {
        ImGui::PushID(int(i));
        if (ImGui::Selectable(names[i].empty() ? "(unnamed)" : names[i].c_str(), names[i] == s.clip.animation))
          e.set_clip_animation(names[i]);
        ImGui::PopID();
      }
      ImGui::EndCombo();
    }
    remember("animation##clip");
  }
  ImGui::Separator();
  scene::ClipSettings st = s.clip.settings;
  bool changed = false, released = false;
  auto track = [&](const char* label, bool c) {
    changed |= c;
    released |= ImGui::IsItemDeactivatedAfterEdit();
    remember(label);
  };
  ImGui::PushItemWidth(150.f);
  track("amplitude C##clip", ImGui::SliderFloat("amplitude C##clip", &st.exaggerate, kCurveMinC, kCurveMaxC, "%.1f deg"));
  track("time shift##clip", ImGui::SliderFloat("time shift##clip", &st.time_shift, -kCurveMaxTimeShift, kCurveMaxTimeShift, "%+.2f"));
  track("cartoon filter A##clip", ImGui::SliderFloat("cartoon filter A##clip", &st.cartoon_filter, 0.f, kCurveMaxFilter, "%.2f"));
  ImGui::PopItemWidth();
  if (changed) e.edit_clip_settings(st);
  if (released) e.end_clip_edit();

  ImGui::TextUnformatted("mode:");
  ImGui::SameLine();
  if (ImGui::RadioButton("detail-preserving", st.mode == ExaggerateMode::detail_preserving)) {
    scene::ClipSettings next = s.clip.settings;
    next.mode = ExaggerateMode::detail_preserving;
    e.set_clip_settings(next);
  }
  remember("detail-preserving");
  ImGui::SameLine();
  if (ImGui::RadioButton("paper", st.mode == ExaggerateMode::paper)) {
    scene::ClipSettings next = s.clip.settings;
    next.mode = ExaggerateMode::paper;
    e.set_clip_settings(next);
  }
  remember("paper");
  bool lock = s.clip.settings.foot_lock;
  if (ImGui::Checkbox("foot lock (F)", &lock)) e.toggle_foot_lock();
  remember("foot lock (F)");
  if (s.clip_loaded && !s.clip_loaded->amplified->has_legs()) {
    ImGui::TextDisabled("(no legs found, by joint name or by the skeleton's shape)");
  } else if (s.clip.settings.foot_lock) {
    // The paper's stylised walk (§3.3.3): the anchored feet brought closer together.
    scene::ClipSettings next = s.clip.settings;
    ImGui::PushItemWidth(150.f);
    const bool moved = ImGui::SliderFloat("feet together##clip", &next.feet_together, 0.f, 1.f, "%.2f");
    ImGui::PopItemWidth();
    remember("feet together##clip");
    if (moved) e.edit_clip_settings(next);
    if (ImGui::IsItemDeactivatedAfterEdit()) e.end_clip_edit();
  }
  bool jump = s.clip.settings.jump;
  if (ImGui::Checkbox("jump: C lifts the root too", &jump)) {
    scene::ClipSettings next = s.clip.settings;
    next.jump = jump;
    e.set_clip_settings(next);
  }
  remember("jump: C lifts the root too");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Paper section 3.3.2: apexes rise and landings dip with C, with a rebound after each landing");

  auto show = [&](const char* label, ClipShow which) {
    if (ImGui::RadioButton(label, s.clip_show == which)) s.clip_show = which;
    remember(label);
  };
  show("both", ClipShow::side_by_side);
  ImGui::SameLine();
  show("original", ClipShow::original);
  ImGui::SameLine();
  show("amplified", ClipShow::amplified);
  ImGui::SameLine();
  show("scene", ClipShow::scene);  // the 2D canvas again, the clip kept
  ImGui::Separator();
  if (ImGui::Button("Bake BVH... (Ctrl+B)")) open_bake_prompt(s);
  remember("Bake BVH... (Ctrl+B)");
  ImGui::SameLine();
  if (ImGui::Button("Export clip GIF...")) open_clip_export_prompt(s);
  remember("Export clip GIF...");
  ImGui::Separator();
  draw_pose_amplifiers(e, s, remember);
  ImGui::Separator();
  draw_style(e, s, remember);
  ImGui::Separator();
  ImGui::TextWrapped("The curve's handles (paper section 3.4): red, up/down: amplitude C of the extremes. "
                     "Orange, left/right: time near the extremes (right lingers there, left rushes "
                     "through). Purple, down: the cartoon filter's anticipation and follow-through.");
}

void draw_clip_curve(Editor& e, State& s, glm::vec2 win, float toolbar_width) {
  s.curve_drawn = false;
  if (s.clip.path.empty()) return;
  ImGui::SetNextWindowPos(ImVec2(8.f, win.y - 8.f - kStatusBarHeight), ImGuiCond_Always, ImVec2(0.f, 1.f));
  ImGui::Begin("##clip_curve", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_NoMove);
  ImGui::TextUnformatted("Curve: time (X) against amount of change (Y)");
  const ImVec2 size(300.f, 150.f);
  ImGui::InvisibleButton("clip_curve", size);
  const ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
  s.curve = {{lo.x, lo.y}, {hi.x, hi.y}};
  s.curve_drawn = true;
  const ImGuiIO& io = ImGui::GetIO();
  const glm::vec2 mouse(io.MousePos.x, io.MousePos.y);
  const ClipHandle handles[3] = {ClipHandle::amplitude, ClipHandle::time, ClipHandle::filter};
  if (ImGui::IsItemActivated()) {
    s.clip_dragging.reset();
    float best = kGrabRadius;
    for (ClipHandle h : handles) {
      const glm::vec2 p = handle_position(s.curve, h, s.clip.settings);
      const float d = std::hypot(mouse.x - p.x, mouse.y - p.y);
      if (d <= best) {
        best = d;
        s.clip_dragging = h;
        s.clip_drag_grab = mouse - p;
      }
    }
  }
  if (ImGui::IsItemActive() && s.clip_dragging)
    e.edit_clip_settings(settings_from_handle(s.curve, *s.clip_dragging, mouse - s.clip_drag_grab, s.clip.settings));
  if (ImGui::IsItemDeactivated()) {
    if (s.clip_dragging) e.end_clip_edit();
    s.clip_dragging.reset();
  }

  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(lo, hi, rgba(0.12f, 0.12f, 0.14f));
  const float y0 = curve_baseline(s.curve);
  dl->AddLine(ImVec2(lo.x, y0), ImVec2(hi.x, y0), rgba(0.35f, 0.35f, 0.38f), 1.f);
  auto polyline = [&](const scene::ClipSettings& st, ImU32 colour, float thickness) {
    ImVec2 pts[97];
    for (int n = 0; n <= 96; ++n) {
      const float u = float(n) / 96.f;
      pts[n] = ImVec2(lo.x + u * (hi.x - lo.x), std::clamp(y0 - curve_height(s.curve, st, u), lo.y, hi.y));
    }
    dl->AddPolyline(pts, 97, colour, 0, thickness);
  };
  scene::ClipSettings rest;
  rest.exaggerate = 0.f;
  polyline(rest, rgba(0.6f, 0.6f, 0.6f), 2.f);                  // grey: the clip as it is
  polyline(s.clip.settings, rgba(0.95f, 0.25f, 0.2f), 2.5f);    // red: as the handles make it
  for (ClipHandle h : handles) {
    const glm::vec2 p = handle_position(s.curve, h, s.clip.settings);
    const float d = std::hypot(mouse.x - p.x, mouse.y - p.y);
    draw_handle(dl, p, h, s.clip_dragging == h || (!s.clip_dragging && d <= kGrabRadius && ImGui::IsItemHovered()));
  }
  const scene::ClipSettings& st = s.clip.settings;
  ImGui::TextColored(ImVec4(0.95f, 0.35f, 0.3f, 1.f), "amplitude C = %.1f deg", st.exaggerate);
  ImGui::TextColored(ImVec4(0.95f, 0.65f, 0.2f, 1.f), "time shift = %+.2f (%s)", st.time_shift,
                     st.time_shift > 0.f ? "slower at the extremes" : st.time_shift < 0.f ? "faster at the extremes" : "off");
  ImGui::TextColored(ImVec4(0.7f, 0.5f, 0.95f, 1.f), "cartoon filter A = %.2f", st.cartoon_filter);
  ImGui::Text("%s%s%s%s%s%s", st.mode == ExaggerateMode::paper ? "paper mode" : "detail-preserving",
              st.foot_lock ? ", foot lock on" : "", st.jump ? ", jump" : "", st.springs.empty() ? "" : ", springs",
              st.bone_squash.empty() ? "" : ", bone squash", st.has_style() ? ", style" : "");
  const ImVec2 wpos = ImGui::GetWindowPos();
  ImGui::End();
  // The characters are framed in the canvas left of the toolbar and above this panel.
  s.clip_viewport = {{0.f, 0.f}, {std::max(win.x - toolbar_width, 64.f), std::max(wpos.y - 4.f, 64.f)}};
}

}  // namespace toonamp::editor::detail
