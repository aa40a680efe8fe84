#include "toonamp/io/scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory_resource>
#include <span>

#include <glm/geometric.hpp>

#include "json_read.h"
#include "toonamp/io/file.h"

namespace toonamp::io {

using namespace detail;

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
  ObjectFields r(file, v, "a stroke");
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

Json color_json(const Color& c);

Json stroke_json(const Stroke& s) {
  Json js = Json::make_object();
  js.add("color", color_json(s.color));
  Json& pts = js.add("points", Json::make_array());
  pts.items.reserve(s.points.size());
  for (const StrokePoint& p : s.points)
    pts.items.push_back(Json::make_array(
        {Json::make_float(p.position.x), Json::make_float(p.position.y), Json::make_float(p.width)}));
  return js;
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


glm::vec2 read_vec2(const std::string& file, const Json& v, std::string_view what, double m) {
  const auto& xy = read_array(file, v, what, 2, 2);
  return {to_float(file, xy[0], read_number(file, xy[0], "x", -m, m)),
          to_float(file, xy[1], read_number(file, xy[1], "y", -m, m))};
}

Json vec2_json(glm::vec2 p) {
  return Json::make_array({Json::make_float(p.x), Json::make_float(p.y)});
}

std::vector<glm::vec2> read_polyline(const std::string& file, const Json& v, std::string_view what,
                                     std::size_t lo, const SceneLimits& limits) {
  std::vector<glm::vec2> out;
  for (const Json& p : read_array(file, v, what, lo, limits.max_samples))
    out.push_back(read_vec2(file, p, "a point ([x, y])", limits.max_coordinate));
  return out;
}

Json polyline_json(std::span<const glm::vec2> points) {
  Json a = Json::make_array();
  for (const glm::vec2& p : points) a.items.push_back(vec2_json(p));
  return a;
}

// ---- profiles: "bell" | "flat" | "ramp" | {"knots": [[u, v]]} | {"sketch": [[u, v]]} ----------

Profile read_profile(const std::string& file, const Json& v, const SceneLimits& limits) {
  if (v.kind == Json::Kind::string) {
    if (v.string == "bell") return Profile::bell();
    if (v.string == "flat") return Profile::flat();
    if (v.string == "ramp") return Profile::ramp();
    fail_at(file, v, "unknown profile '" + v.string + "' (built-ins: bell, flat, ramp)");
  }
  ObjectFields r(file, v, "a profile");
  const Json* knots = r.optional("knots");
  const Json* sketch = r.optional("sketch");
  r.finish();
  if ((knots != nullptr) == (sketch != nullptr))
    fail_at(file, v, "a profile needs either \"knots\" or \"sketch\"");
  Profile profile;
  if (knots) {
    for (const Json& k : read_array(file, *knots, "the profile's knots", 1, limits.max_samples)) {
      const auto& uv = read_array(file, k, "a knot ([u, value])", 2, 2);
      profile.knots.push_back({to_float(file, uv[0], read_number(file, uv[0], "u", 0.0, 1.0)),
                               to_float(file, uv[1], read_number(file, uv[1], "value", -1.0, 1.0))});
    }
    return profile;
  }
  const std::vector<glm::vec2> line = read_polyline(file, *sketch, "the sketched profile", 1, limits);
  if (const Status st = fit_profile(line, profile); !st)
    fail_at(file, *sketch, "cannot fit the sketched profile: " + st.message());
  return profile;
}

Json profile_json(const Profile& p) {
  if (p == Profile::bell()) return Json::make_string("bell");
  if (p == Profile::flat()) return Json::make_string("flat");
  if (p == Profile::ramp()) return Json::make_string("ramp");
  Json o = Json::make_object();
  Json& knots = o.add("knots", Json::make_array());
  for (const ProfileKnot& k : p.knots)
    knots.items.push_back(Json::make_array({Json::make_float(k.u), Json::make_float(k.value)}));
  return o;
}

// ---- settings structs: each lists its fields once; reading and writing both walk the list ---

template <class F>
void fields(F& f, SlowPoint& s) {
  f("u", s.u, 0.0, 1.0);
  f("depth", s.depth, 0.0, 1.0);
  f("width", s.width, 0.0, 1.0);
}
template <class F>
void fields(F& f, SlowInOutSettings& s) {
  f("enabled", s.enabled);
  f("profile", s.profile);
  f("min_speed", s.min_speed, 0.0, 1.0);
  f("slow_points", s.slow_points);
  f("control_point", s.control_point, 0.0, 1.0);
}
template <class F>
void fields(F& f, SquashStretchSettings& s) {
  f("enabled", s.enabled);
  f("strength", s.strength, -10.0, 10.0);
  f("profile", s.profile);
  f("driven_full_speed", s.driven_full_speed, 1e-3, 1e7);
}
template <class F>
void fields(F& f, FollowThroughSettings& s) {
  f("enabled", s.enabled);
  f("strength", s.strength, 0.0, 1.0);
}
template <class F>
void fields(F& f, ArcsSettings& s) {
  f("enabled", s.enabled);
  f("strength", s.strength, 0.0, 1.0);
}
template <class F>
void fields(F& f, SecondaryMotionSettings& s) {
  f("enabled", s.enabled);
}
template <class F>
void fields(F& f, AnticipationSettings& s) {
  f("enabled", s.enabled);
  f("strength", s.strength, 0.0, 1.0);
  f("distance", s.distance, 0.0, 10.0);
  f("angle", s.angle, -6.3, 6.3);
  f("lead", s.lead, 0.0, 0.95);
  f("pose", s.pose);
}
template <class F>
void fields(F& f, StagingSettings& s) {
  f("enabled", s.enabled);
  f("threshold", s.threshold, 0.0, 1e7);
  f("density", s.density, 1, kMaxTrails);
  f("length", s.length, 2, kMaxTrailLength);
  f("width", s.width, 0.0, 1e4);
  f("jitter", s.jitter, 0.0, 1.0);
  f("seed", s.seed, 0, 4294967295ll);
}
template <class F>
void fields(F& f, TimeWarpSettings& s) {
  f("enabled", s.enabled);
  f("lag", s.lag, 0.0, 1.0);
}
template <class F>
void fields(F& f, ImpactSettings& s) {
  f("enabled", s.enabled);
  f("strength", s.strength, 0.0, 10.0);
  f("full_speed", s.full_speed, 1e-3, 1e7);
  f("max_squash", s.max_squash, 0.0, 0.9);
  f("recovery", s.recovery, 1.0 / 120.0, 10.0);
  f("wobble", s.wobble, 0.0, 8.0);
}
template <class F>
void fields(F& f, AmplifierSettings& s) {
  f("slow_in_out", s.slow_in_out);
  f("squash_stretch", s.squash_stretch);
  f("follow_through", s.follow_through);
  f("arcs", s.arcs);
  f("secondary_motion", s.secondary_motion);
  f("anticipation", s.anticipation);
  f("staging", s.staging);
  f("time_warp", s.time_warp);
  f("impact", s.impact);
}
template <class F>
void fields(F& f, LatticeSettings& s) {
  f("resolution", s.resolution, 1, kMaxLatticeSide - 1);
  f("cell_size", s.cell_size, 0.0, 1e5);
  f("margin", s.margin, 0.0, 10.0);
}
template <class F>
void fields(F& f, SolverSettings& s) {
  f("region_half_width", s.region_half_width, 1, kMaxRegionHalfWidth);
  f("damping", s.damping, 0.0, 1.0);
  f("inversion_guard", s.inversion_guard, 0.0, 1.0);
  f("max_speed", s.max_speed, 0.0, 1e5);
}

// Reads the fields a struct lists from one JSON object; absent fields keep their defaults.
class FieldReader {
 public:
  FieldReader(const std::string& file, const Json& v, const std::string& what,
              const SceneLimits& limits)
      : r_(file, v, what), file_(file), limits_(limits) {}
  void finish() const { r_.finish(); }

  void operator()(const char* name, bool& out) {
    if (const Json* v = r_.optional(name)) out = read_bool(file_, *v, name);
  }
  void operator()(const char* name, float& out, double lo, double hi) {
    if (const Json* v = r_.optional(name)) out = to_float(file_, *v, read_number(file_, *v, name, lo, hi));
  }
  void operator()(const char* name, int& out, std::int64_t lo, std::int64_t hi) {
    if (const Json* v = r_.optional(name)) out = static_cast<int>(read_integer(file_, *v, name, lo, hi));
  }
  void operator()(const char* name, std::uint32_t& out, std::int64_t lo, std::int64_t hi) {
    if (const Json* v = r_.optional(name))
      out = static_cast<std::uint32_t>(read_integer(file_, *v, name, lo, hi));
  }
  void operator()(const char* name, Profile& out) {
    if (const Json* v = r_.optional(name)) out = read_profile(file_, *v, limits_);
  }
  void operator()(const char* name, std::pmr::vector<glm::vec2>& out) {
    if (const Json* v = r_.optional(name)) {
      const std::vector<glm::vec2> line = read_polyline(file_, *v, name, 0, limits_);
      out.assign(line.begin(), line.end());
    }
  }
  template <class S, class A>
  void operator()(const char* name, std::vector<S, A>& out) {
    if (const Json* v = r_.optional(name)) {
      out.clear();
      for (const Json& item : read_array(file_, *v, name, 0, limits_.max_samples)) {
        S s{};
        FieldReader inner(file_, item, std::string("an item of \"") + name + "\"", limits_);
        fields(inner, s);
        inner.finish();
        out.push_back(s);
      }
    }
  }
  template <class S>
  void operator()(const char* name, S& out) {
    if (const Json* v = r_.optional(name)) {
      FieldReader inner(file_, *v, std::string("\"") + name + "\"", limits_);
      fields(inner, out);
      inner.finish();
    }
  }

 private:
  ObjectFields r_;
  const std::string& file_;
  const SceneLimits& limits_;
};

class FieldWriter {
 public:
  explicit FieldWriter(Json& out) : out_(out) {}
  void operator()(const char* name, bool& v) { out_.add(name, Json::make_bool(v)); }
  void operator()(const char* name, float& v, double, double) { out_.add(name, Json::make_float(v)); }
  void operator()(const char* name, int& v, std::int64_t, std::int64_t) { out_.add(name, Json::make_number(v)); }
  void operator()(const char* name, std::uint32_t& v, std::int64_t, std::int64_t) {
    out_.add(name, Json::make_number(v));
  }
  void operator()(const char* name, Profile& v) { out_.add(name, profile_json(v)); }
  void operator()(const char* name, std::pmr::vector<glm::vec2>& v) { out_.add(name, polyline_json(v)); }
  template <class S, class A>
  void operator()(const char* name, std::vector<S, A>& v) {
    Json& a = out_.add(name, Json::make_array());
    for (S& s : v) {
      Json o = Json::make_object();
      FieldWriter inner(o);
      fields(inner, s);
      a.items.push_back(std::move(o));
    }
  }
  template <class S>
  void operator()(const char* name, S& v) {
    Json& o = out_.add(name, Json::make_object());
    FieldWriter inner(o);
    fields(inner, v);
  }

 private:
  Json& out_;
};

template <class S>
void read_fields(const std::string& file, const Json& v, const std::string& what,
                 const SceneLimits& limits, S& out) {
  FieldReader r(file, v, what, limits);
  fields(r, out);
  r.finish();
}

template <class S>
Json fields_json(S value) {
  Json o = Json::make_object();
  FieldWriter w(o);
  fields(w, value);
  return o;
}

// ---- motion -------------------------------------------------------------------------------

void read_motion(const std::string& file, const Json& v, const SceneLimits& limits, SceneObject& o) {
  ObjectFields r(file, v, "the motion");
  Motion& m = o.desc.motion;
  m = Motion{};
  o.bounce.reset();
  const std::string& kind = read_string(file, r.required("kind"), "the motion kind");
  if (const Json* p = r.optional("period"))
    m.period = to_float(file, *p, read_number(file, *p, "the period", 0.0, 3600.0));
  const double big = limits.max_coordinate;
  if (kind == "none") {
    m.kind = MotionKind::kNone;
  } else if (kind == "driven") {
    m.kind = MotionKind::kDriven;
  } else if (kind == "bounce") {
    m.kind = MotionKind::kDriven;
    Bounce b;
    if (const Json* p = r.optional("height")) b.height = to_float(file, *p, read_number(file, *p, "the height", 1.0, 1e5));
    if (const Json* p = r.optional("gravity"))
      b.gravity = to_float(file, *p, read_number(file, *p, "the gravity", 1.0, 1e7));
    if (const Json* p = r.optional("contact"))
      b.contact = to_float(file, *p, read_number(file, *p, "the contact time", 0.0, 10.0));
    if (const Json* p = r.optional("normal")) {
      const glm::vec2 n = read_vec2(file, *p, "the floor's normal", 1e6);
      if (!(glm::length(n) > 1e-6f)) fail_at(file, *p, "the floor's normal is zero; give the direction away from the floor");
      b.normal = glm::normalize(n);
    }
    o.bounce = b;
  } else if (kind == "translation") {
    m.kind = MotionKind::kTranslation;
    for (const Json& s : read_array(file, r.required("samples"), "the samples", 1, limits.max_samples)) {
      const auto& txy = read_array(file, s, "a translation sample ([t, x, y])", 3, 3);
      m.translation.push_back({to_float(file, txy[0], read_number(file, txy[0], "t", 0.0, 3600.0)),
                               {to_float(file, txy[1], read_number(file, txy[1], "x", -big, big)),
                                to_float(file, txy[2], read_number(file, txy[2], "y", -big, big))}});
    }
  } else if (kind == "rotation") {
    m.kind = MotionKind::kRotation;
    m.pivot = read_vec2(file, r.required("pivot"), "the pivot", big);
    for (const Json& s : read_array(file, r.required("samples"), "the samples", 1, limits.max_samples)) {
      const auto& ta = read_array(file, s, "a rotation sample ([t, angle])", 2, 2);
      m.rotation.push_back({to_float(file, ta[0], read_number(file, ta[0], "t", 0.0, 3600.0)),
                            to_float(file, ta[1], read_number(file, ta[1], "the angle", -1e4, 1e4))});
    }
  } else {
    fail_at(file, r.required("kind"),
            "unknown motion kind '" + kind + "' (kinds: none, translation, rotation, driven, bounce)");
  }
  r.finish();
}

Json motion_json(const SceneObject& object) {
  const Motion& m = object.desc.motion;
  Json o = Json::make_object();
  if (const auto& b = object.bounce) {
    o.add("kind", Json::make_string("bounce"));
    o.add("height", Json::make_float(b->height));
    o.add("gravity", Json::make_float(b->gravity));
    o.add("contact", Json::make_float(b->contact));
    o.add("normal", vec2_json(b->normal));
    return o;
  }
  switch (m.kind) {
    case MotionKind::kNone: o.add("kind", Json::make_string("none")); break;
    case MotionKind::kDriven: o.add("kind", Json::make_string("driven")); break;
    case MotionKind::kTranslation: o.add("kind", Json::make_string("translation")); break;
    case MotionKind::kRotation: o.add("kind", Json::make_string("rotation")); break;
  }
  o.add("period", Json::make_float(m.period));
  if (m.kind == MotionKind::kRotation) o.add("pivot", vec2_json(m.pivot));
  if (m.kind == MotionKind::kTranslation) {
    Json& a = o.add("samples", Json::make_array());
    for (const auto& s : m.translation)
      a.items.push_back(Json::make_array(
          {Json::make_float(s.t), Json::make_float(s.position.x), Json::make_float(s.position.y)}));
  }
  if (m.kind == MotionKind::kRotation) {
    Json& a = o.add("samples", Json::make_array());
    for (const auto& s : m.rotation)
      a.items.push_back(Json::make_array({Json::make_float(s.t), Json::make_float(s.angle)}));
  }
  return o;
}

const char* role_name(NodeRole r) {
  switch (r) {
    case NodeRole::kRigid: return "rigid";
    case NodeRole::kStationary: return "stationary";
    case NodeRole::kPassive: return "passive";
  }
  return "passive";
}

SceneObject read_object(const std::string& file, const Json& v, const SceneLimits& limits,
                        std::size_t& points_total) {
  ObjectFields r(file, v, "an object");
  SceneObject o;
  if (const Json* n = r.optional("name")) o.name = read_string(file, *n, "the object's name");
  if (const Json* s = r.optional("strokes"))
    for (const Json& item : read_array(file, *s, "the object's strokes", 0, limits.max_strokes))
      o.desc.strokes.push_back(read_stroke(file, item, limits, points_total));
  if (const Json* sp = r.optional("sprite")) {
    ObjectFields sr(file, *sp, "the sprite");
    o.sprite_image = read_string(file, sr.required("image"), "the sprite image");
    if (o.sprite_image.empty()) fail_at(file, *sp, "the sprite image path is empty");
    SpriteDesc d;
    d.min = read_vec2(file, sr.required("min"), "the sprite's min corner", limits.max_coordinate);
    d.max = read_vec2(file, sr.required("max"), "the sprite's max corner", limits.max_coordinate);
    if (!(d.max.x > d.min.x && d.max.y > d.min.y))
      fail_at(file, *sp, "the sprite's max corner must be right of and below its min corner");
    if (const Json* c = sr.optional("columns")) d.columns = static_cast<int>(read_integer(file, *c, "columns", 1, 64));
    if (const Json* c = sr.optional("rows")) d.rows = static_cast<int>(read_integer(file, *c, "rows", 1, 64));
    sr.finish();
    o.desc.sprite = d;
  }
  if (const Json* l = r.optional("lattice")) read_fields(file, *l, "the lattice", limits, o.desc.lattice);
  if (const Json* s = r.optional("solver")) read_fields(file, *s, "the solver", limits, o.desc.solver);
  if (const Json* m = r.optional("motion")) read_motion(file, *m, limits, o);
  if (const Json* a = r.optional("amplifiers"))
    read_fields(file, *a, "the amplifiers", limits, o.desc.amplifiers);
  if (const Json* roles = r.optional("roles")) {
    for (const Json& item : read_array(file, *roles, "the roles", 0, limits.max_samples)) {
      ObjectFields rr(file, item, "a role painting");
      const Json& role = rr.required("role");
      const std::string& name = read_string(file, role, "the role");
      RolePaint paint;
      if (name == "rigid") paint.role = NodeRole::kRigid;
      else if (name == "stationary") paint.role = NodeRole::kStationary;
      else if (name == "passive") paint.role = NodeRole::kPassive;
      else fail_at(file, role, "unknown role '" + name + "' (roles: rigid, stationary, passive)");
      paint.polygon = read_polyline(file, rr.required("polygon"), "the role polygon", 3, limits);
      rr.finish();
      o.roles.push_back(std::move(paint));
    }
  }
  if (const Json* p = r.optional("parent")) {
    o.parent = read_string(file, *p, "the parent");
    if (o.parent.empty()) fail_at(file, *p, "the parent name is empty");
  }
  r.finish();
  if (o.desc.strokes.empty() && !o.desc.sprite)
    fail_at(file, v, "an object needs strokes or a sprite");
  return o;
}

Json object_json(const SceneObject& o) {
  Json j = Json::make_object();
  if (!o.name.empty()) j.add("name", Json::make_string(o.name));
  Json& strokes = j.add("strokes", Json::make_array());
  for (const Stroke& s : o.desc.strokes) strokes.items.push_back(stroke_json(s));
  if (o.desc.sprite) {
    Json& sp = j.add("sprite", Json::make_object());
    sp.add("image", Json::make_string(o.sprite_image));
    sp.add("min", vec2_json(o.desc.sprite->min));
    sp.add("max", vec2_json(o.desc.sprite->max));
    sp.add("columns", Json::make_number(o.desc.sprite->columns));
    sp.add("rows", Json::make_number(o.desc.sprite->rows));
  }
  j.add("lattice", fields_json(o.desc.lattice));
  j.add("solver", fields_json(o.desc.solver));
  j.add("motion", motion_json(o));
  j.add("amplifiers", fields_json(o.desc.amplifiers));
  if (!o.roles.empty()) {
    Json& roles = j.add("roles", Json::make_array());
    for (const RolePaint& p : o.roles) {
      Json rp = Json::make_object();
      rp.add("role", Json::make_string(role_name(p.role)));
      rp.add("polygon", polyline_json(p.polygon));
      roles.items.push_back(std::move(rp));
    }
  }
  if (!o.parent.empty()) j.add("parent", Json::make_string(o.parent));
  return j;
}

// Names are unique, parents exist, and no object is its own ancestor.
void check_links(const std::string& file, const Json& objects, const std::vector<SceneObject>& objs) {
  for (std::size_t i = 0; i < objs.size(); ++i) {
    if (objs[i].name.empty()) continue;
    for (std::size_t k = 0; k < i; ++k)
      if (objs[k].name == objs[i].name)
        fail_at(file, objects.items[i], "two objects are named '" + objs[i].name + "'");
  }
  auto find = [&](const std::string& name) -> int {
    for (std::size_t k = 0; k < objs.size(); ++k)
      if (objs[k].name == name) return static_cast<int>(k);
    return -1;
  };
  for (std::size_t i = 0; i < objs.size(); ++i) {
    if (objs[i].parent.empty()) continue;
    const Json& at = *objects.items[i].find("parent");
    int p = find(objs[i].parent);
    if (p < 0) fail_at(file, at, "no object is named '" + objs[i].parent + "' (the parent)");
    // Walk up: reaching i again means a cycle.
    for (std::size_t hops = 0; p >= 0; ++hops) {
      if (p == static_cast<int>(i) || hops > objs.size())
        fail_at(file, at, "parent links form a cycle through '" + objs[i].name + "'");
      p = objs[static_cast<std::size_t>(p)].parent.empty() ? -1 : find(objs[static_cast<std::size_t>(p)].parent);
    }
  }
}

}  // namespace

bool operator==(const SceneObject& a, const SceneObject& b) {
  return a.name == b.name && a.desc.strokes == b.desc.strokes && a.desc.sprite == b.desc.sprite &&
         a.desc.lattice == b.desc.lattice && a.desc.solver == b.desc.solver &&
         a.desc.motion == b.desc.motion && a.desc.amplifiers == b.desc.amplifiers &&
         a.sprite_image == b.sprite_image && a.roles == b.roles && a.parent == b.parent && a.bounce == b.bounce;
}

float Bounce::period() const { return contact + 2.f * std::sqrt(2.f * height / gravity); }
float Bounce::speed() const { return std::sqrt(2.f * gravity * height); }
float Bounce::lift(double t) const {
  const double T = double(period());
  const double tau = std::max(t - std::floor(t / T) * T - double(contact), 0.0);  // time in the air
  return float(std::max(double(speed()) * tau - 0.5 * double(gravity) * tau * tau, 0.0));
}

float loop_seconds(const Scene& scene) {
  if (scene.playback.seconds > 0.f) return scene.playback.seconds;
  float longest = 0.f;
  for (const SceneObject& o : scene.objects) {
    const Motion& m = o.desc.motion;
    float period = m.period;
    if (period <= 0.f && m.kind == MotionKind::kTranslation && m.translation.size() > 1)
      period = m.translation.back().t - m.translation.front().t;
    if (period <= 0.f && m.kind == MotionKind::kRotation && m.rotation.size() > 1)
      period = m.rotation.back().t - m.rotation.front().t;
    if (o.bounce) period = o.bounce->period();
    longest = std::max(longest, period);
  }
  return longest > 0.f ? longest : 1.f;
}

Status build_world(const Scene& scene, World& world, std::vector<ObjectId>& ids) {
  std::vector<ObjectId> made(scene.objects.size(), ObjectId{});
  // A refusal takes back what this call built, so the world is as it was.
  const auto refuse = [&](const Status& s, const std::string& label) {
    for (const ObjectId id : made)
      if (world.valid(id)) (void)world.destroy_object(id);
    return Status(s.code(), label + ": " + s.message());
  };
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    const std::string label = o.name.empty() ? "object " + std::to_string(i + 1) : "object '" + o.name + "'";
    if (const Status s = world.create_object(o.desc, made[i]); !s) return refuse(s, label);
    for (const RolePaint& paint : o.roles)
      if (const Status s = world.paint_roles(made[i], paint.polygon, paint.role); !s) return refuse(s, label);
  }
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    if (o.parent.empty()) continue;
    for (std::size_t k = 0; k < scene.objects.size(); ++k)
      if (scene.objects[k].name == o.parent)
        if (const Status s = world.set_parent(made[i], made[k]); !s) return refuse(s, "object '" + o.name + "'");
  }
  ids = std::move(made);
  return {};
}

