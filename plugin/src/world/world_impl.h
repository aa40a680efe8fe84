#pragma once
// Internal: what a World holds (its memory, the object slots, the tables objects of one size
// share) and the jobs its API hands off, each in its own file:
//   build_object.cpp  building an object from its description
//   step.cpp          one internal step of one object, stage by stage
//   outputs.cpp       the outputs a step leaves to be read
// world.cpp keeps the API, the slots and the clock.

#include <cstdint>
#include <memory>
#include <memory_resource>
#include <utility>
#include <vector>

#include "../memory.h"
#include "object.h"
#include "toonamp/world.h"

namespace toonamp {

struct World::Impl {
  using Object = detail::Object;
  using ObjectPtr = detail::PoolPtr<Object>;

  // A world's Impl lives in the memory its settings name (the host's, or huge_page_memory()), as
  // everything it holds lives in `memory` over it. Allocates; throws std::bad_alloc from there.
  static Impl* make(const WorldSettings& settings);
  // Destroys `impl` (made by make) and gives its memory back. No allocation.
  static void destroy(Impl* impl);
  explicit Impl(const WorldSettings& settings);

  // Before everything that holds memory: destroyed after it.
  detail::WorldMemory memory;
  std::pmr::memory_resource* mem() { return memory.resource(); }
  ObjectPtr new_object() { return detail::make_in<Object>(mem(), mem()); }

  WorldSettings settings;
  // Slow-in/out's tables, each shared by the objects whose settings make it (those with none
  // wait for the next new one). Before the slots: the objects let go of them first.
  std::pmr::vector<detail::PoolPtr<detail::SharedTiming>> timings{mem()};
  std::pmr::vector<ObjectPtr> slots{mem()};
  std::pmr::vector<std::uint32_t> free_slots{mem()};
  std::pmr::vector<ObjectId> order{mem()};  // parents before children
  // rebuild_order()'s scratch. Both it and `order` have room for every slot (place() sees to it),
  // so changing the order never allocates.
  std::pmr::vector<std::pair<int, std::uint32_t>> order_scratch{mem()};
  double clock = 0.0;
  StepStats stats;

  // Follow-through's solver scratch, one per lattice size: objects are stepped one at a time, so
  // 100 objects share one set of buffers that stays in the cache instead of 100 cold ones.
  std::pmr::vector<detail::PoolPtr<ShapeMatcher>> matchers{mem()};
  ShapeMatcher* matcher_for(const LatticeGrid& g);
  // What the objects of one lattice size share, as they are stepped one at a time (so it stays in
  // the cache): which nodes are a cell's top-left corner (read every step), and the goal shape, the
  // targets a step builds and its dynamics read (written whole before it is read: no state).
  struct SizeTables {
    int nx, ny;
    detail::PoolPtr<std::pmr::vector<float>> cell_valid, targets;
  };
  std::pmr::vector<SizeTables> size_tables{mem()};
  const SizeTables& tables_for(const LatticeGrid& g);
  // The lattice guard's scratch, two floats per node of the largest lattice, and the outputs'
  // bilinear coefficients, eight floats per cell of the largest (both grown at creation; one
  // object at a time uses them).
  std::pmr::vector<float> release_scratch{mem()};
  std::pmr::vector<float> coeff_scratch{mem()};
  // Staging's scratch for ordering its candidates, as long as the longest boundary (grown at
  // creation; one object at a time records).
  std::pmr::vector<std::uint64_t> staging_order{mem()};

  Object* get(ObjectId id) {
    if (!id || id.index >= slots.size()) return nullptr;
    Object* o = slots[id.index].get();
    return o && o->alive && o->generation == id.generation ? o : nullptr;
  }
  const Object* get(ObjectId id) const { return const_cast<Impl*>(this)->get(id); }
  float h() const { return settings.fixed_dt; }
  // Puts a built object in a free slot (its generation one on) or a new one, writes its rest
  // outputs and returns its handle.
  ObjectId place(ObjectPtr o);
  // The step order: parents before children.
  void rebuild_order();

  // build_object.cpp: the box [lo, hi] around the strokes (with their widths) and the sprite, or
  // kInvalidArgument naming the first point that is not finite. O(points).
  static Status box(const ObjectDesc& desc, glm::vec2& lo, glm::vec2& hi);
  // Fills `o` from `desc` (whose box, [lo, hi], is already checked), ready to
  // step. Fails only as bake_motion does. Allocates; O(points + nodes).
  Status build(const ObjectDesc& desc, glm::vec2 lo, glm::vec2 hi, Object& o);
  // The recorded centre path the debug view shows (empty unless recorded). Allocates.
  static void record_path(Object& o);
  // A driven object's history of centre positions, made when it first becomes driven (and kept
  // after). Allocates the first time.
  static void make_history(Object& o);
  // Takes new amplifier settings, keeping the object where it is on its path.
  void apply_amplifiers(Object& o, const AmplifierSettings& a);
  // A hold on a table equal to `table` (bit for bit): one the world has, or a new one. Allocates
  // only for a new one; O(tables).
  detail::TimingHold share_timing(const TimingTable& table);
  // The timing `o` reads, for its settings and motion: slow-in/out's (shared) where it times a
  // recording, else the recording's own (baked again where it was let go). Allocates.
  void fit_timing(Object& o);

  // step.cpp: one internal step of h seconds, ending at time t (s, on the world's clock; a
  // driven object takes the game's transform at t). keep_previous: copy the state before this
  // step to prev_x/prev_y (the outputs interpolate from it when a step() call ends between two
  // internal steps).
  void step_object(Object& o, float h, double t, bool keep_previous);

  // world.cpp: takes the game's transform given since the last step() call (driven objects), at
  // the start of the call, after the clock moved on. O(1).
  void take_sample(Object& o);

  // teleport.cpp: moves a driven object's whole state (nodes, velocities, the last targets,
  // history, trails, the frames its outputs interpolate in) rigidly to the game's transform
  // `game` (about the rest centre), which it then holds from the clock's time on: nothing smears
  // and no trail crosses the jump. O(nodes + trail points).
  void jump_to(Object& o, const Rigid2& game);
  // The rest shape in the object's present frame, with no velocity, and the amplifiers' memory
  // of the motion (follow-through, trails, a driven anticipation, an impact, the history)
  // cleared. O(nodes).
  void rest_in_place(Object& o);

  // outputs.cpp: the outputs at `alpha` of the way from the last internal step but one to the last.
  void write_outputs(Object& o, float alpha);
  // The object with its outputs up to date (they are written on the first read after a step).
  const Object* ready(ObjectId id) const {
    const Object* o = get(id);
    if (o && o->outputs_stale) {
      Object& m = const_cast<Object&>(*o);
      const_cast<Impl*>(this)->write_outputs(m, m.output_alpha);
      m.outputs_stale = false;
    }
    return o;
  }
};

}  // namespace toonamp
