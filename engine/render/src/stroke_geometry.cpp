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

float point_segment_distance(glm::vec2 p, glm::vec2 a, glm::vec2 b) {
  const glm::vec2 ab = b - a;
  const float len2 = glm::dot(ab, ab);
  const float t = len2 > 0.f ? std::clamp(glm::dot(p - a, ab) / len2, 0.f, 1.f) : 0.f;
  return glm::distance(p, a + ab * t);
}

float cross2(glm::vec2 a, glm::vec2 b) { return a.x * b.y - a.y * b.x; }

// Whether the two capsules grown by the anti-aliasing band can share a pixel: the distance
// between their axes is less than their larger radii (+0.5 each). Conservative for tapers.
bool capsules_overlap(const StrokeSegment& s, const StrokeSegment& t) {
  const glm::vec2 a = s.a, b = s.a + s.dir * s.length, c = t.a, d = t.a + t.dir * t.length;
  const float reach = std::max(s.ra, s.rb) + std::max(t.ra, t.rb) + 1.f;
  const float d1 = cross2(b - a, c - a), d2 = cross2(b - a, d - a), d3 = cross2(d - c, a - c), d4 = cross2(d - c, b - c);
  if (((d1 > 0.f && d2 < 0.f) || (d1 < 0.f && d2 > 0.f)) && ((d3 > 0.f && d4 < 0.f) || (d3 < 0.f && d4 > 0.f)))
    return true;  // the axes cross
  const float dist = std::min(std::min(point_segment_distance(a, c, d), point_segment_distance(b, c, d)),
                              std::min(point_segment_distance(c, a, b), point_segment_distance(d, a, b)));
  return dist < reach;
}

// Whether two convex quads share interior (separating-axis test). Quads that only touch --
// the shared edge of a cut join -- do not: the rasteriser gives each pixel to one of them.
bool quads_overlap(const StrokeSegment& s, const StrokeSegment& t) {
  static constexpr int kOrder[4] = {0, 1, 3, 2};  // corners around the quad
  for (const StrokeSegment* q : {&s, &t})
    for (int e = 0; e < 4; ++e) {
      const glm::vec2 a = q->corners[kOrder[e]], b = q->corners[kOrder[(e + 1) % 4]];
      const glm::vec2 n{a.y - b.y, b.x - a.x};
      const float len = std::sqrt(n.x * n.x + n.y * n.y);
      if (!(len > 0.f)) continue;
      float lo_s = 1e30f, hi_s = -1e30f, lo_t = 1e30f, hi_t = -1e30f;
      for (int k = 0; k < 4; ++k) {
        const float ps = glm::dot(s.corners[k], n) / len, pt = glm::dot(t.corners[k], n) / len;
        lo_s = std::min(lo_s, ps);
        hi_s = std::max(hi_s, ps);
        lo_t = std::min(lo_t, pt);
        hi_t = std::max(hi_t, pt);
      }
      if (hi_s <= lo_t + 1e-3f || hi_t <= lo_s + 1e-3f) return false;
    }
  return true;
}

// Two segments of a stroke must compare distances where both may shade the same pixel: their
// quads overlap and their grown capsules do.
// The two segments of a cut join only share an edge (by construction), so they are skipped
// without the separating-axis test: most pairs tested are such.
bool compete(std::span<const StrokeSegment> run, std::size_t i, std::size_t j) {
  if (j == i + 1 && (run[i].joins & StrokeSegment::kJoinedToNext)) return false;
  if (i == j + 1 && (run[j].joins & StrokeSegment::kJoinedToNext)) return false;
  return capsules_overlap(run[i], run[j]) && quads_overlap(run[i], run[j]);
}

struct Scratch {
  std::vector<Point> points;
  std::vector<std::uint32_t> starts;  // per segment of the stroke: index of its first point
  std::vector<Box> boxes;
  std::vector<std::uint32_t> order;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;  // (segment, far segment), run-relative
};

