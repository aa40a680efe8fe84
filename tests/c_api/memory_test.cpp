// Memory through the C API: the per-frame calls allocate nothing (inputs, step, every reader, and
// the failures a game may hit every frame, such as a too-small array), and when an allocation
// fails the call returns TOONAMP_ERROR_OUT_OF_MEMORY with a message instead of throwing through C,
// leaving the world as it was.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace toonamp::c_test
