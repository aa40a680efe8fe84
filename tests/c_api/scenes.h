#pragma once
// The scene the C API tests share, built either through toonamp_c.h or through the C++ API with
// the same values, the per-frame inputs that drive it, and hashes over every output so two runs
// (C and C++, or a world that saw a bad call and its untouched twin) can be compared bit for bit.

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "toonamp/toonamp.h"
#include "toonamp/toonamp_c.h"

namespace toonamp::c_test {

// FNV-1a over raw bytes.
struct Hash {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  }
  void f(float v) { bytes(&v, sizeof v); }
  void u(std::uint64_t v) { bytes(&v, sizeof v); }
};

// The scene's parts, as C descriptions (the arrays they point to live here).
struct SceneData {
  std::vector<toonamp_stroke_point> ring, cross, tuft;
  std::vector<toonamp_stroke> ball_strokes, child_strokes;
  std::vector<toonamp_translation_sample> path;
  std::vector<toonamp_rotation_sample> swing;
  std::vector<toonamp_profile_knot> squash_knots;
  std::vector<toonamp_slow_point> slow_points;
  std::vector<toonamp_vec2> pose, rigid_patch;
  toonamp_object_desc ball{}, box{}, pendulum{}, child{};

  SceneData() {
    for (int i = 0; i <= 32; ++i) {
      const float a = 6.2831853f * float(i) / 32.f;
      ring.push_back({{40.f * std::cos(a), 40.f * std::sin(a)}, 3.f + float(i % 3)});
    }
    for (int i = 0; i <= 8; ++i) cross.push_back({{-40.f + 10.f * float(i), 0.f}, 2.5f});
    for (int i = 0; i <= 4; ++i) tuft.push_back({{540.f + 4.f * float(i), 80.f - 3.f * float(i)}, 2.f});
    ball_strokes = {{ring.data(), ring.size(), {0.9f, 0.2f, 0.1f, 1.f}}, {cross.data(), cross.size(), {0.f, 0.f, 0.f, 1.f}}};
    child_strokes = {{tuft.data(), tuft.size(), {0.1f, 0.6f, 0.2f, 0.8f}}};
    path = {{0.f, {0.f, 0.f}}, {0.7f, {220.f, -60.f}}, {1.3f, {300.f, 40.f}}, {2.f, {0.f, 0.f}}};
    swing = {{0.f, 0.f}, {0.5f, 0.8f}, {1.f, -0.6f}, {1.5f, 0.f}};
    squash_knots = {{0.f, -0.4f}, {0.3f, 0.2f}, {0.6f, 0.9f}, {1.f, 0.f}};
    slow_points = {{0.35f, 0.6f, 0.07f}};
    pose = {{-45.f, 8.f}, {-15.f, 14.f}, {15.f, 14.f}, {45.f, 8.f}};
    rigid_patch = {{-12.f, -12.f}, {12.f, -12.f}, {12.f, 12.f}, {-12.f, 12.f}};

    ball = toonamp_default_object_desc();
    ball.strokes = ball_strokes.data();
    ball.stroke_count = ball_strokes.size();
    ball.motion.kind = TOONAMP_MOTION_DRIVEN;
    ball.lattice.resolution = 10;
    toonamp_amplifier_settings& a = ball.amplifiers;
    a.squash_stretch.enabled = a.follow_through.enabled = a.staging.enabled = a.anticipation.enabled = true;
    a.arcs.enabled = true;
    a.arcs.strength = 0.6f;
    a.staging.threshold = 60.f;
    a.staging.seed = 7;
    a.anticipation.pose = pose.data();
    a.anticipation.pose_count = pose.size();

    box = toonamp_default_object_desc();
    box.has_sprite = true;
    box.sprite = {{500.f, 100.f}, {580.f, 160.f}, 5, 3};
    box.motion.kind = TOONAMP_MOTION_TRANSLATION;
    box.motion.translation = path.data();
    box.motion.translation_count = path.size();
    box.solver.region_half_width = 2;
    box.solver.damping = 0.2f;
    toonamp_amplifier_settings& b = box.amplifiers;
    b.slow_in_out.enabled = b.squash_stretch.enabled = b.arcs.enabled = b.follow_through.enabled = true;
    b.slow_in_out.slow_points = slow_points.data();
    b.slow_in_out.slow_point_count = slow_points.size();
    b.squash_stretch.profile = {squash_knots.data(), squash_knots.size()};
    b.squash_stretch.strength = 0.45f;
    b.staging.enabled = true;

    pendulum = toonamp_default_object_desc();
    pendulum.strokes = ball_strokes.data() + 1;
    pendulum.stroke_count = 1;
    pendulum.lattice.cell_size = 9.f;
    pendulum.motion.kind = TOONAMP_MOTION_ROTATION;
    pendulum.motion.rotation = swing.data();
    pendulum.motion.rotation_count = swing.size();
    pendulum.motion.pivot = {-40.f, 0.f};
    pendulum.motion.period = 1.5f;
    pendulum.amplifiers.anticipation.enabled = pendulum.amplifiers.follow_through.enabled = true;
    pendulum.amplifiers.squash_stretch.enabled = true;

    child = toonamp_default_object_desc();
    child.strokes = child_strokes.data();
    child.stroke_count = child_strokes.size();
    child.amplifiers.secondary_motion.enabled = child.amplifiers.follow_through.enabled = true;
  }
};

