// Bad input through the C API returns an error code with a message naming what was wrong, never
// crashes, and never changes the object. Each test makes a bad call on one world and none on its
// twin (the same scene, stepped the same), then checks that every output and setting of the two
// is still bit-identical, at once and over the next frames.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "scenes.h"

namespace toonamp::c_test {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

// Settings and state a failed call must not touch, beyond the outputs hash_scene() covers.
void hash_settings(toonamp_world* w, toonamp_object_id id, Hash& h) {
  toonamp_amplifier_settings a{};
  ASSERT_EQ(toonamp_world_get_amplifiers(w, id, &a), TOONAMP_OK) << toonamp_last_error();
  const auto profile = [&](const toonamp_profile& p) {
    h.u(p.knot_count);
    h.bytes(p.knots, p.knot_count * sizeof(toonamp_profile_knot));
  };
  h.u(a.slow_in_out.enabled), profile(a.slow_in_out.profile), h.f(a.slow_in_out.min_speed);
  h.u(a.slow_in_out.slow_point_count);
  h.bytes(a.slow_in_out.slow_points, a.slow_in_out.slow_point_count * sizeof(toonamp_slow_point));
  h.f(a.slow_in_out.control_point);
  h.u(a.squash_stretch.enabled), h.f(a.squash_stretch.strength), profile(a.squash_stretch.profile);
  h.f(a.squash_stretch.driven_full_speed);
  h.u(a.follow_through.enabled), h.f(a.follow_through.strength), h.u(a.arcs.enabled), h.f(a.arcs.strength);
  h.u(a.secondary_motion.enabled);
  const toonamp_anticipation_settings& an = a.anticipation;
  h.u(an.enabled), h.f(an.strength), h.f(an.distance), h.f(an.angle), h.f(an.lead), h.u(an.pose_count);
  h.bytes(an.pose, an.pose_count * sizeof(toonamp_vec2));
  const toonamp_staging_settings& st = a.staging;
  h.u(st.enabled), h.f(st.threshold), h.u(std::uint64_t(st.density)), h.u(std::uint64_t(st.length));
  h.f(st.width), h.f(st.jitter), h.u(st.seed), h.u(a.time_warp.enabled), h.f(a.time_warp.lag);
  toonamp_solver_settings s{};
  ASSERT_EQ(toonamp_world_get_solver(w, id, &s), TOONAMP_OK);
  h.u(std::uint64_t(s.region_half_width)), h.f(s.damping), h.f(s.inversion_guard), h.f(s.max_speed);
  std::uint8_t roles[20000];
  std::size_t n = 0;
  ASSERT_EQ(toonamp_world_read_lattice_roles(w, id, roles, sizeof roles, &n), TOONAMP_OK);
  h.bytes(roles, n);
}

std::uint64_t state(const CScene& s) {
  Hash h;
  h.u(hash_scene(s));
  for (toonamp_object_id id : {s.ball, s.box, s.pendulum, s.child}) hash_settings(s.world, id, h);
  double t = 0.0;
  EXPECT_EQ(toonamp_world_time(s.world, &t), TOONAMP_OK);
  h.bytes(&t, sizeof t);
  toonamp_step_stats stats{};
  EXPECT_EQ(toonamp_world_get_stats(s.world, &stats), TOONAMP_OK);
  h.bytes(&stats, sizeof stats);
  return h.h;
}

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_NO_FATAL_FAILURE(build(d_, a_));
    ASSERT_NO_FATAL_FAILURE(build(d_, b_));
    for (int f = 0; f < kAnticipateFrame + 5; ++f) {  // mid-animation, an anticipation in flight
      ASSERT_NO_FATAL_FAILURE(frame(a_, f));
      ASSERT_NO_FATAL_FAILURE(frame(b_, f));
    }
    frame_ = kAnticipateFrame + 5;
  }
  void TearDown() override {
    toonamp_world_destroy(a_.world);
    toonamp_world_destroy(b_.world);
  }

  // `call` on world a_ must fail with `code`, its message holding every one of `words`.
  void expect_fails(toonamp_result code, const std::function<toonamp_result(CScene&)>& call,
                    std::initializer_list<std::string> words) {
    const toonamp_result r = call(a_);
    EXPECT_EQ(r, code) << toonamp_result_name(r) << ": " << toonamp_last_error();
    const std::string message = toonamp_last_error();
    for (const std::string& w : words) EXPECT_NE(message.find(w), std::string::npos) << "'" << w << "' in: " << message;
  }

  // The subject and its twin are still the same, now and over the next frames.
  void expect_unchanged() {
    ASSERT_EQ(state(a_), state(b_)) << "the failed call changed the world";
    for (int k = 0; k < 45; ++k, ++frame_) {
      ASSERT_NO_FATAL_FAILURE(frame(a_, frame_));
      ASSERT_NO_FATAL_FAILURE(frame(b_, frame_));
      ASSERT_EQ(hash_scene(a_), hash_scene(b_)) << "diverged " << k << " frames after the failed call";
    }
    ASSERT_EQ(state(a_), state(b_));
  }

  toonamp_amplifier_settings amplifiers(toonamp_object_id id) {
    toonamp_amplifier_settings s{};
    EXPECT_EQ(toonamp_world_get_amplifiers(a_.world, id, &s), TOONAMP_OK) << toonamp_last_error();
    return s;
  }

  SceneData d_;
  CScene a_, b_;
  int frame_ = 0;
};

