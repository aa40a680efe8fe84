// Stress: ≥ 10,000 randomised scenes, settings and dt sequences — dt spikes to 0.5 s, zero-length
// paths, single-point strokes, degenerate boxes, extreme and non-finite strengths, random
// painting, parent links and mid-run switches. Asserted after every step: every output finite,
// no inverted lattice cell.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "scene_helpers.h"

namespace toonamp {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr int kScenes = 10000;  // the sanitizer build runs the same count (each scene is tiny)
#else
constexpr int kScenes = 10000;
#endif

struct Gen {
  std::mt19937 rng;
  float uni(float a, float b) { return std::uniform_real_distribution<float>(a, b)(rng); }
  int pick(int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); }
  bool coin(float p = 0.5f) { return uni(0.f, 1.f) < p; }
  // Mostly sane, sometimes extreme, rarely not finite.
  float wild(float lo, float hi) {
    const int k = pick(0, 19);
    if (k == 0) return NAN;
    if (k == 1) return uni(-1e6f, 1e6f);
    if (k == 2) return 0.f;
    if (k == 3) return -uni(0.f, 10.f);
    return uni(lo, hi);
  }
  glm::vec2 point(float r) { return {uni(-r, r), uni(-r, r)}; }
};

ObjectDesc random_desc(Gen& g) {
  ObjectDesc d;
  const glm::vec2 c = g.point(300.f);
  const int kind = g.pick(0, 4);
  const int strokes = g.pick(0, 3);
  for (int s = 0; s < strokes; ++s) {
    Stroke st;
    const int n = g.pick(1, 6);
    for (int i = 0; i < n; ++i) {
      glm::vec2 p = c;
      if (kind == 1) p += glm::vec2(g.uni(-50.f, 50.f), 0.f);  // a flat line
      else if (kind != 0) p += g.point(80.f);                  // kind 0: all on one point
      st.points.push_back({p, g.coin(0.2f) ? 0.f : g.uni(0.f, 20.f)});
    }
    d.strokes.push_back(st);
  }
  if (g.coin(0.2f)) d.sprite = SpriteDesc{c, c + (g.coin(0.3f) ? glm::vec2(0.f) : g.point(60.f)), g.pick(-2, 9), g.pick(0, 9)};
  d.lattice.resolution = g.pick(-1, 7);
  if (g.coin(0.2f)) d.lattice.cell_size = g.wild(2.f, 40.f);
  if (g.coin(0.2f)) d.lattice.margin = g.wild(0.f, 2.f);

  switch (g.pick(0, 4)) {
    case 0: break;
    case 1:
    case 2: {
      d.motion.kind = MotionKind::kTranslation;
      const int n = g.pick(1, 8);
      const bool still = g.coin(0.2f);  // zero-length path
      for (int i = 0; i < n; ++i)
        d.motion.translation.push_back({g.coin(0.1f) ? 0.f : g.uni(0.f, 2.f), still ? glm::vec2(5.f) : g.point(300.f)});
      break;
    }
    case 3: {
      d.motion.kind = MotionKind::kRotation;
      d.motion.pivot = c + g.point(150.f);
      const int n = g.pick(1, 6);
      for (int i = 0; i < n; ++i) d.motion.rotation.push_back({g.uni(0.f, 2.f), g.uni(-20.f, 20.f)});
      break;
    }
    default: d.motion.kind = MotionKind::kDriven;
  }
  if (g.coin(0.2f)) d.motion.period = g.uni(0.05f, 3.f);
  return d;
}

AmplifierSettings random_amps(Gen& g) {
  AmplifierSettings a;
  a.slow_in_out.enabled = g.coin();
  a.slow_in_out.min_speed = g.wild(0.f, 1.f);
  if (g.coin(0.3f)) a.slow_in_out.slow_points.push_back({g.wild(0.f, 1.f), g.wild(0.f, 1.f), g.wild(0.f, 0.3f)});
  if (g.coin(0.2f)) a.slow_in_out.profile = Profile{{{0.f, g.wild(0.f, 1.f)}, {g.uni(0.f, 1.f), g.wild(-1.f, 1.f)}}};
  a.squash_stretch.enabled = g.coin();
  a.squash_stretch.strength = g.wild(0.f, 1.f);
  if (g.coin(0.3f)) a.squash_stretch.profile = Profile::flat(g.uni(-1.f, 1.f));
  a.follow_through.enabled = g.coin();
  a.follow_through.strength = g.wild(0.f, 1.f);
  a.arcs.enabled = g.coin();
  a.arcs.strength = g.wild(0.f, 1.f);
  a.secondary_motion.enabled = g.coin();
  a.anticipation.enabled = g.coin();
  a.anticipation.strength = g.wild(0.f, 1.f);
  a.anticipation.distance = g.wild(0.f, 0.5f);
  a.anticipation.angle = g.wild(0.f, 1.f);
  a.anticipation.lead = g.wild(0.f, 0.5f);
  if (g.coin(0.3f))
    for (int i = g.pick(0, 5); i > 0; --i) a.anticipation.pose.push_back(g.point(200.f));
  a.staging.enabled = g.coin();
  a.staging.threshold = g.wild(0.f, 300.f);
  a.staging.density = g.pick(-3, 80);
  a.staging.length = g.pick(-3, 300);
  a.staging.jitter = g.wild(0.f, 1.f);
  a.time_warp.enabled = g.coin(0.8f);
  a.time_warp.lag = g.wild(0.f, 0.5f);
  return a;
}

