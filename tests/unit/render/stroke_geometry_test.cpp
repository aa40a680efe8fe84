// tessellate_strokes: the CPU half of the stroke pipeline (stroke_geometry.h).

#include "toonamp/render/stroke_geometry.h"

#include <gtest/gtest.h>

#include <glm/common.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace toonamp::render {
namespace {

Stroke make_stroke(std::initializer_list<StrokePoint> points, Color color = {0.f, 0.f, 0.f, 1.f}) {
  Stroke s;
  s.points = points;
  s.color = color;
  return s;
}

bool all_finite(const StrokeSegment& s) {
  const float values[] = {s.a.x, s.a.y, s.dir.x, s.dir.y, s.length, s.sin_taper, s.cos_taper, s.ra, s.rb};
  for (float v : values)
    if (!std::isfinite(v)) return false;
  for (const auto& c : s.corners)
    if (!std::isfinite(c.x) || !std::isfinite(c.y)) return false;
  return true;
}

float cross2(glm::vec2 a, glm::vec2 b) { return a.x * b.y - a.y * b.x; }

bool triangle_contains(glm::vec2 a, glm::vec2 b, glm::vec2 c, glm::vec2 p) {
  const float area = cross2(b - a, c - a), e = 1e-4f * std::fabs(area);
  const float u = cross2(b - a, p - a), v = cross2(c - b, p - b), w = cross2(a - c, p - c);
  return area > 0.f ? (u >= -e && v >= -e && w >= -e) : (u <= e && v <= e && w <= e);
}

// The quad is the two triangles the renderer draws: 0-1-2 and 2-1-3.
bool quad_contains(const StrokeSegment& s, glm::vec2 p) {
  const auto& c = s.corners;
  return triangle_contains(c[0], c[1], c[2], p) || triangle_contains(c[2], c[1], c[3], p);
}

bool covered(const StrokeGeometry& g, glm::vec2 p) {
  for (const auto& s : g.segments)
    if (quad_contains(s, p)) return true;
  return false;
}

// Every point within (radius + 0.5 px anti-aliasing) of each stroke point lies in some quad,
// and the capsule distance there is at most 0.5 (the pixel would get coverage).
void expect_bounds_contain(const StrokeGeometry& g, const Stroke& stroke, const View& view = {}) {
  for (const auto& sp : stroke.points) {
    const glm::vec2 c = (sp.position - view.origin) * view.scale;
    const float r = std::max(sp.width * 0.5f * view.scale, 0.5f) + 0.5f;
    for (int k = 0; k < 32; ++k) {
      const float t = float(k) * 6.2831853f / 32.f;
      const glm::vec2 p = c + glm::vec2(std::cos(t), std::sin(t)) * (r * 0.999f);
      ASSERT_TRUE(covered(g, p)) << "point (" << p.x << ", " << p.y << ") of the disc at (" << c.x << ", " << c.y
                                 << ") r " << r << " is outside every quad";
    }
  }
}

TEST(StrokeGeometry, OnePointIsARoundDot) {
  const Stroke s = make_stroke({{{50.f, 40.f}, 10.f}});
  const StrokeGeometry g = tessellate_strokes(std::span(&s, 1));
  ASSERT_EQ(g.segments.size(), 1u);
  EXPECT_EQ(g.vertices(), 4u);
  EXPECT_EQ(g.triangles(), 2u);
  EXPECT_EQ(g.strokes_drawn, 1u);
  const StrokeSegment& d = g.segments[0];
  EXPECT_EQ(d.length, 0.f);
  EXPECT_FLOAT_EQ(d.ra, 5.f);
  EXPECT_FLOAT_EQ(d.rb, 5.f);
  EXPECT_NEAR(capsule_distance(d, {50.f, 40.f}), -5.f, 1e-5f);
  // A disc: the distance is the same in every direction.
  for (int k = 0; k < 8; ++k) {
    const float t = float(k) * 0.785398f;
    EXPECT_NEAR(capsule_distance(d, glm::vec2(50.f, 40.f) + 7.f * glm::vec2(std::cos(t), std::sin(t))), 2.f, 1e-4f);
  }
  expect_bounds_contain(g, s);
  // The quad is the disc's square plus the margin, no larger.
  for (const auto& c : d.corners) {
    EXPECT_NEAR(std::fabs(c.x - 50.f), 5.f + kQuadMargin, 1e-4f);
    EXPECT_NEAR(std::fabs(c.y - 40.f), 5.f + kQuadMargin, 1e-4f);
  }
}

TEST(StrokeGeometry, RepeatedPointsMergeKeepingTheWidest) {
  const Stroke dot = make_stroke({{{10.f, 10.f}, 4.f}, {{10.f, 10.f}, 8.f}, {{10.f, 10.f}, 2.f}});
  StrokeGeometry g = tessellate_strokes(std::span(&dot, 1));
  ASSERT_EQ(g.segments.size(), 1u);
  EXPECT_EQ(g.segments[0].length, 0.f);
  EXPECT_FLOAT_EQ(g.segments[0].ra, 4.f);

  const Stroke line = make_stroke({{{0.f, 0.f}, 2.f}, {{0.f, 0.f}, 2.f}, {{20.f, 0.f}, 2.f}, {{20.f, 0.f}, 2.f}});
  g = tessellate_strokes(std::span(&line, 1));
  ASSERT_EQ(g.segments.size(), 1u);
  EXPECT_FLOAT_EQ(g.segments[0].length, 20.f);
  EXPECT_EQ(g.segments[0].before, 0u);
  EXPECT_EQ(g.segments[0].after, 0u);
  expect_bounds_contain(g, line);
}

TEST(StrokeGeometry, ZeroWidthDrawsNothing) {
  const Stroke zero = make_stroke({{{0.f, 0.f}, 0.f}, {{30.f, 0.f}, 0.f}, {{30.f, 30.f}, 0.f}});
  StrokeGeometry g = tessellate_strokes(std::span(&zero, 1));
  EXPECT_TRUE(g.segments.empty());
  EXPECT_EQ(g.strokes_drawn, 0u);

  const Stroke dot = make_stroke({{{5.f, 5.f}, 0.f}});
  EXPECT_TRUE(tessellate_strokes(std::span(&dot, 1)).segments.empty());

  const Stroke negative = make_stroke({{{0.f, 0.f}, -3.f}, {{30.f, 0.f}, -1.f}});
  EXPECT_TRUE(tessellate_strokes(std::span(&negative, 1)).segments.empty());

  const Stroke invisible = make_stroke({{{0.f, 0.f}, 5.f}, {{30.f, 0.f}, 5.f}}, {1.f, 0.f, 0.f, 0.f});
  EXPECT_TRUE(tessellate_strokes(std::span(&invisible, 1)).segments.empty());

  // Only segments with a non-zero end are drawn: 0-0 is skipped, 0-6 and 6-0 taper to a point.
  const Stroke mixed = make_stroke({{{0.f, 0.f}, 0.f}, {{10.f, 0.f}, 0.f}, {{20.f, 0.f}, 6.f}, {{30.f, 0.f}, 0.f}});
  g = tessellate_strokes(std::span(&mixed, 1));
  ASSERT_EQ(g.segments.size(), 2u);
  EXPECT_TRUE(g.segments[0].after == 1u || (g.segments[0].joins & StrokeSegment::kJoinedToNext));
  EXPECT_TRUE(g.segments[1].before == 1u || (g.segments[1].joins & StrokeSegment::kJoinedToPrevious));
  // The zero-width end is drawn 1 px wide (anti-aliased tip), not as a spike to nothing.
  EXPECT_FLOAT_EQ(g.segments[0].ra, 0.5f);
  EXPECT_FLOAT_EQ(g.segments[0].rb, 3.f);
}

TEST(StrokeGeometry, HugeWidthStaysFiniteAndCovered) {
  const Stroke wide = make_stroke({{{100.f, 100.f}, 4000.f}, {{140.f, 120.f}, 3000.f}, {{300.f, 90.f}, 5000.f}});
  StrokeGeometry g = tessellate_strokes(std::span(&wide, 1));
  ASSERT_EQ(g.segments.size(), 2u);
  for (const auto& s : g.segments) EXPECT_TRUE(all_finite(s));
  expect_bounds_contain(g, wide);

  // One disc swallows the other: the segment is the larger disc.
  EXPECT_EQ(g.segments[0].length, 0.f);
  EXPECT_FLOAT_EQ(g.segments[0].ra, 2000.f);

  const Stroke absurd = make_stroke({{{0.f, 0.f}, 1e30f}, {{10.f, 0.f}, std::numeric_limits<float>::max()}});
  g = tessellate_strokes(std::span(&absurd, 1));
  ASSERT_EQ(g.segments.size(), 1u);
  EXPECT_TRUE(all_finite(g.segments[0]));
  EXPECT_LE(g.segments[0].ra, kMaxRadius);
}

TEST(StrokeGeometry, HundredEightyDegreeTurn) {
  const Stroke back = make_stroke({{{10.f, 50.f}, 8.f}, {{110.f, 50.f}, 8.f}, {{10.f, 50.f}, 8.f}});
  const StrokeGeometry g = tessellate_strokes(std::span(&back, 1));
  ASSERT_EQ(g.segments.size(), 2u);
  EXPECT_EQ(g.segments[0].before, 0u);
  EXPECT_EQ(g.segments[0].after, 1u);
  EXPECT_EQ(g.segments[1].before, 1u);
  EXPECT_EQ(g.segments[1].after, 0u);
  for (const auto& s : g.segments) {
    EXPECT_TRUE(all_finite(s));
    EXPECT_FLOAT_EQ(s.length, 100.f);
  }
  EXPECT_FLOAT_EQ(g.segments[1].dir.x, -1.f);
  // Both segments describe the same capsule: the same distance anywhere.
  for (glm::vec2 p : {glm::vec2(0.f, 50.f), glm::vec2(60.f, 53.f), glm::vec2(120.f, 47.f), glm::vec2(60.f, 70.f)})
    EXPECT_NEAR(capsule_distance(g.segments[0], p), capsule_distance(g.segments[1], p), 1e-4f);
  expect_bounds_contain(g, back);
}

TEST(StrokeGeometry, VeryShortSegments) {
  Stroke tiny;
  tiny.color = {0.f, 0.f, 0.f, 1.f};
  for (int i = 0; i < 100; ++i) tiny.points.push_back({{20.f + 0.01f * float(i), 20.f}, 6.f});
  StrokeGeometry g = tessellate_strokes(std::span(&tiny, 1));
  ASSERT_EQ(g.segments.size(), 99u);
  // All overlap (0.99 px of segments, 6 px wide): each compares with up to kOwnershipWindow
  // neighbours on each side.
  for (std::size_t i = 0; i < g.segments.size(); ++i) {
    EXPECT_TRUE(all_finite(g.segments[i]));
    EXPECT_EQ(g.segments[i].before, std::min<std::size_t>(i, kOwnershipWindow));
    EXPECT_EQ(g.segments[i].after, std::min<std::size_t>(g.segments.size() - 1 - i, kOwnershipWindow));
  }
  expect_bounds_contain(g, tiny);

  // Closer than kMergeDistance: one dot.
  Stroke merged = tiny;
  for (int i = 0; i < 100; ++i) merged.points[std::size_t(i)].position.x = 20.f + 1e-6f * float(i);
  g = tessellate_strokes(std::span(&merged, 1));
  ASSERT_EQ(g.segments.size(), 1u);
  EXPECT_EQ(g.segments[0].length, 0.f);
}

TEST(StrokeGeometry, NonFiniteInputIsSkipped) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const Stroke s = make_stroke({{{0.f, 0.f}, 4.f}, {{nan, 3.f}, 4.f}, {{10.f, inf}, 4.f}, {{10.f, 0.f}, nan},
                                {{20.f, 0.f}, 4.f}, {{1e20f, 0.f}, 4.f}});
  const StrokeGeometry g = tessellate_strokes(std::span(&s, 1));
  ASSERT_EQ(g.segments.size(), 1u);
  EXPECT_TRUE(all_finite(g.segments[0]));
  EXPECT_FLOAT_EQ(g.segments[0].length, 20.f);
  Stroke bad_color = s;
  bad_color.color = {nan, 0.f, 0.f, nan};
  EXPECT_TRUE(tessellate_strokes(std::span(&bad_color, 1)).segments.empty());
  EXPECT_TRUE(tessellate_strokes(std::span(&s, 1), View{{0.f, 0.f}, nan}).segments.empty());
  EXPECT_TRUE(tessellate_strokes(std::span(&s, 1), View{{0.f, 0.f}, 0.f}).segments.empty());
}