// --- NULL handles and pointers ----------------------------------------------------------------

TEST_F(BadInput, ANullWorldIsRefusedByEveryCall) {
  const toonamp_object_id id = a_.ball;
  toonamp_vec2 v[4];
  std::size_t n = 0;
  std::uint8_t bytes[4];
  float f[4];
  int32_t i32 = 0;
  toonamp_amplifier_settings amps = toonamp_default_amplifier_settings();
  toonamp_solver_settings solver = toonamp_default_solver_settings();
  toonamp_motion motion = toonamp_default_motion();
  toonamp_object_desc desc = toonamp_default_object_desc();
  toonamp_color color;
  toonamp_object_id made;
  toonamp_lattice_grid grid;
  toonamp_world_settings ws;
  toonamp_step_stats stats;
  double t;
  const std::vector<std::pair<const char*, std::function<toonamp_result()>>> calls = {
      {"get_settings", [&] { return toonamp_world_get_settings(nullptr, &ws); }},
      {"step", [&] { return toonamp_world_step(nullptr, 0.01f); }},
      {"time", [&] { return toonamp_world_time(nullptr, &t); }},
      {"get_stats", [&] { return toonamp_world_get_stats(nullptr, &stats); }},
      {"create_object", [&] { return toonamp_world_create_object(nullptr, &desc, &made); }},
      {"destroy_object", [&] { return toonamp_world_destroy_object(nullptr, id); }},
      {"set_motion", [&] { return toonamp_world_set_motion(nullptr, id, &motion); }},
      {"set_amplifiers", [&] { return toonamp_world_set_amplifiers(nullptr, id, &amps); }},
      {"get_amplifiers", [&] { return toonamp_world_get_amplifiers(nullptr, id, &amps); }},
      {"set_solver", [&] { return toonamp_world_set_solver(nullptr, id, &solver); }},
      {"get_solver", [&] { return toonamp_world_get_solver(nullptr, id, &solver); }},
      {"paint_roles", [&] { return toonamp_world_paint_roles(nullptr, id, v, 3, TOONAMP_NODE_RIGID); }},
      {"set_roles", [&] { return toonamp_world_set_roles(nullptr, id, bytes, 4); }},
      {"set_transform", [&] { return toonamp_world_set_transform(nullptr, id, toonamp_rigid2{}); }},
      {"anticipate", [&] { return toonamp_world_anticipate(nullptr, id, {1.f, 0.f}, 0.2f, 0.f); }},
      {"set_parent", [&] { return toonamp_world_set_parent(nullptr, a_.child, a_.box); }},
      {"clear_parent", [&] { return toonamp_world_clear_parent(nullptr, a_.child); }},
      {"stroke_count", [&] { return toonamp_world_stroke_count(nullptr, id, &n); }},
      {"stroke_point_count", [&] { return toonamp_world_stroke_point_count(nullptr, id, 0, &n); }},
      {"read_stroke", [&] { return toonamp_world_read_stroke(nullptr, id, 0, v, 4, &n); }},
      {"read_stroke_widths", [&] { return toonamp_world_read_stroke_widths(nullptr, id, 0, f, 4, &n); }},
      {"get_stroke_color", [&] { return toonamp_world_get_stroke_color(nullptr, id, 0, &color); }},
      {"sprite_mesh_size", [&] { return toonamp_world_sprite_mesh_size(nullptr, id, &i32, &i32); }},
      {"sprite_vertex_count", [&] { return toonamp_world_sprite_vertex_count(nullptr, id, &n); }},
      {"read_sprite_vertices", [&] { return toonamp_world_read_sprite_vertices(nullptr, id, v, 4, &n); }},
      {"read_sprite_uvs", [&] { return toonamp_world_read_sprite_uvs(nullptr, id, v, 4, &n); }},
      {"trail_count", [&] { return toonamp_world_trail_count(nullptr, id, &n); }},
      {"trail_point_count", [&] { return toonamp_world_trail_point_count(nullptr, id, 0, &n); }},
      {"read_trail", [&] { return toonamp_world_read_trail(nullptr, id, 0, v, 4, &n, f); }},
      {"get_lattice", [&] { return toonamp_world_get_lattice(nullptr, id, &grid); }},
      {"lattice_node_count", [&] { return toonamp_world_lattice_node_count(nullptr, id, &n); }},
      {"lattice_cell_count", [&] { return toonamp_world_lattice_cell_count(nullptr, id, &n); }},
      {"read_lattice_positions", [&] { return toonamp_world_read_lattice_positions(nullptr, id, v, 4, &n); }},
      {"read_lattice_rest_positions", [&] { return toonamp_world_read_lattice_rest_positions(nullptr, id, v, 4, &n); }},
      {"read_lattice_roles", [&] { return toonamp_world_read_lattice_roles(nullptr, id, bytes, 4, &n); }},
      {"read_lattice_solid", [&] { return toonamp_world_read_lattice_solid(nullptr, id, bytes, 4, &n); }},
      {"line_of_action_count", [&] { return toonamp_world_line_of_action_count(nullptr, id, &n); }},
      {"read_line_of_action", [&] { return toonamp_world_read_line_of_action(nullptr, id, v, 4, &n); }},
  };
  for (const auto& [name, call] : calls) {
    n = 12345;
    EXPECT_EQ(call(), TOONAMP_ERROR_INVALID_ARGUMENT) << name;
    const std::string message = toonamp_last_error();
    EXPECT_NE(message.find(std::string("toonamp_world_") + name + ": world is NULL"), std::string::npos) << message;
    EXPECT_EQ(n, 12345u) << name << " wrote its count on failure";
  }
  EXPECT_FALSE(toonamp_world_is_valid(nullptr, id));
  EXPECT_EQ(toonamp_world_create(nullptr, nullptr), TOONAMP_ERROR_INVALID_ARGUMENT);
  EXPECT_STREQ(toonamp_last_error(), "toonamp_world_create: out is NULL");
  expect_unchanged();
}

