// What the C API accepts: every field of every struct it is given, checked before anything
// changes. The ranges are the ones the C++ side clamps to (so a value the step would silently
// clamp is refused here instead, naming the field and the value) and, where it does not clamp,
// the ones a scene file accepts. They are documented field by field in toonamp_c.h.
#include <cstdio>
#include <cstring>

#include "c_api.h"

namespace toonamp::capi {
namespace {

// A bool read through an FFI may hold any byte; C++ may only read 0 or 1.
// `field` follows `at` as written ("->has_sprite", ".arcs.enabled").
bool check_bool(Check& c, const bool& b, const char* at, const char* field) {
  unsigned char raw;
  static_assert(sizeof(bool) == 1);
  std::memcpy(&raw, &b, 1);
  return c.integer(raw, 0, 1, "%s%s", at, field);
}

void check_profile(Check& c, const char* at, const char* field, const toonamp_profile& p) {
  if (!c.array(p.knots, p.knot_count, "%s.%s.knots", at, field)) return;
  for (std::size_t k = 0; k < p.knot_count && c.ok(); ++k) {
    c.number(p.knots[k].u, 0.0, 1.0, "%s.%s.knots[%zu].u", at, field, k);
    c.number(p.knots[k].value, -1.0, 1.0, "%s.%s.knots[%zu].value", at, field, k);
  }
}

}  // namespace

void check_world_settings(Check& c, const char* at, const toonamp_world_settings& s) {
  c.number(s.fixed_dt, double(1.f / 1000.f), double(1.f / 15.f), "%s.fixed_dt", at);
  c.integer(s.max_substeps, 1, 1000, "%s.max_substeps", at);
  c.number(s.teleport_distance, 0.0, 1e6, "%s.teleport_distance", at);
  c.that(!s.allocate == !s.deallocate, TOONAMP_ERROR_INVALID_ARGUMENT,
         "%s.allocate is %s but %s.deallocate is %s: set both or neither", at, s.allocate ? "set" : "NULL", at,
         s.deallocate ? "set" : "NULL");
}

void check_lattice(Check& c, const char* at, const toonamp_lattice_settings& s) {
  c.integer(s.resolution, 2, TOONAMP_MAX_LATTICE_SIDE - 1, "%s.resolution", at);
  c.number(s.cell_size, 0.0, 1e5, "%s.cell_size", at);
  c.number(s.margin, 0.0, 8.0, "%s.margin", at);
}

void check_solver(Check& c, const char* at, const toonamp_solver_settings& s) {
  c.integer(s.region_half_width, 1, TOONAMP_MAX_REGION_HALF_WIDTH, "%s.region_half_width", at);
  c.number(s.damping, 0.0, 1.0, "%s.damping", at);
  c.number(s.inversion_guard, 0.0, double(0.95f), "%s.inversion_guard", at);
  c.number(s.max_speed, 0.0, 1e5, "%s.max_speed", at);
}

void check_motion(Check& c, const char* at, const toonamp_motion& m) {
  c.integer(m.kind, TOONAMP_MOTION_NONE, TOONAMP_MOTION_DRIVEN, "%s.kind", at);
  c.number(m.period, 0.0, TOONAMP_MAX_TIME, "%s.period", at);
  if (m.kind == TOONAMP_MOTION_TRANSLATION && c.array(m.translation, m.translation_count, "%s.translation", at))
    for (std::size_t i = 0; i < m.translation_count && c.ok(); ++i) {
      c.number(m.translation[i].t, 0.0, TOONAMP_MAX_TIME, "%s.translation[%zu].t", at, i);
      c.position(m.translation[i].position, "%s.translation[%zu].position", at, i);
    }
  if (m.kind == TOONAMP_MOTION_ROTATION) {
    c.position(m.pivot, "%s.pivot", at);
    if (c.array(m.rotation, m.rotation_count, "%s.rotation", at))
      for (std::size_t i = 0; i < m.rotation_count && c.ok(); ++i) {
        c.number(m.rotation[i].t, 0.0, TOONAMP_MAX_TIME, "%s.rotation[%zu].t", at, i);
        c.number(m.rotation[i].angle, -TOONAMP_MAX_ANGLE, TOONAMP_MAX_ANGLE, "%s.rotation[%zu].angle", at, i);
      }
  }
}

void check_amplifiers(Check& c, const char* at, const toonamp_amplifier_settings& a) {
  const toonamp_slow_in_out_settings& sio = a.slow_in_out;
  check_bool(c, sio.enabled, at, ".slow_in_out.enabled");
  check_profile(c, at, "slow_in_out.profile", sio.profile);
  c.number(sio.min_speed, double(0.01f), 1.0, "%s.slow_in_out.min_speed", at);
  if (c.array(sio.slow_points, sio.slow_point_count, "%s.slow_in_out.slow_points", at))
    for (std::size_t k = 0; k < sio.slow_point_count && c.ok(); ++k) {
      c.number(sio.slow_points[k].u, 0.0, 1.0, "%s.slow_in_out.slow_points[%zu].u", at, k);
      c.number(sio.slow_points[k].depth, 0.0, 1.0, "%s.slow_in_out.slow_points[%zu].depth", at, k);
      c.number(sio.slow_points[k].width, double(1e-3f), 1.0, "%s.slow_in_out.slow_points[%zu].width", at, k);
    }
  c.number(sio.control_point, 0.0, 1.0, "%s.slow_in_out.control_point", at);

  const toonamp_squash_stretch_settings& ss = a.squash_stretch;
  check_bool(c, ss.enabled, at, ".squash_stretch.enabled");
  c.number(ss.strength, -10.0, 10.0, "%s.squash_stretch.strength", at);
  check_profile(c, at, "squash_stretch.profile", ss.profile);
  c.number(ss.driven_full_speed, double(1e-3f), 1e7, "%s.squash_stretch.driven_full_speed", at);

  check_bool(c, a.follow_through.enabled, at, ".follow_through.enabled");
  c.number(a.follow_through.strength, double(1e-3f), 1.0, "%s.follow_through.strength", at);
  check_bool(c, a.arcs.enabled, at, ".arcs.enabled");
  c.number(a.arcs.strength, 0.0, 1.0, "%s.arcs.strength", at);
  check_bool(c, a.secondary_motion.enabled, at, ".secondary_motion.enabled");

  const toonamp_anticipation_settings& an = a.anticipation;
  check_bool(c, an.enabled, at, ".anticipation.enabled");
  c.number(an.strength, 0.0, 1.0, "%s.anticipation.strength", at);
  c.number(an.distance, 0.0, 2.0, "%s.anticipation.distance", at);
  c.number(an.angle, -3.0, 3.0, "%s.anticipation.angle", at);
  c.number(an.lead, 0.0, double(0.9f), "%s.anticipation.lead", at);
  if (c.array(an.pose, an.pose_count, "%s.anticipation.pose", at))
    for (std::size_t k = 0; k < an.pose_count && c.ok(); ++k) c.position(an.pose[k], "%s.anticipation.pose[%zu]", at, k);

  const toonamp_staging_settings& st = a.staging;
  check_bool(c, st.enabled, at, ".staging.enabled");
  c.number(st.threshold, 0.0, 1e7, "%s.staging.threshold", at);
  c.integer(st.density, 1, TOONAMP_MAX_TRAILS, "%s.staging.density", at);
  c.integer(st.length, 2, TOONAMP_MAX_TRAIL_LENGTH, "%s.staging.length", at);
  c.number(st.width, 0.0, 1e4, "%s.staging.width", at);
  c.number(st.jitter, 0.0, 1.0, "%s.staging.jitter", at);

  check_bool(c, a.time_warp.enabled, at, ".time_warp.enabled");
  c.number(a.time_warp.lag, 0.0, 1.0, "%s.time_warp.lag", at);

  const toonamp_impact_settings& im = a.impact;
  check_bool(c, im.enabled, at, ".impact.enabled");
  c.number(im.strength, 0.0, 10.0, "%s.impact.strength", at);
  c.number(im.full_speed, 1e-3, 1e7, "%s.impact.full_speed", at);
  c.number(im.max_squash, 0.0, 0.9, "%s.impact.max_squash", at);
  c.number(im.recovery, double(1.f / 120.f), 10.0, "%s.impact.recovery", at);
  c.number(im.wobble, 0.0, 8.0, "%s.impact.wobble", at);
}

void check_object_desc(Check& c, const char* at, const toonamp_object_desc& d) {
  if (c.array(d.strokes, d.stroke_count, "%s->strokes", at))
    for (std::size_t s = 0; s < d.stroke_count && c.ok(); ++s) {
      const toonamp_stroke& stroke = d.strokes[s];
      if (!c.array(stroke.points, stroke.point_count, "%s->strokes[%zu].points", at, s)) break;
      for (std::size_t i = 0; i < stroke.point_count && c.ok(); ++i) {
        c.position(stroke.points[i].position, "%s->strokes[%zu].points[%zu].position", at, s, i);
        c.number(stroke.points[i].width, 0.0, TOONAMP_MAX_STROKE_WIDTH, "%s->strokes[%zu].points[%zu].width", at, s, i);
      }
      c.number(stroke.color.r, 0.0, 1.0, "%s->strokes[%zu].color.r", at, s);
      c.number(stroke.color.g, 0.0, 1.0, "%s->strokes[%zu].color.g", at, s);
      c.number(stroke.color.b, 0.0, 1.0, "%s->strokes[%zu].color.b", at, s);
      c.number(stroke.color.a, 0.0, 1.0, "%s->strokes[%zu].color.a", at, s);
    }
  check_bool(c, d.has_sprite, at, "->has_sprite");
  if (c.ok() && d.has_sprite) {
    const toonamp_sprite_desc& sp = d.sprite;
    c.position(sp.min, "%s->sprite.min", at);
    c.position(sp.max, "%s->sprite.max", at);
    c.that(sp.max.x > sp.min.x && sp.max.y > sp.min.y, TOONAMP_ERROR_INVALID_ARGUMENT,
           "%s->sprite: max (%.9g, %.9g) must lie right of and below min (%.9g, %.9g)", at, double(sp.max.x),
           double(sp.max.y), double(sp.min.x), double(sp.min.y));
    c.integer(sp.columns, 1, TOONAMP_MAX_SPRITE_CELLS, "%s->sprite.columns", at);
    c.integer(sp.rows, 1, TOONAMP_MAX_SPRITE_CELLS, "%s->sprite.rows", at);
  }
  char sub[64];
  std::snprintf(sub, sizeof sub, "%s->lattice", at);
  check_lattice(c, sub, d.lattice);
  std::snprintf(sub, sizeof sub, "%s->solver", at);
  check_solver(c, sub, d.solver);
  std::snprintf(sub, sizeof sub, "%s->motion", at);
  check_motion(c, sub, d.motion);
  std::snprintf(sub, sizeof sub, "%s->amplifiers", at);
  check_amplifiers(c, sub, d.amplifiers);
}

void check_transform(Check& c, const char* at, const toonamp_rigid2& t) {
  c.number(t.angle, -TOONAMP_MAX_ANGLE, TOONAMP_MAX_ANGLE, "%s.angle", at);
  c.position(t.translation, "%s.translation", at);
}

}  // namespace toonamp::capi