namespace {

Scene read_scene(const std::string& text, const std::string& file, const SceneLimits& limits) {
  const Json root = parse_json(text, file);
  ObjectFields r(file, root, "the scene");
  const Json& version = r.required("toonamp");
  if (version.kind != Json::Kind::number || version.number != std::floor(version.number))
    fail_at(file, version, "\"toonamp\" must be the scene format version, a whole number");
  if (version.number != kSceneVersion)
    fail_at(file, version,
            "unknown scene version " + number_text(version.number) + "; this build reads version " +
                std::to_string(kSceneVersion));

  Scene scene;
  std::size_t points_total = 0;
  if (const Json* c = r.optional("canvas")) {
    ObjectFields cr(file, *c, "the canvas");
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
    scene.strokes.reserve(items.size());
    for (const Json& item : items) scene.strokes.push_back(read_stroke(file, item, limits, points_total));
  }
  if (const Json* p = r.optional("playback")) {
    ObjectFields pr(file, *p, "the playback");
    if (const Json* f = pr.optional("fps")) scene.playback.fps = to_float(file, *f, read_number(file, *f, "fps", 1.0, 100.0));
    if (const Json* d = pr.optional("seconds"))
      scene.playback.seconds = to_float(file, *d, read_number(file, *d, "the loop length in seconds", 0.0, 600.0));
    pr.finish();
  }
  if (const Json* o = r.optional("objects")) {
    const auto& items = read_array(file, *o, "\"objects\"", 0, limits.max_objects);
    for (const Json& item : items) scene.objects.push_back(read_object(file, item, limits, points_total));
    check_links(file, *o, scene.objects);
  }
  r.finish();
  return scene;
}

}  // namespace

