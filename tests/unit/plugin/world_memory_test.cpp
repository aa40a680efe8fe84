// Memory the host controls (docs/API.md, "Memory"): a World given a resource takes every byte it
// holds from it and none from the global heap, gives all of it back, stays small (one 8×8 object
// within 256 KB, a hundred of 16×16 within 4 MB, peak bytes out as the resource counts them), and
// gives the same bits whatever the resource.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory_resource>
#include <new>
#include <span>
#include <vector>

#include "scene_helpers.h"
#include "support/counting_allocator.h"

namespace toonamp {
namespace {

// A host's allocator: counts every block it gives and takes back (from malloc, never operator new,
// so the global-heap window sees only what the world itself asks of the heap), the most bytes out
// at once, and any block given back with another size or alignment than it was taken with.
class HostMemory final : public std::pmr::memory_resource {
 public:
  std::size_t out = 0, peak = 0, taken = 0, given_back = 0, calls = 0, mismatches = 0;
  bool refuse = false;

 private:
  struct Block {
    void* p;
    std::size_t bytes, align;
  };
  std::array<Block, 8192> live_{};
  std::size_t live_count_ = 0;

  void* do_allocate(std::size_t bytes, std::size_t align) override {
    if (refuse || live_count_ == live_.size()) throw std::bad_alloc();
    const std::size_t a = std::max(align, sizeof(void*));
    void* p = std::aligned_alloc(a, (std::max<std::size_t>(bytes, 1) + a - 1) / a * a);
    if (!p) throw std::bad_alloc();
    live_[live_count_++] = {p, bytes, align};
    out += bytes, taken += bytes, ++calls;
    peak = std::max(peak, out);
    return p;
  }
  void do_deallocate(void* p, std::size_t bytes, std::size_t align) override {
    auto* end = live_.begin() + std::ptrdiff_t(live_count_);
    auto* b = std::find_if(live_.begin(), end, [&](const Block& k) { return k.p == p; });
    if (b == end || b->bytes != bytes || b->align != align) ++mismatches;
    if (b != end) *b = live_[--live_count_];
    out -= bytes, given_back += bytes;
    std::free(p);
  }
  bool do_is_equal(const std::pmr::memory_resource& o) const noexcept override { return this == &o; }
};

// The benchmarks' object: a filled square (seven strokes of 17 points) on a cells×cells lattice,
// a recorded wave, and every amplifier on with trails always showing.
ObjectDesc busy_object(glm::vec2 c, float size, int cells, int variant) {
  ObjectDesc d;
  for (int k = 0; k <= 6; ++k) {
    Stroke line;
    for (int i = 0; i <= 16; ++i)
      line.points.push_back({c + glm::vec2(size * (float(i) / 16.f - 0.5f), size * (float(k) / 6.f - 0.5f)), 3.f});
    d.strokes.push_back(line);
  }
  d.lattice.resolution = cells;
  d.lattice.margin = 0.f;
  d.motion.kind = MotionKind::kTranslation;
  for (int i = 0; i <= 32; ++i) {
    const float t = float(i) / 32.f;
    d.motion.translation.push_back({2.f * t, c + glm::vec2(300.f * t, 60.f * std::sin(6.28318f * t + float(variant)))});
  }
  AmplifierSettings& a = d.amplifiers;
  a.slow_in_out.enabled = a.squash_stretch.enabled = a.follow_through.enabled = a.arcs.enabled = true;
  a.secondary_motion.enabled = a.anticipation.enabled = a.staging.enabled = true;
  a.staging.threshold = 0.f;
  return d;
}

// Steps `frames` frames at 60 Hz and reads every output a renderer reads.
float run(World& w, int frames) {
  float sink = 0.f;
  for (int f = 0; f < frames; ++f) {
    w.step(1.f / 60.f);
    for (ObjectId id : w.objects()) {
      for (std::size_t k = 0; k < w.stroke_count(id); ++k) sink += w.deformed_stroke(id, k)[0].x;
      for (const Trail& t : w.trails(id)) sink += t.points[0].x;
      sink += w.lattice(id).x[0] + float(w.line_of_action(id).size() + w.sprite_vertices(id).size());
    }
  }
  return sink;
}

// Every kind of object and input: strokes and a sprite, recorded translation (samples out of
// order) and rotation, driven, no motion; every amplifier, a sketched pose, slow points and a
// profile with unsorted knots (the sorting scratch paths); a parent link.
std::vector<ObjectDesc> every_kind() {
  std::vector<ObjectDesc> descs;
  for (int k = 0; k < 5; ++k) {
    ObjectDesc d = busy_object({200.f * float(k), 0.f}, 120.f, 6 + 2 * k, k);
    d.sprite = SpriteDesc{{200.f * float(k), 0.f}, {200.f * float(k) + 40.f, 40.f}, 6, 4};
    if (k == 1) d.motion = test::rotation({0.f, 1.f, -1.f, 0.f}, {200.f, 0.f}, 1.5f);
    if (k == 2) d.motion = Motion{.kind = MotionKind::kDriven};
    if (k == 3) d.motion = Motion{};
    if (k == 4) std::swap(d.motion.translation[3], d.motion.translation[9]);
    AmplifierSettings& a = d.amplifiers;
    a.anticipation.pose = {{200.f * float(k) - 60.f, 10.f}, {200.f * float(k), -5.f}, {200.f * float(k) + 60.f, 10.f}};
    a.slow_in_out.slow_points = {{0.3f, 0.5f, 0.05f}};
    a.squash_stretch.profile.knots = {{1.f, 0.f}, {0.f, 0.f}, {0.5f, 1.f}};
    descs.push_back(d);
  }
  return descs;
}

TEST(WorldMemory, EveryByteComesFromTheHostAndGoesBack) {
  const std::vector<ObjectDesc> descs = every_kind();
  AmplifierSettings more_trails = descs[0].amplifiers, staging_off = descs[0].amplifiers;
  more_trails.staging.density = 20, more_trails.staging.length = 60;
  staging_off.staging.enabled = false;
  AmplifierSettings wider = descs[4].amplifiers;
  wider.staging.density = 12;  // more trails, as long: the ring widens
  const Motion recorded = test::back_and_forth({400.f, 0.f}, {700.f, 100.f}, 2.f);  // for the driven one, later
  HostMemory host;
  std::vector<ObjectId> ids;
  ids.reserve(16);
  test::AllocationWindow window;
  float sink = 0.f;
  {
    World w(WorldSettings{.memory = &host});
    for (const ObjectDesc& d : descs) {
      ObjectId id;
      ASSERT_TRUE(w.create_object(d, id).ok());
      ids.push_back(id);
    }
    ASSERT_TRUE(w.set_parent(ids[4], ids[0]).ok());
    for (int f = 0; f < 120; ++f) {
      if (f < 80) {
        ASSERT_TRUE(w.set_transform(ids[2], Rigid2{0.01f * float(f), {4.f * float(f), 0.f}}).ok());
      }
      if (f == 30) {
        ASSERT_TRUE(w.anticipate(ids[2], {1.f, 0.f}, 0.3f).ok());
      }
      if (f == 40) {
        ASSERT_TRUE(w.set_amplifiers(ids[0], more_trails).ok());
        ASSERT_TRUE(w.set_amplifiers(ids[1], staging_off).ok());
      }
      if (f == 50) {
        ASSERT_TRUE(w.set_amplifiers(ids[4], wider).ok());
      }
      if (f == 60) {
        ASSERT_TRUE(w.destroy_object(ids[3]).ok());
        ASSERT_TRUE(w.create_object(descs[3], ids[3]).ok());
      }
      if (f == 80) {
        ASSERT_TRUE(w.set_motion(ids[2], recorded).ok());  // now timed by slow-in/out: its table is made
      }
      sink += run(w, 1);
    }
    World moved(std::move(w));  // the moved-from world takes a fresh state from the host too
    sink += run(moved, 10);
    ASSERT_TRUE(moved.destroy_object(ids[0]).ok());
    sink += run(moved, 10);
    EXPECT_GT(host.out, 0u);
  }
  EXPECT_EQ(window.allocations(), 0u) << "the world went to the global heap";
  EXPECT_TRUE(std::isfinite(sink));
  EXPECT_GT(host.calls, 3u);
  EXPECT_EQ(host.out, 0u) << "bytes not given back";
  EXPECT_EQ(host.given_back, host.taken);
  EXPECT_EQ(host.mismatches, 0u) << "blocks given back with another size or alignment";
}

// A ball of radius r at c: a circle of 33 points, on a cells×cells lattice, moved by the game.
ObjectDesc ball(glm::vec2 c, float r, int cells) {
  ObjectDesc d;
  Stroke circle;
  for (int i = 0; i <= 32; ++i) {
    const float a = 2.f * test::kPi * float(i) / 32.f;
    circle.points.push_back({c + r * glm::vec2(std::cos(a), std::sin(a)), 4.f});
  }
  d.strokes = {circle};
  d.lattice.resolution = cells;
  d.lattice.margin = 0.f;
  d.motion.kind = MotionKind::kDriven;
  return d;
}

// Peak bytes out for one world of `descs` (parents linked in tens), stepped two seconds with the
// driven ones thrown across the screen, every output read.
std::size_t peak_of(const std::vector<ObjectDesc>& descs) {
  HostMemory host;
  {
    World w(WorldSettings{.memory = &host});
    std::vector<ObjectId> ids;
    for (const ObjectDesc& d : descs) {
      ObjectId id;
      EXPECT_TRUE(w.create_object(d, id).ok());
      ids.push_back(id);
    }
    for (std::size_t k = 10; k < ids.size(); k += 10) EXPECT_TRUE(w.set_parent(ids[k], ids[k - 10]).ok());
    for (int f = 0; f < 120; ++f) {
      for (std::size_t k = 0; k < ids.size(); ++k) {
        if (w.motion(ids[k])->kind != MotionKind::kDriven) continue;
        EXPECT_TRUE(w.set_transform(ids[k], Rigid2{0.f, {12.f * float(f), 40.f * std::sin(0.1f * float(f + int(k)))}}).ok());
      }
      EXPECT_TRUE(std::isfinite(run(w, 1)));
    }
  }
  EXPECT_EQ(host.out, 0u);
  return host.peak;
}

std::size_t kilobytes(std::size_t bytes) { return (bytes + 1023) / 1024; }

TEST(WorldMemory, OneSmallObjectTakesAtMost256KB) {
  const std::size_t busy = peak_of({busy_object({0.f, 0.f}, 80.f, 8, 0)});
  ObjectDesc game_ball = ball({0.f, 0.f}, 40.f, 8);
  game_ball.amplifiers = busy_object({0.f, 0.f}, 80.f, 8, 0).amplifiers;
  const std::size_t juiced = peak_of({game_ball});
  // The ball: the default lattice and settings.
  ObjectDesc plain = ball({0.f, 0.f}, 40.f, 8);
  plain.lattice = LatticeSettings{};
  const std::size_t defaults = peak_of({plain});
  std::printf("one object of 8x8 cells, every amplifier: recorded square %zu KB, driven ball %zu KB; "
              "a ball with the defaults: %zu KB\n", kilobytes(busy), kilobytes(juiced), kilobytes(defaults));
  EXPECT_LE(busy, std::size_t(256) << 10);
  EXPECT_LE(juiced, std::size_t(256) << 10);
  EXPECT_LE(defaults, std::size_t(256) << 10);
}

TEST(WorldMemory, HundredObjectsOf16x16TakeAtMost4MB) {
  // A game's: balls moved by the game with every amplifier on (trails showing).
  std::vector<ObjectDesc> balls;
  for (int k = 0; k < 100; ++k) {
    balls.push_back(ball({float(k % 10) * 170.f, float(k / 10) * 170.f}, 80.f, 16));
    balls.back().amplifiers = busy_object({0.f, 0.f}, 160.f, 16, 0).amplifiers;
  }
  // The frame benchmark's objects (hatched squares of 119 points, recorded), with the defaults.
  std::vector<ObjectDesc> squares, busy;
  for (int k = 0; k < 100; ++k) {
    busy.push_back(busy_object({float(k % 10) * 170.f, float(k / 10) * 170.f}, 160.f, 16, k));
    squares.push_back(busy.back());
    squares.back().amplifiers = {};
  }
  const std::size_t game = peak_of(balls), plain = peak_of(squares), all = peak_of(busy);
  std::printf("100 objects of 16x16 cells: balls, every amplifier %.2f MB; squares, defaults %.2f MB; "
              "squares, every amplifier %.2f MB\n", double(game) / double(1 << 20), double(plain) / double(1 << 20),
              double(all) / double(1 << 20));
  // (About 2.8, 2.8 and 3.7 MB: the node arrays are a third of an object; docs/PERFORMANCE.md
  // has the rest.)
  EXPECT_LE(game, std::size_t(4) << 20);
  EXPECT_LE(plain, std::size_t(4) << 20);
  EXPECT_LE(all, std::size_t(4) << 20);
}

// An object made after one destroyed reuses its blocks: a world that keeps replacing objects
// does not grow.
TEST(WorldMemory, ReplacingObjectsDoesNotGrow) {
  HostMemory host;
  World w(WorldSettings{.memory = &host});
  const ObjectDesc d = busy_object({0.f, 0.f}, 80.f, 8, 0);
  std::vector<ObjectId> ids(20);
  for (ObjectId& id : ids) ASSERT_TRUE(w.create_object(d, id).ok());
  std::size_t after_first = 0;
  for (int round = 0; round < 50; ++round) {
    for (ObjectId& id : ids) {
      ASSERT_TRUE(w.destroy_object(id).ok());
      ASSERT_TRUE(w.create_object(d, id).ok());
    }
    run(w, 2);
    if (round == 0) after_first = host.peak;
  }
  EXPECT_EQ(host.peak, after_first) << "50 rounds of replacing 20 objects grew the world";
}

// A resource that refuses: create_object throws std::bad_alloc, the world keeps what it had and
// works on once memory comes back, and nothing is lost.
TEST(WorldMemory, AHostThatRefusesLeavesTheWorldWorking) {
  HostMemory host;
  {
    World w(WorldSettings{.memory = &host});
    ObjectId a, b;
    ASSERT_TRUE(w.create_object(busy_object({0.f, 0.f}, 80.f, 8, 0), a).ok());
    run(w, 5);
    host.refuse = true;
    EXPECT_THROW((void)w.create_object(busy_object({200.f, 0.f}, 160.f, 32, 1), b), std::bad_alloc);
    host.refuse = false;
    EXPECT_EQ(w.objects().size(), 1u);
    ASSERT_TRUE(w.create_object(busy_object({200.f, 0.f}, 160.f, 32, 1), b).ok());
    EXPECT_TRUE(std::isfinite(run(w, 30)));
  }
  EXPECT_EQ(host.out, 0u);
  EXPECT_EQ(host.mismatches, 0u);
}

// What a world lets go of and makes again gives the same bits as keeping it: a recording's own
// timing, let go while slow-in/out times the motion and baked again when it is switched off, and
// arcs' rounded path, made when arcs is switched on (not in the step: stepping takes nothing more
// from the host).
TEST(WorldMemory, TablesLetGoAndMadeAgainGiveTheSameBits) {
  HostMemory host;
  World w(WorldSettings{.memory = &host});
  ObjectDesc kept = busy_object({0.f, 0.f}, 160.f, 16, 3);
  kept.amplifiers.slow_in_out.enabled = false;
  ObjectDesc remade = kept;
  remade.amplifiers.slow_in_out.enabled = true;
  remade.amplifiers.arcs.enabled = false;
  ObjectId a, b;
  ASSERT_TRUE(w.create_object(kept, a).ok());
  ASSERT_TRUE(w.create_object(remade, b).ok());
  ASSERT_TRUE(w.set_amplifiers(b, kept.amplifiers).ok());  // slow-in/out off, arcs on
  const std::size_t calls = host.calls;
  for (int f = 0; f < 90; ++f) {
    w.step(1.f / 60.f);
    for (std::size_t k = 0; k < w.stroke_count(a); ++k) {
      const std::span<const glm::vec2> pa = w.deformed_stroke(a, k), pb = w.deformed_stroke(b, k);
      ASSERT_EQ(pa.size(), pb.size());
      ASSERT_EQ(std::memcmp(pa.data(), pb.data(), pa.size_bytes()), 0) << "frame " << f << ", stroke " << k;
    }
    ASSERT_EQ(w.trails(a).size(), w.trails(b).size()) << "frame " << f;
  }
  EXPECT_GT(w.trails(a).size(), 0u);
  EXPECT_EQ(host.calls, calls) << "a step took memory";
}

// The same scene in the default memory, a host's and huge_page_memory() gives the same bits.
std::uint64_t scene_hash(std::pmr::memory_resource* memory) {
  World w(WorldSettings{.memory = memory});
  std::vector<ObjectId> ids;
  for (const ObjectDesc& d : every_kind()) {
    ObjectId id;
    EXPECT_TRUE(w.create_object(d, id).ok());
    ids.push_back(id);
  }
  EXPECT_TRUE(w.set_parent(ids[4], ids[0]).ok());
  std::uint64_t h = 1469598103934665603ull;
  const auto add = [&h](std::span<const glm::vec2> points) {
    for (const glm::vec2 p : points) {
      std::uint64_t bits[2] = {};
      std::memcpy(&bits[0], &p.x, sizeof p.x), std::memcpy(&bits[1], &p.y, sizeof p.y);
      h = (h ^ bits[0]) * 1099511628211ull, h = (h ^ bits[1]) * 1099511628211ull;
    }
  };
  for (int f = 0; f < 200; ++f) {
    EXPECT_TRUE(w.set_transform(ids[2], Rigid2{0.02f * float(f), {5.f * float(f), 0.f}}).ok());
    w.step(f % 5 ? 1.f / 60.f : 1.f / 144.f);
    for (ObjectId id : ids) {
      for (std::size_t k = 0; k < w.stroke_count(id); ++k) add(w.deformed_stroke(id, k));
      add(w.sprite_vertices(id));
      for (const Trail& t : w.trails(id)) add(t.points);
    }
  }
  return h;
}

TEST(WorldMemory, MemoryDoesNotChangeTheBits) {
  HostMemory host;
  const std::uint64_t plain = scene_hash(nullptr);
  EXPECT_EQ(scene_hash(&host), plain);
  EXPECT_EQ(scene_hash(huge_page_memory()), plain);
  EXPECT_EQ(scene_hash(std::pmr::new_delete_resource()), plain);
}

}  // namespace
}  // namespace toonamp
