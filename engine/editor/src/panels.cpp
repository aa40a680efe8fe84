// The Dear ImGui panels (paper "SYSTEM UI AND INTERACTION", Fig. 7): the seven amplifier icons
// along the top of the canvas, the toolbar on the right with its Tools and Motion Controls tabs,
// the motion-profile widgets at the bottom, the radial menu, help, file prompts and shortcuts.
// Plain ImGui calls over the editor's state: tests run them with no window.

#include <cstdio>
#include <cstring>
#include <vector>

#include <imgui.h>

#include "clip_curve.h"
#include "editor_state.h"
#include "toonamp/imgui/widgets.h"

namespace toonamp::editor {

namespace {

// GLFW key codes, the indices imgui_impl_glfw (1.86) writes into io.KeysDown.
constexpr int kKeySpace = 32;
constexpr int kKeyEscape = 256;
constexpr int kKeyDelete = 261;
constexpr int kKeyF1 = 290;
constexpr int key(char c) { return static_cast<unsigned char>(c); }

enum class Command {
  none, undo, redo, save, save_as, open, new_document, quit, export_gif, import_png, help,
  delete_object, deselect, tool, amplifier, foot_lock, bake_clip,
};

struct Binding {
  int key;  // < 0: a mouse gesture, listed in the help only
  bool ctrl, shift;
  Command command;
  int argument;  // the Tool or Amplifier
  Shortcut text;
};

// The one table: draw_ui handles these and the help panel lists them.
const std::vector<Binding>& bindings() {
  static const std::vector<Binding> table = {
      {key('Z'), true, false, Command::undo, 0, {"Ctrl+Z", "Undo"}},
      {key('Z'), true, true, Command::redo, 0, {"Ctrl+Shift+Z", "Redo"}},
      {key('Y'), true, false, Command::redo, 0, {"Ctrl+Y", "Redo"}},
      {key('S'), true, false, Command::save, 0, {"Ctrl+S", "Save (asks for a file the first time)"}},
      {key('S'), true, true, Command::save_as, 0, {"Ctrl+Shift+S", "Save as"}},
      {key('O'), true, false, Command::open, 0, {"Ctrl+O", "Open a scene, or a .bvh / .gltf / .glb clip"}},
      {key('N'), true, false, Command::new_document, 0, {"Ctrl+N", "New document"}},
      {key('I'), true, false, Command::import_png, 0, {"Ctrl+I", "Import a PNG as a sprite object"}},
      {key('E'), true, false, Command::export_gif, 0, {"Ctrl+E", "Export a looping GIF (of the clip, while it shows)"}},
      {key('Q'), true, false, Command::quit, 0, {"Ctrl+Q", "Quit (asks to save unsaved changes)"}},
      {kKeyF1, false, false, Command::help, 0, {"F1 or H", "Show / hide this help"}},
      {key('H'), false, false, Command::help, 0, {"", ""}},
      {key('P'), false, false, Command::tool, int(Tool::pen), {"P", "Pen (pressure, else speed sets the width)"}},
      {key('E'), false, false, Command::tool, int(Tool::eraser), {"E", "Eraser"}},
      {key('L'), false, false, Command::tool, int(Tool::lasso), {"L", "Lasso: encircle strokes to make an object"}},
      {key('V'), false, false, Command::tool, int(Tool::select), {"V", "Select (radial menu: translate, rotate, pivot)"}},
      {key('R'), false, false, Command::tool, int(Tool::rigid_brush), {"R", "Rigid brush"}},
      {key('S'), false, false, Command::tool, int(Tool::stationary_brush), {"S", "Stationary brush"}},
      {key('K'), false, false, Command::tool, int(Tool::parent_link), {"K", "Parent-link stroke (child to parent)"}},
      {key('A'), false, false, Command::tool, int(Tool::anticipation_pose), {"A", "Anticipation-pose stroke"}},
      {key('B'), false, false, Command::tool, int(Tool::break_point), {"B", "Break-point: click the motion path"}},
      {key('1'), false, false, Command::amplifier, int(Amplifier::squash_stretch), {"1", "Toggle squash & stretch"}},
      {key('2'), false, false, Command::amplifier, int(Amplifier::arcs), {"2", "Toggle arcs"}},
      {key('3'), false, false, Command::amplifier, int(Amplifier::anticipation), {"3", "Toggle anticipation"}},
      {key('4'), false, false, Command::amplifier, int(Amplifier::follow_through), {"4", "Toggle follow-through"}},
      {key('5'), false, false, Command::amplifier, int(Amplifier::secondary_motion), {"5", "Toggle secondary motion"}},
      {key('6'), false, false, Command::amplifier, int(Amplifier::slow_in_out), {"6", "Toggle slow-in / slow-out"}},
      {key('7'), false, false, Command::amplifier, int(Amplifier::staging), {"7", "Toggle staging"}},
      {key('F'), false, false, Command::foot_lock, 0, {"F", "Clip: foot lock on / off"}},
      {key('B'), true, false, Command::bake_clip, 0, {"Ctrl+B", "Clip: bake the amplified clip to BVH"}},
      {kKeyDelete, false, false, Command::delete_object, 0, {"Delete", "Delete the selected object"}},
      {kKeyEscape, false, false, Command::deselect, 0, {"Esc", "Deselect"}},
      {-1, false, false, Command::none, 0, {"Middle / right drag, Space+drag", "Pan the canvas"}},
      {-1, false, false, Command::none, 0, {"Scroll", "Zoom about the cursor"}},
      {-1, false, false, Command::none, 0, {"Drag the red handle", "Clip: amplitude (exaggeration C of the extremes)"}},
      {-1, false, false, Command::none, 0, {"Drag the orange handle", "Clip: time near the extremes (right slower, left faster)"}},
      {-1, false, false, Command::none, 0, {"Drag the purple handle", "Clip: cartoon filter (anticipation, follow-through)"}},
  };
  return table;
}

ImU32 color_u32(float r, float g, float b, float a = 1.f) {
  return ImGui::ColorConvertFloat4ToU32(ImVec4(r, g, b, a));
}

ImVec2 iv(glm::vec2 v) { return {v.x, v.y}; }

}  // namespace

std::span<const Shortcut> Editor::shortcuts() {
  static const std::vector<Shortcut> list = [] {
    std::vector<Shortcut> out;
    for (const Binding& b : bindings())
      if (b.text.keys[0] != '\0') out.push_back(b.text);
    return out;
  }();
  return list;
}

namespace {

// --- file prompts ---------------------------------------------------------------------------------

void open_file_popup(Editor::State& s, Editor::State::FilePopup which, const std::string& initial) {
  s.file_popup = which;
  s.file_popup_pending = true;
  std::snprintf(s.path_buffer, sizeof s.path_buffer, "%s", initial.c_str());
}

}  // namespace

// One frame of every panel.
void Editor::draw_ui() {
  State& s = *state_;
  ImGuiIO& io = ImGui::GetIO();
  s.space_held = !io.WantTextInput && ImGui::IsKeyDown(kKeySpace);
  for (auto& r : s.icon_rects) r.reset();
  for (auto& r : s.profile_rects) r.reset();
  s.control_rects.clear();
  // Remembers where a control was drawn (tests and scripted e2e runs find it there).
  auto remember = [&](const char* label) {
    const ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
    s.control_rects[label] = Rect{{lo.x, lo.y}, {hi.x, hi.y}};
  };
  std::optional<Tab> front = s.show_tab;
  s.show_tab.reset();

  // --- shortcuts ----------------------------------------------------------------------------------
  const bool modal = s.quit_prompt || s.file_popup != State::FilePopup::none;
  if (!io.WantTextInput && !modal) {
    for (const Binding& b : bindings()) {
      if (b.key < 0 || b.ctrl != io.KeyCtrl || b.shift != io.KeyShift) continue;
      if (!ImGui::IsKeyPressed(b.key, false)) continue;
      std::string error;
      switch (b.command) {
        case Command::none: break;
        case Command::undo: undo(); break;
        case Command::redo: redo(); break;
        case Command::save:
          if (s.path.empty()) open_file_popup(s, State::FilePopup::save_as, "scene.json");
          else save(s.path, error);
          break;
        case Command::save_as: open_file_popup(s, State::FilePopup::save_as, s.path.empty() ? "scene.json" : s.path); break;
        case Command::open: open_file_popup(s, State::FilePopup::open, s.path); break;
        case Command::new_document:
          if (dirty()) s.status = "unsaved changes: save first, or undo them (new document refused)";
          else new_document();
          break;
        case Command::import_png: open_file_popup(s, State::FilePopup::import_png, ""); break;
        case Command::export_gif:
          if (!s.clip.path.empty() && s.clip_show != ClipShow::scene) detail::open_clip_export_prompt(s);
          else open_file_popup(s, State::FilePopup::export_gif, detail::export_gif_path(s.path));
          break;
        case Command::quit: request_quit(); break;
        case Command::help: s.help = !s.help; break;
        case Command::delete_object:
          if (s.selected) delete_object(*s.selected);
          break;
        case Command::deselect: select(std::nullopt); break;
        case Command::tool: set_tool(static_cast<Tool>(b.argument)); break;
        case Command::amplifier: toggle_amplifier(static_cast<Amplifier>(b.argument)); break;
        case Command::foot_lock: toggle_foot_lock(); break;
        case Command::bake_clip: detail::open_bake_prompt(s); break;
      }
      break;  // one shortcut per frame
    }
  }

  // Panels lay out in ImGui's coordinates, which are the window pixels pointer events use.
  const glm::vec2 win = io.DisplaySize.x > 0.f && io.DisplaySize.y > 0.f
                            ? glm::vec2(io.DisplaySize.x, io.DisplaySize.y)
                            : s.window_size;
  constexpr float kToolbarWidth = 320.f;

  // --- the radial menu and selection (drawn on the canvas, under every window) --------------------
  ImDrawList* bg = ImGui::GetBackgroundDrawList();
  if (s.selected) {
    const Box b = detail::current_box(s, *s.selected);
    if (!b.empty)
      bg->AddRect(iv(to_window(b.min)), iv(to_window(b.max)), color_u32(0.2f, 0.5f, 0.95f, 0.6f), 4.f);
    auto handle = [&](RadialHandle h, const char* label, ImU32 colour) {
      const auto p = radial_handle(h);
      if (!p) return;
      bg->AddCircleFilled(iv(*p), 13.f, colour, 20);
      const ImVec2 ts = ImGui::CalcTextSize(label);
      bg->AddText(ImVec2(p->x - ts.x * 0.5f, p->y - ts.y * 0.5f), color_u32(1, 1, 1), label);
    };
    handle(RadialHandle::translate, "T", color_u32(0.2f, 0.5f, 0.95f, 0.9f));
    handle(RadialHandle::rotate, "R", color_u32(0.2f, 0.7f, 0.4f, 0.9f));
    handle(RadialHandle::rigid_brush, "Rg", color_u32(0.85f, 0.2f, 0.2f, 0.9f));
    handle(RadialHandle::stationary_brush, "St", color_u32(0.15f, 0.35f, 0.9f, 0.9f));
    if (const auto p = radial_handle(RadialHandle::pivot)) {
      const ImU32 c = color_u32(0.95f, 0.4f, 0.1f, 1.f);
      bg->AddCircle(iv(*p), 7.f, c, 16, 2.f);
      bg->AddLine(ImVec2(p->x - 11, p->y), ImVec2(p->x + 11, p->y), c, 1.5f);
      bg->AddLine(ImVec2(p->x, p->y - 11), ImVec2(p->x, p->y + 11), c, 1.5f);
    }
  }

  // --- the seven amplifier icons along the top of the canvas -----------------------------------
  if (s.selected) {
    ImGui::SetNextWindowPos(ImVec2(8.f, 8.f));
    ImGui::Begin("##amplifiers", nullptr,
                 ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                     ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing |
                     ImGuiWindowFlags_NoMove);
    static constexpr const char* kShort[kAmplifierCount] = {"Squash", "Arcs", "Anticip.", "Follow", "Second.", "Slow", "Staging"};
    for (int i = 0; i < kAmplifierCount; ++i) {
      const auto a = static_cast<Amplifier>(i);
      const bool on = amplifier_enabled(a);
      if (i) ImGui::SameLine();
      ImGui::PushStyleColor(ImGuiCol_Button, on ? ImVec4(0.95f, 0.7f, 0.1f, 1.f) : ImVec4(0.3f, 0.3f, 0.33f, 1.f));
      ImGui::PushStyleColor(ImGuiCol_Text, on ? ImVec4(0.1f, 0.1f, 0.1f, 1.f) : ImVec4(0.9f, 0.9f, 0.9f, 1.f));
      ImGui::PushID(i);
      if (ImGui::Button(kShort[i], ImVec2(70.f, 40.f))) toggle_amplifier(a);
      ImGui::PopID();
      ImGui::PopStyleColor(2);
      const ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
      s.icon_rects[i] = Rect{{lo.x, lo.y}, {hi.x, hi.y}};
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s (%s): tap to toggle", amplifier_name(a), on ? "on" : "off");
    }
    ImGui::End();
  }

  // --- the toolbar: Tools and Motion Controls ---------------------------------------------------
  // --- the status bar: one line along the bottom, the whole message on hover ----------------
  const float bar = detail::kStatusBarHeight;
  ImGui::SetNextWindowPos(ImVec2(0.f, win.y - bar));
  ImGui::SetNextWindowSize(ImVec2(win.x, bar));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(8.f, 4.f));
  ImGui::Begin("##status", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoBringToFrontOnFocus |
                   ImGuiWindowFlags_NoScrollWithMouse);
  ImGui::TextUnformatted(s.status.empty() ? "ready" : s.status.c_str());
  remember("##status");
  if (!s.status.empty() && ImGui::IsItemHovered() && ImGui::CalcTextSize(s.status.c_str()).x > win.x - 16.f) {
    ImGui::BeginTooltip();
    ImGui::PushTextWrapPos(std::min(win.x * 0.8f, 900.f));
    ImGui::TextUnformatted(s.status.c_str());
    ImGui::PopTextWrapPos();
    ImGui::EndTooltip();
  }
  ImGui::End();
  ImGui::PopStyleVar();