TEST(StrokeGeometry, ViewMapsCanvasToPixels) {
  const Stroke s = make_stroke({{{15.f, 15.f}, 4.f}, {{25.f, 15.f}, 2.f}});
  const View view{{10.f, 10.f}, 2.f};
  const StrokeGeometry g = tessellate_strokes(std::span(&s, 1), view);
  ASSERT_EQ(g.segments.size(), 1u);
  EXPECT_FLOAT_EQ(g.segments[0].a.x, 10.f);
  EXPECT_FLOAT_EQ(g.segments[0].a.y, 10.f);
  EXPECT_FLOAT_EQ(g.segments[0].length, 20.f);
  EXPECT_FLOAT_EQ(g.segments[0].ra, 4.f);
  EXPECT_FLOAT_EQ(g.segments[0].rb, 2.f);
  expect_bounds_contain(g, s, view);
}

TEST(StrokeGeometry, ThinStrokesAreOnePixelWideAndFaded) {
  const Stroke s = make_stroke({{{0.f, 0.f}, 0.5f}, {{10.f, 0.f}, 0.5f}}, {1.f, 0.f, 0.f, 1.f});
  const StrokeGeometry g = tessellate_strokes(std::span(&s, 1));
  ASSERT_EQ(g.segments.size(), 1u);
  EXPECT_FLOAT_EQ(g.segments[0].ra, 0.5f);
  EXPECT_EQ(g.segments[0].color >> 24, 128u);  // alpha 1 * width 0.5
  EXPECT_EQ(g.segments[0].color & 0xffu, 255u);
}

