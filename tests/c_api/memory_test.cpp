// Memory through the C API: the per-frame calls allocate nothing (inputs, step, every reader, and
// the failures a game may hit every frame, such as a too-small array), and when an allocation
// fails the call returns TOONAMP_ERROR_OUT_OF_MEMORY with a message instead of throwing through C,
// leaving the world as it was; a host's allocate/deallocate give a world all its memory.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <string>

#include "../unit/plugin/support/counting_allocator.h"
#include "scenes.h"

namespace toonamp::c_test {
namespace {

// (Calls of operator new itself: a new-expression may be optimised away.)
TEST(CApiMemory, TheWindowsWork) {
  std::size_t counted = 0, refused = 0;
  bool threw = false;
  {
    test::AllocationWindow window;
    ::operator delete(::operator new(16));
    counted = window.allocations();
  }
  {
    test::FailAllocations refuse;
    try {
      ::operator delete(::operator new(16));
    } catch (const std::bad_alloc&) {
      threw = true;
    }
    refused = refuse.refused();
  }
  EXPECT_EQ(counted, 1u);
  EXPECT_EQ(refused, 1u);
  EXPECT_TRUE(threw);
}

TEST(CApiMemory, PerFrameCallsDoNotAllocate) {
  SceneData d;
  CScene s;
  ASSERT_NO_FATAL_FAILURE(build(d, s));
  for (int f = 0; f < 5; ++f) ASSERT_NO_FATAL_FAILURE(frame(s, f));  // first steps may size things
  std::vector<toonamp_vec2> buffer(20000);
  std::vector<std::uint8_t> bytes(20000);
  std::vector<float> widths(1000);
  std::size_t trails_seen = 0, calls = 0;
  test::AllocationWindow window;
  for (int f = 5; f < 200; ++f) {
    if (toonamp_world_set_transform(s.world, s.ball, ball_transform(f)) != TOONAMP_OK) ADD_FAILURE();
    if (f % 50 == 0 && toonamp_world_anticipate(s.world, s.ball, {1.f, 0.f}, 0.25f, 0.f) != TOONAMP_OK) ADD_FAILURE();
    if (toonamp_world_step(s.world, frame_dt(f)) != TOONAMP_OK) ADD_FAILURE();
    for (toonamp_object_id id : {s.ball, s.box, s.pendulum, s.child}) {
      std::size_t n = 0, strokes = 0, trails = 0;
      calls += toonamp_world_read_lattice_positions(s.world, id, buffer.data(), buffer.size(), &n) == TOONAMP_OK;
      calls += toonamp_world_read_lattice_roles(s.world, id, bytes.data(), bytes.size(), &n) == TOONAMP_OK;
      calls += toonamp_world_read_line_of_action(s.world, id, buffer.data(), buffer.size(), &n) == TOONAMP_OK;
      calls += toonamp_world_read_sprite_vertices(s.world, id, buffer.data(), buffer.size(), &n) == TOONAMP_OK;
      calls += toonamp_world_stroke_count(s.world, id, &strokes) == TOONAMP_OK;
      for (std::size_t k = 0; k < strokes; ++k) {
        calls += toonamp_world_read_stroke(s.world, id, k, buffer.data(), buffer.size(), &n) == TOONAMP_OK;
        calls += toonamp_world_read_stroke_widths(s.world, id, k, widths.data(), widths.size(), &n) == TOONAMP_OK;
      }
      calls += toonamp_world_trail_count(s.world, id, &trails) == TOONAMP_OK;
      trails_seen += trails;
      for (std::size_t k = 0; k < trails; ++k) {
        float width = 0.f;
        calls += toonamp_world_read_trail(s.world, id, k, buffer.data(), buffer.size(), &n, &width) == TOONAMP_OK;
      }
    }
    // Failures a game may hit every frame report without allocating.
    if (toonamp_world_read_stroke(s.world, s.ball, 0, buffer.data(), 1, nullptr) != TOONAMP_ERROR_BUFFER_TOO_SMALL) ADD_FAILURE();
    if (toonamp_world_set_transform(s.world, s.ball, {0.f, {std::nanf(""), 0.f}}) != TOONAMP_ERROR_INVALID_ARGUMENT) ADD_FAILURE();
    if (toonamp_world_step(s.world, -1.f) != TOONAMP_ERROR_INVALID_ARGUMENT) ADD_FAILURE();
  }
  const std::size_t allocations = window.allocations();
  EXPECT_EQ(allocations, 0u);
  EXPECT_GT(calls, 195u * 20u);
  EXPECT_GT(trails_seen, 0u) << "the trail readers ran";
  toonamp_world_destroy(s.world);
}

TEST(CApiMemory, OutOfMemoryIsAnErrorCodeAndChangesNothing) {
  SceneData d;
  CScene a, b;
  ASSERT_NO_FATAL_FAILURE(build(d, a));
  ASSERT_NO_FATAL_FAILURE(build(d, b));
  for (int f = 0; f < 20; ++f) {
    ASSERT_NO_FATAL_FAILURE(frame(a, f));
    ASSERT_NO_FATAL_FAILURE(frame(b, f));
  }
  toonamp_amplifier_settings amps{};
  ASSERT_EQ(toonamp_world_get_amplifiers(a.world, a.box, &amps), TOONAMP_OK);
  amps.squash_stretch.strength = 0.9f;
  toonamp_world* w = nullptr;
  toonamp_object_id id{5, 5};
  toonamp_amplifier_settings out{};
  out.arcs.strength = -123.f;
  toonamp_result created, made, set, got;
  std::size_t refused = 0;
  {
    test::FailAllocations refuse;
    created = toonamp_world_create(nullptr, &w);
    made = toonamp_world_create_object(a.world, &d.ball, &id);
    set = toonamp_world_set_amplifiers(a.world, a.box, &amps);
    got = toonamp_world_get_amplifiers(a.world, a.pendulum, &out);
    refused = refuse.refused();
  }
  EXPECT_GE(refused, 4u);
  EXPECT_EQ(created, TOONAMP_ERROR_OUT_OF_MEMORY);
  EXPECT_EQ(w, nullptr);
  EXPECT_EQ(made, TOONAMP_ERROR_OUT_OF_MEMORY);
  EXPECT_EQ(id.index, 5u);
  EXPECT_EQ(set, TOONAMP_ERROR_OUT_OF_MEMORY);
  EXPECT_EQ(got, TOONAMP_ERROR_OUT_OF_MEMORY);
  EXPECT_EQ(out.arcs.strength, -123.f) << "nothing written";
  EXPECT_EQ(std::string(toonamp_last_error()), "toonamp_world_get_amplifiers: out of memory");
  // The world is its twin still, and keeps working.
  for (int f = 20; f < 80; ++f) {
    ASSERT_NO_FATAL_FAILURE(frame(a, f));
    ASSERT_NO_FATAL_FAILURE(frame(b, f));
    ASSERT_EQ(hash_scene(a), hash_scene(b)) << "frame " << f;
  }
  ASSERT_EQ(toonamp_world_set_amplifiers(a.world, a.box, &amps), TOONAMP_OK) << toonamp_last_error();
  toonamp_world_destroy(a.world);
  toonamp_world_destroy(b.world);
}

// A host's allocator for C: counts what it gives and takes back (from malloc, never operator new),
// and any block given back with another size or alignment than it went out with.
struct CHost {
  struct Block {
    void* p;
    std::size_t size, alignment;
  };
  std::vector<Block> live = std::vector<Block>(4096);
  std::size_t live_count = 0, out = 0, taken = 0, calls = 0, mismatches = 0;
  bool refuse = false;
};

void* host_allocate(std::size_t size, std::size_t alignment, void* user) {
  CHost& h = *static_cast<CHost*>(user);
  if (h.refuse || h.live_count == h.live.size()) return nullptr;
  const std::size_t a = std::max(alignment, sizeof(void*));
  void* p = std::aligned_alloc(a, (std::max<std::size_t>(size, 1) + a - 1) / a * a);
  if (!p) return nullptr;
  h.live[h.live_count++] = {p, size, alignment};
  h.out += size, h.taken += size, ++h.calls;
  return p;
}

void host_deallocate(void* p, std::size_t size, std::size_t alignment, void* user) {
  CHost& h = *static_cast<CHost*>(user);
  auto end = h.live.begin() + std::ptrdiff_t(h.live_count);
  auto b = std::find_if(h.live.begin(), end, [&](const CHost::Block& k) { return k.p == p; });
  if (b == end || b->size != size || b->alignment != alignment) ++h.mismatches;
  if (b != end) *b = h.live[--h.live_count];
  h.out -= size;
  std::free(p);
}

// The handle, the world and the arrays get_amplifiers hands out all come from the host's
// allocate: stepping, reading and getting amplifiers touch no operator new, the results are the
// default world's bit for bit, a refusal is TOONAMP_ERROR_OUT_OF_MEMORY, and destroy gives back
// every byte.
TEST(CApiMemory, AHostsAllocatorGivesTheWorldItsMemory) {
  SceneData d;
  CHost host;
  toonamp_world_settings ws = toonamp_default_world_settings();
  EXPECT_EQ(ws.allocate, nullptr);
  EXPECT_EQ(ws.deallocate, nullptr);
  ws.allocate = host_allocate, ws.deallocate = host_deallocate, ws.memory_user = &host;
  CScene a, b;
  ASSERT_NO_FATAL_FAILURE(build(d, a, &ws));
  ASSERT_NO_FATAL_FAILURE(build(d, b));
  toonamp_world_settings got{};
  ASSERT_EQ(toonamp_world_get_settings(a.world, &got), TOONAMP_OK);
  EXPECT_EQ(got.allocate, &host_allocate);
  EXPECT_EQ(got.deallocate, &host_deallocate);
  EXPECT_EQ(got.memory_user, &host);
  const std::size_t made = host.taken;
  EXPECT_GT(made, 4u * 16384u) << "the handle and four objects";

  std::vector<toonamp_vec2> buffer(20000);
  toonamp_amplifier_settings amps{};
  std::size_t allocations = 0, n = 0;
  {
    test::AllocationWindow window;
    for (int f = 0; f < 60; ++f) {
      ASSERT_NO_FATAL_FAILURE(frame(a, f));
      ASSERT_EQ(toonamp_world_read_stroke(a.world, a.ball, 0, buffer.data(), buffer.size(), &n), TOONAMP_OK)
          << toonamp_last_error();
    }
    ASSERT_EQ(toonamp_world_get_amplifiers(a.world, a.box, &amps), TOONAMP_OK);
    allocations = window.allocations();
  }
  EXPECT_EQ(allocations, 0u) << "the world went to the global heap";
  EXPECT_GT(host.taken, made) << "the amplifier arrays come from the host";
  for (int f = 0; f < 60; ++f) ASSERT_NO_FATAL_FAILURE(frame(b, f));
  EXPECT_EQ(hash_scene(a), hash_scene(b)) << "memory changed the results";

  host.refuse = true;
  toonamp_object_id id{7, 7};
  EXPECT_EQ(toonamp_world_create_object(a.world, &d.ball, &id), TOONAMP_ERROR_OUT_OF_MEMORY);
  EXPECT_EQ(id.index, 7u);
  toonamp_world* refused = nullptr;
  EXPECT_EQ(toonamp_world_create(&ws, &refused), TOONAMP_ERROR_OUT_OF_MEMORY);
  EXPECT_EQ(refused, nullptr);
  host.refuse = false;
  ASSERT_NO_FATAL_FAILURE(frame(a, 60));
  ASSERT_EQ(toonamp_world_set_amplifiers(a.world, a.box, &amps), TOONAMP_OK) << toonamp_last_error();

  toonamp_world_destroy(a.world);
  toonamp_world_destroy(b.world);
  EXPECT_EQ(host.out, 0u) << "bytes not given back";
  EXPECT_EQ(host.mismatches, 0u);

  ws.deallocate = nullptr;
  toonamp_world* half = nullptr;
  EXPECT_EQ(toonamp_world_create(&ws, &half), TOONAMP_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(toonamp_last_error()).find("settings.allocate is set but settings.deallocate is NULL"),
            std::string::npos)
      << toonamp_last_error();
}

}  // namespace
}  // namespace toonamp::c_test