TEST_F(BadInput, NullPointersAndNullArraysWithACountAreRefused) {
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [](CScene& s) { return toonamp_world_create_object(s.world, nullptr, nullptr); },
               {"desc is NULL"});
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [](CScene& s) { return toonamp_world_set_amplifiers(s.world, s.ball, nullptr); },
               {"settings is NULL"});
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [](CScene& s) { return toonamp_world_get_amplifiers(s.world, s.ball, nullptr); },
               {"out is NULL"});
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [](CScene& s) { return toonamp_world_set_motion(s.world, s.ball, nullptr); },
               {"motion is NULL"});
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [](CScene& s) { return toonamp_world_set_solver(s.world, s.ball, nullptr); },
               {"settings is NULL"});
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [](CScene& s) { return toonamp_world_stroke_count(s.world, s.ball, nullptr); },
               {"count is NULL"});
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT,
               [](CScene& s) { return toonamp_world_read_stroke(s.world, s.ball, 0, nullptr, 5, nullptr); },
               {"positions is NULL but its capacity is 5"});
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT,
               [](CScene& s) { return toonamp_world_paint_roles(s.world, s.ball, nullptr, 4, TOONAMP_NODE_RIGID); },
               {"polygon is NULL but its count is 4"});
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [](CScene& s) { return toonamp_world_set_roles(s.world, s.ball, nullptr, 9); },
               {"roles is NULL but its count is 9"});

  toonamp_object_desc desc = d_.ball;
  desc.strokes = nullptr;
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](CScene& s) { toonamp_object_id id; return toonamp_world_create_object(s.world, &desc, &id); },
               {"desc->strokes is NULL but its count is 2"});
  std::vector<toonamp_stroke> strokes = d_.ball_strokes;
  strokes[1].points = nullptr;
  desc.strokes = strokes.data();
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](CScene& s) { toonamp_object_id id; return toonamp_world_create_object(s.world, &desc, &id); },
               {"desc->strokes[1].points is NULL but its count is 9"});

  toonamp_amplifier_settings a = amplifiers(a_.box);
  a.squash_stretch.profile.knots = nullptr;
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](CScene& s) { return toonamp_world_set_amplifiers(s.world, s.box, &a); },
               {"settings.squash_stretch.profile.knots is NULL but its count is 4"});
  a = amplifiers(a_.box);
  a.slow_in_out.slow_points = nullptr;
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](CScene& s) { return toonamp_world_set_amplifiers(s.world, s.box, &a); },
               {"settings.slow_in_out.slow_points is NULL"});
  a = amplifiers(a_.ball);
  a.anticipation.pose = nullptr;
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](CScene& s) { return toonamp_world_set_amplifiers(s.world, s.ball, &a); },
               {"settings.anticipation.pose is NULL but its count is 4"});
  toonamp_motion m = d_.box.motion;
  m.translation = nullptr;
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](CScene& s) { return toonamp_world_set_motion(s.world, s.box, &m); },
               {"motion.translation is NULL but its count is 4"});
  expect_unchanged();
}

// --- NaN and infinity -------------------------------------------------------------------------

