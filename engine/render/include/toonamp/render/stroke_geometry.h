#pragma once
// CPU tessellation of strokes into the GPU's capsule quads (anti-aliased variable-width
// ribbons with round joins and caps).
//
// Shape model: a stroke is the union, over its segments, of the convex hull of the two discs
// at the segment's ends (radius = width / 2): a "tapered capsule". Round joins and caps fall
// out of the discs; a one-point stroke is a disc (a dot).
//
// Each segment becomes one StrokeSegment: a quad that covers the capsule plus the
// anti-aliasing band, and the capsule's exact signed-distance parameters. stroke.frag turns
// the distance into coverage; see stroke_renderer.h for how a stroke's own overlaps are blended
// once.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec2.hpp>

#include "toonamp/stroke.h"

namespace toonamp::render {

// pixel = (canvas_point - origin) * scale; widths scale too.
struct View {
  glm::vec2 origin{0.f};
  float scale = 1.f;
};

// One capsule quad (a trapezoid where a join is cut), laid out exactly as the storage buffer stroke.vert reads (std430).
struct StrokeSegment {
  // Quad corners in pixels: 0 start/right, 1 end/right, 2 start/left, 3 end/left (triangles
  // 0-1-2 and 2-1-3); a convex quad.
  std::array<glm::vec2, 4> corners;
  glm::vec2 a{0.f};                  // first end (pixels); the larger disc's centre for a dot
  glm::vec2 dir{1.f, 0.f};           // unit vector from a to b
  float length = 0.f;                // |b - a|; 0 when one disc contains the other (a dot)
  float sin_taper = 0.f;             // (ra - rb) / length
  float cos_taper = 1.f;             // sqrt(1 - sin_taper^2)
  float ra = 0.f;                    // radius at a (pixels)
  float rb = 0.f;                    // radius at b (pixels)
  std::uint32_t color = 0;           // straight RGBA8, red in the low byte; alpha includes thin-line fade
  std::uint32_t stroke = 0;          // index of its stroke among those drawn
  // The competitors: the other segments of the same stroke that could shade a pixel of this
  // one's (quads and capsules grown by the anti-aliasing band overlap); stroke.frag gives
  // each such pixel to the nearest. competitors_first/count index StrokeGeometry::competitors
  // (at most kMaxCompetitors); `before`/`after` say how many of them are the contiguous run
  // of records just before/after this one (at most kOwnershipWindow each), the rest are
  // further parts of the stroke (it comes back over itself).
  std::uint16_t before = 0, after = 0;
  std::uint32_t competitors_first = 0, competitors_count = 0;
  // kJoinedToPrevious/kJoinedToNext: at that end the quad is cut along the bisector of the
  // join and shares its edge (bit-identical corners) with the neighbour's quad, so the
  // rasteriser gives each pixel to exactly one of the two; used where that is exact (a join
  // of up to 120 degrees between segments long for their width, see joins_are_cut). Otherwise
  // the quads overlap and the fragment shader compares distances (kComparesNeighbours: it
  // has some neighbour to compare with).
  std::uint32_t joins = 0;
  std::uint32_t padding = 0;
  static constexpr std::uint32_t kJoinedToPrevious = 1, kJoinedToNext = 2, kComparesNeighbours = 4;
};
static_assert(sizeof(StrokeSegment) == 96, "must match struct Segment in shaders/stroke.vert");

struct StrokeGeometry {
  std::vector<StrokeSegment> segments;  // strokes in array order, each stroke's segments in order
  std::vector<std::uint32_t> competitors;  // segment indices, see StrokeSegment::competitors_first
  std::uint32_t strokes_drawn = 0;  // strokes that produced at least one segment
  std::size_t triangles() const { return segments.size() * 2; }
  std::size_t vertices() const { return segments.size() * 4; }
};

// Largest contiguous run of neighbours on each side a segment competes with (see `before`).
constexpr std::uint16_t kOwnershipWindow = 24;
// Largest number of competitors of a segment; beyond that (a scribble going over one spot
// again and again) the extra overlaps are blended twice, see stroke_renderer.h.
constexpr std::uint32_t kMaxCompetitors = 64;
// Pixels of margin around each capsule in its quad: a pixel whose centre is further than
// 0.5 px outside the capsule gets no coverage (the ramp is 1 px wide, centred on the edge).
constexpr float kQuadMargin = 0.5f;
// Consecutive points closer than this (pixels) are merged, keeping the larger width.
constexpr float kMergeDistance = 1e-3f;
// Radii are clamped to this many pixels, positions further than kMaxCoordinate from the
// origin are dropped, so float maths in the shaders stays finite.
constexpr float kMaxRadius = 1.0e6f;
constexpr float kMaxCoordinate = 1.0e7f;

// Turns strokes into capsule quads in pixel space. What it promises:
// - strokes in array order (later on top), each stroke's segments in point order;
// - a point with a non-finite position or width is skipped; negative widths count as 0;
// - a segment whose two widths are 0 draws nothing; a stroke with colour alpha <= 0 draws
//   nothing; a one-point stroke (or all points merged) is one dot segment;
// - strokes thinner than 1 px are drawn 1 px wide with their alpha scaled by the width
//   (keeps them anti-aliased instead of vanishing between pixel centres);
// - every quad covers its capsule grown by kQuadMargin; no output value is NaN or infinite;
// - any two segments of a stroke that could shade the same pixel list each other as
//   competitors, up to kMaxCompetitors; a cut join's two segments never can.
// Cost: O(points log points) (a sweep over each stroke's segment boxes) plus the overlapping
// pairs; reuses `out`'s capacity.
void tessellate_strokes(std::span<const Stroke> strokes, const View& view, StrokeGeometry& out);
StrokeGeometry tessellate_strokes(std::span<const Stroke> strokes, const View& view = {});

// The draws of a frame's strokes. A segment with competitors needs stroke.frag's distance
// comparison, which costs on every fragment of every segment the pipeline draws (llvmpipe runs
// it under a mask even where no lane needs it), so the segments without any (nearly all) go
// through a pipeline without it. Changing pipeline must keep "later on top" wherever two
// segments may share a pixel, so the segments are put in layers, drawn one after another: a
// segment goes into the lowest layer not below any earlier segment whose quad may reach the
// same pixels (a grid of cells keeps the highest layer so far), of its kind: even layers don't
// compare, odd ones do. The top layer (kMaxStrokeDraws - 1, odd) takes whatever reaches it.
// Draws with no segment are dropped. Within a layer segments keep array order.
constexpr std::uint32_t kMaxStrokeDraws = 8;

struct DrawPlan {
  struct Draw {
    std::uint32_t first = 0, count = 0;  // positions in `order` (or segments when order is empty)
    bool compares = false;               // needs the comparing pipeline
  };
  std::vector<Draw> draws;
  // Segment indices in draw order; empty when the segments are drawn in array order (one draw).
  std::vector<std::uint32_t> order;
  // Scratch, reused across frames: per cell, the highest layer so far and the stroke that
  // drew it there, and the highest layer of the other strokes.
  struct Cell {
    std::uint32_t stroke = ~0u;
    std::uint8_t top = 0, others = 0;
  };
  std::vector<Cell> cells;
  std::vector<std::uint8_t> layers;
};

// Plans the draws of `g` for a frame of width x height pixels. Cost: O(segments x cells each
// quad covers); reuses `plan`'s capacity.
void plan_draws(const StrokeGeometry& g, std::uint32_t width, std::uint32_t height, DrawPlan& plan);

// Signed distance (pixels) from p to the segment's capsule: < 0 inside. The same formula as
// capsule_distance in shaders/stroke.frag (an uneven capsule, after Inigo Quilez).
float capsule_distance(const StrokeSegment& segment, glm::vec2 p);

}  // namespace toonamp::render
