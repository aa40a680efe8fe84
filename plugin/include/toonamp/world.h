#pragma once
// World: the scene of animated objects and THE per-frame call, World::step(dt) (docs/API.md).
//
//   toonamp::World world;
//   toonamp::ObjectDesc desc;
//   desc.strokes = my_strokes;                                  // and/or desc.sprite
//   desc.motion = {.kind = toonamp::MotionKind::kTranslation, .translation = samples};
//   desc.amplifiers.squash_stretch.enabled = true;
//   toonamp::ObjectId ball;
//   if (auto s = world.create_object(desc, ball); !s) log(s.message());
//   each frame: world.step(dt); then read world.deformed_stroke(ball, k), world.trails(ball) ...
//
// Ownership: the world copies what it is given. Spans it returns stay valid until the next call
// that changes that object (step, set_*, destroy) or the world's destruction.
// Outputs are written on the first read after a step (a caller pays only for what it reads), so
// even the const readers mutate: a World is not thread-safe; distinct Worlds are independent.

#include <cstdint>
#include <memory_resource>
#include <optional>
#include <span>
#include <vector>

#include <glm/vec2.hpp>

#include "toonamp/export.h"
#include "toonamp/amplifiers/anticipation.h"
#include "toonamp/amplifiers/arcs.h"
#include "toonamp/amplifiers/follow_through.h"
#include "toonamp/amplifiers/impact.h"
#include "toonamp/amplifiers/secondary_motion.h"
#include "toonamp/amplifiers/slow_in_out.h"
#include "toonamp/amplifiers/squash_stretch.h"
#include "toonamp/amplifiers/staging.h"
#include "toonamp/amplifiers/time_warp.h"
#include "toonamp/lattice.h"
#include "toonamp/memory.h"
#include "toonamp/motion.h"
#include "toonamp/solver.h"
#include "toonamp/status.h"
#include "toonamp/stroke.h"

namespace toonamp TOONAMP_VISIBLE {

// A typed, generational handle: index + generation. A handle to a destroyed object stays invalid
// even after its slot is reused. The zero handle never names an object.
struct ObjectId {
  std::uint32_t index = 0;
  std::uint32_t generation = 0;  // 0 = null
  explicit operator bool() const { return generation != 0; }
  friend bool operator==(const ObjectId&, const ObjectId&) = default;
};

// A textured rectangle treated like strokes: a (columns+1)×(rows+1) vertex mesh over [min, max]
// (canvas pixels) embedded in the lattice. The image itself is the renderer's business.
struct SpriteDesc {
  glm::vec2 min{0.f}, max{0.f};
  int columns = 8, rows = 8;  // mesh resolution, clamped into [1, 64]
  friend bool operator==(const SpriteDesc&, const SpriteDesc&) = default;
};

// Every amplifier's settings; each has an `enabled` flag. Switch any at any moment.
struct AmplifierSettings {
  SlowInOutSettings slow_in_out;
  SquashStretchSettings squash_stretch;
  FollowThroughSettings follow_through;
  ArcsSettings arcs;
  SecondaryMotionSettings secondary_motion;
  AnticipationSettings anticipation;
  StagingSettings staging;
  TimeWarpSettings time_warp;
  ImpactSettings impact;  // acts on World::impact()
  friend bool operator==(const AmplifierSettings&, const AmplifierSettings&) = default;
};

// Everything an object is made from. A default ObjectDesc{} is valid (an empty, still object with
// a 3×3 lattice around the origin).
struct ObjectDesc {
  std::vector<Stroke> strokes;
  std::optional<SpriteDesc> sprite;
  LatticeSettings lattice;
  SolverSettings solver;
  Motion motion;
  AmplifierSettings amplifiers;
};

// World-wide settings.
struct WorldSettings {
  float fixed_dt = 1.f / 120.f;  // the internal step (s), clamped into [1/1000, 1/15]
  int max_substeps = 12;         // internal steps one step() may run; time beyond is dropped
                                 // (so a 0.5 s spike costs at most this many)
  float teleport_distance = 8.f; // a driven object whose transform moves further than this many
                                 // of its own sizes (the longer side of its box) from one step()
                                 // call to the next is teleported, not swept (0: never)
  // Where every byte the world holds comes from: its objects and their arrays, the amplifiers'
  // contexts and tables, the copies of what it is given, its lists and outputs (docs/API.md,
  // "Memory"). nullptr: huge_page_memory(). The world asks it for chunks that grow from 16 KB to
  // 2 MB and carves them itself, and for blocks over 64 KB one by one; it gives everything back
  // when it is destroyed. With it the world calls neither the global operator new nor malloc,
  // except for the message of a failed call's Status (a std::string). What it throws (say
  // std::bad_alloc) leaves the call that asked, the world still consistent. The resource must
  // outlive the world and is used from the thread that uses the world. Memory does not change
  // results: the same inputs give the same bits whatever the resource.
  std::pmr::memory_resource* memory = nullptr;
};

// Where the yellow control point is: its parameter and its place on the path.
struct ControlPoint {
  float u = 0.f;
  glm::vec2 position{0.f};
};

// The renderer implements this to draw the debug overlays; every callback is optional.
struct DebugDraw {
  virtual ~DebugDraw() = default;
  virtual void lattice(ObjectId, const LatticeView&) {}
  virtual void path(ObjectId, std::span<const glm::vec2> /*centre path, world space*/) {}
  virtual void line_of_action(ObjectId, std::span<const glm::vec2>) {}
  virtual void trail(ObjectId, const Trail&) {}
  virtual void control_point(ObjectId, const ControlPoint&) {}
};

// Counters for tests and tools.
struct StepStats {
  std::uint64_t internal_steps = 0;  // since creation of the world
  std::uint64_t dropped_steps = 0;   // internal steps skipped because of max_substeps
  std::uint64_t guard_events = 0;    // times a guard stepped in: goal_blends + lattice_repairs
  std::uint64_t goal_blends = 0;     // an amplifier folded the goal shape: bent back toward rest
  std::uint64_t lattice_repairs = 0; // the dynamics left a cell too thin: its free nodes moved
  std::uint64_t lattice_snaps = 0;   // of those, the ones local moves could not fix: the whole
                                     // lattice took its goal shape (a visible pop)
  std::uint64_t teleports = 0;       // teleport() calls and jumps found by teleport_distance
  std::uint64_t impacts = 0;         // impact() calls that squashed
};

class World {
 public:
  // An empty world. Takes its own state (under 2 KB) from settings.memory; throws what that
  // resource throws (std::bad_alloc) when it has none.
  explicit World(WorldSettings settings = {});
  // Gives every byte back to the resource it came from. O(objects + their sizes).
  ~World();
  // The moved-from world is left empty, with the same settings and resource (from which it takes
  // its state again: a resource that then fails ends the program, as the move cannot throw).
  World(World&&) noexcept;
  // Swaps the two worlds, resources and all.
  World& operator=(World&&) noexcept;
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // --- objects -----------------------------------------------------------------------------