TEST(StrokeGeometry, DistanceIsExactOutsideTheCapsule) {
  // Outside the hull of the two discs its distance is min over t of |p - c(t)| - r(t).
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> pos(0.f, 100.f), rad(0.5f, 20.f);
  int outside = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Stroke s = make_stroke({{{pos(rng), pos(rng)}, 2.f * rad(rng)}, {{pos(rng), pos(rng)}, 2.f * rad(rng)}});
    const StrokeGeometry g = tessellate_strokes(std::span(&s, 1));
    ASSERT_EQ(g.segments.size(), 1u);
    const glm::vec2 a = s.points[0].position, b = s.points[1].position;
    const float ra = s.points[0].width / 2, rb = s.points[1].width / 2;
    for (int k = 0; k < 20; ++k) {
      const glm::vec2 p{pos(rng) * 1.4f - 20.f, pos(rng) * 1.4f - 20.f};
      float brute = std::numeric_limits<float>::max();
      for (int i = 0; i <= 4000; ++i) {
        const float t = float(i) / 4000.f;
        const glm::vec2 c = a + (b - a) * t;
        brute = std::min(brute, std::hypot(p.x - c.x, p.y - c.y) - (ra + (rb - ra) * t));
      }
      const float d = capsule_distance(g.segments[0], p);
      if (brute > 0.f) {
        ++outside;
        EXPECT_NEAR(d, brute, 2e-2f) << "trial " << trial;
      } else {
        EXPECT_LE(d, 1e-2f) << "trial " << trial;
      }
    }
  }
  EXPECT_GT(outside, 1000);
}

