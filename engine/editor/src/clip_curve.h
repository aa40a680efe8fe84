#pragma once
// The curve panel's geometry (paper §3.4, Fig. 3): a curve over time (X) of the amount of change
// (Y), grey as the clip is, red as the settings change it, and the three arrow handles that set
// those settings. Pure functions of the widget's rectangle, so tests check the mapping.
//
//   amplitude  on the red peak: a(C) = a0 * (1 + C / 45 deg) (times the filter's lift of the peak)
//   time       on the right flank; right of its rest place slows the clip down near the extremes
//              (time shift > 0, the peak widens), left speeds it up (< 0, the peak narrows)
//   filter     below the left flank; its depth is the cartoon filter's A (the anticipation dip)

#include <functional>

#include <glm/vec2.hpp>

#include "editor_state.h"

namespace toonamp::editor::detail {

// Ranges the handles cover (the CLI accepts wider ones).
inline constexpr float kCurveMinC = -40.f, kCurveMaxC = 90.f;
inline constexpr float kCurveMaxTimeShift = 0.9f;
inline constexpr float kCurveMaxFilter = 2.f;

// Where a handle sits for these settings (window pixels).
glm::vec2 handle_position(const CurveLayout& layout, ClipHandle handle, const scene::ClipSettings& settings);
// Moves a handle to window point p (its free axis only), clamped to its range: the new settings.
scene::ClipSettings settings_from_handle(const CurveLayout& layout, ClipHandle handle, glm::vec2 p,
                                         scene::ClipSettings settings);
// The curve's height above its baseline at u in [0, 1] of the widget's width (pixels, y up) for
// these settings; the grey curve is curve_height(layout, {.exaggerate = 0}, u).
float curve_height(const CurveLayout& layout, const scene::ClipSettings& settings, float u);
// The baseline's y (window pixels).
float curve_baseline(const CurveLayout& layout);

// The Clip tab's controls (inside the toolbar's tab item) and the curve panel (its own window at
// the bottom left of the canvas, when a clip is open); clip_panel.cpp.
void draw_clip_tab(Editor& editor, State& s, const std::function<void(const char*)>& remember);
void draw_clip_curve(Editor& editor, State& s, glm::vec2 window, float toolbar_width);
// Opens the bake prompt, the path defaulting to <clip>_amplified.bvh beside the clip.
void open_bake_prompt(State& s);
// Opens the clip GIF export prompt, the path defaulting to <clip>_amplified.gif beside the clip.
void open_clip_export_prompt(State& s);

}  // namespace toonamp::editor::detail
