// The controls every widget is made of (controls.h).

#include "controls.h"

namespace toonamp::imgui::detail {

void finish(Tracking* tracking, const char* what) {
  if (!tracking) return;
  tracking->finished = true;
  tracking->what = what;
}

bool Controls::after(const char* label, bool changed, const char* tip) {
  changed_ = changed_ || changed;
  if (tracking_) {
    // A slider reports the end of its drag; a box its click (ImGui deactivates it at once).
    if (ImGui::IsItemDeactivatedAfterEdit()) finish(tracking_, label);
    if (tracking_->on_control) tracking_->on_control(label);
  }
  // Last: the tooltip is a window of its own, after which the last item may not be this one.
  if (tip && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", tip);
  return changed;
}

void Controls::report(const char* label) const {
  if (tracking_ && tracking_->on_control) tracking_->on_control(label);
}

bool Controls::slider(const char* label, float& value, float lo, float hi, const char* format, const char* tip) {
  return after(label, ImGui::SliderFloat(label, &value, lo, hi, format, ImGuiSliderFlags_AlwaysClamp), tip);
}

bool Controls::slider(const char* label, int& value, int lo, int hi, const char* tip) {
  return after(label, ImGui::SliderInt(label, &value, lo, hi, "%d", ImGuiSliderFlags_AlwaysClamp), tip);
}

bool Controls::slider(const char* label, std::uint32_t& value, std::uint32_t lo, std::uint32_t hi, const char* tip) {
  return after(label, ImGui::SliderScalar(label, ImGuiDataType_U32, &value, &lo, &hi, "%u", ImGuiSliderFlags_AlwaysClamp), tip);
}

bool Controls::checkbox(const char* label, bool& value, const char* tip) {
  return after(label, ImGui::Checkbox(label, &value), tip);
}

bool Controls::button(const char* label, const char* tip) {
  const bool pressed = ImGui::SmallButton(label);
  if (pressed) finish(tracking_, label);
  after(label, false, tip);  // the caller says whether pressing it changed anything
  return pressed;
}

}  // namespace toonamp::imgui::detail
