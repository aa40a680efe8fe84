#pragma once
// The controls every widget is made of: an ImGui slider, box or button that also says what it
// does on hover and reports to the caller's Tracking. Internal to toonamp::imgui.

#include <cstdint>

#include <imgui.h>

#include "toonamp/imgui/widgets.h"

namespace toonamp::imgui::detail {

// Marks the gesture that ended this frame as finished (an undo step for the caller).
void finish(Tracking* tracking, const char* what);

// Collects "changed" over a widget's controls and reports each one.
class Controls {
 public:
  explicit Controls(Tracking* tracking) : tracking_(tracking) {}

  // Sliders clamp what the user sets to [lo, hi] (typing too); `tip` shows on hover.
  bool slider(const char* label, float& value, float lo, float hi, const char* format, const char* tip);
  bool slider(const char* label, int& value, int lo, int hi, const char* tip);
  bool slider(const char* label, std::uint32_t& value, std::uint32_t lo, std::uint32_t hi, const char* tip);
  bool checkbox(const char* label, bool& value, const char* tip);
  // A small button: true when pressed (a finished gesture of its own); the caller adds what
  // pressing it changed.
  bool button(const char* label, const char* tip);
  // Tells the caller about an item that edits nothing (a header, a list that opens).
  void report(const char* label) const;
  // After a control drawn elsewhere (a nested widget): folds its result in.
  bool add(bool changed) { return changed_ = changed_ || changed; }

  bool changed() const { return changed_; }
  Tracking* tracking() const { return tracking_; }

 private:
  bool after(const char* label, bool changed, const char* tip);
  Tracking* tracking_;
  bool changed_ = false;
};

}  // namespace toonamp::imgui::detail
