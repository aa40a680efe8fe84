#include "cairo_reference.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include <glm/geometric.hpp>

namespace toonamp::render::golden {

namespace {

// Appends a closed polygon so that its orientation matches cairo_arc's (positive signed area
// in Cairo's coordinates): with nonzero winding, overlapping sub-paths then form a union.
void add_positive_polygon(cairo_t* cr, const glm::dvec2 (&p)[4]) {
  double area = 0;
  for (int i = 0; i < 4; ++i) area += p[i].x * p[(i + 1) % 4].y - p[(i + 1) % 4].x * p[i].y;
  cairo_new_sub_path(cr);
  if (area >= 0) {
    for (int i = 0; i < 4; ++i) cairo_line_to(cr, p[i].x, p[i].y);
  } else {
    for (int i = 3; i >= 0; --i) cairo_line_to(cr, p[i].x, p[i].y);
  }
  cairo_close_path(cr);
}

}  // namespace

Image cairo_render(const Frame& frame, std::span<const Stroke> strokes) {
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, int(frame.width), int(frame.height));
  cairo_t* cr = cairo_create(surface);
  cairo_set_operator(cr, CAIRO_OPERATOR_SOURCE);
  const Color& bg = frame.background;
  cairo_set_source_rgba(cr, bg.r, bg.g, bg.b, bg.a);
  cairo_paint(cr);
  cairo_set_operator(cr, CAIRO_OPERATOR_OVER);
  cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_BEST);

  const double scale = frame.view.scale;
  for (const Stroke& stroke : strokes) {
    cairo_new_path(cr);
    std::vector<glm::dvec2> c;
    std::vector<double> r;
    for (const auto& sp : stroke.points) {
      c.push_back((glm::dvec2(sp.position) - glm::dvec2(frame.view.origin)) * scale);
      r.push_back(std::max(0.0, double(sp.width)) * 0.5 * scale);
    }
    for (std::size_t i = 0; i < c.size(); ++i)
      if (r[i] > 0) {
        cairo_new_sub_path(cr);
        cairo_arc(cr, c[i].x, c[i].y, r[i], 0, 2 * M_PI);
        cairo_close_path(cr);
      }
    for (std::size_t i = 0; i + 1 < c.size(); ++i) {
      const glm::dvec2 a = c[i], b = c[i + 1];
      const double h = glm::length(b - a);
      if (!(h > std::fabs(r[i] - r[i + 1]))) continue;  // one disc holds the other
      const glm::dvec2 u = (b - a) / h, v{-u.y, u.x};
      const double s = (r[i] - r[i + 1]) / h, co = std::sqrt(1 - s * s);
      const glm::dvec2 n1 = co * v + s * u, n2 = -co * v + s * u;  // outer normals of the two tangents
      const glm::dvec2 quad[4] = {a + r[i] * n1, b + r[i + 1] * n1, b + r[i + 1] * n2, a + r[i] * n2};
      add_positive_polygon(cr, quad);
    }
    cairo_set_source_rgba(cr, stroke.color.r, stroke.color.g, stroke.color.b, stroke.color.a);
    cairo_fill(cr);
  }
  cairo_destroy(cr);
  cairo_surface_flush(surface);

  Image img;
  img.width = frame.width;
  img.height = frame.height;
  img.rgba.resize(std::size_t(frame.width) * frame.height * 4);
  const unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  for (std::uint32_t y = 0; y < frame.height; ++y)
    for (std::uint32_t x = 0; x < frame.width; ++x) {
      std::uint32_t argb;
      std::memcpy(&argb, data + std::size_t(y) * stride + x * 4, 4);
      const unsigned a = argb >> 24;
      unsigned rgb[3] = {(argb >> 16) & 0xff, (argb >> 8) & 0xff, argb & 0xff};
      std::uint8_t* out = img.rgba.data() + (std::size_t(y) * frame.width + x) * 4;
      for (int k = 0; k < 3; ++k) out[k] = a ? std::uint8_t(std::min(255u, (rgb[k] * 255 + a / 2) / a)) : 0;
      out[3] = std::uint8_t(a);
    }
  cairo_surface_destroy(surface);
  return img;
}

}  // namespace toonamp::render::golden