SolverSettings random_solver(Gen& g) {
  return {g.pick(-2, 6), g.wild(0.f, 0.3f), g.wild(0.f, 0.9f), g.wild(1.f, 100.f)};
}

float random_dt(Gen& g) {
  switch (g.pick(0, 9)) {
    case 0: return 0.5f;  // a spike
    case 1: return 0.f;
    case 2: return 1.f / 30.f;
    case 3: return 1.f / 144.f;
    case 4: return g.uni(0.f, 0.2f);
    default: return 1.f / 60.f;
  }
}

void check(const World& w, ObjectId id, int scene, int step) {
  const LatticeView v = w.lattice(id);
  ASSERT_TRUE(test::all_finite(v)) << "scene " << scene << " step " << step;
  ASSERT_GT(test::min_ratio(v), 0.f) << "scene " << scene << " step " << step;
  for (std::size_t k = 0; k < w.stroke_count(id); ++k)
    for (glm::vec2 p : w.deformed_stroke(id, k)) ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y)) << scene;
  for (glm::vec2 p : w.sprite_vertices(id)) ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y)) << scene;
  for (const Trail& t : w.trails(id)) {
    ASSERT_TRUE(std::isfinite(t.width)) << scene;
    for (glm::vec2 p : t.points) ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y)) << scene;
  }
  for (glm::vec2 p : w.line_of_action(id)) ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y)) << scene;
}

TEST(Stress, TenThousandRandomScenesStayFiniteAndUninverted) {
  Gen g{std::mt19937(20261213)};
  int created = 0, stepped = 0;
  for (int scene = 0; scene < kScenes; ++scene) {
    World w;
    std::vector<ObjectId> ids;
    const int objects = g.pick(1, 3);
    for (int k = 0; k < objects; ++k) {
      ObjectDesc d = random_desc(g);
      d.amplifiers = random_amps(g);
      d.solver = random_solver(g);
      ObjectId id;
      if (!w.create_object(d, id).ok()) continue;  // rejected input is fine; it must not crash
      ++created;
      ids.push_back(id);
      if (g.coin(0.5f)) {
        const LatticeGrid grid = w.lattice(id).grid;
        const glm::vec2 c = grid.centre() + g.point(grid.cell_size * float(grid.nx) * 0.5f);
        const float r = g.uni(0.f, grid.cell_size * float(grid.nx));
        const std::vector<glm::vec2> poly{c + glm::vec2(-r, -r), c + glm::vec2(r, -r), c + glm::vec2(r, r), c + glm::vec2(-r, r)};
        (void)w.paint_roles(id, poly, NodeRole(g.pick(0, 2)));
      }
    }
    for (std::size_t k = 1; k < ids.size(); ++k)
      if (g.coin()) (void)w.set_parent(ids[k], ids[std::size_t(g.pick(0, int(ids.size()) - 1))]);
    const int steps = g.pick(3, 14);
    for (int s = 0; s < steps; ++s) {
      for (ObjectId id : ids) {
        if (w.motion(id)->kind == MotionKind::kDriven) {
          (void)w.set_transform(id, Rigid2{g.uni(-4.f, 4.f), g.point(g.coin(0.1f) ? 1e4f : 100.f)});
          if (g.coin(0.2f)) (void)w.anticipate(id, g.point(1.f), g.wild(0.f, 1.f), float(g.pick(-1, 1)));
        }
        if (g.coin(0.1f)) (void)w.set_amplifiers(id, random_amps(g));
        if (g.coin(0.05f)) (void)w.set_solver(id, random_solver(g));
      }
      w.step(random_dt(g));
      ++stepped;
      for (ObjectId id : ids) {
        check(w, id, scene, s);
        if (HasFatalFailure()) return;
      }
    }
  }
  EXPECT_GT(created, kScenes);  // most descs are accepted
  EXPECT_GT(stepped, 5 * kScenes);
}

}  // namespace
}  // namespace toonamp