// For the segments of one stroke (`run`, starting at record `first`): which others each must
// compare distances with. Neighbours overlap at the joins, and many more do where short
// segments are wide: those are the contiguous window. A part of the stroke that comes back
// over an earlier one goes in the far lists, found by a sweep over the boxes sorted by x.
void set_overlaps(std::span<StrokeSegment> run, std::uint32_t first, Scratch& scratch,
                  std::vector<std::uint32_t>& competitors) {
  const std::size_t n = run.size();
  auto& boxes = scratch.boxes;
  boxes.resize(n);
  for (std::size_t i = 0; i < n; ++i) boxes[i] = coverage_box(run[i]);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint16_t before = 0, after = 0;
    auto touches = [&](std::size_t j) { return overlap(boxes[i], boxes[j]) && compete(run, i, j); };
    while (before < kOwnershipWindow && before < i && touches(i - before - 1)) ++before;
    while (after < kOwnershipWindow && i + after + 1 < n && touches(i + after + 1)) ++after;
    run[i].before = before;
    run[i].after = after;
    run[i].competitors_first = run[i].competitors_count = 0;
  }
  auto& order = scratch.order;
  order.resize(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = std::uint32_t(i);
  std::sort(order.begin(), order.end(), [&](std::uint32_t x, std::uint32_t y) { return boxes[x].lo.x < boxes[y].lo.x; });
  auto& pairs = scratch.pairs;
  pairs.clear();
  for (std::uint32_t i = 0; i < n; ++i) {
    for (std::uint32_t k = 1; k <= run[i].before; ++k) pairs.emplace_back(i, i - k);
    for (std::uint32_t k = 1; k <= run[i].after; ++k) pairs.emplace_back(i, i + k);
  }
  auto in_window = [&](std::uint32_t i, std::uint32_t j) {
    return j < i ? i - j <= run[i].before : j - i <= run[i].after;
  };
  for (std::size_t a = 0; a < n; ++a) {
    const std::uint32_t i = order[a];
    for (std::size_t b = a + 1; b < n && boxes[order[b]].lo.x <= boxes[i].hi.x; ++b) {
      const std::uint32_t j = order[b];
      if (!overlap(boxes[i], boxes[j]) || !compete(run, i, j)) continue;
      if (!in_window(i, j)) pairs.emplace_back(i, j);
      if (!in_window(j, i)) pairs.emplace_back(j, i);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  for (std::size_t k = 0; k < pairs.size();) {
    const std::uint32_t i = pairs[k].first;
    run[i].competitors_first = std::uint32_t(competitors.size());
    for (; k < pairs.size() && pairs[k].first == i; ++k)
      if (run[i].competitors_count < kMaxCompetitors) {
        competitors.push_back(first + pairs[k].second);
        ++run[i].competitors_count;
      }
  }
}

// A leg shorter than the overlap zone (a wide stroke drawn with short steps) may still be cut:
// the other leg's grown capsule then reaches behind this leg's far end `a`, but there the
// disc at `a` (in this capsule, and in the previous segment's) is nearer. For x behind a
// ((x - a).u <= 0, u this leg's direction, p the join, L = |p - a|) and within
// H = r_other + 0.5 of the other leg (else it gives no coverage): if L cos(theta) >= H sin(theta),
// the other leg's nearest point to x is p, and |x - p|^2 >= |x - a|^2 + L^2; with
// d_other >= |x - p| - r_other and d_this <= |x - a| - r_a, this leg is nearer when
// sqrt(H^2 + L^2) - H >= r_other - r_a (always, for even widths).
bool short_leg_ok(float length, float r_far, const StrokeSegment& other, float cos_turn) {
  const float r_other = std::max(other.ra, other.rb), h = r_other + 0.5f;
  const float sin_turn = std::sqrt(std::max(0.f, 1.f - cos_turn * cos_turn));
  if (!(length * cos_turn >= h * sin_turn)) return false;
  return std::sqrt(h * h + length * length) - h >= r_other - r_far + 1e-3f;
}

// With tapers the bisector is not exact: near the join one capsule's tangent can pass outside
// the other's disc (a widening stroke), so the side that shades a pixel may see a larger
// distance than the union's. On the cut line at distance l from the join both distances lie
// in [l cos(theta/2 + taper angle) - r, l - r] (the tangent line and the disc at the join),
// so while that spread is within kCutTolerance where coverage can be non-zero the cut is
// exact enough; else both distances are compared where the coverage ramps, on both sides.
constexpr float kCutTolerance = 0.01f;  // pixels of distance, about 2.5/255 of coverage
bool bisector_is_exact(const StrokeSegment& s, const StrokeSegment& t, float cos_half, float sin_half) {
  if (s.sin_taper == 0.f && t.sin_taper == 0.f) return true;  // the reflection argument holds
  const float r = t.ra;  // the radius at the join
  const float st = std::max(std::fabs(s.sin_taper), std::fabs(t.sin_taper)), ct = std::sqrt(1.f - st * st);
  const float c = cos_half * ct - sin_half * st;  // cos(theta/2 + taper angle)
  if (c > 0.5f && (r + 0.5f) * (1.f - c) <= kCutTolerance * c) return true;
  const glm::vec2 p = t.a;
  const glm::vec2 nrm = glm::normalize(s.dir + t.dir);
  const glm::vec2 along{-nrm.y, nrm.x};
  const float to_cut = 1.f / glm::dot(nrm, s.dir);  // lateral offset -> distance along the cut
  for (const float side : {-1.f, 1.f})
    for (const float lateral : {r - 0.5f, r, r + 0.5f}) {
      const glm::vec2 q = p + along * (side * std::max(lateral, 0.f) * to_cut);
      const float ds = capsule_distance(s, q), dt = capsule_distance(t, q);
      if (std::min(ds, dt) < 0.5f && std::fabs(ds - dt) > kCutTolerance) return false;
    }
  return true;
}

// Cut joins: where two consecutive segments meet at a point at up to 120 degrees and both
// are long for their width, the plane through the shared point along the angle bisector
// splits their union exactly: on each side, every point of the other capsule is also in this
// one (it is nearer this axis than that one), so the distance to this capsule is the
// distance to the union. Both quads are then cut along that plane, sharing the edge, and the
// rasteriser shades each pixel once -- no distance comparison, no overdraw. Conditions:
// tapers are mild, each segment is longer than the zone where the two grown capsules overlap
// (R / sin(half the angle between the legs)) or short_leg_ok, and a segment's two cuts do not cross inside
// its quad. Other overlapping segments (further along, or far) are still compared by
// distance; on each side of the cut that side's segment is the nearer of the two, so the
// two rules agree.
void cut_joins(std::span<StrokeSegment> run, std::span<const std::uint32_t> starts) {
  const std::size_t n = run.size();
  for (auto& s : run) s.joins = 0;
  struct Cut {
    bool ok = false;
    float reach = 0.f;  // R tan(theta/2): how far along each axis the cut leans
  };
  std::vector<Cut> cuts(n);  // cuts[i]: the join between i and i + 1
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const StrokeSegment &s = run[i], &t = run[i + 1];
    if (starts[i + 1] != starts[i] + 1 || s.length <= 0.f || t.length <= 0.f) continue;
    if (std::fabs(s.sin_taper) > 0.25f || std::fabs(t.sin_taper) > 0.25f) continue;
    const float cos_turn = glm::dot(s.dir, t.dir);
    if (cos_turn < -0.5f) continue;                               // sharper than 120 degrees
    const float cos_half = std::sqrt(std::max(0.f, (1.f + cos_turn) * 0.5f));  // cos(theta/2)
    const float sin_half = std::sqrt(std::max(0.f, (1.f - cos_turn) * 0.5f));
    const float R = std::max(std::max(s.ra, s.rb), std::max(t.ra, t.rb)) + kQuadMargin;
    const float overlap_zone = R / std::max(cos_half, 1e-3f);  // R / sin(phi/2), phi = pi - theta
    const bool long_legs = s.length >= overlap_zone && t.length >= overlap_zone;
    if (!long_legs && !(short_leg_ok(s.length, s.ra, t, cos_turn) && short_leg_ok(t.length, t.rb, s, cos_turn)))
      continue;
    if (!bisector_is_exact(s, t, cos_half, sin_half)) continue;
    cuts[i] = {true, R * sin_half / std::max(cos_half, 1e-3f)};
  }
  // A segment's two cuts must not cross inside its quad; dropping a cut only helps the other.
  for (std::size_t i = 0; i < n; ++i) {
    const float start = i > 0 && cuts[i - 1].ok ? cuts[i - 1].reach : 0.f;
    const float end = i + 1 < n && cuts[i].ok ? cuts[i].reach : 0.f;
    if (start + end >= run[i].length) {
      if (i > 0) cuts[i - 1].ok = false;
      if (i + 1 < n) cuts[i].ok = false;
    }
  }
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if (!cuts[i].ok) continue;
    StrokeSegment &s = run[i], &t = run[i + 1];
    const glm::vec2 p = t.a;                                  // the shared point
    const glm::vec2 nrm = glm::normalize(s.dir + t.dir);      // normal of the cut plane
    const float R = std::max(std::max(s.ra, s.rb), std::max(t.ra, t.rb)) + kQuadMargin;
    const float half_extent = R / glm::dot(nrm, s.dir);       // along the cut, to lateral R
    glm::vec2 along{-nrm.y, nrm.x};
    if (glm::dot(along, glm::vec2(-s.dir.y, s.dir.x)) > 0.f) along = -along;  // towards "right" (-v)
    const glm::vec2 right = p + along * half_extent, left = p - along * half_extent;
    s.corners[1] = right;
    s.corners[3] = left;
    t.corners[0] = right;
    t.corners[2] = left;
    s.joins |= StrokeSegment::kJoinedToNext;
    t.joins |= StrokeSegment::kJoinedToPrevious;
  }
}