  // Builds an object: lattice around the strokes' and sprite's box, embedding, baked motion and
  // profiles, and every buffer the step will need. On success writes its handle to `out`.
  // Fails with kInvalidArgument naming the field (non-finite point, bad sample). Allocates;
  // O(points + nodes).
  Status create_object(const ObjectDesc& desc, ObjectId& out);
  // Removes an object; its children lose their parent link. O(objects).
  Status destroy_object(ObjectId id);
  // Whether `id` names a live object. O(1).
  bool valid(ObjectId id) const;
  // Live objects, in step order (parents before children). O(1).
  std::span<const ObjectId> objects() const;

  // --- settings and inputs (any moment; nothing restarts) -----------------------------------

  // Replaces the motion (re-bakes its tables; keeps the loop phase). Allocates. O(samples).
  Status set_motion(ObjectId id, const Motion& motion);
  // Replaces the amplifier settings; the animation continues where it is (slow-in/out switching
  // keeps the current path position). Allocates only for new pose / trail capacity.
  Status set_amplifiers(ObjectId id, const AmplifierSettings& settings);
  // Replaces the solver settings. O(1).
  Status set_solver(ObjectId id, const SolverSettings& settings);
  // Paints `role` on the nodes inside `polygon` (canvas pixels at rest). O(nodes · points).
  Status paint_roles(ObjectId id, std::span<const glm::vec2> polygon, NodeRole role);
  // Paints `role` on the nodes that fall on non-zero mask pixels. O(nodes).
  Status paint_roles(ObjectId id, const RoleMask& mask, NodeRole role);
  // Sets every node's role at once (nx·ny values). O(nodes).
  Status set_roles(ObjectId id, std::span<const NodeRole> roles);
  // Driven mode: the object's transform this frame (rotation about its rest centre, then
  // translation). The motion becomes kDriven if it was not. O(1).
  Status set_transform(ObjectId id, const Rigid2& transform);
  // Driven mode: puts the object at `transform` (as set_transform) and moves its whole state with
  // it (nodes, velocities, the centre's history, trails), so nothing smears or springs and no
  // trail crosses the jump; the motion becomes kDriven if it was not. A set_transform that jumps
  // further than WorldSettings::teleport_distance does this by itself. Fails with
  // kInvalidArgument (and changes nothing) for a non-finite transform. O(nodes + trail points).
  Status teleport(ObjectId id, const Rigid2& transform);
  // The rest shape where the object is now, with no velocity: follow-through's wobble, trails, a
  // driven anticipation and an impact in flight are dropped. The motion, its phase and the
  // game's transform stay. O(nodes).
  Status reset(ObjectId id);
  // A collision: the object squashes against `normal` (pointing away from what it hit, any
  // length) about its side that touched, by impact.strength · speed / impact.full_speed, its
  // area kept, and springs back within impact.recovery seconds (amplifiers().impact). A new
  // impact while a harder one is still squashing more turns it to the new normal. Does nothing
  // with impact.enabled off or speed ≤ 0. Fails with kInvalidArgument (and changes nothing) for
  // a zero or non-finite normal or a non-finite speed. O(points).
  Status impact(ObjectId id, glm::vec2 normal, float speed);
  // Driven mode: start an anticipation against `direction` (the coming motion) lasting
  // `duration` seconds; `turn` (+1/−1) anticipates a coming rotation instead. O(1).
  Status anticipate(ObjectId id, glm::vec2 direction, float duration, float turn = 0.f);
  // Links `child` to `parent` for secondary motion (the child's secondary_motion.enabled decides
  // whether it follows). Fails with kCycle if parent is child or one of its descendants, with
  // kNotFound for a stale handle. O(objects).
  Status set_parent(ObjectId child, ObjectId parent);
  // Removes the child's parent link. O(objects).
  Status clear_parent(ObjectId child);