  ImGui::SetNextWindowPos(ImVec2(win.x - kToolbarWidth, 0.f));
  ImGui::SetNextWindowSize(ImVec2(kToolbarWidth, win.y - bar));
  ImGui::Begin("toonamp", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                   ImGuiWindowFlags_NoSavedSettings);
  // One line (a long path is clipped, whole on hover): nothing below it moves.
  const std::string title_line = (s.path.empty() ? std::string("(new document)") : s.path) + (dirty() ? " *" : "");
  ImGui::TextUnformatted(title_line.c_str());
  if (ImGui::IsItemHovered() && !s.path.empty()) ImGui::SetTooltip("%s", title_line.c_str());
  ImGui::Separator();
  if (ImGui::BeginTabBar("tabs")) {
    if (ImGui::BeginTabItem("Tools", nullptr, front == Tab::tools ? ImGuiTabItemFlags_SetSelected : 0)) {
      for (Tool t : {Tool::pen, Tool::eraser, Tool::lasso, Tool::select, Tool::rigid_brush,
                     Tool::stationary_brush, Tool::parent_link, Tool::anticipation_pose, Tool::break_point}) {
        if (ImGui::RadioButton(tool_name(t), s.tool == t)) set_tool(t);
        remember(tool_name(t));
      }
      ImGui::TextUnformatted("break-points add:");
      ImGui::SameLine();
      if (ImGui::RadioButton("slow point", s.break_point_kind == ProfileKind::velocity)) s.break_point_kind = ProfileKind::velocity;
      ImGui::SameLine();
      if (ImGui::RadioButton("squash", s.break_point_kind == ProfileKind::squash_stretch)) s.break_point_kind = ProfileKind::squash_stretch;
      ImGui::Separator();
      ImGui::SliderFloat("pen width", &s.pen_width, 0.5f, 40.f, "%.1f px");
      float col[4] = {s.pen_color.r, s.pen_color.g, s.pen_color.b, s.pen_color.a};
      if (ImGui::ColorEdit4("pen colour", col, ImGuiColorEditFlags_NoInputs)) s.pen_color = {col[0], col[1], col[2], col[3]};
      ImGui::SliderFloat("brush radius", &s.brush_radius, 1.f, 120.f, "%.0f px");
      ImGui::Separator();
      ImGui::TextUnformatted("Overlays");
      ImGui::Checkbox("lattice", &s.overlays.lattice);
      ImGui::SameLine();
      ImGui::Checkbox("path", &s.overlays.path);
      ImGui::Checkbox("line of action", &s.overlays.line_of_action);
      ImGui::SameLine();
      ImGui::Checkbox("control point", &s.overlays.control_point);
      ImGui::Separator();
      if (ImGui::Button("Undo")) undo();
      ImGui::SameLine();
      if (ImGui::Button("Redo")) redo();
      ImGui::SameLine();
      if (ImGui::Button("Help")) s.help = !s.help;
      if (ImGui::Button("Open...")) open_file_popup(s, State::FilePopup::open, s.path);
      ImGui::SameLine();
      if (ImGui::Button("Save")) {
        std::string error;
        if (s.path.empty()) open_file_popup(s, State::FilePopup::save_as, "scene.json");
        else save(s.path, error);
      }
      ImGui::SameLine();
      if (ImGui::Button("Save as...")) open_file_popup(s, State::FilePopup::save_as, s.path.empty() ? "scene.json" : s.path);
      if (ImGui::Button("Import PNG...")) open_file_popup(s, State::FilePopup::import_png, "");
      ImGui::SameLine();
      if (ImGui::Button("Export GIF...")) open_file_popup(s, State::FilePopup::export_gif, detail::export_gif_path(s.path));
      ImGui::Separator();
      ImGui::TextUnformatted("Objects");
      for (std::size_t i = 0; i < s.doc.objects.size(); ++i) {
        ImGui::PushID(int(i));
        if (ImGui::Selectable(s.doc.objects[i].name.c_str(), s.selected == i)) select(i);
        ImGui::PopID();
      }
      if (s.selected && ImGui::Button("Delete object")) delete_object(*s.selected);
      ImGui::EndTabItem();
    }
    if (ImGui::BeginTabItem("Motion Controls", nullptr,
                            front == Tab::motion_controls ? ImGuiTabItemFlags_SetSelected : 0)) {
      if (!s.selected) {
        ImGui::TextWrapped("Select an object (Select tool, or the Objects list) to set its motion.");
      } else {
        const std::size_t i = *s.selected;
        io::SceneObject& o = s.doc.objects[i];
        ImGui::Text("%s", o.name.c_str());
        ImGui::PushItemWidth(170.f);  // room for the labels beside the sliders
        AmplifierSettings a = o.desc.amplifiers;
        SolverSettings solver = o.desc.solver;
        float period = o.desc.motion.period;
        // Every control: the world follows while it moves; its release is one undo step.
        imgui::Tracking tracking;
        tracking.on_control = remember;
        bool changed = false;
        const MotionKind kind = o.desc.motion.kind;
        ImGui::Text("motion: %s", kind == MotionKind::kTranslation ? "translation"
                                  : kind == MotionKind::kRotation  ? "rotation"
                                  : kind == MotionKind::kDriven    ? "driven"
                                                                   : "none (record one with the radial menu)");
        if (kind == MotionKind::kTranslation || kind == MotionKind::kRotation) {
          changed |= ImGui::SliderFloat("loop period", &period, 0.f, 10.f, period > 0.f ? "%.2f s" : "as recorded");
          if (ImGui::IsItemDeactivatedAfterEdit()) tracking.finished = true;
          remember("loop period");
        }
        // The amplifiers' own controls are toonamp::imgui's, as a game's overlay has them; the
        // profiles are at the bottom of the canvas, and these lines are the editor's.
        imgui::AmplifierPanel panel;
        panel.solver = &solver;
        panel.profiles = false;
        panel.tracking = &tracking;
        panel.more = [&](imgui::Section section) {
          if (section == imgui::Section::follow_through) ImGui::TextWrapped("%zu painted region(s)", o.roles.size());
          if (section == imgui::Section::secondary_motion)
            ImGui::TextWrapped("parent: %s", o.parent.empty() ? "(none: draw a parent-link stroke)" : o.parent.c_str());
          if (section == imgui::Section::anticipation && a.anticipation.pose.empty())
            ImGui::TextWrapped("(sketch a pose with the pose tool)");
        };
        changed |= imgui::edit(a, panel);
        const bool released = tracking.finished;
        ImGui::PopItemWidth();
        if (changed) {
          o.desc.amplifiers = a;
          o.desc.solver = solver;
          o.desc.motion.period = period;
          s.live_edit = true;
          detail::apply_live(s, i);
        }
        if (released) {
          detail::commit_live(s);
          s.status = "settings changed";
        }
      }
      ImGui::EndTabItem();
    }
    if (ImGui::BeginTabItem("Clip", nullptr, front == Tab::clip ? ImGuiTabItemFlags_SetSelected : 0)) {
      detail::draw_clip_tab(*this, s, remember);
      ImGui::EndTabItem();
    }
    ImGui::EndTabBar();
  }
  ImGui::End();