void set_comparison_flags(std::span<StrokeSegment> run) {
  for (auto& s : run) {
    // A cut join's neighbour never shares a pixel (quads only touch), so it is not in the window.
    if (s.competitors_count > 0) s.joins |= StrokeSegment::kComparesNeighbours;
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
  out.competitors.clear();
  out.strokes_drawn = 0;
  const float scale = view.scale;
  if (!(std::isfinite(scale) && scale > 0.f) || !std::isfinite(view.origin.x) || !std::isfinite(view.origin.y))
    return;

  Scratch scratch;
  std::vector<Point>& points = scratch.points;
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
    scratch.starts.clear();
    auto emit = [&](const Point& a, const Point& b, std::uint32_t start) {
      // Thinner than 1 px: draw 1 px wide, fade by the width (coverage of a sub-pixel line).
      const float fade = std::min(1.f, a.r + b.r);
      const std::uint32_t color = pack_rgba8(c.r, c.g, c.b, alpha * fade);
      if ((color >> 24) == 0) return false;
      StrokeSegment s = make_segment(a.p, std::max(a.r, 0.5f), b.p, std::max(b.r, 0.5f));
      s.color = color;
      s.stroke = out.strokes_drawn;
      out.segments.push_back(s);
      scratch.starts.push_back(start);
      return true;
    };
    if (points.size() == 1) {
      if (points[0].r > 0.f) emit(points[0], points[0], 0);
    } else {
      for (std::size_t i = 0; i + 1 < points.size(); ++i)
        if (points[i].r > 0.f || points[i + 1].r > 0.f) emit(points[i], points[i + 1], std::uint32_t(i));
    }
    if (out.segments.size() == first) continue;
    const auto run = std::span(out.segments).subspan(first);
    cut_joins(run, scratch.starts);
    set_overlaps(run, std::uint32_t(first), scratch, out.competitors);
    set_comparison_flags(run);
    ++out.strokes_drawn;
  }
}