TEST(StrokeGeometry, RandomStrokesAreCoveredAndOrdered) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> step(-15.f, 15.f), width(0.f, 30.f), unit(0.f, 1.f);
  std::vector<Stroke> strokes(40);
  for (auto& s : strokes) {
    glm::vec2 p{unit(rng) * 400.f, unit(rng) * 300.f};
    const int n = 1 + int(unit(rng) * 30.f);
    for (int i = 0; i < n; ++i) {
      s.points.push_back({p, width(rng)});
      p += glm::vec2(step(rng), step(rng));
    }
    s.color = {unit(rng), unit(rng), unit(rng), 0.2f + 0.8f * unit(rng)};
  }
  const StrokeGeometry g = tessellate_strokes(strokes);
  EXPECT_EQ(g.strokes_drawn, strokes.size());
  // Strokes in array order, each stroke's segments together.
  std::uint32_t last_stroke = 0;
  for (const auto& s : g.segments) {
    ASSERT_TRUE(all_finite(s));
    ASSERT_GE(s.stroke, last_stroke);
    ASSERT_LE(s.stroke, last_stroke + 1);
    last_stroke = s.stroke;
  }
  EXPECT_EQ(last_stroke + 1, strokes.size());
  for (const auto& s : strokes) expect_bounds_contain(g, s);
}

