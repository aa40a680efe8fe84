// The camera of a rendered clip (clip_framing.h).

#include "clip_framing.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_access.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace toonamp::app {

namespace {

constexpr double kSmoothingSeconds = 1.0;  // the track's window: longer than a step, shorter than a turn
constexpr float kWorthTracking = 1.15f;    // how much larger the figure must get for the camera to move

void add_shifted(render::Bounds& into, const render::Bounds& b, glm::vec3 by) {
  if (b.empty()) return;
  into.add(b.min - by);
  into.add(b.max - by);
}

float scale_of(const render::Camera& c) { return glm::length(glm::vec3(glm::row(c.world_to_pixels, 0))); }

// Moving average of `x` over `half` samples each side, twice (a triangular window: the track's
// speed changes smoothly too), the window shrinking at the ends so the first and last frames
// keep their own place.
std::vector<float> smoothed(const std::vector<float>& x, int half) {
  std::vector<float> a = x, b(x.size());
  const int n = static_cast<int>(x.size());
  for (int pass = 0; pass < 2; ++pass) {
    for (int i = 0; i < n; ++i) {
      const int h = std::min({half, i, n - 1 - i});
      double sum = 0.0;
      for (int k = i - h; k <= i + h; ++k) sum += a[k];
      b[i] = static_cast<float>(sum / (2 * h + 1));
    }
    a.swap(b);
  }
  return a;
}

}  // namespace

render::Camera ClipFraming::at(std::size_t frame) const {
  render::Camera c = still;
  if (frame < track.size()) c.world_to_pixels = c.world_to_pixels * glm::translate(glm::mat4(1.f), -track[frame]);
  return c;
}

render::Camera ClipFraming::at_time(double seconds, double frame_seconds) const {
  if (track.empty() || !(frame_seconds > 0.0)) return still;
  const double x = std::clamp(seconds / frame_seconds, 0.0, static_cast<double>(track.size() - 1));
  const std::size_t i = std::min(static_cast<std::size_t>(x), track.size() - 1), k = std::min(i + 1, track.size() - 1);
  render::Camera c = still;
  const glm::vec3 offset = glm::mix(track[i], track[k], static_cast<float>(x - static_cast<double>(i)));
  c.world_to_pixels = c.world_to_pixels * glm::translate(glm::mat4(1.f), -offset);
  return c;
}

ClipFraming frame_clip(std::span<const ClipSample> samples, glm::vec3 up, glm::vec3 travel, double frame_seconds,
                       std::uint32_t width, std::uint32_t height) {
  render::SideViewSettings view;
  view.up = up;
  view.travel = travel;
  // Every vertex of every frame is inside the box framed, the sinking amplified one included:
  // thin margins are enough, and leave the figure large.
  view.margin = 0.05f;
  view.ground_room = 0.05f;
  ClipFraming f;
  render::Bounds all, original;
  for (const ClipSample& s : samples) {
    add_shifted(all, s.original, {});
    add_shifted(all, s.amplified, {});
    add_shifted(original, s.original, {});
  }
  f.still = render::side_view(all, width, height, view);
  f.scale = scale_of(f.still);
  if (!original.empty()) {
    float lowest = INFINITY;
    for (int k = 0; k < 8; ++k)
      lowest = std::min(lowest, glm::dot(glm::vec3((k & 1) ? original.max.x : original.min.x,
                                                   (k & 2) ? original.max.y : original.min.y,
                                                   (k & 4) ? original.max.z : original.min.z),
                                         up));
    f.ground = up * lowest;
  }
  if (samples.size() < 2) return f;

  // The root along the picture's horizontal (right = forward x up, as side_view builds it),
  // smoothed; every vertex measured from it.
  const glm::vec3 right = glm::normalize(glm::cross(f.still.forward, up));
  std::vector<float> along(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) along[i] = glm::dot(samples[i].root, right);
  const int half = std::max(1, static_cast<int>(std::lround(0.5 * kSmoothingSeconds / std::max(frame_seconds, 1e-6))));
  const std::vector<float> centre = smoothed(along, half);
  std::vector<glm::vec3> track(samples.size());
  render::Bounds relative;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    track[i] = right * (centre[i] - centre[0]);
    add_shifted(relative, samples[i].original, track[i]);
    add_shifted(relative, samples[i].amplified, track[i]);
  }
  view.travel = right;  // the still camera's axis: the tracked one must look the same way
  const render::Camera tracking = render::side_view(relative, width, height, view);
  if (scale_of(tracking) < kWorthTracking * scale_of(f.still)) return f;
  f.still = tracking;
  f.scale = scale_of(tracking);
  f.track = std::move(track);
  return f;
}

}  // namespace toonamp::app