// The driven ball's transform at frame f, the dt of frame f (uneven, with a spike), and the frame
// the ball is told to anticipate.
inline toonamp_rigid2 ball_transform(int f) {
  const float t = float(f) / 60.f;
  return {0.3f * std::sin(2.f * t), {220.f * t, 300.f - 500.f * t + 400.f * t * t}};
}
inline float frame_dt(int f) { return f % 37 == 36 ? 0.4f : (f % 3 ? 1.f / 60.f : 1.f / 144.f); }
inline constexpr int kAnticipateFrame = 30;

// --- through C ----------------------------------------------------------------------------------

struct CScene {
  toonamp_world* world = nullptr;
  toonamp_object_id ball{}, box{}, pendulum{}, child{};
};

// Builds the scene in a new world made with `settings` (NULL: the defaults). ASSERTs inside: call
// through ASSERT_NO_FATAL_FAILURE.
inline void build(const SceneData& d, CScene& s, const toonamp_world_settings* settings = nullptr) {
  ASSERT_EQ(toonamp_world_create(settings, &s.world), TOONAMP_OK) << toonamp_last_error();
  ASSERT_EQ(toonamp_world_create_object(s.world, &d.ball, &s.ball), TOONAMP_OK) << toonamp_last_error();
  ASSERT_EQ(toonamp_world_create_object(s.world, &d.box, &s.box), TOONAMP_OK) << toonamp_last_error();
  ASSERT_EQ(toonamp_world_create_object(s.world, &d.pendulum, &s.pendulum), TOONAMP_OK) << toonamp_last_error();
  ASSERT_EQ(toonamp_world_create_object(s.world, &d.child, &s.child), TOONAMP_OK) << toonamp_last_error();
  ASSERT_EQ(toonamp_world_set_parent(s.world, s.child, s.box), TOONAMP_OK) << toonamp_last_error();
  ASSERT_EQ(toonamp_world_paint_roles(s.world, s.ball, d.rigid_patch.data(), d.rigid_patch.size(), TOONAMP_NODE_RIGID),
            TOONAMP_OK)
      << toonamp_last_error();
}

// One frame's inputs and step.
inline void frame(CScene& s, int f) {
  ASSERT_EQ(toonamp_world_set_transform(s.world, s.ball, ball_transform(f)), TOONAMP_OK) << toonamp_last_error();
  if (f == kAnticipateFrame) {
    ASSERT_EQ(toonamp_world_anticipate(s.world, s.ball, {0.6f, -0.8f}, 0.3f, 0.f), TOONAMP_OK) << toonamp_last_error();
  }
  ASSERT_EQ(toonamp_world_step(s.world, frame_dt(f)), TOONAMP_OK) << toonamp_last_error();
}

