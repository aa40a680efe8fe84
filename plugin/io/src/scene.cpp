#include "toonamp/io/scene.h"

#include <cmath>
#include <cstdio>

#include "toonamp/io/json.h"

namespace toonamp::io {

namespace {

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

Color read_color(const std::string& file, const Json& v, std::string_view what) {
  if (v.kind == Json::Kind::string) {
    const std::string& s = v.string;
    if ((s.size() != 7 && s.size() != 9) || s[0] != '#')
      fail_at(file, v, std::string(what) + " '" + s + "' must look like \"#rrggbb\" or \"#rrggbbaa\"");
    float c[4] = {0, 0, 0, 1};
    for (std::size_t i = 0; i + 1 < s.size(); i += 2) {
      const int hi = hex_digit(s[i + 1]), lo = hex_digit(s[i + 2]);
      if (hi < 0 || lo < 0)
        fail_at(file, v, std::string(what) + " '" + s + "' has a character that is not a hex digit");
      c[i / 2] = static_cast<float>(hi * 16 + lo) / 255.f;
    }
    return {c[0], c[1], c[2], c[3]};
  }
  if (v.kind == Json::Kind::array) {
    const auto& items = read_array(file, v, what, 3, 4);
    float c[4] = {0, 0, 0, 1};
    for (std::size_t i = 0; i < items.size(); ++i)
      c[i] = static_cast<float>(read_number(file, items[i], "a colour component", 0.0, 1.0));
    return {c[0], c[1], c[2], c[3]};
  }
  fail_at(file, v, std::string(what) + " must be a \"#rrggbb\" string or an [r, g, b, a] array");
}

float to_float(const std::string& file, const Json& v, double value) {
  const float f = static_cast<float>(value);
  if (!std::isfinite(f)) fail_at(file, v, "number too large for a float");
  return f;
}

Stroke read_stroke(const std::string& file, const Json& v, const SceneLimits& limits,
                   std::size_t& points_total) {
  JsonObjectReader r(file, v, "a stroke");
  Stroke stroke;
  if (const Json* c = r.optional("color")) stroke.color = read_color(file, *c, "the stroke colour");
  float width = 4.f;
  if (const Json* w = r.optional("width"))
    width = to_float(file, *w, read_number(file, *w, "the stroke width", 0.0, limits.max_width));
  const Json& points = r.required("points");
  const auto& items = read_array(file, points, "the stroke's points", 1, limits.max_points_per_stroke);
  points_total += items.size();
  if (points_total > limits.max_points_total)
    fail_at(file, points, "the scene has more than " + std::to_string(limits.max_points_total) +
                              " stroke points in all");
  stroke.points.reserve(items.size());
  for (const Json& p : items) {
    const auto& xyw = read_array(file, p, "a point ([x, y] or [x, y, width])", 2, 3);
    StrokePoint sp;
    const double m = limits.max_coordinate;
    sp.position.x = to_float(file, xyw[0], read_number(file, xyw[0], "x", -m, m));
    sp.position.y = to_float(file, xyw[1], read_number(file, xyw[1], "y", -m, m));
    sp.width = xyw.size() == 3
                   ? to_float(file, xyw[2], read_number(file, xyw[2], "the point width", 0.0, limits.max_width))
                   : width;
    stroke.points.push_back(sp);
  }
  r.finish();
  return stroke;
}

Json color_json(const Color& c) {
  const float ch[4] = {c.r, c.g, c.b, c.a};
  bool exact = true;
  for (const float f : ch) {
    const float q = std::round(f * 255.f);
    exact = exact && f >= 0.f && f <= 1.f && q / 255.f == f;
  }
  if (exact) {
    char buf[16];
    const auto b = [](float f) { return static_cast<unsigned>(std::lround(f * 255.f)); };
    if (c.a == 1.f)
      std::snprintf(buf, sizeof buf, "#%02x%02x%02x", b(c.r), b(c.g), b(c.b));
    else
      std::snprintf(buf, sizeof buf, "#%02x%02x%02x%02x", b(c.r), b(c.g), b(c.b), b(c.a));
    return Json::make_string(buf);
  }
  Json a = Json::make_array();
  for (const float f : ch) a.items.push_back(Json::make_float(f));
  return a;
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& file, const SceneLimits& limits) {
  const Json root = parse_json(text, file);
  JsonObjectReader r(file, root, "the scene");
  const Json& version = r.required("toonamp");
  if (version.kind != Json::Kind::number || version.number != std::floor(version.number))
    fail_at(file, version, "\"toonamp\" must be the scene format version, a whole number");
  if (version.number != kSceneVersion)
    fail_at(file, version,
            "unknown scene version " + number_text(version.number) + "; this build reads version " +
                std::to_string(kSceneVersion));

  Scene scene;
  if (const Json* c = r.optional("canvas")) {
    JsonObjectReader cr(file, *c, "the canvas");
    const auto side = static_cast<std::int64_t>(limits.max_canvas_side);
    if (const Json* w = cr.optional("width"))
      scene.canvas.width = static_cast<std::uint32_t>(read_integer(file, *w, "the canvas width", 1, side));
    if (const Json* h = cr.optional("height"))
      scene.canvas.height = static_cast<std::uint32_t>(read_integer(file, *h, "the canvas height", 1, side));
    if (const Json* b = cr.optional("background"))
      scene.canvas.background = read_color(file, *b, "the background colour");
    cr.finish();
  }
  if (const Json* s = r.optional("strokes")) {
    const auto& items = read_array(file, *s, "\"strokes\"", 0, limits.max_strokes);
    std::size_t points_total = 0;
    scene.strokes.reserve(items.size());
    for (const Json& item : items) scene.strokes.push_back(read_stroke(file, item, limits, points_total));
  }
  r.finish();
  return scene;
}

Scene load_scene(const std::string& path, const SceneLimits& limits) {
  return parse_scene(read_file(path, limits.max_file_bytes), path, limits);
}

std::string to_scene_json(const Scene& scene) {
  Json root = Json::make_object();
  root.add("toonamp", Json::make_number(kSceneVersion));
  Json& canvas = root.add("canvas", Json::make_object());
  canvas.add("width", Json::make_number(scene.canvas.width));
  canvas.add("height", Json::make_number(scene.canvas.height));
  canvas.add("background", color_json(scene.canvas.background));
  Json& strokes = root.add("strokes", Json::make_array());
  for (const Stroke& s : scene.strokes) {
    Json js = Json::make_object();
    js.add("color", color_json(s.color));
    Json& pts = js.add("points", Json::make_array());
    pts.items.reserve(s.points.size());
    for (const StrokePoint& p : s.points)
      pts.items.push_back(Json::make_array(
          {Json::make_float(p.position.x), Json::make_float(p.position.y), Json::make_float(p.width)}));
    strokes.items.push_back(std::move(js));
  }
  return write_json(root);
}

void save_scene(const std::string& path, const Scene& scene) {
  write_file_atomic(path, to_scene_json(scene));
}

}  // namespace toonamp::io
