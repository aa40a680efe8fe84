// The motion-profile widget (paper "SYSTEM UI AND INTERACTION", Fig. 8 and 15): the curve, its
// knots and the yellow control point, dragged or sketched over (widgets.h).

#include <algorithm>
#include <cmath>
#include <vector>

#include <imgui.h>

#include "controls.h"
#include "toonamp/imgui/widgets.h"

namespace toonamp::imgui {

namespace {

constexpr float kGrabRadius = 8.f;   // a press this close to a knot drags it
constexpr float kControlPointRadius = 10.f;
constexpr float kKnotGap = 0.01f;    // the least u between a dragged knot and its neighbours
constexpr int kCurveSamples = 64;

ImU32 rgba(float r, float g, float b, float a = 1.f) { return ImGui::ColorConvertFloat4ToU32(ImVec4(r, g, b, a)); }

enum class Grab { none, control_point, knot, sketch };

// The one press in progress. ImGui has one active item at a time, so one record does; it names
// the context and the item it belongs to.
struct Gesture {
  ImGuiContext* context = nullptr;
  ImGuiID item = 0;
  Grab grab = Grab::none;
  std::size_t knot = 0;
  ImVec2 offset{0.f, 0.f};  // pointer minus the knot's place at the press (no jump on grabbing)
  bool edited = false;
  std::vector<glm::vec2> sketch;  // widget space: x = u, y = value
};
thread_local Gesture gesture;

// The plot's mapping between widget space (u, value) and screen pixels.
struct Plot {
  ImVec2 lo, hi;
  float lowest;
  ImVec2 to_screen(float u, float v) const {
    return {lo.x + u * (hi.x - lo.x), hi.y - (v - lowest) / (1.f - lowest) * (hi.y - lo.y)};
  }
  glm::vec2 to_widget(ImVec2 p) const {
    return {std::clamp((p.x - lo.x) / (hi.x - lo.x), 0.f, 1.f),
            std::clamp(lowest + (hi.y - p.y) / (hi.y - lo.y) * (1.f - lowest), lowest, 1.f)};
  }
  float shown(float v) const { return std::clamp(v, lowest, 1.f); }
};

float distance(ImVec2 a, ImVec2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

bool finite(const ProfileKnot& k) { return std::isfinite(k.u) && std::isfinite(k.value); }

// The knot nearest the pointer within the grab radius, or knots.size().
std::size_t knot_at(const Profile& p, const Plot& plot, ImVec2 mouse) {
  std::size_t best = p.knots.size();
  float best_d = kGrabRadius;
  for (std::size_t k = 0; k < p.knots.size(); ++k) {
    if (!finite(p.knots[k])) continue;
    const float d = distance(mouse, plot.to_screen(std::clamp(p.knots[k].u, 0.f, 1.f), plot.shown(p.knots[k].value)));
    if (d <= best_d) best_d = d, best = k;
  }
  return best;
}

// Knot k moved to widget point w: the ends keep their u, the others stay between their
// neighbours (by u, so an unsorted list is handled too). True if it moved.
bool move_knot(Profile& p, std::size_t k, glm::vec2 w) {
  ProfileKnot& knot = p.knots[k];
  float below = -1.f, above = 2.f;  // the neighbours' u
  for (std::size_t j = 0; j < p.knots.size(); ++j) {
    if (j == k || !finite(p.knots[j])) continue;
    if (p.knots[j].u < knot.u) below = std::max(below, p.knots[j].u);
    if (p.knots[j].u > knot.u) above = std::min(above, p.knots[j].u);
  }
  float u = knot.u;
  const bool end = below < 0.f || above > 1.f;
  if (!end && below + kKnotGap <= above - kKnotGap) u = std::clamp(w.x, below + kKnotGap, above - kKnotGap);
  if (u == knot.u && w.y == knot.value) return false;
  knot = {u, w.y};
  return true;
}

void draw(const Profile& p, const Plot& plot, const ProfileOptions& o, ImGuiID item, bool hovered, ImVec2 mouse) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(plot.lo, plot.hi, rgba(0.12f, 0.12f, 0.14f));
  // The grey neutral line: above it stretches, below squashes (a speed: zero).
  dl->AddLine(plot.to_screen(0.f, 0.f), plot.to_screen(1.f, 0.f), rgba(0.55f, 0.55f, 0.55f), 1.f);
  ImVec2 curve[kCurveSamples + 1];
  for (int n = 0; n <= kCurveSamples; ++n) {
    const float u = float(n) / float(kCurveSamples);
    curve[n] = plot.to_screen(u, plot.shown(p.evaluate(u)));
  }
  dl->AddPolyline(curve, kCurveSamples + 1, rgba(0.3f, 0.8f, 1.f), 0, 2.f);
  for (const SlowPoint& sp : o.slow_points)
    if (std::isfinite(sp.u))
      dl->AddLine(plot.to_screen(std::clamp(sp.u, 0.f, 1.f), plot.lowest), plot.to_screen(std::clamp(sp.u, 0.f, 1.f), 1.f),
                  rgba(0.9f, 0.4f, 0.3f, 0.7f));
  const bool mine = gesture.context == ImGui::GetCurrentContext() && gesture.item == item;
  const std::size_t hot = mine && gesture.grab == Grab::knot ? gesture.knot
                          : hovered                         ? knot_at(p, plot, mouse)
                                                            : p.knots.size();
  for (std::size_t k = 0; k < p.knots.size(); ++k) {
    if (!finite(p.knots[k])) continue;
    const ImVec2 at = plot.to_screen(std::clamp(p.knots[k].u, 0.f, 1.f), plot.shown(p.knots[k].value));
    dl->AddCircleFilled(at, k == hot ? 4.5f : 3.f, k == hot ? rgba(1.f, 1.f, 1.f) : rgba(0.85f, 0.9f, 0.95f, 0.8f));
  }
  // The yellow control point, linked with the one on the path.
  if (o.control_point && std::isfinite(*o.control_point)) {
    const float cu = std::clamp(*o.control_point, 0.f, 1.f);
    dl->AddCircleFilled(plot.to_screen(cu, plot.shown(p.evaluate(cu))), 6.f, rgba(1.f, 0.82f, 0.f));
  }
  if (mine && gesture.sketch.size() > 1) {
    std::vector<ImVec2> pts;
    pts.reserve(gesture.sketch.size());
    for (const glm::vec2 w : gesture.sketch) pts.push_back(plot.to_screen(w.x, w.y));
    dl->AddPolyline(pts.data(), int(pts.size()), rgba(1.f, 1.f, 1.f, 0.8f), 0, 1.5f);
  }
}

}  // namespace

bool edit(Profile& profile, const ProfileOptions& o) {
  const ImGuiIO& io = ImGui::GetIO();
  ImGui::PushID(o.id);
  ImGui::BeginGroup();
  ImVec2 size = o.size;
  if (!(size.x > 0.f)) size.x = std::max(ImGui::GetContentRegionAvail().x, 120.f);
  if (!(size.y > 0.f)) size.y = 100.f;
  const ImGuiID item = ImGui::GetID("##plot");  // the ID InvisibleButton gives itself
  ImGui::InvisibleButton("##plot", size);
  const Plot plot{ImGui::GetItemRectMin(), ImGui::GetItemRectMax(), std::isfinite(o.lowest) ? std::clamp(o.lowest, -1.f, 0.f) : -1.f};
  const bool hovered = ImGui::IsItemHovered(), active = ImGui::IsItemActive();
  const ImVec2 mouse = io.MousePos;
  bool changed = false;

  if (ImGui::IsItemActivated()) {
    gesture = {};
    gesture.context = ImGui::GetCurrentContext();
    gesture.item = item;
    const std::size_t k = knot_at(profile, plot, mouse);
    float cu = 0.f;
    if (o.control_point && std::isfinite(*o.control_point)) cu = std::clamp(*o.control_point, 0.f, 1.f);
    if (o.control_point && distance(mouse, plot.to_screen(cu, plot.shown(profile.evaluate(cu)))) <= kControlPointRadius) {
      gesture.grab = Grab::control_point;
    } else if (k < profile.knots.size()) {
      gesture.grab = Grab::knot;
      gesture.knot = k;
      const ImVec2 at = plot.to_screen(std::clamp(profile.knots[k].u, 0.f, 1.f), plot.shown(profile.knots[k].value));
      gesture.offset = ImVec2(mouse.x - at.x, mouse.y - at.y);
    } else {
      gesture.grab = Grab::sketch;
    }
  }
  const bool mine = gesture.context == ImGui::GetCurrentContext() && gesture.item == item;
  if (active && mine) {
    switch (gesture.grab) {
      case Grab::control_point: {
        const float u = plot.to_widget(mouse).x;
        if (*o.control_point != u) *o.control_point = u, changed = true;
        break;
      }
      case Grab::knot:
        if (gesture.knot < profile.knots.size())
          changed = move_knot(profile, gesture.knot, plot.to_widget(ImVec2(mouse.x - gesture.offset.x, mouse.y - gesture.offset.y)));
        break;
      case Grab::sketch: {
        const glm::vec2 w = plot.to_widget(mouse);
        if (gesture.sketch.empty() || gesture.sketch.back() != w) gesture.sketch.push_back(w);
        break;
      }
      case Grab::none: break;
    }
    gesture.edited = gesture.edited || changed;
  }
  if (ImGui::IsItemDeactivated() && mine) {
    if (gesture.grab == Grab::sketch && gesture.sketch.size() >= 2) {
      Profile fitted;
      if (fit_profile(gesture.sketch, fitted, o.fit).ok() && !(fitted == profile)) {
        profile = std::move(fitted);
        changed = gesture.edited = true;
      }
    }
    if (gesture.edited)
      detail::finish(o.tracking, gesture.grab == Grab::sketch ? "profile sketched"
                                 : gesture.grab == Grab::knot ? "knot moved"
                                                              : "control point moved");
    gesture = {};
  }
  if (o.tracking && o.tracking->on_control) o.tracking->on_control(o.id);
  draw(profile, plot, o, item, hovered, mouse);
  if (hovered && !active)
    ImGui::SetTooltip("%s", o.control_point ? "Drag a white knot to reshape the curve, the yellow point to move the control point, or draw a new curve in the box"
                                            : "Drag a white knot to reshape the curve, or draw a new curve in the box");

  if (o.shapes) {
    detail::Controls c(o.tracking);
    auto shape = [&](const char* label, const char* tip, Profile (*make)()) {
      if (c.button(label, tip)) {
        Profile next = make();
        if (!(next == profile)) profile = std::move(next), changed = true;
      }
    };
    shape("bell", "Ease in and out: slow (or squashed) at both ends, fastest in the middle", [] { return Profile::bell(); });
    ImGui::SameLine();
    shape("flat", "The same all along: no easing", [] { return Profile::flat(1.f); });
    ImGui::SameLine();
    shape("ramp", "From nothing at the start to full at the end", [] { return Profile::ramp(0.f, 1.f); });
  }
  ImGui::EndGroup();
  ImGui::PopID();
  return changed;
}

}  // namespace toonamp::imgui
