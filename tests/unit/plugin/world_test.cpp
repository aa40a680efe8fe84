// The world: handles, errors, frame-rate independence, determinism, spikes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "scene_helpers.h"

namespace toonamp {
namespace {

// A scene with most amplifiers on: a square on a curved path plus a child on it.
void busy_scene(World& w, ObjectId& a, ObjectId& b) {
  ObjectDesc d;
  d.strokes = test::square({0.f, 0.f}, 80.f);
  std::vector<glm::vec2> path;
  for (int i = 0; i <= 40; ++i) {
    const float t = float(i) / 40.f;
    path.push_back({400.f * t, 80.f * std::sin(2.f * test::kPi * t)});
  }
  d.motion = test::translation(path, 2.f);
  AmplifierSettings& amp = d.amplifiers;
  amp.slow_in_out.enabled = true;
  amp.squash_stretch.enabled = true;
  amp.follow_through.enabled = true;
  amp.arcs.enabled = true;
  amp.anticipation.enabled = true;
  amp.staging.enabled = true;
  ASSERT_TRUE(w.create_object(d, a).ok());
  ObjectDesc c;
  c.strokes = test::square({40.f, 0.f}, 30.f);
  c.amplifiers.secondary_motion.enabled = true;
  c.amplifiers.follow_through.enabled = true;
  ASSERT_TRUE(w.create_object(c, b).ok());
  ASSERT_TRUE(w.set_parent(b, a).ok());
}

std::vector<float> snapshot(const World& w, ObjectId a, ObjectId b) {
  std::vector<float> s;
  for (ObjectId id : {a, b}) {
    const LatticeView v = w.lattice(id);
    s.insert(s.end(), v.x.begin(), v.x.end());
    s.insert(s.end(), v.y.begin(), v.y.end());
  }
  return s;
}

TEST(World, HandlesAreGenerational) {
  World w;
  ObjectId a, b;
  ASSERT_TRUE(w.create_object({}, a).ok());
  EXPECT_TRUE(w.valid(a));
  EXPECT_FALSE(w.valid(ObjectId{}));
  ASSERT_TRUE(w.destroy_object(a).ok());
  EXPECT_FALSE(w.valid(a));
  ASSERT_TRUE(w.create_object({}, b).ok());
  EXPECT_EQ(a.index, b.index);
  EXPECT_NE(a.generation, b.generation);
  EXPECT_FALSE(w.valid(a));
  EXPECT_EQ(w.destroy_object(a).code(), StatusCode::kNotFound);
  EXPECT_EQ(w.set_amplifiers(a, {}).code(), StatusCode::kNotFound);
  EXPECT_TRUE(w.lattice(a).x.empty());
  EXPECT_TRUE(w.deformed_stroke(a, 0).empty());
}

TEST(World, BadInputGetsAClearError) {
  World w;
  ObjectId id;
  ObjectDesc d;
  d.strokes = test::square({0.f, 0.f}, 10.f);
  d.strokes[1].points[3].position.x = NAN;
  const Status s = w.create_object(d, id);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("strokes[1].points[3]"), std::string::npos) << s.message();
  ObjectDesc m;
  m.motion.kind = MotionKind::kTranslation;
  m.motion.translation = {{0.f, {0.f, 0.f}}, {INFINITY, {1.f, 0.f}}};
  EXPECT_NE(w.create_object(m, id).message().find("translation[1]"), std::string::npos);
  ASSERT_TRUE(w.create_object({}, id).ok());
  EXPECT_EQ(w.paint_roles(id, std::vector<glm::vec2>{{0.f, 0.f}}, NodeRole::kRigid).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(w.set_transform(id, Rigid2{NAN, {0.f, 0.f}}).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(w.set_roles(id, std::vector<NodeRole>(3)).code(), StatusCode::kInvalidArgument);
  std::vector<glm::vec2> buf(5);
  EXPECT_EQ(w.read_deformed_stroke(id, 0, buf).code(), StatusCode::kInvalidArgument);
}

TEST(World, RestPoseBeforeTheFirstStepAndDeformedStrokesFollowTheLattice) {
  World w;
  ObjectDesc d;
  d.strokes = test::square({10.f, 20.f}, 50.f);
  d.motion = test::translation({{0.f, 0.f}, {100.f, 50.f}}, 1.f);
  ObjectId id;
  ASSERT_TRUE(w.create_object(d, id).ok());
  ASSERT_EQ(w.stroke_count(id), d.strokes.size());
  for (std::size_t k = 0; k < d.strokes.size(); ++k) {
    const auto s = w.deformed_stroke(id, k);
    ASSERT_EQ(s.size(), d.strokes[k].points.size());
    for (std::size_t i = 0; i < s.size(); ++i) {
      EXPECT_NEAR(s[i].x, d.strokes[k].points[i].position.x, 1e-3f);
      EXPECT_NEAR(s[i].y, d.strokes[k].points[i].position.y, 1e-3f);
    }
  }
  for (int k = 0; k < 30; ++k) w.step(1.f / 60.f);  // halfway along a straight path, no amplifier
  std::vector<glm::vec2> buf(d.strokes[0].points.size());
  ASSERT_TRUE(w.read_deformed_stroke(id, 0, buf).ok());
  for (std::size_t i = 0; i < buf.size(); ++i)
    EXPECT_NEAR(glm::length(buf[i] - (d.strokes[0].points[i].position + glm::vec2(50.f, 25.f))), 0.f, 1e-2f);
}

TEST(World, FrameRateIndependent) {
  // 30, 60, 144 Hz and an irregular dt sequence agree within 1 % of the object's size.
  const float size = 80.f;
  std::vector<std::vector<float>> runs[4];
  const std::vector<double> checks{0.5, 1.0, 1.5, 2.0, 2.5, 3.0};
  for (int r = 0; r < 4; ++r) {
    World w;
    ObjectId a, b;
    busy_scene(w, a, b);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> jitter(0.001f, 0.05f);
    for (double t : checks) {
      while (w.time() < t - 1e-9) {
        float dt = r == 0 ? 1.f / 30.f : r == 1 ? 1.f / 60.f : r == 2 ? 1.f / 144.f : jitter(rng);
        dt = float(std::min(double(dt), t - w.time()));
        w.step(dt);
      }
      runs[r].push_back(snapshot(w, a, b));
    }
  }
  for (int r = 1; r < 4; ++r)
    for (std::size_t c = 0; c < checks.size(); ++c) {
      float worst = 0.f;
      for (std::size_t i = 0; i < runs[0][c].size(); ++i)
        worst = std::max(worst, std::fabs(runs[r][c][i] - runs[0][c][i]));
      EXPECT_LT(worst, 0.01f * size) << "run " << r << " at t=" << checks[c];
    }
}

TEST(World, DeterministicBitForBit) {
  std::vector<float> out[2];
  for (int r = 0; r < 2; ++r) {
    World w;
    ObjectId a, b;
    busy_scene(w, a, b);
    std::mt19937 rng(99);
    std::uniform_real_distribution<float> dt(0.f, 0.04f);
    for (int k = 0; k < 400; ++k) {
      w.step(dt(rng));
      const auto s = snapshot(w, a, b);
      out[r].insert(out[r].end(), s.begin(), s.end());
      for (const Trail& t : w.trails(a))
        for (glm::vec2 p : t.points) out[r].push_back(p.x), out[r].push_back(p.y + t.width);
    }
  }
  ASSERT_EQ(out[0].size(), out[1].size());
  EXPECT_EQ(std::memcmp(out[0].data(), out[1].data(), out[0].size() * sizeof(float)), 0);
}

TEST(World, ADtSpikeCostsBoundedSubstepsAndStaysSane) {
  World w;
  ObjectId a, b;
  busy_scene(w, a, b);
  w.step(1.f / 60.f);
  const auto before = w.stats().internal_steps;
  w.step(0.5f);
  EXPECT_LE(w.stats().internal_steps - before, std::uint64_t(w.settings().max_substeps));
  EXPECT_GT(w.stats().dropped_steps, 0u);
  for (int k = 0; k < 30; ++k) w.step(k % 3 == 0 ? 0.5f : 0.f);
  for (ObjectId id : {a, b}) {
    EXPECT_TRUE(test::all_finite(w.lattice(id)));
    EXPECT_GT(test::min_ratio(w.lattice(id)), 0.f);
  }
  w.step(NAN);
  w.step(-1.f);
  EXPECT_TRUE(test::all_finite(w.lattice(a)));
}

TEST(World, ParentsStepBeforeChildren) {
  World w;
  ObjectId a, b, c;
  ASSERT_TRUE(w.create_object({}, a).ok());
  ASSERT_TRUE(w.create_object({}, b).ok());
  ASSERT_TRUE(w.create_object({}, c).ok());
  ASSERT_TRUE(w.set_parent(a, b).ok());
  ASSERT_TRUE(w.set_parent(b, c).ok());
  const auto order = w.objects();
  ASSERT_EQ(order.size(), 3u);
  EXPECT_EQ(order[0], c);
  EXPECT_EQ(order[1], b);
  EXPECT_EQ(order[2], a);
  ASSERT_TRUE(w.destroy_object(b).ok());
  EXPECT_EQ(w.objects().size(), 2u);
}

TEST(World, SpriteMeshIsEmbedded) {
  World w;
  ObjectDesc d;
  d.sprite = SpriteDesc{{0.f, 0.f}, {64.f, 32.f}, 4, 2};
  d.motion = test::translation({{0.f, 0.f}, {30.f, 0.f}}, 1.f);
  ObjectId id;
  ASSERT_TRUE(w.create_object(d, id).ok());
  ASSERT_EQ(w.sprite_vertices(id).size(), 15u);
  ASSERT_EQ(w.sprite_uvs(id).size(), 15u);
  EXPECT_NEAR(w.sprite_vertices(id)[14].x, 64.f, 1e-3f);
  EXPECT_EQ(w.sprite_uvs(id)[14], glm::vec2(1.f, 1.f));
  for (int k = 0; k < 90; ++k) w.step(1.f / 60.f);  // one loop and a half
  EXPECT_NEAR(w.sprite_vertices(id)[0].x, 15.f, 1e-2f);
}

TEST(World, DebugDrawVisitsEveryObject) {
  struct Counter : DebugDraw {
    int lattices = 0, paths = 0, lines = 0, points = 0;
    void lattice(ObjectId, const LatticeView& v) override { lattices += v.x.empty() ? 0 : 1; }
    void path(ObjectId, std::span<const glm::vec2> p) override { paths += p.empty() ? 0 : 1; }
    void line_of_action(ObjectId, std::span<const glm::vec2> l) override { lines += l.empty() ? 0 : 1; }
    void control_point(ObjectId, const ControlPoint&) override { ++points; }
  } draw;
  World w;
  ObjectId a, b;
  busy_scene(w, a, b);
  w.step(0.1f);
  w.debug_draw(draw);
  EXPECT_EQ(draw.lattices, 2);
  EXPECT_EQ(draw.paths, 1);
  EXPECT_EQ(draw.lines, 2);
  EXPECT_EQ(draw.points, 1);
}

}  // namespace
}  // namespace toonamp