// Every float of the amplifier settings, with its range: NaN, ±infinity, and the values just past
// either end are refused (no silent clamp); the ends themselves are accepted.
struct FloatField {
  const char* name;
  double lo, hi;
  float* (*at)(toonamp_amplifier_settings&);
};
const FloatField kAmplifierFloats[] = {
    {"slow_in_out.min_speed", 0.01f, 1, [](toonamp_amplifier_settings& a) { return &a.slow_in_out.min_speed; }},
    {"slow_in_out.control_point", 0, 1, [](toonamp_amplifier_settings& a) { return &a.slow_in_out.control_point; }},
    {"squash_stretch.strength", -10, 10, [](toonamp_amplifier_settings& a) { return &a.squash_stretch.strength; }},
    {"squash_stretch.driven_full_speed", 1e-3f, 1e7, [](toonamp_amplifier_settings& a) { return &a.squash_stretch.driven_full_speed; }},
    {"follow_through.strength", 1e-3f, 1, [](toonamp_amplifier_settings& a) { return &a.follow_through.strength; }},
    {"arcs.strength", 0, 1, [](toonamp_amplifier_settings& a) { return &a.arcs.strength; }},
    {"anticipation.strength", 0, 1, [](toonamp_amplifier_settings& a) { return &a.anticipation.strength; }},
    {"anticipation.distance", 0, 2, [](toonamp_amplifier_settings& a) { return &a.anticipation.distance; }},
    {"anticipation.angle", -3, 3, [](toonamp_amplifier_settings& a) { return &a.anticipation.angle; }},
    {"anticipation.lead", 0, 0.9f, [](toonamp_amplifier_settings& a) { return &a.anticipation.lead; }},
    {"staging.threshold", 0, 1e7, [](toonamp_amplifier_settings& a) { return &a.staging.threshold; }},
    {"staging.width", 0, 1e4, [](toonamp_amplifier_settings& a) { return &a.staging.width; }},
    {"staging.jitter", 0, 1, [](toonamp_amplifier_settings& a) { return &a.staging.jitter; }},
    {"time_warp.lag", 0, 1, [](toonamp_amplifier_settings& a) { return &a.time_warp.lag; }},
    {"slow_in_out.slow_points[0].width", 1e-3f, 1, nullptr},
};

TEST_F(BadInput, EveryAmplifierFloatRefusesNaNInfinityAndValuesPastItsRange) {
  std::vector<toonamp_slow_point> points = d_.slow_points;
  for (const FloatField& field : kAmplifierFloats) {
    for (int which = 0; which < 5; ++which) {
      toonamp_amplifier_settings a = amplifiers(a_.box);
      points = d_.slow_points;
      a.slow_in_out.slow_points = points.data();
      float* v = field.at ? field.at(a) : &points[0].width;
      const float values[] = {kNaN, kInf, -kInf, std::nextafter(float(field.hi), kInf), std::nextafter(float(field.lo), -kInf)};
      *v = values[which];
      SCOPED_TRACE(std::string(field.name) + " = " + std::to_string(*v));
      const bool finite = std::isfinite(*v);
      expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](CScene& s) { return toonamp_world_set_amplifiers(s.world, s.box, &a); },
                   {std::string("toonamp_world_set_amplifiers: settings.") + field.name + " = ",
                    finite ? "is out of range [" : "is not finite"});
    }
  }
  expect_unchanged();
  // The ends themselves are in range (set on both worlds, so they stay twins).
  for (const FloatField& field : kAmplifierFloats) {
    if (!field.at) continue;
    for (double end : {field.lo, field.hi}) {
      for (CScene* s : {&a_, &b_}) {
        toonamp_amplifier_settings a{};
        ASSERT_EQ(toonamp_world_get_amplifiers(s->world, s->box, &a), TOONAMP_OK);
        *field.at(a) = float(end);
        EXPECT_EQ(toonamp_world_set_amplifiers(s->world, s->box, &a), TOONAMP_OK) << field.name << " = " << end << ": " << toonamp_last_error();
      }
    }
  }
  expect_unchanged();
}

TEST_F(BadInput, IntegerAndEnumSettingsOutOfRangeAreRefused) {
  toonamp_amplifier_settings a = amplifiers(a_.ball);
  a.staging.density = TOONAMP_MAX_TRAILS + 1;
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](CScene& s) { return toonamp_world_set_amplifiers(s.world, s.ball, &a); },
               {"settings.staging.density = 65 is out of range [1, 64]"});
  a = amplifiers(a_.ball);
  a.staging.length = 1;
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](CScene& s) { return toonamp_world_set_amplifiers(s.world, s.ball, &a); },
               {"settings.staging.length = 1 is out of range [2, 240]"});
  // A bool holding a byte other than 0 or 1 (as an FFI may write it).
  a = amplifiers(a_.ball);
  const unsigned char two = 2;
  std::memcpy(&a.arcs.enabled, &two, 1);
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](CScene& s) { return toonamp_world_set_amplifiers(s.world, s.ball, &a); },
               {"settings.arcs.enabled = 2 is out of range [0, 1]"});

  toonamp_solver_settings s = toonamp_default_solver_settings();
  s.region_half_width = 4;
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](CScene& c) { return toonamp_world_set_solver(c.world, c.ball, &s); },
               {"settings.region_half_width = 4 is out of range [1, 3]"});
  s = toonamp_default_solver_settings();
  s.inversion_guard = 0.96f;
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](CScene& c) { return toonamp_world_set_solver(c.world, c.ball, &s); },
               {"settings.inversion_guard = 0.9", "out of range [0, 0.9"});
  s = toonamp_default_solver_settings();
  s.damping = kNaN;
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](CScene& c) { return toonamp_world_set_solver(c.world, c.ball, &s); },
               {"settings.damping = nan is not finite"});

  toonamp_motion m = d_.box.motion;
  m.kind = toonamp_motion_kind(7);
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](CScene& c) { return toonamp_world_set_motion(c.world, c.box, &m); },
               {"motion.kind = 7 is out of range [0, 3]"});
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT,
               [&](CScene& c) { return toonamp_world_paint_roles(c.world, c.ball, d_.rigid_patch.data(), 4, toonamp_node_role(5)); },
               {"role = 5 is out of range [0, 2]"});
  expect_unchanged();
}

