#pragma once
// Staging (docs/ARCHITECTURE.md; paper "Staging", Fig. 14, 18): motion trails from solid boundary
// nodes facing away from the motion, recorded over the last `length` internal steps, shown while
// the object moves faster than `threshold`; `density` trails with thickness, position and length
// jittered by a seeded generator (deterministic).

#include <cstdint>
#include <memory_resource>
#include <span>
#include <vector>

#include <glm/vec2.hpp>

#include "toonamp/export.h"
#include "toonamp/lattice.h"
#include "toonamp/motion.h"

namespace toonamp TOONAMP_VISIBLE {

inline constexpr int kMaxTrails = 64;
inline constexpr int kMaxTrailLength = 240;

struct StagingSettings {
  bool enabled = false;
  float threshold = 150.f;  // centre speed (px/s) above which trails show
  int density = 6;          // number of trails, [1, kMaxTrails]
  int length = 24;          // internal steps a trail spans, [2, kMaxTrailLength]
  float width = 3.f;        // mean trail thickness, px
  float jitter = 0.35f;     // relative randomisation of thickness, position and length, [0,1]
  std::uint32_t seed = 1;
  friend bool operator==(const StagingSettings&, const StagingSettings&) = default;
};

// One trail: newest point first; `width` in px.
struct Trail {
  std::span<const glm::vec2> points;
  float width = 0.f;
};

// Per-object state: candidate source nodes (solid boundary) and the ring buffers. Its arrays come
// from `memory` (the world keeps every object's state in its own pool).
struct StagingContext {
  StagingContext() = default;
  explicit StagingContext(std::pmr::memory_resource* memory)
      : boundary(memory), facing(memory), order(memory), source(memory), slot_width(memory),
        slot_offset(memory), slot_length(memory), history(memory), count(memory) {}
  std::pmr::vector<int> boundary;          // solid boundary nodes
  std::pmr::vector<std::uint8_t> facing;   // their outward normals at rest, one of 81 (staging.cpp)
  std::pmr::vector<std::uint64_t> order;   // while choosing: the candidates, each its position
                                           // across the motion above its index (sized at prepare)
  // Where given, the scratch record() orders in instead of `order` (sized at prepare): objects
  // recorded one at a time can share one. It must outlive the context's use.
  std::pmr::vector<std::uint64_t>* shared_order = nullptr;
  std::pmr::vector<int> source;            // per trail slot (`slots` of them): node, −1 unused
  std::pmr::vector<float> slot_width, slot_offset, slot_length;  // jitter per slot
  std::pmr::vector<glm::vec2> history;     // capacity × slots positions: a ring of steps, each
                                           // holding every slot's point
  std::pmr::vector<int> count;             // per slot: points recorded
  int capacity = 0, head = 0;
  int slots = 0;                           // trail slots the history holds (the most trails asked)
  glm::vec2 chosen_for{0.f};          // motion direction the sources were chosen for
  std::uint32_t rng = 1, selections = 0, chosen_seed = 0;
  int chosen_density = 0;
  bool visible = false;
};

namespace staging {

// Finds the solid boundary nodes of the lattice. Where given, `shared_order` becomes the
// context's scratch (grown to its boundary where shorter). Allocates; call at creation.
void prepare(const LatticeGrid& grid, std::span<const std::uint8_t> solid, StagingContext& context,
             std::pmr::vector<std::uint64_t>* shared_order = nullptr);

// Makes room for `settings`: a ring of length + 1 steps for density trails. A longer ring starts
// empty; more trails widen it and keep what it holds. Allocates (from the context's memory) only
// when it grows; call when settings change.
void reserve(const StagingSettings& settings, StagingContext& context);

// The most trails and trail points collect() writes for `settings`: the density, and density ·
// (length + 1) (each clamped as the step clamps them). O(1), no allocation.
std::size_t max_trails(const StagingSettings& settings);
std::size_t max_trail_points(const StagingSettings& settings);

// Records one internal step: (re)chooses sources if the motion direction `tangent` turned more
// than 30° since the last choice, appends the sources' positions (x, y) to their rings, and
// remembers whether `speed` is above the threshold. `frame` rotates the rest normals. Records at
// most the trails reserve() made room for. O(boundary + density), no allocation.
void record(const StagingSettings& settings, const LatticeGrid& grid, std::span<const float> x,
            std::span<const float> y, const Rigid2& frame, glm::vec2 tangent, float speed,
            StagingContext& context);

// Moves every recorded point by `delta` (used when a loop jumps back to its start). O(points).
void shift(StagingContext& context, const Rigid2& delta);

// Forgets every recorded point (the object was reset): no trail until new steps record one.
// O(slots), no allocation.
void clear(StagingContext& context);

// Writes the visible trails: none below the threshold, `density` above it (or fewer if the
// object has fewer boundary nodes). Points go to `points` (room for max_trail_points(settings);
// trails that do not fit are left out) and the trails to `trails` (room for max_trails(settings));
// returns the number of trails written. O(points), no allocation.
int collect(const StagingSettings& settings, const StagingContext& context, glm::vec2 tangent,
            std::span<glm::vec2> points, std::span<Trail> trails);

}  // namespace staging
}  // namespace toonamp
