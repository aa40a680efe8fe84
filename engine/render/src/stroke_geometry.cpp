#include "toonamp/render/stroke_geometry.h"

#include <algorithm>
#include <cmath>

#include <glm/common.hpp>

#include <glm/geometric.hpp>

namespace toonamp::render {

namespace {

struct Point {
  glm::vec2 p;
  float r;
};

std::uint32_t pack_rgba8(float r, float g, float b, float a) {
  auto q = [](float v) { return std::uint32_t(std::lround(std::clamp(std::isfinite(v) ? v : 0.f, 0.f, 1.f) * 255.f)); };
  return q(r) | (q(g) << 8) | (q(b) << 16) | (q(a) << 24);
}

// Depth level of the n-th stroke of an epoch: 1 - (n + 1) / 2^14. stroke.frag adds up to
// 255 / 2^22 (< 2^-14) for partial coverage, so a stroke's depths never reach the previous
// stroke's level. All these values are exact in float.
float depth_level(std::uint32_t n) { return 1.f - float(n + 1) * (1.f / 16384.f); }

// The tapered capsule from (a, ra) to (b, rb): the hull of the two discs, or the larger disc
// when it contains the other.
StrokeSegment make_segment(glm::vec2 a, float ra, glm::vec2 b, float rb) {
  StrokeSegment s;
  const glm::vec2 ba = b - a;
  const float h = std::sqrt(ba.x * ba.x + ba.y * ba.y);
  if (!(h > std::fabs(ra - rb))) {
    s.a = ra >= rb ? a : b;
    s.ra = s.rb = std::max(ra, rb);
  } else {
    s.a = a;
    s.dir = ba / h;
    s.length = h;
    s.sin_taper = (ra - rb) / h;
    s.cos_taper = std::sqrt(std::max(0.f, 1.f - s.sin_taper * s.sin_taper));
    s.ra = ra;
    s.rb = rb;
  }
  const glm::vec2 u = s.dir, v{-s.dir.y, s.dir.x};
  const float lo = -s.ra - kQuadMargin, hi = s.length + s.rb + kQuadMargin;
  const float half = std::max(s.ra, s.rb) + kQuadMargin;
  s.corners = {s.a + u * lo - v * half, s.a + u * hi - v * half, s.a + u * lo + v * half, s.a + u * hi + v * half};
  return s;
}

struct Box {
  glm::vec2 lo, hi;
};

// The capsule's bounds grown by the anti-aliasing band: where it can give coverage.
Box coverage_box(const StrokeSegment& s) {
  const glm::vec2 b = s.a + s.dir * s.length;
  const float g = 0.5f;
  return {glm::min(s.a - glm::vec2(s.ra + g), b - glm::vec2(s.rb + g)),
          glm::max(s.a + glm::vec2(s.ra + g), b + glm::vec2(s.rb + g))};
}

bool overlap(const Box& a, const Box& b) {
  return a.lo.x <= b.hi.x && b.lo.x <= a.hi.x && a.lo.y <= b.hi.y && b.lo.y <= a.hi.y;
}

struct Scratch {
  std::vector<Point> points;
  std::vector<Box> boxes;
  std::vector<std::uint32_t> order;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;  // (segment, far segment), run-relative
};

// For the segments of one stroke (`run`, starting at record `first`): which others each must
// compare distances with. Neighbours overlap at the joins, and many more do where short
// segments are wide: those are the contiguous window. A part of the stroke that comes back
// over an earlier one goes in the far lists, found by a sweep over the boxes sorted by x.
void set_overlaps(std::span<StrokeSegment> run, std::uint32_t first, Scratch& scratch,
                  std::vector<std::uint32_t>& far_overlaps) {
  const std::size_t n = run.size();
  auto& boxes = scratch.boxes;
  boxes.resize(n);
  for (std::size_t i = 0; i < n; ++i) boxes[i] = coverage_box(run[i]);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint16_t before = 0, after = 0;
    while (before < kOwnershipWindow && before < i && overlap(boxes[i], boxes[i - before - 1])) ++before;
    while (after < kOwnershipWindow && i + after + 1 < n && overlap(boxes[i], boxes[i + after + 1])) ++after;
    run[i].before = before;
    run[i].after = after;
    run[i].far_first = run[i].far_count = 0;
  }
  if (n < 3) return;
  auto& order = scratch.order;
  order.resize(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = std::uint32_t(i);
  std::sort(order.begin(), order.end(), [&](std::uint32_t x, std::uint32_t y) { return boxes[x].lo.x < boxes[y].lo.x; });
  auto& pairs = scratch.pairs;
  pairs.clear();
  auto in_window = [&](std::uint32_t i, std::uint32_t j) {
    return j < i ? i - j <= run[i].before : j - i <= run[i].after;
  };
  for (std::size_t a = 0; a < n; ++a) {
    const std::uint32_t i = order[a];
    for (std::size_t b = a + 1; b < n && boxes[order[b]].lo.x <= boxes[i].hi.x; ++b) {
      const std::uint32_t j = order[b];
      if (!overlap(boxes[i], boxes[j])) continue;
      if (!in_window(i, j)) pairs.emplace_back(i, j);
      if (!in_window(j, i)) pairs.emplace_back(j, i);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  for (std::size_t k = 0; k < pairs.size();) {
    const std::uint32_t i = pairs[k].first;
    run[i].far_first = std::uint32_t(far_overlaps.size());
    for (; k < pairs.size() && pairs[k].first == i; ++k)
      if (run[i].far_count < kMaxFarOverlaps) {
        far_overlaps.push_back(first + pairs[k].second);
        ++run[i].far_count;
      }
  }
}

}  // namespace

float capsule_distance(const StrokeSegment& s, glm::vec2 p) {
  const glm::vec2 q = p - s.a;
  const float y = q.x * s.dir.x + q.y * s.dir.y;
  const float x = std::fabs(q.x * s.dir.y - q.y * s.dir.x);
  const float k = s.cos_taper * y - s.sin_taper * x;
  if (k < 0.f) return std::sqrt(q.x * q.x + q.y * q.y) - s.ra;
  if (k > s.cos_taper * s.length) return std::sqrt(x * x + (y - s.length) * (y - s.length)) - s.rb;
  return s.cos_taper * x + s.sin_taper * y - s.ra;
}

void tessellate_strokes(std::span<const Stroke> strokes, const View& view, StrokeGeometry& out) {
  out.segments.clear();
  out.far_overlaps.clear();
  out.epochs.clear();
  out.strokes_drawn = 0;
  const float scale = view.scale;
  if (!(std::isfinite(scale) && scale > 0.f) || !std::isfinite(view.origin.x) || !std::isfinite(view.origin.y))
    return;

  Scratch scratch;
  std::vector<Point>& points = scratch.points;
  std::uint32_t in_epoch = kStrokesPerDepthEpoch;  // forces an epoch start at the first stroke drawn
  for (const Stroke& stroke : strokes) {
    const Color& c = stroke.color;
    const float alpha = std::isfinite(c.a) ? std::clamp(c.a, 0.f, 1.f) : 0.f;
    if (alpha <= 0.f) continue;

    points.clear();
    for (const StrokePoint& sp : stroke.points) {
      if (!std::isfinite(sp.position.x) || !std::isfinite(sp.position.y) || !std::isfinite(sp.width)) continue;
      const glm::vec2 p = (sp.position - view.origin) * scale;
      if (!(std::fabs(p.x) <= kMaxCoordinate && std::fabs(p.y) <= kMaxCoordinate)) continue;
      const float r = std::min(std::max(sp.width, 0.f) * 0.5f * scale, kMaxRadius);
      if (!points.empty() && glm::distance(points.back().p, p) < kMergeDistance) {
        points.back().r = std::max(points.back().r, r);  // a repeated point: keep the wider
        continue;
      }
      points.push_back({p, r});
    }
    if (points.empty()) continue;

    const std::size_t first = out.segments.size();
    const bool new_epoch = in_epoch == kStrokesPerDepthEpoch;
    const float depth = depth_level(new_epoch ? 0 : in_epoch);
    auto emit = [&](const Point& a, const Point& b) {
      // Thinner than 1 px: draw 1 px wide, fade by the width (coverage of a sub-pixel line).
      const float fade = std::min(1.f, a.r + b.r);
      const std::uint32_t color = pack_rgba8(c.r, c.g, c.b, alpha * fade);
      if ((color >> 24) == 0) return false;
      StrokeSegment s = make_segment(a.p, std::max(a.r, 0.5f), b.p, std::max(b.r, 0.5f));
      s.color = color;
      s.depth = depth;
      out.segments.push_back(s);
      return true;
    };
    if (points.size() == 1) {
      if (points[0].r > 0.f) emit(points[0], points[0]);
    } else {
      for (std::size_t i = 0; i + 1 < points.size(); ++i)
        if (points[i].r > 0.f || points[i + 1].r > 0.f) emit(points[i], points[i + 1]);
    }
    if (out.segments.size() == first) continue;
    set_overlaps(std::span(out.segments).subspan(first), std::uint32_t(first), scratch, out.far_overlaps);
    if (new_epoch) {
      out.epochs.push_back(std::uint32_t(first));
      in_epoch = 0;
    }
    ++in_epoch;
    ++out.strokes_drawn;
  }
}

StrokeGeometry tessellate_strokes(std::span<const Stroke> strokes, const View& view) {
  StrokeGeometry g;
  tessellate_strokes(strokes, view, g);
  return g;
}

}  // namespace toonamp::render
