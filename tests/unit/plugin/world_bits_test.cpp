// The world's output bits, pinned. World.DeterministicBitForBit shows that two runs agree; this
// shows that the code gives the bits it gave when the constant below was taken, so a change that
// is meant to keep them (a refactor, a faster kernel) is checked to, and one that changes them has
// to change the constant and say why in its commit message and here.
//
// The scene runs every amplifier and every guard: recorded translations (closed and open, whose
// loop jumps back), rotations, driven objects (with anticipation triggers and a jump), parent
// links, sprites, painted roles, lattices of 2 to 40 cells, settings switched mid-run (follow-
// through off and on again, slow-in/out, the solver), a 0.3 s hitch and zero-length frames.
// Every frame hashes each object's lattice, strokes, sprite mesh, line of action and trails; the
// end hashes the step counters.
//
// The bits hold across the plugin's AVX-512, AVX2 and baseline clones (no FMA, see simd.h) and
// build types; they would differ with another libm's cos, sin or atan2.
//
// The constant's changes, newest first (each with the commit that made it and why):
// - 35d13c74952dbdfa: a driven path past its oldest remembered point goes on the way the history
//   leaves that point, measured to the first point clearly apart from it (a start from rest left
//   a corner there, which arcs bent to meet at some frame rates). Driven objects with arcs change;
//   blends 5 758 -> 5 745, repairs 15 389 -> 15 385, snaps 4 244 -> 4 277.
// - c042ad951f0c8b41: the two below together (game mode without lag, and sharp turns), with
//   memory from the host and the hot files' options as a CMake property (both keep the bits).
// - a58c67efe769e17f: game mode without lag. Driven objects take the game's transform at each
//   internal step's own time (a cubic through the game's last three), the outputs interpolate the
//   shape in the frames the steps placed it in and show it in the game's frame now, and arcs fade
//   in with a driven object's speed. Every driven and rotating object's bits change.
// - f44b813ca54f9ad3: sharp turns (on their own). Arcs lays a recorded object's line of action
//   along its path with the corners the object is too thick for rounded, and a driven one's no
//   tighter than it can bend; the time warp moves the line along the path instead of by straight
//   offsets and fades at sharp turns; with arcs on, squash & stretch stretches along the path and
//   thins its rows. Goal blends fell from 13 852 to 5 758, lattice repairs from 16 212 to 15 389,
//   snaps rose from 4 196 to 4 244. Objects without arcs keep their bits.
// - ae3196c74ef6dd44: taken when this test was written; the split of the world into files by job
//   kept it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "scene_helpers.h"