  // --- the clip's curve panel (bottom left, where the profile widgets go for objects) ------------
  const bool clip_shown = !s.clip.path.empty() && s.clip_show != ClipShow::scene;
  detail::draw_clip_curve(*this, s, win, kToolbarWidth);

  // --- motion-profile widgets at the bottom of the canvas --------------------------------------
  if (s.selected && !clip_shown) {
    const std::size_t i = *s.selected;
    const AmplifierSettings& a = s.doc.objects[i].desc.amplifiers;
    const bool show[2] = {a.slow_in_out.enabled, a.squash_stretch.enabled};
    if (show[0] || show[1]) {
      ImGui::SetNextWindowPos(ImVec2(8.f, win.y - 8.f - detail::kStatusBarHeight), ImGuiCond_Always, ImVec2(0.f, 1.f));
      ImGui::Begin("##profiles", nullptr,
                   ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                       ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoMove);
      bool first = true;
      for (int k = 0; k < 2; ++k) {
        if (!show[k]) continue;
        const auto kind = static_cast<ProfileKind>(k);
        if (!first) ImGui::SameLine();
        first = false;
        ImGui::BeginGroup();
        ImGui::TextUnformatted(kind == ProfileKind::velocity ? "Velocity (slow-in / slow-out)" : "Squash & stretch");
        // toonamp::imgui's widget on a copy: the world follows while a knot, the control point
        // (linked with the one on the path) or a sketch moves; the release is one undo step.
        const AmplifierSettings& now = s.doc.objects[i].desc.amplifiers;
        Profile profile = kind == ProfileKind::velocity ? now.slow_in_out.profile : now.squash_stretch.profile;
        float control_point = now.slow_in_out.control_point;
        imgui::Tracking tracking;
        tracking.on_control = [&](const char* label) {
          if (std::strcmp(label, "profile") != 0) return;
          const ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
          s.profile_rects[k] = Rect{{lo.x, lo.y}, {hi.x, hi.y}};
        };
        imgui::ProfileOptions options;
        options.id = "profile";
        options.lowest = kind == ProfileKind::velocity ? 0.f : -1.f;  // a speed; signed around the neutral line
        options.size = ImVec2(260.f, 110.f);
        options.control_point = &control_point;
        if (kind == ProfileKind::velocity) options.slow_points = now.slow_in_out.slow_points;
        options.tracking = &tracking;
        ImGui::PushID(k);
        const bool changed = imgui::edit(profile, options);
        ImGui::PopID();
        if (changed) {
          AmplifierSettings& target = s.doc.objects[i].desc.amplifiers;
          (kind == ProfileKind::velocity ? target.slow_in_out.profile : target.squash_stretch.profile) = std::move(profile);
          target.slow_in_out.control_point = control_point;
          s.live_edit = true;
          detail::apply_live(s, i);
        }
        if (tracking.finished) {
          detail::commit_live(s);
          s.status = tracking.what == "control point moved"
                         ? tracking.what
                         : (kind == ProfileKind::velocity ? "velocity profile: " : "squash & stretch profile: ") + tracking.what;
        }
        ImGui::EndGroup();
      }
      ImGui::End();
    }
  }