TEST_F(BadInput, NonFiniteTransformsAnticipationsStepsAndMotionsAreRefused) {
  for (float bad : {kNaN, kInf, -kInf}) {
    expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT,
                 [&](CScene& s) { return toonamp_world_set_transform(s.world, s.ball, {bad, {1.f, 2.f}}); },
                 {"toonamp_world_set_transform: transform.angle = "});
    expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT,
                 [&](CScene& s) { return toonamp_world_set_transform(s.world, s.ball, {0.f, {1.f, bad}}); },
                 {"transform.translation = (1.000000, ", "is not finite"});
    expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT,
                 [&](CScene& s) { return toonamp_world_anticipate(s.world, s.ball, {bad, 0.f}, 0.2f, 0.f); },
                 {"direction = ("});
    expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT,
                 [&](CScene& s) { return toonamp_world_anticipate(s.world, s.ball, {1.f, 0.f}, bad, 0.f); },
                 {"duration = "});
    expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT,
                 [&](CScene& s) { return toonamp_world_anticipate(s.world, s.ball, {1.f, 0.f}, 0.2f, bad); }, {"turn = "});
    expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](CScene& s) { return toonamp_world_step(s.world, bad); }, {"dt = "});
  }
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](CScene& s) { return toonamp_world_step(s.world, -0.01f); },
               {"dt = -0.00999999978 is out of range"});
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT,
               [&](CScene& s) { return toonamp_world_set_transform(s.world, s.ball, {0.f, {2e6f, 0.f}}); },
               {"transform.translation = (2000000, 0) is out of range"});
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT,
               [&](CScene& s) { return toonamp_world_anticipate(s.world, s.ball, {1.f, 0.f}, 11.f, 0.f); },
               {"duration = 11 is out of range [0.00833333", ", 10]"});
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT,
               [&](CScene& s) { return toonamp_world_anticipate(s.world, s.ball, {1.f, 0.f}, 0.3f, 2.f); },
               {"turn = 2 is out of range [-1, 1]"});

  std::vector<toonamp_translation_sample> path = d_.path;
  toonamp_motion m = d_.box.motion;
  m.translation = path.data();
  path[2].position.y = kNaN;
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](CScene& s) { return toonamp_world_set_motion(s.world, s.box, &m); },
               {"motion.translation[2].position = (300.000000, nan) is not finite"});
  path = d_.path;
  path[1].t = -1.f;
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](CScene& s) { return toonamp_world_set_motion(s.world, s.box, &m); },
               {"motion.translation[1].t = -1 is out of range [0, 3600]"});
  m = d_.pendulum.motion;
  m.pivot.x = kInf;
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](CScene& s) { return toonamp_world_set_motion(s.world, s.pendulum, &m); },
               {"motion.pivot = (inf, 0.000000) is not finite"});
  m = d_.pendulum.motion;
  m.period = kNaN;
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](CScene& s) { return toonamp_world_set_motion(s.world, s.pendulum, &m); },
               {"motion.period = nan is not finite"});
  std::vector<toonamp_vec2> polygon = d_.rigid_patch;
  polygon[3].x = kNaN;
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT,
               [&](CScene& s) { return toonamp_world_paint_roles(s.world, s.ball, polygon.data(), 4, TOONAMP_NODE_STATIONARY); },
               {"polygon[3] = (nan, 12.000000) is not finite"});
  toonamp_amplifier_settings a = amplifiers(a_.box);
  std::vector<toonamp_profile_knot> knots = d_.squash_knots;
  knots[2].value = kNaN;
  a.squash_stretch.profile = {knots.data(), knots.size()};
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](CScene& s) { return toonamp_world_set_amplifiers(s.world, s.box, &a); },
               {"settings.squash_stretch.profile.knots[2].value = nan is not finite"});
  knots = d_.squash_knots;
  knots[1].value = 1.5f;
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](CScene& s) { return toonamp_world_set_amplifiers(s.world, s.box, &a); },
               {"settings.squash_stretch.profile.knots[1].value = 1.5 is out of range [-1, 1]"});
  a = amplifiers(a_.ball);
  std::vector<toonamp_vec2> pose = d_.pose;
  pose[1].y = -kInf;
  a.anticipation.pose = pose.data();
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](CScene& s) { return toonamp_world_set_amplifiers(s.world, s.ball, &a); },
               {"settings.anticipation.pose[1] = (-15.000000, -inf) is not finite"});
  expect_unchanged();
}