namespace toonamp {
namespace {

// FNV-1a over the bytes of floats and integers.
struct Hash {
  std::uint64_t h = 0xcbf29ce484222325ull;
  void bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 0x100000001b3ull;
  }
  void floats(std::span<const float> v) { bytes(v.data(), v.size() * sizeof(float)); }
  void points(std::span<const glm::vec2> v) { bytes(v.data(), v.size() * sizeof(glm::vec2)); }
  template <class T>
  void value(T v) {
    bytes(&v, sizeof v);
  }
};

// A small seeded generator of our own (the standard distributions are not the same everywhere).
struct Gen {
  std::uint32_t s = 12345;
  float uni(float a, float b) {
    s ^= s << 13, s ^= s >> 17, s ^= s << 5;
    return a + (b - a) * float(s >> 8) / float(1u << 24);
  }
};

AmplifierSettings every_amplifier() {
  AmplifierSettings a;
  a.slow_in_out.enabled = true;
  a.squash_stretch.enabled = true;
  a.follow_through.enabled = true;
  a.arcs.enabled = true;
  a.anticipation.enabled = true;
  a.staging.enabled = true;
  a.staging.threshold = 40.f;
  a.secondary_motion.enabled = true;
  return a;
}

struct Scene {
  World world;
  std::vector<ObjectId> ids, driven;
};

void build(Scene& s) {
  Gen g;
  for (int k = 0; k < 32; ++k) {
    ObjectDesc d;
    const glm::vec2 c{float(k % 8) * 140.f, float(k / 8) * 140.f};
    const float size = 30.f + 8.f * float(k % 5);
    d.strokes = test::square(c, size, 2 + k % 5);
    if (k % 4 == 1) d.sprite = SpriteDesc{c - glm::vec2(0.6f * size), c + glm::vec2(0.4f * size), 3 + k % 6, 2 + k % 4};
    d.lattice.resolution = 2 + (k * 7) % 39;  // 2 … 40 cells
    d.amplifiers = every_amplifier();
    d.amplifiers.follow_through.strength = 0.15f + 0.05f * float(k % 8);
    d.amplifiers.arcs.strength = k % 3 == 0 ? 1.f : 0.6f;
    d.amplifiers.anticipation.lead = 0.1f + 0.05f * float(k % 4);
    d.amplifiers.squash_stretch.strength = 0.2f + 0.1f * float(k % 4);
    d.amplifiers.staging.density = 2 + k % 7;
    d.amplifiers.staging.length = 6 + 3 * (k % 5);
    if (k % 6 == 2) d.amplifiers.anticipation.pose = {c + glm::vec2(-size, 0.2f * size), c, c + glm::vec2(size, -0.3f * size)};
    if (k % 5 == 3) d.solver.region_half_width = 1 + k % 3;
    switch (k % 4) {
      case 0: {  // a closed wavy loop; some very tight, so that the goal shape folds
        std::vector<glm::vec2> p;
        const float amp = k % 8 == 0 ? 3.f * size : 60.f;
        for (int i = 0; i <= 24; ++i) {
          const float t = float(i) / 24.f;
          p.push_back(c + glm::vec2(200.f * std::sin(2.f * test::kPi * t), amp * std::sin(4.f * test::kPi * t)));
        }
        d.motion = test::translation(p, 0.8f + 0.1f * float(k % 3));
        break;
      }
      case 1: {  // an open path: the loop jumps back to its start
        std::vector<glm::vec2> p;
        for (int i = 0; i <= 10; ++i) p.push_back(c + glm::vec2(30.f * float(i), g.uni(-40.f, 40.f)));
        d.motion = test::translation(p, 0.7f);
        break;
      }
      case 2:
        d.motion = test::rotation({0.f, 1.2f, -0.8f, 2.5f, 0.f}, c + glm::vec2(size, 0.f), 1.1f);
        break;
      default: d.motion.kind = MotionKind::kDriven;
    }
    ObjectId id;
    ASSERT_TRUE(s.world.create_object(d, id).ok()) << k;
    s.ids.push_back(id);
    if (d.motion.kind == MotionKind::kDriven) s.driven.push_back(id);
    // Painted roles: a rigid core on some, a stationary foot on others.
    const float r = 0.25f * size;
    const std::vector<glm::vec2> core{c - glm::vec2(r), c + glm::vec2(r, -r), c + glm::vec2(r), c + glm::vec2(-r, r)};
    if (k % 3 == 1) {
      ASSERT_TRUE(s.world.paint_roles(id, core, NodeRole::kRigid).ok());
    }
    if (k % 7 == 5) {
      const glm::vec2 f = c + glm::vec2(0.f, 0.5f * size);
      ASSERT_TRUE(s.world.paint_roles(id, {{f - glm::vec2(r, 2.f), f + glm::vec2(r, -2.f), f + glm::vec2(r, 2.f)}},
                                      NodeRole::kStationary).ok());
    }
  }
  // Children of children: secondary motion down a chain, and on a driven parent.
  for (int k = 1; k < 32; k += 5) ASSERT_TRUE(s.world.set_parent(s.ids[std::size_t(k)], s.ids[std::size_t(k - 1)]).ok());
  ASSERT_TRUE(s.world.set_parent(s.ids[9], s.ids[3]).ok());
}

// Where the game puts driven object j at time t: a zigzag with a turn, a jump at 1.5 s.
Rigid2 driven_at(std::size_t j, double t) {
  const float f = float(t) * (1.f + 0.3f * float(j));
  const float zig = std::fmod(f, 1.f) < 0.5f ? std::fmod(f, 1.f) : 1.f - std::fmod(f, 1.f);
  glm::vec2 p{300.f * zig + 40.f * f, 80.f * std::sin(3.f * f)};
  if (t > 1.5) p.x += 250.f;
  return {0.4f * std::sin(2.f * f), p};
}

void hash_object(const World& w, ObjectId id, Hash& h) {
  const LatticeView v = w.lattice(id);
  h.floats(v.x), h.floats(v.y);
  for (std::size_t k = 0; k < w.stroke_count(id); ++k) h.points(w.deformed_stroke(id, k));
  h.points(w.sprite_vertices(id));
  h.points(w.line_of_action(id));
  for (const Trail& t : w.trails(id)) h.points(t.points), h.value(t.width);
  h.value(w.phase(id)), h.value(w.path_parameter(id));
}

std::uint64_t run() {
  Scene s;
  build(s);
  Hash h;
  for (int frame = 0; frame < 300; ++frame) {
    float dt = 1.f / 60.f + (frame % 7) * (1.f / 500.f);
    if (frame == 120) dt = 0.3f;             // a hitch: max_substeps drops the rest
    if (frame % 50 == 17) dt = 0.f;          // a frame with no time
    const double t = s.world.time() + double(dt);
    for (std::size_t j = 0; j < s.driven.size(); ++j) {
      EXPECT_TRUE(s.world.set_transform(s.driven[j], driven_at(j, t)).ok());
      if (frame % 45 == int(j)) {
        EXPECT_TRUE(s.world.anticipate(s.driven[j], {1.f, 0.2f}, 0.25f, j % 2 ? 1.f : 0.f).ok());
      }
    }
    if (frame == 90 || frame == 200) {  // follow-through off on some, back on at 200
      for (std::size_t k = 0; k < s.ids.size(); k += 3) {
        AmplifierSettings a = *s.world.amplifiers(s.ids[k]);
        a.follow_through.enabled = frame == 200;
        a.slow_in_out.enabled = frame == 200 || k % 2 == 0;
        EXPECT_TRUE(s.world.set_amplifiers(s.ids[k], a).ok());
      }
    }
    if (frame == 150) {
      SolverSettings solver;
      solver.damping = 0.3f;
      solver.region_half_width = 2;
      for (std::size_t k = 1; k < s.ids.size(); k += 4) EXPECT_TRUE(s.world.set_solver(s.ids[k], solver).ok());
    }
    s.world.step(dt);
    for (ObjectId id : s.ids) hash_object(s.world, id, h);
  }
  const StepStats& st = s.world.stats();
  // The scene reaches every guard (else the pin would not cover them).
  EXPECT_GT(st.goal_blends, 0u);
  EXPECT_GT(st.lattice_repairs, 0u);
  h.value(st.internal_steps), h.value(st.dropped_steps), h.value(st.guard_events), h.value(st.goal_blends),
      h.value(st.lattice_repairs), h.value(st.lattice_snaps);
  std::printf("world bits: %016llx (steps %llu, dropped %llu, blends %llu, repairs %llu, snaps %llu)\n",
              (unsigned long long)h.h, (unsigned long long)st.internal_steps, (unsigned long long)st.dropped_steps,
              (unsigned long long)st.goal_blends, (unsigned long long)st.lattice_repairs,
              (unsigned long long)st.lattice_snaps);
  return h.h;
}

TEST(WorldBits, TheSceneGivesThePinnedBits) {
  constexpr std::uint64_t kPinned = 0x35d13c74952dbdfaull;
  EXPECT_EQ(run(), kPinned);
}

}  // namespace
}  // namespace toonamp