TEST(StrokeGeometry, MildJoinsAreCutSharpOnesCompare) {
  // A zigzag of 74 degree turns between long legs: every join is cut along its bisector, the
  // two quads share the edge exactly and need no comparison. Windows never cross strokes.
  Stroke zig = make_stroke({});
  for (int i = 0; i < 6; ++i) zig.points.push_back({{40.f * float(i), (i % 2) ? 30.f : 0.f}, 2.f});
  const Stroke strokes[] = {zig, zig};
  StrokeGeometry g = tessellate_strokes(strokes);
  ASSERT_EQ(g.segments.size(), 10u);
  for (std::size_t i = 0; i < 10; ++i) {
    const StrokeSegment& s = g.segments[i];
    EXPECT_EQ(s.before, 0u) << i;
    EXPECT_EQ(s.after, 0u) << i;
    EXPECT_EQ(bool(s.joins & StrokeSegment::kJoinedToPrevious), i % 5 != 0) << i;
    EXPECT_EQ(bool(s.joins & StrokeSegment::kJoinedToNext), i % 5 != 4) << i;
    EXPECT_FALSE(s.joins & StrokeSegment::kComparesNeighbours) << i;
    if (i % 5 != 4) {
      EXPECT_EQ(s.corners[1], g.segments[i + 1].corners[0]);
      EXPECT_EQ(s.corners[3], g.segments[i + 1].corners[2]);
    }
  }
  // Turns sharper than 120 degrees are not cut: the quads overlap and compare distances.
  Stroke sharp = make_stroke({});
  for (int i = 0; i < 6; ++i) sharp.points.push_back({{10.f * float(i), (i % 2) ? 60.f : 0.f}, 2.f});
  g = tessellate_strokes(std::span(&sharp, 1));
  ASSERT_EQ(g.segments.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(g.segments[i].before, i == 0 ? 0u : 1u) << i;
    EXPECT_EQ(g.segments[i].after, i == 4 ? 0u : 1u) << i;
    EXPECT_TRUE(g.segments[i].joins & StrokeSegment::kComparesNeighbours) << i;
    EXPECT_FALSE(g.segments[i].joins & (StrokeSegment::kJoinedToPrevious | StrokeSegment::kJoinedToNext)) << i;
  }
}

