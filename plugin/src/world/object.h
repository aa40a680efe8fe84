#pragma once
// Internal: one object of a world, as the step reads it. Built by build_object.cpp, stepped by
// step.cpp, written out by outputs.cpp; the World's API (world.cpp) hands out its settings and
// outputs.

#include <cstdint>
#include <memory_resource>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include <glm/vec2.hpp>

#include "../baked_motion.h"
#include "../memory.h"
#include "toonamp/embedding.h"
#include "toonamp/world.h"

namespace toonamp::detail {

inline constexpr int kHistory = 64;  // driven objects: centre positions remembered

// Slow-in/out's timing table, one for every object whose settings make the same table
// (World::Impl::share_timing): `users` objects hold it.
struct SharedTiming {
  TimingTable table;
  int users = 0;
};
// One object's hold on a SharedTiming: it counts as a user while held. Moves only; no allocation.
class TimingHold {
 public:
  TimingHold() = default;
  explicit TimingHold(SharedTiming* s) : s_(s) { ++s_->users; }
  TimingHold(TimingHold&& o) noexcept : s_(std::exchange(o.s_, nullptr)) {}
  TimingHold& operator=(TimingHold&& o) noexcept {
    if (this != &o) release(), s_ = std::exchange(o.s_, nullptr);
    return *this;
  }
  ~TimingHold() { release(); }
  explicit operator bool() const { return s_ != nullptr; }
  const TimingTable& operator*() const { return s_->table; }
  const TimingTable* get() const { return s_ ? &s_->table : nullptr; }

 private:
  void release() {
    if (s_) --s_->users, s_ = nullptr;
  }
  SharedTiming* s_ = nullptr;
};

// Empty settings, a motion and a stroke whose lists are in `memory`: assigning to them then copies
// what is given into `memory` (a pmr vector keeps its resource on assignment). No allocation.
inline AmplifierSettings settings_in(std::pmr::memory_resource* memory) {
  return {.slow_in_out = {.profile = {.knots = std::pmr::vector<ProfileKnot>(memory)},
                          .slow_points = std::pmr::vector<SlowPoint>(memory)},
          .squash_stretch = {.profile = {.knots = std::pmr::vector<ProfileKnot>(memory)}},
          .anticipation = {.pose = std::pmr::vector<glm::vec2>(memory)}};
}
inline Motion motion_in(std::pmr::memory_resource* memory) {
  return {.translation = std::pmr::vector<TranslationSample>(memory),
          .rotation = std::pmr::vector<RotationSample>(memory)};
}
inline Stroke stroke_in(std::pmr::memory_resource* memory) { return {.points = std::pmr::vector<StrokePoint>(memory)}; }

// Every container below takes the world's memory in the constructor (and so must a new one):
// the no-allocation test with a host resource counts the bytes that miss it.
struct Object {
  explicit Object(std::pmr::memory_resource* memory)
      : amps(settings_in(memory)), node_block(memory), roles(memory), roles_eff(memory), solid(memory),
        stroke_embedding(memory), sprite_embedding(memory), stroke_offset(memory), sprite_uv(memory),
        used_cells(memory), follow(memory), anticipation(memory), staging(memory), history(memory),
        history_arc(memory), stroke_out(memory), sprite_out(memory), line_out(memory),
        path_out(memory), trail_points(memory), trails_out(memory), baked(memory),
        squash{.table = {}},  // (not the default bell: baking it would take heap; build() bakes)
        strokes(memory), motion(motion_in(memory)) {}
  std::uint32_t generation = 0;
  bool alive = false;

  // As given (authoring data; the strokes, sprite and motion at the end: the step does not read
  // them).
  AmplifierSettings amps;
  SolverSettings solver;