// Every output of one object, read through C, into the hash.
inline void hash_object(const toonamp_world* w, toonamp_object_id id, Hash& h) {
  std::vector<toonamp_vec2> p(20000);
  std::size_t n = 0, strokes = 0, trails = 0;
  ASSERT_EQ(toonamp_world_read_lattice_positions(w, id, p.data(), p.size(), &n), TOONAMP_OK) << toonamp_last_error();
  h.bytes(p.data(), n * sizeof(toonamp_vec2));
  ASSERT_EQ(toonamp_world_stroke_count(w, id, &strokes), TOONAMP_OK);
  for (std::size_t k = 0; k < strokes; ++k) {
    ASSERT_EQ(toonamp_world_read_stroke(w, id, k, p.data(), p.size(), &n), TOONAMP_OK) << toonamp_last_error();
    h.bytes(p.data(), n * sizeof(toonamp_vec2));
  }
  ASSERT_EQ(toonamp_world_read_sprite_vertices(w, id, p.data(), p.size(), &n), TOONAMP_OK);
  h.bytes(p.data(), n * sizeof(toonamp_vec2));
  ASSERT_EQ(toonamp_world_read_line_of_action(w, id, p.data(), p.size(), &n), TOONAMP_OK);
  h.bytes(p.data(), n * sizeof(toonamp_vec2));
  ASSERT_EQ(toonamp_world_trail_count(w, id, &trails), TOONAMP_OK);
  h.u(trails);
  for (std::size_t k = 0; k < trails; ++k) {
    float width = 0.f;
    ASSERT_EQ(toonamp_world_read_trail(w, id, k, p.data(), p.size(), &n, &width), TOONAMP_OK);
    h.bytes(p.data(), n * sizeof(toonamp_vec2));
    h.f(width);
  }
}

inline std::uint64_t hash_scene(const CScene& s) {
  Hash h;
  for (toonamp_object_id id : {s.ball, s.box, s.pendulum, s.child}) hash_object(s.world, id, h);
  return h.h;
}

// --- through C++ --------------------------------------------------------------------------------

struct CppScene {
  World world;
  ObjectId ball, box, pendulum, child;
};

inline std::vector<Stroke> strokes_of(const std::vector<toonamp_stroke_point>& points, toonamp_color c) {
  Stroke s;
  for (const toonamp_stroke_point& p : points) s.points.push_back({{p.position.x, p.position.y}, p.width});
  s.color = {c.r, c.g, c.b, c.a};
  return {s};
}

