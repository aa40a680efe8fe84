// Jump exaggeration (paper §3.3.2): eq. (1) on the root height, extra knots, landing bounce.

#include "toonamp/skeleton/jump.h"

#include <algorithm>
#include <cmath>

namespace toonamp {

namespace {
float factor(float x, const ChannelExaggeration& c) {
  if (x >= c.median) return c.maximum > c.median ? (x - c.median) / (c.maximum - c.median) : 0.f;
  return c.minimum < c.median ? -(x - c.median) / (c.minimum - c.median) : 0.f;
}
}  // namespace

JumpExaggeration prepare_jump(const Skeleton& skeleton, const Clip& clip,
                              const JumpSettings& settings) {
  JumpExaggeration jump;
  jump.frame_time = clip.frame_time;
  jump.up = glm::length(settings.up) > 0.f ? glm::normalize(settings.up) : glm::vec3(0, 1, 0);
  jump.root = moving_root(skeleton, clip);
  const int n = clip.frame_count;
  if (jump.root < 0 || n == 0) return jump;
  std::vector<float> h(n);
  for (int f = 0; f < n; ++f) h[f] = glm::dot(clip.translation(f, jump.root), jump.up);
  // Median, extremes and eq. (1)'s factors come from the plain exaggeration of the height.
  std::vector<float> scratch_base(n), scratch_offset(n);
  jump.height = exaggerate_curve(h, settings.mode, settings.extrema, scratch_base, scratch_offset,
                                 clip.frame_time);
  const ChannelExaggeration& c = jump.height;

  struct Knot {
    int frame;
    float offset;
  };
  std::vector<Knot> knots;
  knots.push_back({0, factor(h[0], c)});
  for (int e : c.extrema) knots.push_back({e, factor(h[e], c)});
  if (n > 1) knots.push_back({n - 1, factor(h[n - 1], c)});
  // Landing bounce: a trough right after an apex gets a rebound knot shortly after it.
  const int bounce_frames = std::max(1, static_cast<int>(std::lround(settings.bounce_time / clip.frame_time)));
  std::vector<Knot> bounces;
  for (size_t i = 1; i < c.extrema.size(); ++i) {
    const int peak = c.extrema[i - 1], trough = c.extrema[i];
    if (h[trough] >= h[peak]) continue;  // not a landing
    const int at = trough + bounce_frames;
    const int limit = i + 1 < c.extrema.size() ? c.extrema[i + 1] : n - 1;
    if (at >= limit) continue;
    bounces.push_back({at, settings.bounce * factor(h[peak], c)});
  }
  // Keep more than the extremes: regular knots in between, away from the special ones.
  const int spacing = std::max(2, static_cast<int>(std::lround(settings.knot_spacing / clip.frame_time)));
  std::vector<int> special;
  for (const Knot& k : knots) special.push_back(k.frame);
  for (const Knot& k : bounces) special.push_back(k.frame);
  std::sort(special.begin(), special.end());
  for (int f = spacing; f < n - 1; f += spacing) {
    const auto it = std::lower_bound(special.begin(), special.end(), f);
    const int after = it == special.end() ? n + spacing : *it;
    const int before = it == special.begin() ? -spacing : *(it - 1);
    if (after - f >= spacing / 2 && f - before >= spacing / 2) knots.push_back({f, factor(h[f], c)});
  }
  knots.insert(knots.end(), bounces.begin(), bounces.end());
  std::sort(knots.begin(), knots.end(), [](const Knot& a, const Knot& b) { return a.frame < b.frame; });
  knots.erase(std::unique(knots.begin(), knots.end(),
                          [](const Knot& a, const Knot& b) { return a.frame == b.frame; }),
              knots.end());
  std::vector<int> frames;
  std::vector<float> offsets, values;
  for (const Knot& k : knots) {
    frames.push_back(k.frame);
    offsets.push_back(k.offset);
    values.push_back(h[k.frame]);
  }
  jump.offset.resize(n);
  interpolate_knots(frames, offsets, jump.offset);
  jump.base.resize(n);
  if (settings.mode == ExaggerateMode::paper)
    interpolate_knots(frames, values, jump.base);
  else
    jump.base = h;
  return jump;
}

void apply_jump(const JumpExaggeration& jump, float coefficient, double time, Pose& pose, Wrap wrap) {
  if (jump.root < 0 || jump.base.empty()) return;
  const KeyPosition k =
      key_position(jump.frame_time, static_cast<int>(jump.base.size()), time, wrap);
  const float b = jump.base[k.key] + (jump.base[k.next] - jump.base[k.key]) * k.alpha;
  const float o = jump.offset[k.key] + (jump.offset[k.next] - jump.offset[k.key]) * k.alpha;
  glm::vec3& t = pose.translations[jump.root];
  t += jump.up * ((b + coefficient * o) - glm::dot(t, jump.up));
}

}  // namespace toonamp