  // --- help -----------------------------------------------------------------------------------------
  if (s.help) {
    ImGui::SetNextWindowPos(ImVec2(win.x * 0.5f - kToolbarWidth * 0.5f, win.y * 0.5f), ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
    ImGui::Begin("Help", &s.help, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings);
    ImGui::TextUnformatted("Sketch with the pen, lasso strokes into an object, select it and drag the");
    ImGui::TextUnformatted("radial menu's T (translate) or R (rotate) handle to record a looping motion.");
    ImGui::TextUnformatted("Tap the amplifier icons along the top to add the principles of animation.");
    ImGui::TextUnformatted("Clips: open a .bvh / .gltf / .glb (Ctrl+O or the Clip tab). The curve panel's");
    ImGui::TextUnformatted("three handles amplify it live: red (up/down) the amplitude C of the extremes,");
    ImGui::TextUnformatted("orange (left/right) the time near them (right: slower, the pose reads; left:");
    ImGui::TextUnformatted("faster), purple (down) the cartoon filter's anticipation and follow-through.");
    ImGui::TextUnformatted("The Clip tab: foot lock, paper or detail-preserving mode, bake to BVH, GIF.");
    ImGui::Separator();
    if (ImGui::BeginTable("shortcuts", 2, ImGuiTableFlags_RowBg)) {
      for (const Shortcut& sc : shortcuts()) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(sc.keys);
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(sc.action);
      }
      ImGui::EndTable();
    }
    ImGui::End();
  }