void plan_draws(const StrokeGeometry& g, std::uint32_t width, std::uint32_t height, DrawPlan& plan) {
  plan.draws.clear();
  plan.order.clear();
  const std::size_t n = g.segments.size();
  if (n == 0) return;
  if (g.competitors.empty()) {
    plan.draws.push_back({0, std::uint32_t(n), false});
    return;
  }
  // Cells of at least 8 px, at most 256 a side.
  const std::uint32_t side = std::max(width, height);
  const std::uint32_t cell = std::max<std::uint32_t>(8, (side + 255) / 256);
  const std::uint32_t gw = (width + cell - 1) / cell, gh = (height + cell - 1) / cell;
  plan.cells.assign(std::size_t(gw) * gh, DrawPlan::Cell{});
  plan.layers.resize(n);
  constexpr std::uint8_t kTop = kMaxStrokeDraws - 1;
  static_assert(kTop % 2 == 1, "the top layer must compare");
  std::uint32_t per_layer[kMaxStrokeDraws] = {};
  const float fw = float(width), fh = float(height);
  for (std::size_t i = 0; i < n; ++i) {
    const StrokeSegment& s = g.segments[i];
    const bool compares = s.competitors_count > 0;
    glm::vec2 lo = s.corners[0], hi = s.corners[0];
    for (const glm::vec2& c : s.corners) {
      lo = glm::min(lo, c);
      hi = glm::max(hi, c);
    }
    std::uint8_t layer = compares ? 1 : 0;
    if (hi.x >= 0.f && hi.y >= 0.f && lo.x < fw && lo.y < fh) {
      // The cells of the pixels the quad can reach, clamped to the frame.
      const std::uint32_t x0 = std::uint32_t(std::max(lo.x, 0.f)) / cell, y0 = std::uint32_t(std::max(lo.y, 0.f)) / cell;
      const std::uint32_t x1 = std::uint32_t(std::min(hi.x, fw - 1.f)) / cell;
      const std::uint32_t y1 = std::uint32_t(std::min(hi.y, fh - 1.f)) / cell;
      // Only other strokes' segments count: within a stroke no two segments blend the same
      // pixel (cut joins share an edge, competitors give it to one), so their order is free.
      std::uint8_t below = 0;
      for (std::uint32_t y = y0; y <= y1; ++y)
        for (std::uint32_t x = x0; x <= x1; ++x) {
          const DrawPlan::Cell& c = plan.cells[std::size_t(y) * gw + x];
          below = std::max(below, c.stroke == s.stroke ? c.others : c.top);
        }
      // The lowest layer of this kind at or above `below`; the top one takes both kinds.
      layer = below;
      if (layer < kTop && (layer % 2 == 1) != compares) ++layer;
      // Layer 0 raises no cell (every value is at least 0, and the stroke only matters above 0).
      if (layer == 0) {
        plan.layers[i] = 0;
        ++per_layer[0];
        continue;
      }
      for (std::uint32_t y = y0; y <= y1; ++y)
        for (std::uint32_t x = x0; x <= x1; ++x) {
          DrawPlan::Cell& c = plan.cells[std::size_t(y) * gw + x];
          if (c.stroke == s.stroke) {
            c.top = std::max(c.top, layer);
          } else if (layer >= c.top) {
            c.others = c.top;
            c.top = layer;
            c.stroke = s.stroke;
          } else {
            c.others = std::max(c.others, layer);
          }
        }
    }
    plan.layers[i] = layer;
    ++per_layer[layer];
  }
  std::uint32_t start[kMaxStrokeDraws] = {};
  std::uint32_t at = 0;
  for (std::uint32_t l = 0; l < kMaxStrokeDraws; ++l) {
    start[l] = at;
    at += per_layer[l];
    if (per_layer[l] > 0) plan.draws.push_back({start[l], per_layer[l], l % 2 == 1});
  }
  if (plan.draws.size() == 1) return;  // one draw, in array order
  plan.order.resize(n);
  for (std::size_t i = 0; i < n; ++i) plan.order[start[plan.layers[i]]++] = std::uint32_t(i);
}

StrokeGeometry tessellate_strokes(std::span<const Stroke> strokes, const View& view) {
  StrokeGeometry g;
  tessellate_strokes(strokes, view, g);
  return g;
}

}  // namespace toonamp::render
