#pragma once
// Measures of how an object reads on its path, shared by the runtime's and the samples' tests:
//
// - how far its line of action strays from the path, in object sizes;
// - the kink figure of its outline: the largest turning angle between successive deformed stroke
//   segments, less the turning at the same point at rest (a crumpled outline turns sharply where
//   the drawing did not), in degrees.

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "toonamp/world.h"

namespace toonamp::test {

// The distance from p to the polyline. O(points).
inline float distance_to_polyline(glm::vec2 p, std::span<const glm::vec2> line) {
  float best = 1e30f;
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const glm::vec2 a = line[i], d = line[i + 1] - a;
    const float dd = glm::dot(d, d);
    const float t = dd > 0.f ? std::clamp(glm::dot(p - a, d) / dd, 0.f, 1.f) : 0.f;
    best = std::min(best, glm::length(p - (a + t * d)));
  }
  return best;
}

// The longer side of the object's strokes' box, widths included (the world's object size).
inline float object_size(const World& w, ObjectId id) {
  glm::vec2 lo(1e30f), hi(-1e30f);
  for (const Stroke& s : w.strokes(id))
    for (const StrokePoint& p : s.points) {
      lo = glm::min(lo, p.position - 0.5f * p.width);
      hi = glm::max(hi, p.position + 0.5f * p.width);
    }
  return std::max({hi.x - lo.x, hi.y - lo.y, 1.f});
}

// The object's path as arcs reads it: World::path, and past the ends of an open path its end
// directions, `reach` px on.
inline std::vector<glm::vec2> path_as_laid(const World& w, ObjectId id, float reach) {
  const auto p = w.path(id);
  std::vector<glm::vec2> out(p.begin(), p.end());
  if (out.size() < 2 || glm::length(out.front() - out.back()) < 1e-3f) return out;
  const glm::vec2 t0 = glm::normalize(out[1] - out[0]), t1 = glm::normalize(out.back() - out[out.size() - 2]);
  out.insert(out.begin(), out.front() - reach * t0);
  out.push_back(out.back() + reach * t1);
  return out;
}

// How far the line of action is from the path now, in object sizes.
inline float line_of_action_stray(const World& w, ObjectId id) {
  const float size = object_size(w, id);
  const std::vector<glm::vec2> path = path_as_laid(w, id, 4.f * size);
  float worst = 0.f;
  for (const glm::vec2 p : w.line_of_action(id)) worst = std::max(worst, distance_to_polyline(p, path));
  return worst / size;
}

inline float turning(glm::vec2 a, glm::vec2 b, glm::vec2 c) {
  const glm::vec2 u = b - a, v = c - b;
  if (glm::length(u) < 1e-4f || glm::length(v) < 1e-4f) return 0.f;
  return std::fabs(std::atan2(u.x * v.y - u.y * v.x, glm::dot(u, v)));
}

// The kink figure of one object, over the frames it is shown (record() after each step).
class KinkFigure {
 public:
  KinkFigure(const World& w, ObjectId id) : id_(id) {  // the world at rest
    for (std::size_t k = 0; k < w.stroke_count(id); ++k) rest_.push_back(turns(w.deformed_stroke(id, k)));
  }
  void record(const World& w) {
    for (std::size_t k = 0; k < w.stroke_count(id_) && k < rest_.size(); ++k) {
      const std::vector<float> now = turns(w.deformed_stroke(id_, k));
      for (std::size_t i = 0; i < now.size() && i < rest_[k].size(); ++i)
        if (now[i] - rest_[k][i] > worst_) worst_ = now[i] - rest_[k][i], stroke_ = k, point_ = i, at_ = w.phase(id_);
    }
  }
  float degrees() const { return worst_ * 180.f / 3.14159265f; }
  // Where the worst kink was: the stroke, its point, and the loop phase then.
  std::size_t stroke() const { return stroke_; }
  std::size_t point() const { return point_; }
  float phase() const { return at_; }

 private:
  static std::vector<float> turns(std::span<const glm::vec2> p) {
    std::vector<float> t(p.size(), 0.f);
    for (std::size_t i = 1; i + 1 < p.size(); ++i) t[i] = turning(p[i - 1], p[i], p[i + 1]);
    return t;
  }
  ObjectId id_;
  std::vector<std::vector<float>> rest_;
  float worst_ = 0.f;
  std::size_t stroke_ = 0, point_ = 0;
  float at_ = 0.f;
};

}  // namespace toonamp::test