// A bad object description makes no object: the next good one gets the id it would have had.
TEST_F(BadInput, ABadDescriptionMakesNoObject) {
  std::vector<toonamp_stroke_point> ring = d_.ring;
  std::vector<toonamp_stroke> strokes = d_.ball_strokes;
  strokes[0].points = ring.data();
  toonamp_object_desc desc = d_.ball;
  desc.strokes = strokes.data();
  const auto create = [&](CScene& s) {
    toonamp_object_id id{77, 77};
    const toonamp_result r = toonamp_world_create_object(s.world, &desc, &id);
    EXPECT_EQ(id.index, 77u) << "the id was written on failure";
    return r;
  };
  ring[5].position.x = kNaN;
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, create, {"desc->strokes[0].points[5].position = (nan, "});
  ring = d_.ring;
  ring[6].width = -1.f;
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, create, {"desc->strokes[0].points[6].width = -1 is out of range [0, 10000]"});
  ring = d_.ring;
  ring[7].position.y = 3e6f;
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, create, {"desc->strokes[0].points[7].position = (", "is out of range"});
  ring = d_.ring;
  strokes[1].color.a = 1.5f;
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, create, {"desc->strokes[1].color.a = 1.5 is out of range [0, 1]"});
  strokes[1].color.a = 1.f;
  desc.lattice.resolution = 200;
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, create, {"desc->lattice.resolution = 200 is out of range [2, 128]"});
  desc.lattice = d_.ball.lattice;
  desc.lattice.margin = kInf;
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, create, {"desc->lattice.margin = inf is not finite"});
  desc.lattice = d_.ball.lattice;
  desc.has_sprite = true;
  desc.sprite = {{10.f, 10.f}, {5.f, 20.f}, 4, 4};
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, create, {"desc->sprite: max (5, 20) must lie right of and below min (10, 10)"});
  desc.sprite = {{0.f, 0.f}, {5.f, 20.f}, 65, 4};
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, create, {"desc->sprite.columns = 65 is out of range [1, 64]"});
  desc.sprite = {{0.f, kNaN}, {5.f, 20.f}, 4, 4};
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, create, {"desc->sprite.min = (0.000000, nan) is not finite"});
  desc.has_sprite = false;
  desc.amplifiers.follow_through.strength = 0.f;
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, create, {"desc->amplifiers.follow_through.strength = 0 is out of range [0.001"});
  desc.amplifiers = d_.ball.amplifiers;
  desc.solver.max_speed = -1.f;
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, create, {"desc->solver.max_speed = -1 is out of range [0, 100000]"});
  desc.solver = d_.ball.solver;
  desc.motion.kind = TOONAMP_MOTION_TRANSLATION;
  desc.motion.translation_count = 3;
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, create, {"desc->motion.translation is NULL but its count is 3"});
  ASSERT_NO_FATAL_FAILURE(expect_unchanged());
  // The next good object has the same id in both worlds.
  toonamp_object_id ia{}, ib{};
  ASSERT_EQ(toonamp_world_create_object(a_.world, &d_.child, &ia), TOONAMP_OK);
  ASSERT_EQ(toonamp_world_create_object(b_.world, &d_.child, &ib), TOONAMP_OK);
  EXPECT_EQ(ia.index, ib.index);
  EXPECT_EQ(ia.generation, ib.generation);
}

