#pragma once
// Extremes of a joint curve — the peaks and troughs an animator would key — found robustly on
// jittery motion capture: hysteresis with a prominence threshold relative to the curve's range,
// so sensor noise smaller than the threshold never makes an extreme.

#include <span>
#include <vector>

#include "toonamp/export.h"

namespace toonamp TOONAMP_VISIBLE {

struct ExtremaSettings {
  // A peak counts only once the curve has fallen this fraction of its total range below it
  // (a trough: risen above it). 0.1 keeps the beats of a walk and drops mocap jitter.
  float relative_prominence = 0.1f;
  // ...and at least this much in the curve's own units (degrees for rotations), so a channel
  // that barely moves (pure jitter, about ±0.5° in CMU hands) gets no extremes at all.
  float minimum_prominence = 1.f;
  // Seconds of Gaussian smoothing (sigma) applied before the search, so frame-to-frame sensor
  // noise on a held pose cannot cross the threshold; each extreme is then moved to the actual
  // highest (lowest) raw sample nearby. 0 disables.
  float smoothing = 1.f / 40.f;
};

// Takes a curve, settings and the seconds between frames; returns the frame indices of its
// extremes in time order, alternating peak / trough, each the actual highest (lowest) raw
// sample near the smoothed curve's extreme. The first and last frames are not included (they
// are not extremes). Costs O(n * smoothing / frame_time); allocates the result.
std::vector<int> find_extrema(std::span<const float> curve, const ExtremaSettings& settings = {},
                              double frame_time = 1.0 / 30.0);

// Takes an angle curve in degrees; removes the ±360° jumps some exporters write when an Euler
// angle crosses ±180° (each frame becomes the 360° copy nearest the previous frame), so the
// curve's extremes are the motion's, not the wrap's. Costs O(n), in place.
void unwrap_degrees(std::span<float> curve);

// Monotone cubic (Fritsch-Carlson) interpolation through knots (frame index, value): writes the
// curve at every frame 0..out.size()-1. Between two knots the curve never leaves their value
// range, and at a knot that is a local extreme of the knot values its slope is zero. Frames
// before the first knot / after the last hold the end values. Costs O(frames + knots), no
// allocation.
void interpolate_knots(std::span<const int> frames, std::span<const float> values,
                       std::span<float> out);

// Takes a curve, its extremes (find_extrema) and a tolerance; writes the monotone cubic
// (interpolate_knots) through the end frames, the extremes and as few more frames of the curve
// as keep it within `tolerance` of the curve at every frame (each pass adds, to every span
// still off by more, the frame where it is most off), and returns those knots. The rebuild
// never leaves the curve's range. Costs O(n) per pass, about log2(longest span) passes.
std::vector<int> rebuild_curve(std::span<const float> curve, std::span<const int> extremes,
                               float tolerance, std::span<float> out);

}  // namespace toonamp
