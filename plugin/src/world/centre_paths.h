#pragma once
// Internal: what arcs and the time warp ask about the centre's path (toonamp/path.h), answered for
// a recorded motion from its tables and for a driven one from the game's recent transforms.

#include <algorithm>
#include <cmath>
#include <span>

#include <glm/geometric.hpp>

#include "../numeric.h"
#include "object.h"
#include "timing.h"
#include "toonamp/path.h"

namespace toonamp::detail {

// The recording, carried by `pre` (anticipation's pull-back), from where the object is now. Its
// points along the path (at_arc) come from the path rounded for arcs (o.baked.rounded) where that
// has been made and differs from it.
class RecordedPath final : public CentrePath {
 public:
  // u: where the object is now, timing_at(o, phase).u.
  RecordedPath(const Object& o, float u, const Rigid2& pre) : o_(o), u_(u), pre_(pre) {}
  glm::vec2 at_arc(float sigma) const override {
    const float l = o_.baked.length;
    const float u = l > 1e-4f ? u_ + sigma / l : u_;
    return apply(pre_, o_.baked.rounded.changed ? rounded_at(o_.baked, u) : centre_at(o_.baked, u));
  }
  void along(int first, float step, std::span<glm::vec2> out) const override {
    const float l = o_.baked.length;
    const bool rounded = o_.baked.rounded.changed;
    for (std::size_t k = 0; k < out.size(); ++k) {
      const float sigma = float(first + int(k)) * step;
      const float u = l > 1e-4f ? u_ + sigma / l : u_;
      out[k] = apply(pre_, rounded ? rounded_at(o_.baked, u) : centre_at(o_.baked, u));
    }
  }
  // (Rounded or not, the path turns no tighter than the fold radius it was checked against.)
  float min_radius() const override { return std::max(o_.baked.rounded.fold, 0.f); }
  glm::vec2 at_time(float dt) const override {
    if (dt == 0.f) return apply(pre_, centre_at(o_.baked, u_));  // u_ is timing_at(phase).u
    double tau = o_.phase + double(dt) / double(o_.baked.period);
    tau = o_.baked.closed ? tau - std::floor(tau) : std::clamp(tau, 0.0, 1.0);
    return apply(pre_, centre_at(o_.baked, timing_at(o_, float(tau)).u));
  }
  float arc_at_time(float dt) const override {
    if (dt == 0.f) return 0.f;
    double tau = o_.phase + double(dt) / double(o_.baked.period);
    float loops = 0.f;  // a closed path: u runs on past its ends, one per loop
    if (o_.baked.closed) {
      loops = float(std::floor(tau));
      tau -= double(loops);
    } else {
      tau = std::clamp(tau, 0.0, 1.0);
    }
    return (loops + timing_at(o_, float(tau)).u - u_) * o_.baked.length;
  }

 private:
  const Object& o_;
  float u_;
  Rigid2 pre_;
};

// A driven object's path: ahead along the current velocity, behind from its history (whose arc
// lengths back from now, history_arc, the step fills first).
class DrivenPath final : public CentrePath {
 public:
  // now: where the centre is this step; h: the internal step (s).
  DrivenPath(const Object& o, glm::vec2 now, float h) : o_(o), now_(now), h_(h) {}
  glm::vec2 at_arc(float sigma) const override {
    if (sigma >= 0.f || o_.history_count < 2) return now_ + sigma * o_.tangent;
    const float want = -sigma;
    const int count = o_.history_count;
    int lo = 0, hi = count - 1;
    if (want >= o_.history_arc[std::size_t(hi)])
      return o_.history_at(hi) + (want - o_.history_arc[std::size_t(hi)]) * beyond(o_);
    while (hi - lo > 1) {
      const int m = (lo + hi) / 2;
      (o_.history_arc[std::size_t(m)] <= want ? lo : hi) = m;
    }
    const float a = o_.history_arc[std::size_t(lo)], b = o_.history_arc[std::size_t(hi)];
    const float f = b - a > 1e-9f ? (want - a) / (b - a) : 0.f;
    return o_.history_at(lo) + f * (o_.history_at(hi) - o_.history_at(lo));
  }
  glm::vec2 at_time(float dt) const override {
    if (dt >= 0.f || o_.history_count < 2) return now_ + dt * o_.driven_velocity;
    const float back = std::min(-dt / h_, float(o_.history_count - 1));
    const int k = std::min(int(back), o_.history_count - 2);
    const float f = back - float(k);
    return o_.history_at(k) + f * (o_.history_at(k + 1) - o_.history_at(k));
  }
  float arc_at_time(float dt) const override {
    if (dt >= 0.f || o_.history_count < 2) return dt * glm::length(o_.driven_velocity);
    const float back = std::min(-dt / h_, float(o_.history_count - 1));
    const int k = std::min(int(back), o_.history_count - 2);
    const float f = back - float(k);
    const float a = o_.history_arc[std::size_t(k)], b = o_.history_arc[std::size_t(k + 1)];
    return -(a + f * (b - a));
  }

 private:
  // Which way the path goes on back past the oldest point remembered: the way the history leaves
  // it, measured to the first point clearly apart from it. A start from rest leaves a cluster of
  // points a step's crawl apart there, whose directions are noise (and a corner against the
  // path, which arcs would bend to meet, at some frame rates and not others); with none apart
  // yet, back along the motion's direction. O(points in the cluster), asked only past the end.
  static glm::vec2 beyond(const Object& o) {
    if (o.history_count < 2) return -o.tangent;
    const int oldest = o.history_count - 1;
    const float apart = 0.02f * o.size, end = o.history_arc[std::size_t(oldest)];
    for (int k = oldest - 1; k >= 0; --k)
      if (end - o.history_arc[std::size_t(k)] > apart) return safe_normalize(o.history_at(oldest) - o.history_at(k), -o.tangent);
    return -o.tangent;
  }

  const Object& o_;
  glm::vec2 now_;
  float h_;
};

}  // namespace toonamp::detail