TEST_F(BadInput, WorldSettingsOutOfRangeMakeNoWorld) {
  toonamp_world* w = reinterpret_cast<toonamp_world*>(&frame_);  // a value the call must not overwrite
  toonamp_world_settings s = toonamp_default_world_settings();
  s.fixed_dt = 0.5f;
  EXPECT_EQ(toonamp_world_create(&s, &w), TOONAMP_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(toonamp_last_error()).find("settings.fixed_dt = 0.5 is out of range [0.001"), std::string::npos)
      << toonamp_last_error();
  s = toonamp_default_world_settings();
  s.fixed_dt = kNaN;
  EXPECT_EQ(toonamp_world_create(&s, &w), TOONAMP_ERROR_INVALID_ARGUMENT);
  s = toonamp_default_world_settings();
  s.max_substeps = 1001;
  EXPECT_EQ(toonamp_world_create(&s, &w), TOONAMP_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(w, reinterpret_cast<toonamp_world*>(&frame_));
  s.max_substeps = 1000;
  s.fixed_dt = 1.f / 15.f;  // the ends are fine
  ASSERT_EQ(toonamp_world_create(&s, &w), TOONAMP_OK) << toonamp_last_error();
  toonamp_world_destroy(w);
}

// --- wrong array sizes ------------------------------------------------------------------------

TEST_F(BadInput, ATooSmallArrayFailsSaysTheSizeAndIsNotWritten) {
  std::size_t points = 0;
  ASSERT_EQ(toonamp_world_stroke_point_count(a_.world, a_.ball, 0, &points), TOONAMP_OK);
  ASSERT_EQ(points, d_.ring.size());
  std::vector<toonamp_vec2> out(points, toonamp_vec2{-7.f, -7.f});
  std::size_t count = 0;
  EXPECT_EQ(toonamp_world_read_stroke(a_.world, a_.ball, 0, out.data(), points - 1, &count), TOONAMP_ERROR_BUFFER_TOO_SMALL);
  EXPECT_EQ(count, points) << "the size needed";
  EXPECT_NE(std::string(toonamp_last_error()).find("positions holds 32 elements but the output has 33"), std::string::npos)
      << toonamp_last_error();
  for (const toonamp_vec2& p : out) EXPECT_EQ(p.x, -7.f) << "nothing written";
  // A size query: no array.
  count = 0;
  EXPECT_EQ(toonamp_world_read_stroke(a_.world, a_.ball, 0, nullptr, 0, &count), TOONAMP_ERROR_BUFFER_TOO_SMALL);
  EXPECT_EQ(count, points);
  EXPECT_EQ(toonamp_world_read_stroke(a_.world, a_.ball, 0, out.data(), points, &count), TOONAMP_OK);
  EXPECT_NE(out[0].x, -7.f);

  std::size_t nodes = 0, cells = 0, vertices = 0, loa = 0;
  ASSERT_EQ(toonamp_world_lattice_node_count(a_.world, a_.box, &nodes), TOONAMP_OK);
  ASSERT_EQ(toonamp_world_lattice_cell_count(a_.world, a_.box, &cells), TOONAMP_OK);
  ASSERT_EQ(toonamp_world_sprite_vertex_count(a_.world, a_.box, &vertices), TOONAMP_OK);
  ASSERT_EQ(toonamp_world_line_of_action_count(a_.world, a_.box, &loa), TOONAMP_OK);
  EXPECT_EQ(vertices, 6u * 4u);
  std::vector<toonamp_vec2> big(nodes);
  std::vector<std::uint8_t> bytes(nodes);
  EXPECT_EQ(toonamp_world_read_lattice_positions(a_.world, a_.box, big.data(), nodes - 1, &count), TOONAMP_ERROR_BUFFER_TOO_SMALL);
  EXPECT_EQ(count, nodes);
  EXPECT_EQ(toonamp_world_read_lattice_rest_positions(a_.world, a_.box, big.data(), 0, &count), TOONAMP_ERROR_BUFFER_TOO_SMALL);
  EXPECT_EQ(toonamp_world_read_lattice_roles(a_.world, a_.box, bytes.data(), nodes - 1, &count), TOONAMP_ERROR_BUFFER_TOO_SMALL);
  EXPECT_EQ(toonamp_world_read_lattice_solid(a_.world, a_.box, bytes.data(), cells - 1, &count), TOONAMP_ERROR_BUFFER_TOO_SMALL);
  EXPECT_EQ(count, cells);
  EXPECT_EQ(toonamp_world_read_sprite_vertices(a_.world, a_.box, big.data(), vertices - 1, &count), TOONAMP_ERROR_BUFFER_TOO_SMALL);
  EXPECT_EQ(toonamp_world_read_sprite_uvs(a_.world, a_.box, big.data(), 3, &count), TOONAMP_ERROR_BUFFER_TOO_SMALL);
  EXPECT_EQ(toonamp_world_read_line_of_action(a_.world, a_.box, big.data(), loa - 1, &count), TOONAMP_ERROR_BUFFER_TOO_SMALL);
  EXPECT_EQ(count, loa);
  float widths[4];
  EXPECT_EQ(toonamp_world_read_stroke_widths(a_.world, a_.ball, 0, widths, 4, &count), TOONAMP_ERROR_BUFFER_TOO_SMALL);
  std::size_t trails = 0, trail_points = 0;
  ASSERT_EQ(toonamp_world_trail_count(a_.world, a_.ball, &trails), TOONAMP_OK);
  ASSERT_GT(trails, 0u) << "the scene shows trails at this frame";
  ASSERT_EQ(toonamp_world_trail_point_count(a_.world, a_.ball, 0, &trail_points), TOONAMP_OK);
  float width = -3.f;
  EXPECT_EQ(toonamp_world_read_trail(a_.world, a_.ball, 0, big.data(), trail_points - 1, &count, &width),
            TOONAMP_ERROR_BUFFER_TOO_SMALL);
  EXPECT_EQ(count, trail_points);
  EXPECT_EQ(width, -3.f) << "the width is not written on failure";

  // Inputs of the wrong size.
  std::vector<std::uint8_t> roles(nodes + 1, TOONAMP_NODE_PASSIVE);
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](CScene& s) { return toonamp_world_set_roles(s.world, s.box, roles.data(), nodes + 1); },
               {"count = " + std::to_string(nodes + 1) + " but the lattice has " + std::to_string(nodes) + " nodes"});
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](CScene& s) { return toonamp_world_set_roles(s.world, s.box, roles.data(), nodes - 1); },
               {"but the lattice has"});
  roles[3] = 3;
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](CScene& s) { return toonamp_world_set_roles(s.world, s.box, roles.data(), nodes); },
               {"roles[3] = 3 is out of range [0, 2]"});
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT,
               [&](CScene& s) { return toonamp_world_paint_roles(s.world, s.ball, d_.rigid_patch.data(), 2, TOONAMP_NODE_RIGID); },
               {"point_count = 2 is out of range [3, "});
  // Indices past the end.
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](CScene& s) { return toonamp_world_read_stroke(s.world, s.ball, 2, big.data(), nodes, &count); },
               {"stroke = 2 but the object has 2 strokes"});
  expect_fails(TOONAMP_ERROR_INVALID_ARGUMENT, [&](CScene& s) { return toonamp_world_trail_point_count(s.world, s.ball, trails, &count); },
               {"trail = " + std::to_string(trails) + " but the object shows " + std::to_string(trails) + " trails now"});
  expect_unchanged();
}