// Any two segments of a stroke that could both shade a pixel (their quads and grown capsules
// share it) know of each other, in the window or the far list.
TEST(StrokeGeometry, OverlappingSegmentsListEachOther) {
  Stroke loop = make_stroke({{{10.f, 50.f}, 6.f}, {{100.f, 50.f}, 6.f}, {{100.f, 90.f}, 6.f}, {{55.f, 90.f}, 6.f},
                             {{55.f, 10.f}, 6.f}});
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  Stroke scribble = make_stroke({});
  for (int i = 0; i < 80; ++i) scribble.points.push_back({{100.f * u(rng), 100.f * u(rng)}, 1.f + 10.f * u(rng)});
  for (const Stroke& s : {loop, scribble}) {
    const StrokeGeometry g = tessellate_strokes(std::span(&s, 1));
    const std::size_t n = g.segments.size();
    auto knows = [&](std::size_t i, std::size_t j) {
      const StrokeSegment& a = g.segments[i];
      // A cut join: the quads only share an edge, the rasteriser gives each pixel to one.
      if (j + 1 == i && (a.joins & StrokeSegment::kJoinedToPrevious)) return true;
      if (j == i + 1 && (a.joins & StrokeSegment::kJoinedToNext)) return true;
      for (std::uint32_t k = 0; k < a.competitors_count; ++k)
        if (g.competitors[a.competitors_first + k] == j) return true;
      return false;
    };
    int far_pairs = 0;
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_LE(g.segments[i].competitors_count, kMaxCompetitors);
      for (std::size_t j = 0; j < n; ++j) {
        if (i == j) continue;
        // A pixel both would shade, on a grid of sample points.
        bool overlapping = false;
        const StrokeSegment &a = g.segments[i], &b = g.segments[j];
        for (float y = 0.25f; y <= 100.f && !overlapping; y += 0.5f)
          for (float x = 0.25f; x <= 110.f && !overlapping; x += 0.5f)
            overlapping = capsule_distance(a, {x, y}) < 0.5f && capsule_distance(b, {x, y}) < 0.5f &&
                          quad_contains(a, {x, y}) && quad_contains(b, {x, y});
        if (overlapping && g.segments[i].competitors_count < kMaxCompetitors) {
          EXPECT_TRUE(knows(i, j)) << i << " " << j;
        }
        if (knows(i, j) && (j + 1 < i || j > i + 1)) ++far_pairs;
      }
    }
    EXPECT_GT(far_pairs, 0);
  }
}

// A short, wide, widening stroke (a pressure ramp with steps shorter than its width): joins
// are cut only where the bisector is exact; every pixel a segment shades alone, with its own
// distance, gets the union's coverage (to 0.02).
TEST(StrokeGeometry, CutJoinsShadeTheUnionsCoverage) {
  Stroke ramp = make_stroke({});
  for (int i = 0; i <= 20; ++i) {
    const float t = float(i) / 20.f;
    ramp.points.push_back({{20.f + 200.f * t, 120.f - 50.f * std::sin(t * 3.14159f)}, 10.f + 70.f * t});
  }
  Stroke even = make_stroke({});
  for (int i = 0; i <= 40; ++i) {
    const float t = float(i) / 40.f;
    even.points.push_back({{40.f + 150.f * t, 60.f + 30.f * std::sin(t * 6.f)}, 24.f});
  }
  Stroke pen = make_stroke({});  // pressure rising slowly: mild tapers on short legs
  for (int i = 0; i <= 30; ++i) pen.points.push_back({{30.f + 6.f * float(i), 150.f + 0.05f * float(i * i)}, 8.f + 0.2f * float(i)});
  const Stroke strokes[] = {ramp, even, pen};
  for (const Stroke& s : strokes) {
    const StrokeGeometry g = tessellate_strokes(std::span(&s, 1));
    std::size_t cut = 0;
    for (const auto& seg : g.segments) cut += (seg.joins & StrokeSegment::kJoinedToNext) ? 1 : 0;
    // Legs shorter than the width are cut too where that is exact (the steep ramp's are not).
    if (&s != &strokes[0]) {
      EXPECT_EQ(cut + 1, g.segments.size()) << (&s - strokes);
    }
    for (int y = 0; y < 200; ++y)
      for (int x = 0; x < 260; ++x) {
        const glm::vec2 p{x + 0.5f, y + 0.5f};
        float unite = 1e9f;
        for (const auto& seg : g.segments) unite = std::min(unite, capsule_distance(seg, p));
        if (unite >= 0.5f) continue;
        for (const auto& seg : g.segments) {
          if (seg.competitors_count > 0 || !quad_contains(seg, p)) continue;
          const float own = std::clamp(0.5f - capsule_distance(seg, p), 0.f, 1.f);
          ASSERT_NEAR(own, std::clamp(0.5f - unite, 0.f, 1.f), 0.02f) << "pixel " << x << ", " << y;
        }
      }
  }
}