  // Built once (runtime data).
  LatticeGrid grid;
  float size = 1.f;  // longer side of the object's box, px
  // The node arrays, in one 64-byte aligned block (each array padded to whole cache lines), in
  // the order a step first reads them: with many small objects memory streams one block per
  // object rather than a dozen scattered arrays, and full vectors load from one line. The
  // targets (tx, ty) are a step's scratch, the world's, shared by the objects of this size.
  std::pmr::vector<float> node_block;
  std::span<float> tx, ty, x, y, vx, vy, rest_x, rest_y, prev_x, prev_y, out_x, out_y;
  const float* cell_valid = nullptr;  // 1 where a node is a cell's top-left corner (shared per size)
  std::pmr::vector<NodeRole> roles, roles_eff;
  bool roles_dirty = true;           // roles_eff must be rebuilt (painting, switches)
  bool roles_arcs = false, roles_follow = false;  // what roles_eff was built for
  std::pmr::vector<std::uint8_t> solid;
  Embedding stroke_embedding, sprite_embedding;
  std::pmr::vector<std::size_t> stroke_offset;
  std::pmr::vector<glm::vec2> sprite_uv;
  std::pmr::vector<std::uint32_t> used_cells;  // cells the strokes and the sprite are embedded in
  FollowThroughContext follow;
  AnticipationContext anticipation;
  StagingContext staging;
  ImpactContext impact;

  // State (the node arrays above).
  double phase = 0.0;  // loop phase τ ∈ [0,1)
  float u = 0.f;       // arc-length parameter of the last step
  Rigid2 lock{};       // secondary motion: the parent node's frame
  glm::vec2 tangent{1.f, 0.f};  // own motion direction (before the lock)
  glm::vec2 centre{0.f}, centre_prev{0.f};
  float speed = 0.f;
  bool stepped = false;
  bool goal_folded = false;  // the goal-shape guard had to blend last step

  // Where the rest shape was placed (lock ∘ anticipation ∘ own frame, all told) and the own frame
  // alone, at the last internal step and the one before: the outputs interpolate the shape in
  // these frames, not across them (world/outputs.cpp).
  Rigid2 placed_now{}, placed_prev{}, own_now{}, own_prev{};

  // Driven mode: the game's last two transforms and the clock times they are for; the internal
  // steps take the transform at their own time (world/step.cpp). `driven_next` is the one given
  // since the last step() call (`driven_fresh`).
  Rigid2 driven_before{}, driven_from{}, driven_to{}, driven_now{}, driven_next{};
  double driven_before_time = 0.0, driven_from_time = 0.0, driven_to_time = 0.0;
  bool driven_fresh = false;
  glm::vec2 driven_velocity{0.f};
  std::pmr::vector<glm::vec2> history;  // ring of centre positions, one per internal step (kHistory
                                        // of them once driven, none before)
  std::pmr::vector<float> history_arc;  // scratch: arc length back from now (as many)
  int history_head = 0, history_count = 0;

  // Secondary motion.
  ObjectId parent{};
  int parent_node = -1;

  // Outputs (out_x, out_y above).
  std::pmr::vector<glm::vec2> stroke_out, sprite_out, line_out, path_out, trail_points;
  std::pmr::vector<Trail> trails_out;
  int trail_count = 0;
  bool outputs_stale = false;  // written lazily, on the first read after a step
  float output_alpha = 1.f;

  // The tables (kilobytes each, a few entries read per step) after everything else, so the
  // fields every step reads share few cache lines.
  BakedMotion baked;
  TimingHold slow_table;  // slow-in/out's timing, while it times a recording (the recording's own
                          // table, baked.recorded, is kept only while it does not)
  SquashStretchContext squash;
  std::pmr::vector<Stroke> strokes;
  std::optional<SpriteDesc> sprite;
  Motion motion;

  bool recorded() const {
    return baked.kind == MotionKind::kTranslation || baked.kind == MotionKind::kRotation;
  }
  bool driven() const { return baked.kind == MotionKind::kDriven; }
  // The world's memory, which every container above takes.
  std::pmr::memory_resource* memory() const { return node_block.get_allocator().resource(); }
  std::size_t n() const { return std::size_t(grid.node_count()); }
  std::size_t mid() const { return std::size_t(grid.index(grid.nx / 2, grid.ny / 2)); }
  // (A recorded motion under slow-in/out always has its table; the test keeps others safe.)
  const TimingTable& timing() const { return amps.slow_in_out.enabled && slow_table ? *slow_table : baked.timing(); }
  // The k-th newest centre position of a driven object (0 = now).
  glm::vec2 history_at(int k) const { return history[std::size_t((history_head - k + kHistory) % kHistory)]; }
};

// Moves the object's dynamic state rigidly by `d` (world space): nodes, previous nodes, last
// targets, velocities, the centre and its history, the trails and the frames the outputs
// interpolate in (an open loop jumping back to its start; a teleport). O(nodes + trail points).
void move_state(Object& o, const Rigid2& d);

}  // namespace toonamp::detail
