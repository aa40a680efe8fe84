#pragma once
// Scene files: versioned JSON ("toonamp": 1) holding what an illustration is made of.
//
//   {
//     "toonamp": 1,
//     "canvas": { "width": 640, "height": 480, "background": "#ffffff" },
//     "strokes": [ { "color": "#1a1a1a", "points": [[x, y, width], ...] } ]
//   }
//
// Points are [x, y] (taking the stroke's "width") or [x, y, width]; coordinates are canvas
// pixels with y down. Colours are "#rrggbb", "#rrggbbaa" or [r, g, b(, a)] in 0..1.

#include <cstdint>
#include <string>
#include <vector>

#include "toonamp/io/error.h"
#include "toonamp/stroke.h"

namespace toonamp::io {

constexpr int kSceneVersion = 1;

struct Canvas {
  std::uint32_t width = 640, height = 480;
  Color background{1.f, 1.f, 1.f, 1.f};
  friend bool operator==(const Canvas&, const Canvas&) = default;
};

struct Scene {
  Canvas canvas;
  std::vector<Stroke> strokes;
  friend bool operator==(const Scene&, const Scene&) = default;
};

// Bounds a scene may not exceed, so a small file cannot ask for a huge allocation.
struct SceneLimits {
  std::size_t max_file_bytes = 256u << 20;
  std::size_t max_strokes = 100'000;
  std::size_t max_points_per_stroke = 100'000;
  std::size_t max_points_total = 4'000'000;
  std::uint32_t max_canvas_side = 16384;
  double max_coordinate = 1e6;
  double max_width = 1e4;
};

// Parses scene text. `file` only names the source in errors. Throws ParseError with the line
// and column of the offending value: syntax, a missing or unknown version, unknown fields,
// wrong types, values out of range, sizes over the limits.
Scene parse_scene(const std::string& text, const std::string& file, const SceneLimits& = {});

// Reads a scene file (ParseError when it cannot be opened or read; see parse_scene).
Scene load_scene(const std::string& path, const SceneLimits& = {});

// Scene -> JSON text. parse_scene(to_scene_json(s)) == s exactly (floats written shortest
// round-trip; colours as hex when they are exact 8-bit values).
std::string to_scene_json(const Scene& scene);

// Writes the scene atomically (temp file, fsync, rename): a failed save never loses the old file.
void save_scene(const std::string& path, const Scene& scene);

}  // namespace toonamp::io