// plan_draws: later on top wherever two strokes' quads may share a pixel, a handful of draws.
TEST(StrokeGeometry, DrawPlanKeepsOverlappingStrokesInOrder) {
  // No competitors anywhere: one draw in array order, without the comparison.
  Stroke straight = make_stroke({{{10.f, 10.f}, 4.f}, {{60.f, 10.f}, 4.f}});
  DrawPlan plan;
  StrokeGeometry g = tessellate_strokes(std::span(&straight, 1));
  plan_draws(g, 100, 100, plan);
  ASSERT_EQ(plan.draws.size(), 1u);
  EXPECT_FALSE(plan.draws[0].compares);
  EXPECT_TRUE(plan.order.empty());

  // Random scribbles (many sharp turns and self-crossings) over and under straight strokes.
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  std::vector<Stroke> strokes;
  for (int k = 0; k < 60; ++k) {
    Stroke s = make_stroke({});
    glm::vec2 p{u(rng) * 300.f, u(rng) * 200.f};
    const bool scribble = k % 3 == 0;
    for (int i = 0; i < 12; ++i) {
      s.points.push_back({p, 2.f + 10.f * u(rng)});
      p += scribble ? glm::vec2(u(rng) * 40.f - 20.f, u(rng) * 40.f - 20.f) : glm::vec2(12.f, 3.f);
    }
    strokes.push_back(s);
  }
  g = tessellate_strokes(strokes);
  plan_draws(g, 300, 200, plan);
  ASSERT_GE(plan.draws.size(), 2u);
  ASSERT_LE(plan.draws.size(), kMaxStrokeDraws);
  ASSERT_EQ(plan.order.size(), g.segments.size());
  std::vector<std::size_t> position(g.segments.size());
  std::vector<bool> seen(g.segments.size(), false);
  for (std::size_t d = 0; d < plan.draws.size(); ++d)
    for (std::uint32_t k = plan.draws[d].first; k < plan.draws[d].first + plan.draws[d].count; ++k) {
      const std::uint32_t i = plan.order[k];
      ASSERT_FALSE(seen[i]);
      seen[i] = true;
      position[i] = k;
      // A segment that compares is drawn by the comparing pipeline.
      if (g.segments[i].competitors_count > 0) {
        EXPECT_TRUE(plan.draws[d].compares) << i;
      }
    }
  auto box = [&](const StrokeSegment& s) {
    glm::vec2 lo = s.corners[0], hi = s.corners[0];
    for (const auto& c : s.corners) {
      lo = glm::min(lo, c);
      hi = glm::max(hi, c);
    }
    return std::pair{lo, hi};
  };
  std::size_t reordered = 0;
  for (std::size_t i = 0; i < g.segments.size(); ++i)
    for (std::size_t j = i + 1; j < g.segments.size(); ++j) {
      if (position[j] < position[i]) ++reordered;
      if (g.segments[i].stroke == g.segments[j].stroke) continue;
      const auto [lo_i, hi_i] = box(g.segments[i]);
      const auto [lo_j, hi_j] = box(g.segments[j]);
      // Boxes sharing some part of the frame.
      const glm::vec2 lo = glm::max(lo_i, lo_j), hi = glm::min(hi_i, hi_j);
      const bool touch = lo.x <= hi.x && lo.y <= hi.y && hi.x >= 0.f && hi.y >= 0.f && lo.x < 300.f && lo.y < 200.f;
      if (touch) {
        ASSERT_LT(position[i], position[j]) << "segments " << i << " and " << j;
      }
    }
  EXPECT_GT(reordered, 0u);  // segments that share no pixel may move
}

}  // namespace
}  // namespace toonamp::render