Status parse_scene(const std::string& text, const std::string& file, Scene& out, const SceneLimits& limits) {
  return guarded([&] { out = read_scene(text, file, limits); });
}

Status load_scene(const std::string& path, Scene& out, const SceneLimits& limits) {
  return guarded([&] { out = read_scene(read_whole_file(path, limits.max_file_bytes), path, limits); });
}

std::string to_scene_json(const Scene& scene) {
  Json root = Json::make_object();
  root.add("toonamp", Json::make_number(kSceneVersion));
  Json& canvas = root.add("canvas", Json::make_object());
  canvas.add("width", Json::make_number(scene.canvas.width));
  canvas.add("height", Json::make_number(scene.canvas.height));
  canvas.add("background", color_json(scene.canvas.background));
  Json& playback = root.add("playback", Json::make_object());
  playback.add("fps", Json::make_float(scene.playback.fps));
  playback.add("seconds", Json::make_float(scene.playback.seconds));
  Json& strokes = root.add("strokes", Json::make_array());
  for (const Stroke& s : scene.strokes) strokes.items.push_back(stroke_json(s));
  if (!scene.objects.empty()) {
    Json& objects = root.add("objects", Json::make_array());
    for (const SceneObject& o : scene.objects) objects.items.push_back(object_json(o));
  }
  return write_json(root);
}

Status save_scene(const std::string& path, const Scene& scene) { return write_file_atomic(path, to_scene_json(scene)); }

}  // namespace toonamp::io