  // --- the per-frame call --------------------------------------------------------------------

  // Advances the world's clock by dt seconds (negative or non-finite dt counts as 0): runs the
  // fixed internal steps (fixed_dt each, at most max_substeps per call; time beyond that is
  // dropped from the clock) that take the simulation to or just past the clock, each doing
  // inputs → timing → rigid frame → goal shape → dynamics for every object (parents first), then
  // writes the outputs, interpolated between the last two internal steps to the clock's time, so
  // they do not depend on the frame rate. Deterministic: the same objects and dt sequence give
  // bit-identical outputs. No heap allocation.
  // O(objects · nodes · substeps + points).
  void step(float dt);

  // --- outputs (valid after step; before the first step: the rest pose) --------------------
  // Each reader brings the object's outputs up to date on its first call after a step:
  // O(nodes + points + trail points) once, O(1) after; no allocation.

  // Number of strokes the object was made from (0 if invalid).
  std::size_t stroke_count(ObjectId id) const;
  // Deformed positions of stroke k (same count and order as its points). Empty if invalid.
  std::span<const glm::vec2> deformed_stroke(ObjectId id, std::size_t k) const;
  // Copies stroke k's deformed positions into `out` (out.size() must equal the point count).
  Status read_deformed_stroke(ObjectId id, std::size_t k, std::span<glm::vec2> out) const;
  // The strokes as given (colours, widths).
  std::span<const Stroke> strokes(ObjectId id) const;
  // Deformed sprite mesh vertices, (columns+1)·(rows+1), row-major; empty without a sprite.
  std::span<const glm::vec2> sprite_vertices(ObjectId id) const;
  // The matching texture coordinates in [0,1]² (static). Empty without a sprite.
  std::span<const glm::vec2> sprite_uvs(ObjectId id) const;
  // The lattice now.
  LatticeView lattice(ObjectId id) const;
  // The staging trails now (empty below the threshold or with staging off).
  std::span<const Trail> trails(ObjectId id) const;
  // The line of action now (the centred row's nodes, left to right).
  std::span<const glm::vec2> line_of_action(ObjectId id) const;
  // The centre's recorded path in world space (empty for still or driven objects).
  std::span<const glm::vec2> path(ObjectId id) const;
  // The control point (slow_in_out.control_point on the path).
  ControlPoint control_point(ObjectId id) const;
  // The loop phase τ ∈ [0,1) and arc-length parameter u of the last internal step.
  float phase(ObjectId id) const;
  float path_parameter(ObjectId id) const;
  // Settings as last set (nullptr if invalid).
  const AmplifierSettings* amplifiers(ObjectId id) const;
  const SolverSettings* solver(ObjectId id) const;
  const Motion* motion(ObjectId id) const;
  // Calls `draw` for every live object. O(nodes + points).
  void debug_draw(DebugDraw& draw) const;

  const WorldSettings& settings() const;
  const StepStats& stats() const;
  // The clock: the sum of the dt given to step(), less any dropped time. The outputs show this
  // moment. O(1).
  double time() const;

  struct Impl;

 private:
  Impl* impl_;
};

}  // namespace toonamp
