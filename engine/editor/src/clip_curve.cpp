// The curve panel's geometry (clip_curve.h).

#include "clip_curve.h"

#include <algorithm>
#include <cmath>

namespace toonamp::editor::detail {

namespace {

constexpr float kDegreesPerAmplitude = 45.f;  // C that doubles the grey peak

float width(const CurveLayout& l) { return std::max(l.hi.x - l.lo.x, 1.f); }
float height(const CurveLayout& l) { return std::max(l.hi.y - l.lo.y, 1.f); }
float centre_x(const CurveLayout& l) { return l.lo.x + 0.5f * width(l); }
float rest_amplitude(const CurveLayout& l) { return 0.25f * height(l); }
float amplitude(const CurveLayout& l, float c) { return rest_amplitude(l) * (1.f + c / kDegreesPerAmplitude); }
// The peak's half-width: wider when the clip lingers at its extremes.
float peak_width(const CurveLayout& l, float shift) { return 0.12f * width(l) * (1.f + shift); }
float filter_depth(const CurveLayout& l) { return 0.1f * height(l); }  // per unit of A
// The cartoon filter raises the peak too (x - A * LoG(x) on a bump): the red peak's height is
// amplitude * lift, so the amplitude handle sits on it.
float filter_lift(const CurveLayout& l, float a) { return 1.f + 1.5f * a * filter_depth(l) / rest_amplitude(l); }

}  // namespace

float curve_baseline(const CurveLayout& l) { return l.hi.y - 0.25f * height(l); }

glm::vec2 handle_position(const CurveLayout& l, ClipHandle handle, const scene::ClipSettings& st) {
  const float cx = centre_x(l), y0 = curve_baseline(l);
  switch (handle) {
    case ClipHandle::amplitude: return {cx, y0 - amplitude(l, st.exaggerate) * filter_lift(l, st.cartoon_filter)};
    case ClipHandle::time: return {cx + 0.2f * width(l) * (1.f + st.time_shift), y0 - 0.5f * amplitude(l, st.exaggerate)};
    case ClipHandle::filter: return {cx - 0.3f * width(l), y0 + st.cartoon_filter * filter_depth(l)};
  }
  return {cx, y0};
}

scene::ClipSettings settings_from_handle(const CurveLayout& l, ClipHandle handle, glm::vec2 p, scene::ClipSettings st) {
  const float cx = centre_x(l), y0 = curve_baseline(l);
  switch (handle) {
    case ClipHandle::amplitude: {
      const float c = ((y0 - p.y) / filter_lift(l, st.cartoon_filter) / rest_amplitude(l) - 1.f) * kDegreesPerAmplitude;
      st.exaggerate = std::clamp(c, kCurveMinC, kCurveMaxC);
      break;
    }
    case ClipHandle::time: {
      const float shift = (p.x - cx) / (0.2f * width(l)) - 1.f;
      st.time_shift = std::clamp(shift, -kCurveMaxTimeShift, kCurveMaxTimeShift);
      break;
    }
    case ClipHandle::filter:
      st.cartoon_filter = std::clamp((p.y - y0) / filter_depth(l), 0.f, kCurveMaxFilter);
      break;
  }
  return st;
}

float curve_height(const CurveLayout& l, const scene::ClipSettings& st, float u) {
  // A bump at the centre (one extreme of a joint's curve), and the cartoon filter's
  // x - A * LoG(x) on it: the peak rises and a dip appears on either side.
  const float dx = (u - 0.5f) * width(l);
  const float w = peak_width(l, st.time_shift);
  const float r2 = dx * dx / (w * w);
  const float bump = std::exp(-0.5f * r2);
  const float a = amplitude(l, st.exaggerate);
  return a * bump + st.cartoon_filter * filter_depth(l) * 1.5f * (1.f - r2) * bump * (a / rest_amplitude(l));
}

}  // namespace toonamp::editor::detail
