#pragma once
// An independent raster of the same strokes, drawn by Cairo, for the coverage check.

#include <span>

#include "toonamp/render/image.h"
#include "toonamp/render/stroke_renderer.h"

namespace toonamp::render::golden {

// Each stroke is one fill (nonzero winding) of the union of: a disc per point (radius width/2)
// and, per segment, the quadrilateral between the two discs' outer tangent points -- i.e.
// the union of the segments' tapered capsules, which is the renderer's shape model
// (stroke_geometry.h), with round joins and caps. One fill per stroke, so a translucent stroke
// is blended once, as the renderer promises. Cairo blends premultiplied in sRGB-encoded space.
Image cairo_render(const Frame& frame, std::span<const Stroke> strokes);

}  // namespace toonamp::render::golden
