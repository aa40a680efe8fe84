// Time shift (paper §3.4 "uniform time-scale based on the root rotations"), both directions.

#include "toonamp/skeleton/time_shift.h"

#include <algorithm>
#include <cmath>

#include "toonamp/skeleton/jump.h"
#include "toonamp/skeleton/rotation.h"

namespace toonamp {

TimeShift prepare_time_shift(const Skeleton& skeleton, const Clip& clip,
                             const TimeShiftSettings& settings) {
  TimeShift shift;
  shift.frame_time = clip.frame_time;
  const int n = clip.frame_count;
  shift.source_duration = clip.duration();
  if (n < 2) {
    shift.duration = shift.source_duration;
    shift.source_time.assign(static_cast<size_t>(n), 0.0);
    return shift;
  }
  int root = moving_root(skeleton, clip);
  if (root < 0) root = 0;
  // Extremes of the root's height and of its rotation (rotation vectors about the median).
  std::vector<glm::quat> q(n);
  for (int f = 0; f < n; ++f) q[f] = clip.rotation(f, root);
  const glm::quat median = median_rotation(q);
  std::vector<float> curve(n);
  std::vector<int> extremes;
  for (int c = 0; c < 4; ++c) {
    for (int f = 0; f < n; ++f)
      curve[f] = c == 3 ? clip.translation(f, root).y
                        : glm::degrees(rotation_vector(glm::conjugate(median) * q[f])[c]);
    const std::vector<int> e = find_extrema(curve, settings.extrema, clip.frame_time);
    extremes.insert(extremes.end(), e.begin(), e.end());
  }
  std::sort(extremes.begin(), extremes.end());
  extremes.erase(std::unique(extremes.begin(), extremes.end()), extremes.end());
  shift.extremes = extremes;

  const double a = std::clamp(static_cast<double>(settings.amount), -0.9, 0.9);
  const double dt = clip.frame_time, w = std::max(1e-4, static_cast<double>(settings.width));
  std::vector<double> speed(n, 1.0);
  for (int f = 0; f < n; ++f) {
    double g = 0.0;
    for (int e : extremes) {
      const double d = (f - e) * dt / w;
      if (std::fabs(d) < 4.0) g = std::max(g, std::exp(-0.5 * d * d));
    }
    speed[f] = 1.0 - a * g;
  }
  // Output time of each source frame: time spent is 1 / speed.
  std::vector<double> out(n, 0.0);
  for (int f = 1; f < n; ++f) out[f] = out[f - 1] + dt / (0.5 * (speed[f - 1] + speed[f]));
  if (settings.keep_duration) {
    const double s = shift.source_duration / out[n - 1];
    for (double& t : out) t *= s;
    out[n - 1] = shift.source_duration;
  }
  shift.duration = out[n - 1];
  const int frames = static_cast<int>(std::floor(shift.duration / dt + 1e-9)) + 1;
  shift.source_time.resize(static_cast<size_t>(frames));
  int f = 0;
  for (int k = 0; k < frames; ++k) {
    const double t = std::min(k * dt, shift.duration);
    while (f + 1 < n - 1 && out[f + 1] < t) ++f;
    const double span = out[f + 1] - out[f];
    const double frac = span > 0.0 ? std::clamp((t - out[f]) / span, 0.0, 1.0) : 0.0;
    shift.source_time[k] = (f + frac) * dt;
  }
  return shift;
}

double source_time(const TimeShift& shift, double output_time) {
  const int n = static_cast<int>(shift.source_time.size());
  if (n == 0) return 0.0;
  const KeyPosition k = key_position(shift.frame_time, n, output_time, Wrap::clamp);
  return shift.source_time[k.key] + (shift.source_time[k.next] - shift.source_time[k.key]) * k.alpha;
}

Clip apply_time_shift(const Clip& clip, const TimeShift& shift) {
  Clip out;
  out.frame_time = clip.frame_time;
  out.frame_count = static_cast<int>(shift.source_time.size());
  out.joint_count = clip.joint_count;
  out.rotations.resize(static_cast<size_t>(out.frame_count) * out.joint_count);
  out.translations.resize(out.rotations.size());
  if (!clip.scales.empty()) out.scales.resize(out.rotations.size());
  out.weight_count = clip.weight_count;
  out.weights.resize(static_cast<size_t>(out.frame_count) * std::max(0, clip.weight_count));
  out.morph_tracks = clip.morph_tracks;
  Pose pose;
  pose.rotations.resize(clip.joint_count);
  pose.translations.resize(clip.joint_count);
  if (!clip.scales.empty()) pose.scales.resize(clip.joint_count);
  size_weights(clip, pose);
  for (int k = 0; k < out.frame_count; ++k) {
    sample(clip, shift.source_time[k], pose);
    for (int j = 0; j < clip.joint_count; ++j) {
      out.rotation(k, j) = pose.rotations[j];
      out.translation(k, j) = pose.translations[j];
    }
    if (!out.scales.empty())
      std::copy(pose.scales.begin(), pose.scales.end(), out.scales.begin() + static_cast<std::ptrdiff_t>(k) * clip.joint_count);
    std::copy(pose.weights.begin(), pose.weights.end(),
              out.weights.begin() + static_cast<std::ptrdiff_t>(k) * std::max(0, clip.weight_count));
  }
  return out;
}

}  // namespace toonamp