// --- stale ids and links ----------------------------------------------------------------------

TEST_F(BadInput, StaleIdsAreNotFound) {
  // An object made and destroyed in both worlds: its id is stale; so are ids never handed out.
  toonamp_object_id gone{}, gone_b{};
  ASSERT_EQ(toonamp_world_create_object(a_.world, &d_.child, &gone), TOONAMP_OK);
  ASSERT_EQ(toonamp_world_create_object(b_.world, &d_.child, &gone_b), TOONAMP_OK);
  ASSERT_EQ(toonamp_world_destroy_object(a_.world, gone), TOONAMP_OK);
  ASSERT_EQ(toonamp_world_destroy_object(b_.world, gone_b), TOONAMP_OK);
  const toonamp_object_id wrong_generation{a_.ball.index, a_.ball.generation + 1};
  for (toonamp_object_id id : {gone, toonamp_object_id{0, 0}, wrong_generation, toonamp_object_id{999, 1}}) {
    SCOPED_TRACE("id {" + std::to_string(id.index) + ", " + std::to_string(id.generation) + "}");
    EXPECT_FALSE(toonamp_world_is_valid(a_.world, id));
    toonamp_amplifier_settings amps = toonamp_default_amplifier_settings();
    toonamp_vec2 v[64];
    std::size_t n = 0;
    const std::string names = "id {index " + std::to_string(id.index) + ", generation " + std::to_string(id.generation) +
                              "} names no live object";
    expect_fails(TOONAMP_ERROR_NOT_FOUND, [&](CScene& s) { return toonamp_world_set_amplifiers(s.world, id, &amps); }, {names});
    expect_fails(TOONAMP_ERROR_NOT_FOUND, [&](CScene& s) { return toonamp_world_get_amplifiers(s.world, id, &amps); }, {names});
    expect_fails(TOONAMP_ERROR_NOT_FOUND, [&](CScene& s) { return toonamp_world_set_transform(s.world, id, {}); }, {names});
    expect_fails(TOONAMP_ERROR_NOT_FOUND, [&](CScene& s) { return toonamp_world_anticipate(s.world, id, {1.f, 0.f}, 0.2f, 0.f); }, {names});
    expect_fails(TOONAMP_ERROR_NOT_FOUND, [&](CScene& s) { return toonamp_world_read_stroke(s.world, id, 0, v, 64, &n); }, {names});
    expect_fails(TOONAMP_ERROR_NOT_FOUND, [&](CScene& s) { return toonamp_world_trail_count(s.world, id, &n); }, {names});
    expect_fails(TOONAMP_ERROR_NOT_FOUND, [&](CScene& s) { return toonamp_world_read_lattice_positions(s.world, id, v, 64, &n); }, {names});
    expect_fails(TOONAMP_ERROR_NOT_FOUND, [&](CScene& s) { return toonamp_world_destroy_object(s.world, id); }, {names});
    expect_fails(TOONAMP_ERROR_NOT_FOUND, [&](CScene& s) { return toonamp_world_set_parent(s.world, id, s.box); },
                 {"child {index " + std::to_string(id.index)});
    expect_fails(TOONAMP_ERROR_NOT_FOUND, [&](CScene& s) { return toonamp_world_set_parent(s.world, s.child, id); },
                 {"parent {index " + std::to_string(id.index)});
  }
  expect_unchanged();
}

TEST_F(BadInput, ParentCyclesAreRefused) {
  expect_fails(TOONAMP_ERROR_CYCLE, [](CScene& s) { return toonamp_world_set_parent(s.world, s.box, s.child); },
               {"toonamp_world_set_parent: ", "cycle"});
  expect_fails(TOONAMP_ERROR_CYCLE, [](CScene& s) { return toonamp_world_set_parent(s.world, s.ball, s.ball); },
               {"cannot be its own parent"});
  expect_unchanged();
}

}  // namespace
}  // namespace toonamp::c_test
