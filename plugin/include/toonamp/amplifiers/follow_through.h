#pragma once
// Follow-through (docs/ARCHITECTURE.md, Follow-through; paper "Follow through", Fig. 12, 16b):
// rigid nodes follow the motion exactly, stationary nodes stay where they rest, passive nodes are
// pulled toward their shape-matching goals with stiffness = strength, so they lag when motion
// starts, overshoot when it stops (overlapping action), then settle.

#include <cstddef>
#include <cstdint>
#include <memory_resource>
#include <new>
#include <span>
#include <vector>

#include "toonamp/export.h"
#include "toonamp/lattice.h"
#include "toonamp/solver.h"

namespace toonamp TOONAMP_VISIBLE {

struct FollowThroughSettings {
  bool enabled = false;
  float strength = 0.4f;  // stiffness: fraction of the way to the goal per internal step, (0, 1]
  friend bool operator==(const FollowThroughSettings&, const FollowThroughSettings&) = default;
};

// Allocates from `memory` on Align-byte boundaries (the dynamics' arrays: whole cache lines per
// vector load; the world passes its own pool). It asks for Align more bytes and aligns by hand,
// keeping the offset in the byte before the block: a pool resource may hand back a block less
// aligned than asked (libstdc++ 12's pools do, for some sizes of 72-96 bytes at 64).
template <class T, std::size_t Align>
struct AlignedAllocator {
  static_assert(Align >= alignof(std::max_align_t) && Align <= 256 && (Align & (Align - 1)) == 0);
  using value_type = T;
  template <class U>
  struct rebind {
    using other = AlignedAllocator<U, Align>;
  };
  std::pmr::memory_resource* memory = std::pmr::get_default_resource();
  AlignedAllocator() = default;
  explicit AlignedAllocator(std::pmr::memory_resource* m) noexcept : memory(m) {}
  template <class U>
  AlignedAllocator(const AlignedAllocator<U, Align>& o) noexcept : memory(o.memory) {}
  T* allocate(std::size_t n) {
    if (n > (std::size_t(-1) - Align) / sizeof(T)) throw std::bad_array_new_length();
    auto* raw = static_cast<unsigned char*>(memory->allocate(n * sizeof(T) + Align, alignof(std::max_align_t)));
    const std::size_t offset = Align - reinterpret_cast<std::uintptr_t>(raw) % Align;  // 1 … Align
    raw[offset - 1] = static_cast<unsigned char>(offset - 1);
    return reinterpret_cast<T*>(raw + offset);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    auto* block = reinterpret_cast<unsigned char*>(p);
    const std::size_t offset = std::size_t(block[-1]) + 1;
    memory->deallocate(block - offset, n * sizeof(T) + Align, alignof(std::max_align_t));
  }
  friend bool operator==(const AlignedAllocator& a, const AlignedAllocator& b) { return a.memory == b.memory; }
};
using AlignedFloats = std::vector<float, AlignedAllocator<float, 64>>;

// The node arrays the dynamics stage reads and writes (all nx·ny long).
struct LatticeNodes {
  std::span<float> x, y;                  // positions, in/out
  std::span<float> vx, vy;                // velocities (px/s), in/out
  std::span<const float> tx, ty;          // goal shape of this step (targets), world space
  std::span<const float> rest_x, rest_y;  // rest positions (where stationary nodes stay)
  std::span<const NodeRole> roles;        // effective roles of this step
};

// Scratch sized at creation: the solver's buffers, per-cell stiffness of the inversion guard (the
// goals are computed inside the solver's last pass, node by node, and kept nowhere).
struct FollowThroughContext {
  // The arrays come from `memory` (the world keeps every object's state in its own pool).
  FollowThroughContext() = default;
  explicit FollowThroughContext(std::pmr::memory_resource* memory)
      : stiffness(AlignedAllocator<float, 64>(memory)), kind(AlignedAllocator<float, 64>(memory)),
        cell_valid(AlignedAllocator<float, 64>(memory)), last_tx(AlignedAllocator<float, 64>(memory)),
        last_ty(AlignedAllocator<float, 64>(memory)) {}
  ShapeMatcher matcher;
  // Where set (before resize()), the solver's scratch to use instead of `matcher`, shared by
  // every lattice of its size that is stepped one at a time: each step() writes all of it before
  // reading it, so objects need not each keep their own copy (46 KB at 16×16) warm in the cache.
  ShapeMatcher* shared_matcher = nullptr;
  // stiffness: what each cell asks of its nodes (the inversion guard), after guard cells (at
  // least nx + 1, a whole number of cache lines); each step writes it for the next from the cell
  // areas it computes anyway (the areas themselves where it was not stiffening).
  AlignedFloats stiffness, kind, cell_valid;  // cell_valid: 1 where a node is a cell's top-left corner
  // Where set (before resize()), the cell_valid table to read instead (one per lattice size).
  const float* shared_cell_valid = nullptr;
  AlignedFloats last_tx, last_ty;  // the targets of the previous step (the frame's velocity)
  bool primed = false;         // false: last_tx/ty are stale (first step, or just enabled)
  bool roles_changed = true;   // set when the roles given to step() differ from the last ones
  bool areas_valid = false;    // `thin_cells` (and `stiffness`) are those of the current positions and velocities
  bool stiffness_valid = false;  // `stiffness` holds stiffness (else the cell areas)
  int thin_cells = 0;          // how many cells are, or soon will be, at or below the guard's threshold
  float stiffness_thin = 0.f;  // the threshold (cell area) both were computed for
  // Sizes everything for `grid`. Allocates; call at creation.
  void resize(const LatticeGrid& grid);
};

// The dynamics never leave a cell with less than this fraction of its rest area (the world's
// inversion guard takes over below it).
inline constexpr float kMinCellAreaRatio = 0.02f;

namespace follow_through {

// Makes sure the lattice has an anchor: if no node is rigid, the centre node and its 8
// neighbours become rigid (otherwise nothing would carry the motion into the passive region).
// O(nodes), no allocation.
void ensure_anchor(const LatticeGrid& grid, std::span<NodeRole> roles);

// One internal step of length h (seconds): shape-matching goals against the targets, passive
// nodes integrated (Müller 2005: v += α(g − x)/h, x += h·v; damping acts on the velocity relative
// to the targets' own motion, so it calms the wobble without dragging the object). Inversion
// guard: in cells that are thin, or will be within a few steps at their nodes' velocities, α is
// raised toward 1 and the velocity relative to the targets damped as much. Rigid nodes are placed
// on their targets, stationary nodes on their rest positions. Speeds are clamped to solver.max_speed · object_size; a non-finite
// result is replaced by the target. Returns the number of cells left at or below
// kMinCellAreaRatio of their rest area (0 almost always). O(nodes · w), no allocation.
int step(const FollowThroughSettings& settings, const SolverSettings& solver,
          const LatticeGrid& grid, float object_size, float h, LatticeNodes nodes,
          FollowThroughContext& context);

}  // namespace follow_through
}  // namespace toonamp