// The same scene written with the C++ API (values copied by hand, not through the C API's
// conversions, so a conversion that lost a bit shows).
inline void build(const SceneData& d, CppScene& s) {
  ObjectDesc ball;
  ball.strokes = strokes_of(d.ring, {0.9f, 0.2f, 0.1f, 1.f});
  ball.strokes.push_back(strokes_of(d.cross, {0.f, 0.f, 0.f, 1.f})[0]);
  ball.motion.kind = MotionKind::kDriven;
  ball.lattice.resolution = 10;
  AmplifierSettings& a = ball.amplifiers;
  a.squash_stretch.enabled = a.follow_through.enabled = a.staging.enabled = a.anticipation.enabled = true;
  a.arcs.enabled = true;
  a.arcs.strength = 0.6f;
  a.staging.threshold = 60.f;
  a.staging.seed = 7;
  for (toonamp_vec2 p : d.pose) a.anticipation.pose.push_back({p.x, p.y});
  ASSERT_TRUE(s.world.create_object(ball, s.ball).ok());

  ObjectDesc box;
  box.sprite = SpriteDesc{{500.f, 100.f}, {580.f, 160.f}, 5, 3};
  box.motion.kind = MotionKind::kTranslation;
  for (const toonamp_translation_sample& p : d.path) box.motion.translation.push_back({p.t, {p.position.x, p.position.y}});
  box.solver.region_half_width = 2;
  box.solver.damping = 0.2f;
  AmplifierSettings& b = box.amplifiers;
  b.slow_in_out.enabled = b.squash_stretch.enabled = b.arcs.enabled = b.follow_through.enabled = true;
  for (const toonamp_slow_point& p : d.slow_points) b.slow_in_out.slow_points.push_back({p.u, p.depth, p.width});
  b.squash_stretch.profile.knots.clear();
  for (const toonamp_profile_knot& k : d.squash_knots) b.squash_stretch.profile.knots.push_back({k.u, k.value});
  b.squash_stretch.strength = 0.45f;
  b.staging.enabled = true;
  ASSERT_TRUE(s.world.create_object(box, s.box).ok());

  ObjectDesc pendulum;
  pendulum.strokes = strokes_of(d.cross, {0.f, 0.f, 0.f, 1.f});
  pendulum.lattice.cell_size = 9.f;
  pendulum.motion.kind = MotionKind::kRotation;
  for (const toonamp_rotation_sample& r : d.swing) pendulum.motion.rotation.push_back({r.t, r.angle});
  pendulum.motion.pivot = {-40.f, 0.f};
  pendulum.motion.period = 1.5f;
  pendulum.amplifiers.anticipation.enabled = pendulum.amplifiers.follow_through.enabled = true;
  pendulum.amplifiers.squash_stretch.enabled = true;
  ASSERT_TRUE(s.world.create_object(pendulum, s.pendulum).ok());

  ObjectDesc child;
  child.strokes = strokes_of(d.tuft, {0.1f, 0.6f, 0.2f, 0.8f});
  child.amplifiers.secondary_motion.enabled = child.amplifiers.follow_through.enabled = true;
  ASSERT_TRUE(s.world.create_object(child, s.child).ok());
  ASSERT_TRUE(s.world.set_parent(s.child, s.box).ok());
  std::vector<glm::vec2> patch;
  for (toonamp_vec2 p : d.rigid_patch) patch.push_back({p.x, p.y});
  ASSERT_TRUE(s.world.paint_roles(s.ball, patch, NodeRole::kRigid).ok());
}

inline void frame(CppScene& s, int f) {
  const toonamp_rigid2 t = ball_transform(f);
  ASSERT_TRUE(s.world.set_transform(s.ball, Rigid2{t.angle, {t.translation.x, t.translation.y}}).ok());
  if (f == kAnticipateFrame) {
    ASSERT_TRUE(s.world.anticipate(s.ball, {0.6f, -0.8f}, 0.3f, 0.f).ok());
  }
  s.world.step(frame_dt(f));
}

inline void hash_object(const World& w, ObjectId id, Hash& h) {
  const LatticeView v = w.lattice(id);
  for (std::size_t i = 0; i < v.x.size(); ++i) h.f(v.x[i]), h.f(v.y[i]);
  for (std::size_t k = 0; k < w.stroke_count(id); ++k)
    for (glm::vec2 p : w.deformed_stroke(id, k)) h.f(p.x), h.f(p.y);
  for (glm::vec2 p : w.sprite_vertices(id)) h.f(p.x), h.f(p.y);
  for (glm::vec2 p : w.line_of_action(id)) h.f(p.x), h.f(p.y);
  h.u(w.trails(id).size());
  for (const Trail& t : w.trails(id)) {
    for (glm::vec2 p : t.points) h.f(p.x), h.f(p.y);
    h.f(t.width);
  }
}

inline std::uint64_t hash_scene(const CppScene& s) {
  Hash h;
  for (ObjectId id : {s.ball, s.box, s.pendulum, s.child}) hash_object(s.world, id, h);
  return h.h;
}

}  // namespace toonamp::c_test