  // --- file prompts (Open, Save as, Import PNG, Export GIF) -----------------------------------------
  if (s.file_popup_pending) {
    ImGui::OpenPopup("File");
    s.file_popup_pending = false;
  }
  if (ImGui::BeginPopupModal("File", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    using P = State::FilePopup;
    const char* title = s.file_popup == P::open              ? "Open scene (or a .bvh / .gltf / .glb clip)"
                        : s.file_popup == P::save_as         ? "Save scene as"
                        : s.file_popup == P::import_png      ? "Import PNG as a sprite object"
                        : s.file_popup == P::open_clip       ? "Open clip (.bvh, .gltf, .glb)"
                        : s.file_popup == P::bake_clip       ? "Bake the amplified clip to BVH"
                        : s.file_popup == P::export_clip_gif ? "Export the clip (original | amplified) as GIF"
                                                             : "Export looping GIF";
    ImGui::TextUnformatted(title);
    if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
    const bool enter = ImGui::InputText("path", s.path_buffer, sizeof s.path_buffer, ImGuiInputTextFlags_EnterReturnsTrue);
    bool close = false;
    // Opening replaces the document and its history: say so when that loses changes.
    const bool loses = s.file_popup == P::open && dirty() && !scene::is_clip_path(s.path_buffer);
    if (loses) ImGui::TextColored(ImVec4(1.f, 0.6f, 0.2f, 1.f), "The document has unsaved changes; opening discards them.");
    if (ImGui::Button(loses ? "Discard changes and open" : "OK") || enter) {
      const std::string p = s.path_buffer;
      std::string error;
      bool ok = !p.empty();
      if (ok) switch (s.file_popup) {
          case P::open: ok = scene::is_clip_path(p) ? open_clip(p, error) : open(p, error); break;
          case P::open_clip: ok = open_clip(p, error); break;
          case P::bake_clip: ok = bake_clip(p, error); break;
          case P::export_clip_gif: request_clip_export(p); break;
          case P::save_as:
            ok = save(p, error);
            if (ok && s.quit_after_save) s.quit = true;
            break;
          case P::import_png: {
            const glm::vec2 centre{0.5f * float(s.doc.canvas.width), 0.5f * float(s.doc.canvas.height)};
            ok = import_png(p, centre);
            break;
          }
          case P::export_gif: request_export(p); break;
          case P::none: break;
        }
      close = ok;  // on failure the prompt stays, showing why
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) close = true;
    if (close) s.quit_after_save = false;
    if (!s.status.empty()) ImGui::TextWrapped("%s", s.status.c_str());
    if (close) {
      s.file_popup = P::none;
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  } else if (s.file_popup != State::FilePopup::none && !s.file_popup_pending) {
    s.file_popup = State::FilePopup::none;  // closed by ImGui (e.g. Escape)
  }

  // --- the unsaved-changes prompt on quit -------------------------------------------------------
  if (s.quit_prompt && !ImGui::IsPopupOpen("Unsaved changes")) ImGui::OpenPopup("Unsaved changes");
  if (ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::TextUnformatted("The document has unsaved changes.");
    std::string error;
    if (ImGui::Button(s.path.empty() ? "Save as..." : "Save and quit")) {
      if (s.path.empty()) {
        s.quit_prompt = false;
        s.quit_after_save = true;
        open_file_popup(s, State::FilePopup::save_as, "scene.json");
      } else {
        answer_quit_prompt(QuitAnswer::save, error);
      }
    }
    ImGui::SameLine();
    if (ImGui::Button("Discard and quit")) answer_quit_prompt(QuitAnswer::discard, error);
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) answer_quit_prompt(QuitAnswer::cancel, error);
    if (!error.empty()) ImGui::TextWrapped("%s", error.c_str());
    if (!s.quit_prompt) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
}

}  // namespace toonamp::editor
