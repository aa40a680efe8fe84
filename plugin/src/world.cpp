// The world and THE per-frame flow (docs/ARCHITECTURE.md): for every object each internal step runs
//
//   inputs → timing → rigid frame → goal shape → dynamics → (bookkeeping)
//
// top to bottom in step_object() below, each stage calling the amplifiers that act in it; the
// outputs (deformed strokes, sprite mesh, line of action, trails) are written once per step()
// call by write_outputs().
// Before any #include, so inline helpers from headers get the same options (else GCC will not
// inline them into the hot loops). See simd.h.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("O3", "no-trapping-math")
#endif

#include "toonamp/world.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <memory>
#include <memory_resource>
#include <new>
#include <span>
#include <string>

#include "baked_motion.h"
#include "goal_shape.h"
#include "lattice_kernels.h"
#include "numeric.h"
#include "simd.h"
#include "toonamp/embedding.h"

#if defined(__linux__)
#include <sys/mman.h>
#endif


namespace toonamp {
namespace {

using detail::BakedMotion;

// Rounds of releasing a thin cell's free nodes before the whole lattice takes its goal shape: the
// first part of the way (a squeeze, as when a jelly lands: no pop), the others to the targets (a
// goal that jumped). The benchmark's 1000 small objects on a tight path need up to 9 (with 8: 17
// whole-lattice snaps in 270 steps); 16 leaves room.
constexpr int kReleaseRounds = 16;
constexpr float kMinTargetRatio = 0.05f; // the goal shape never asks for a cell thinner than this
constexpr int kHistory = 64;             // driven objects: centre positions remembered

// Memory in 2 MB chunks that the kernel may back with huge pages (a hint; without it, plain
// pages): a world of a thousand small objects otherwise spreads their state over thousands of
// 4 KB pages, and most first touches in a step are TLB misses.
class HugeChunks final : public std::pmr::memory_resource {
  static constexpr std::size_t kChunk = std::size_t(2) << 20;
  void* do_allocate(std::size_t bytes, std::size_t align) override {
    const std::size_t size = (bytes + kChunk - 1) / kChunk * kChunk;
    void* p = std::aligned_alloc(std::max(align, kChunk), size);
    if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    madvise(p, size, MADV_HUGEPAGE);
#endif
    return p;
  }
  void do_deallocate(void* p, std::size_t, std::size_t) override { std::free(p); }
  bool do_is_equal(const std::pmr::memory_resource& o) const noexcept override { return this == &o; }
};

struct Object {
  explicit Object(std::pmr::memory_resource* memory)
      : node_block(AlignedAllocator<float, 64>(memory)), follow(memory), staging(memory) {}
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
  // object rather than a dozen scattered arrays, and full vectors load from one line.
  AlignedFloats node_block;  // (from the world's pool, as follow-through's arrays)
  std::span<float> tx, ty, x, y, vx, vy, rest_x, rest_y, prev_x, prev_y, out_x, out_y;
  const float* cell_valid = nullptr;  // 1 where a node is a cell's top-left corner (shared per size)
  std::vector<NodeRole> roles, roles_eff;
  bool roles_dirty = true;           // roles_eff must be rebuilt (painting, switches)
  bool roles_arcs = false, roles_follow = false;  // what roles_eff was built for
  std::vector<std::uint8_t> solid;
  Embedding stroke_embedding, sprite_embedding;
  std::vector<std::size_t> stroke_offset;
  std::vector<glm::vec2> sprite_uv;
  std::vector<std::uint32_t> used_cells;  // cells the strokes and the sprite are embedded in
  FollowThroughContext follow;
  AnticipationContext anticipation;
  StagingContext staging;

  // State (the node arrays above).
  double phase = 0.0;  // loop phase τ ∈ [0,1)
  float u = 0.f;       // arc-length parameter of the last step
  Rigid2 lock{};       // secondary motion: the parent node's frame
  glm::vec2 tangent{1.f, 0.f};  // own motion direction (before the lock)
  glm::vec2 centre{0.f}, centre_prev{0.f};
  float speed = 0.f;
  bool stepped = false;
  bool goal_folded = false;  // the goal-shape guard had to blend last step

  // Driven mode.
  Rigid2 driven_from{}, driven_to{}, driven_now{};
  glm::vec2 driven_velocity{0.f};
  std::vector<glm::vec2> history;  // ring of centre positions, one per internal step
  std::vector<float> history_arc;  // scratch: arc length back from now
  int history_head = 0, history_count = 0;

  // Secondary motion.
  ObjectId parent{};
  int parent_node = -1;

  // Scratch.
  std::vector<float> coeffs;

  // Outputs (out_x, out_y above).
  std::vector<glm::vec2> stroke_out, sprite_out, line_out, path_out, trail_points;
  std::vector<Trail> trails_out;
  int trail_count = 0;
  bool outputs_stale = false;  // written lazily, on the first read after a step
  float output_alpha = 1.f;

  // The tables (kilobytes each, a few entries read per step) after everything else, so the
  // fields every step reads share few cache lines.
  BakedMotion baked;
  TimingTable slow_table = uniform_timing();
  SquashStretchContext squash;
  std::vector<Stroke> strokes;
  std::optional<SpriteDesc> sprite;
  Motion motion;

  bool recorded() const {
    return baked.kind == MotionKind::kTranslation || baked.kind == MotionKind::kRotation;
  }
  bool driven() const { return baked.kind == MotionKind::kDriven; }
  std::size_t n() const { return std::size_t(grid.node_count()); }
  std::size_t mid() const { return std::size_t(grid.index(grid.nx / 2, grid.ny / 2)); }
  const TimingTable& timing() const { return amps.slow_in_out.enabled ? slow_table : baked.recorded; }
};

// Timing stage for a recorded motion: phase τ → (anticipation) → (slow-in/out or the recording's
// own timing) → u.
struct Timing {
  float u = 0.f, pull = 0.f;
};
Timing timing_at(const Object& o, float tau) {
  const anticipation::Phase p = anticipation::timing(o.amps.anticipation, tau);
  return {o.timing().u_at(p.tau_action), o.amps.anticipation.enabled ? p.pull : 0.f};
}

// The inverse, for switching settings without a jump: the phase at which the path is at u.
double phase_for(const Object& o, float u) {
  const float tau_action = o.timing().tau_at(u);
  const AnticipationSettings& a = o.amps.anticipation;
  const float lead = a.enabled && std::isfinite(a.lead) ? std::clamp(a.lead, 0.f, 0.9f) : 0.f;
  return std::min(double(lead) + double(tau_action) * (1.0 - double(lead)), 1.0 - 1e-9);
}

// The centre's path for arcs and the time warp, from the recording.
class RecordedPath final : public CentrePath {
 public:
  // u: where the object is now, timing_at(o, phase).u.
  RecordedPath(const Object& o, float u, const Rigid2& pre) : o_(o), u_(u), pre_(pre) {}
  glm::vec2 at_arc(float sigma) const override {
    const float l = o_.baked.length;
    return apply(pre_, detail::centre_at(o_.baked, l > 1e-4f ? u_ + sigma / l : u_));
  }
  void along(int first, float step, std::span<glm::vec2> out) const override {
    const float l = o_.baked.length;
    for (std::size_t k = 0; k < out.size(); ++k) {
      const float sigma = float(first + int(k)) * step;
      out[k] = apply(pre_, detail::centre_at(o_.baked, l > 1e-4f ? u_ + sigma / l : u_));
    }
  }
  glm::vec2 at_time(float dt) const override {
    if (dt == 0.f) return apply(pre_, detail::centre_at(o_.baked, u_));  // u_ is timing_at(phase).u
    double tau = o_.phase + double(dt) / double(o_.baked.period);
    tau = o_.baked.closed ? tau - std::floor(tau) : std::clamp(tau, 0.0, 1.0);
    return apply(pre_, detail::centre_at(o_.baked, timing_at(o_, float(tau)).u));
  }

 private:
  const Object& o_;
  float u_;
  Rigid2 pre_;
};

// The centre's path for a driven object: ahead along the current velocity, behind from history.
class DrivenPath final : public CentrePath {
 public:
  DrivenPath(const Object& o, glm::vec2 now, float h) : o_(o), now_(now), h_(h) {}
  glm::vec2 at_arc(float sigma) const override {
    if (sigma >= 0.f || o_.history_count < 2) return now_ + sigma * o_.tangent;
    // history_arc[k]: arc length from now back to the k-th newest sample (filled per step).
    const float want = -sigma;
    const int count = o_.history_count;
    int lo = 0, hi = count - 1;
    if (want >= o_.history_arc[std::size_t(hi)]) {
      const glm::vec2 last = sample(hi), before = sample(std::max(hi - 1, 0));
      const glm::vec2 dir = detail::safe_normalize(last - before, -o_.tangent);
      return last + (want - o_.history_arc[std::size_t(hi)]) * dir;
    }
    while (hi - lo > 1) {
      const int m = (lo + hi) / 2;
      (o_.history_arc[std::size_t(m)] <= want ? lo : hi) = m;
    }
    const float a = o_.history_arc[std::size_t(lo)], b = o_.history_arc[std::size_t(hi)];
    const float f = b - a > 1e-9f ? (want - a) / (b - a) : 0.f;
    return sample(lo) + f * (sample(hi) - sample(lo));
  }
  glm::vec2 at_time(float dt) const override {
    if (dt >= 0.f || o_.history_count < 2) return now_ + dt * o_.driven_velocity;
    const float back = std::min(-dt / h_, float(o_.history_count - 1));
    const int k = std::min(int(back), o_.history_count - 2);
    const float f = back - float(k);
    return sample(k) + f * (sample(k + 1) - sample(k));
  }

 private:
  glm::vec2 sample(int k) const {  // k-th newest (0 = now)
    return o_.history[std::size_t((o_.history_head - k + kHistory) % kHistory)];
  }
  const Object& o_;
  glm::vec2 now_;
  float h_;
};

// No follow-through: the lattice takes the goal shape; velocities follow from the move.
TOONAMP_CLONES void take_targets(const float* __restrict tx, const float* __restrict ty, float* __restrict x,
                                 float* __restrict y, float* __restrict vx, float* __restrict vy, std::size_t n,
                                 float inv_h) {
  for (std::size_t i = 0; i < n; ++i) {
    vx[i] = (tx[i] - x[i]) * inv_h;
    vy[i] = (ty[i] - y[i]) * inv_h;
    x[i] = tx[i];
    y[i] = ty[i];
  }
}

// t = b + λ·(t − b) in place, with b the rest shape carried by `frame` (the goal-shape guard's
// blend).
TOONAMP_CLONES void blend_toward_rest(const Rigid2& frame, float lambda, const float* __restrict rx,
                                      const float* __restrict ry, float* __restrict tx, float* __restrict ty,
                                      std::size_t n) {
  const detail::Transform place(frame);
  const float c = place.c, s = place.s, ox = place.t.x, oy = place.t.y;
  for (std::size_t i = 0; i < n; ++i) {
    const float bx = c * rx[i] - s * ry[i] + ox, by = s * rx[i] + c * ry[i] + oy;
    tx[i] = bx + lambda * (tx[i] - bx);
    ty[i] = by + lambda * (ty[i] - by);
  }
}

Rigid2 lerp_frame(const Rigid2& a, const Rigid2& b, float t) {
  return {a.angle + t * (b.angle - a.angle), a.translation + t * (b.translation - a.translation)};
}

bool finite_frame(const Rigid2& f) {
  return std::isfinite(f.angle) && std::isfinite(f.translation.x) && std::isfinite(f.translation.y);
}

// Cache hints while one object steps: with many objects each table lookup of a step (timing,
// path, profile) is a miss to memory, and each depends on the one before (phase → u → path), so
// they cannot overlap by themselves. Two objects ahead the fields these addresses come from, one
// object ahead the table entries (its fields are in by then). Hints only.
void prefetch_fields(const Object& o) {
  // Every field before the outputs (settings, grid, node spans, the amplifiers' contexts, the
  // state: some of each is read in every step), then the tables' first lines.
  const char* b = reinterpret_cast<const char*>(&o);
  const char* e = reinterpret_cast<const char*>(&o.stroke_out);
  for (; b < e; b += 64) __builtin_prefetch(b, 0, 3);
  for (const void* p : {static_cast<const void*>(&o.baked), static_cast<const void*>(&o.slow_table),
                        static_cast<const void*>(&o.squash)})
    __builtin_prefetch(p, 0, 3);
}
void prefetch_tables(const Object& o, float h) {
  // The cache lines of `table` (entries of `size` bytes sampled over [0, 1]) within `reach`
  // entries of parameter `at`.
  const auto around = [](const void* table, std::size_t size, int samples, double at, int reach) {
    const int i = std::clamp(int(at * double(samples - 1)), 0, samples - 1);
    const char* base = static_cast<const char*>(table);
    for (int k = std::max(i - reach, 0); k <= std::min(i + reach, samples - 1); k += int(64 / size))
      __builtin_prefetch(base + std::size_t(k) * size, 0, 3);
  };
  // Staging writes one line of its history per step, and its per-trail counts.
  const StagingContext& st = o.staging;
  if (st.capacity > 0 && !st.history.empty()) {
    __builtin_prefetch(&st.history[std::size_t((st.head + 1) % st.capacity) * std::size_t(kMaxTrails)], 1, 3);
    __builtin_prefetch(st.count.data(), 1, 3);
    __builtin_prefetch(st.source.data(), 0, 3);
  }
  if (!o.recorded()) return;
  // The timing table where the next step reads it: at the phase as anticipation maps it (its lead
  // moves the lookup up to a fifth of the table away from the phase itself).
  double phase = o.phase + double(h) / double(o.baked.period);
  phase -= std::floor(phase);
  const float tau = anticipation::timing(o.amps.anticipation, float(phase)).tau_action;
  around(o.timing().u_of_tau.data(), sizeof(float), TimingTable::kSamples, double(tau), 16);
  // The path around where the object is (arcs reaches half the lattice's width either way).
  const float reach = o.baked.length > 1e-4f ? 0.5f * float(o.grid.nx) * o.grid.cell_size / o.baked.length : 0.f;
  const int entries = int(std::min(reach, 1.f) * float(BakedMotion::kSamples - 1)) + 8;
  around(o.baked.offset.data(), sizeof(glm::vec2), BakedMotion::kSamples, double(o.u), entries);
  around(o.squash.table.values.data(), sizeof(float), ProfileTable::kSamples, double(o.u), 16);
}

// Moves the dynamic state rigidly by `d` (a loop that jumps back to its start).
void shift_state(Object& o, const Rigid2& d) {
  const float c = std::cos(d.angle), s = std::sin(d.angle);
  const detail::Transform move(d);
  for (std::size_t i = 0; i < o.n(); ++i) {
    const glm::vec2 p = move({o.x[i], o.y[i]}), q = move({o.prev_x[i], o.prev_y[i]});
    o.x[i] = p.x, o.y[i] = p.y, o.prev_x[i] = q.x, o.prev_y[i] = q.y;
    const float vx = o.vx[i], vy = o.vy[i];
    o.vx[i] = c * vx - s * vy, o.vy[i] = s * vx + c * vy;
  }
  // The last targets too: follow-through's frame velocity (targets minus last targets) must not
  // see the jump.
  if (o.follow.primed)
    for (std::size_t i = 0; i < o.n(); ++i) {
      const glm::vec2 t = move({o.follow.last_tx[i], o.follow.last_ty[i]});
      o.follow.last_tx[i] = t.x, o.follow.last_ty[i] = t.y;
    }
  o.centre_prev = apply(d, o.centre_prev);
  staging::shift(o.staging, d);
}

}  // namespace

// Objects live in the world's pool (see HugeChunks), and so do their node arrays.
struct ObjectDelete {
  std::pmr::memory_resource* from = nullptr;
  void operator()(Object* o) const {
    o->~Object();
    from->deallocate(o, sizeof(Object), alignof(Object));
  }
};
using ObjectPtr = std::unique_ptr<Object, ObjectDelete>;

struct World::Impl {
  // Before the objects: destroyed after them.
  HugeChunks huge;
  std::pmr::monotonic_buffer_resource chunks{std::size_t(2) << 20, &huge};
  std::pmr::unsynchronized_pool_resource pool{{0, 64 * 1024}, &chunks};
  ObjectPtr new_object() {
    return ObjectPtr(new (pool.allocate(sizeof(Object), alignof(Object))) Object(&pool), ObjectDelete{&pool});
  }

  WorldSettings settings;
  std::vector<ObjectPtr> slots;
  std::vector<std::uint32_t> free_slots;
  std::vector<ObjectId> order;  // parents before children
  double clock = 0.0;
  StepStats stats;
  // Follow-through's solver scratch, one per lattice size: objects are stepped one at a time, so
  // 100 objects share one set of buffers that stays in the cache instead of 100 cold ones.
  std::vector<std::unique_ptr<ShapeMatcher>> matchers;

  // Which nodes are a cell's top-left corner, one table per lattice size (read every step: shared,
  // it stays in the cache).
  std::vector<std::pair<std::pair<int, int>, std::unique_ptr<std::vector<float>>>> valid_tables;
  const float* cell_valid_for(const LatticeGrid& g) {
    for (const auto& [size, t] : valid_tables)
      if (size == std::pair(g.nx, g.ny)) return t->data();
    auto t = std::make_unique<std::vector<float>>(std::size_t(g.node_count()), 0.f);
    for (int j = 0; j + 1 < g.ny; ++j)
      for (int i = 0; i + 1 < g.nx; ++i) (*t)[std::size_t(g.index(i, j))] = 1.f;
    valid_tables.emplace_back(std::pair(g.nx, g.ny), std::move(t));
    return valid_tables.back().second->data();
  }

  // The lattice guard's scratch, two floats per node of the largest lattice (grown at creation).
  std::vector<float> release_scratch;

  ShapeMatcher* matcher_for(const LatticeGrid& g) {
    for (const auto& m : matchers)
      if (m->nx() == g.nx && m->ny() == g.ny) return m.get();
    matchers.push_back(std::make_unique<ShapeMatcher>());
    matchers.back()->resize(g.nx, g.ny);
    return matchers.back().get();
  }

  Object* get(ObjectId id) {
    if (!id || id.index >= slots.size()) return nullptr;
    Object* o = slots[id.index].get();
    return o && o->alive && o->generation == id.generation ? o : nullptr;
  }
  const Object* get(ObjectId id) const { return const_cast<Impl*>(this)->get(id); }
  float h() const { return settings.fixed_dt; }

  void rebuild_order();
  // keep_previous: copy the state before this step to prev_x/prev_y (the outputs interpolate
  // from it when a step() call ends between two internal steps).
  void step_object(Object& o, float h, float driven_t, bool keep_previous);
  void guard_targets(Object& o, const Rigid2& frame);
  void guard_lattice(Object& o, const Rigid2& frame);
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
  void apply_amplifiers(Object& o, const AmplifierSettings& a);
};

// ---------------------------------------------------------------------------------------------
// The per-step flow of one object.

void World::Impl::step_object(Object& o, float h, float driven_t, bool keep_previous) {
  const std::size_t n = o.n();
  const AmplifierSettings& amps = o.amps;
  if (keep_previous) {
    std::copy(o.x.begin(), o.x.end(), o.prev_x.begin());
    std::copy(o.y.begin(), o.y.end(), o.prev_y.begin());
  }

  // 1. Inputs: the game's transform for this sub-step (driven), the parent's lock.
  if (o.driven()) o.driven_now = lerp_frame(o.driven_from, o.driven_to, driven_t);
  Rigid2 lock{};
  if (amps.secondary_motion.enabled && o.parent_node >= 0) {
    if (const Object* p = get(o.parent)) lock = secondary_motion::node_frame(p->grid, p->x, p->y, o.parent_node);
  }

  // 2. Timing: loop phase → anticipation → slow-in/out → u.
  float pull = 0.f;
  bool wrapped = false;
  if (o.recorded()) {
    o.phase += double(h) / double(o.baked.period);
    if (o.phase >= 1.0) {
      o.phase -= std::floor(o.phase);
      wrapped = true;
    }
    const Timing t = timing_at(o, float(o.phase));
    o.u = t.u;
    pull = t.pull;
  } else if (amps.anticipation.enabled) {
    pull = anticipation::advance(o.anticipation, h);
  }

  // 3. Rigid frame: the recorded or driven transform, preceded by the anticipation pull-back.
  Rigid2 own{};
  glm::vec2 turn_pivot = o.baked.pivot;
  if (o.recorded()) {
    own = detail::frame_at(o.baked, o.u);
    o.tangent = detail::tangent_at(o.baked, o.u, o.tangent);
    if (wrapped && !o.baked.closed) {
      // An open loop jumps back to its start: carry the lattice along so nothing springs.
      const Rigid2 jump = compose(own, inverse(detail::frame_at(o.baked, 1.f)));
      shift_state(o, compose(lock, compose(jump, inverse(o.lock))));
    }
  } else if (o.driven()) {
    own = o.driven_now;
    const glm::vec2 c = apply(own, o.grid.centre());
    if (o.stepped) {
      const glm::vec2 v = (c - o.history[std::size_t(o.history_head)]) / h;
      o.driven_velocity += 0.35f * (v - o.driven_velocity);  // light smoothing of the game's input
    }
    o.tangent = detail::safe_normalize(o.driven_velocity, o.tangent);
    o.history_head = (o.history_head + 1) % kHistory;
    o.history[std::size_t(o.history_head)] = c;
    o.history_count = std::min(o.history_count + 1, kHistory);
    turn_pivot = c;
  }
  Rigid2 pre{};
  if (amps.anticipation.enabled && pull > 0.f) {
    const bool turning = o.recorded() ? o.baked.kind == MotionKind::kRotation : o.anticipation.trigger_turn != 0.f;
    const glm::vec2 dir = o.recorded() ? o.baked.start_direction : o.anticipation.trigger_direction;
    const float turn = o.recorded() ? o.baked.start_turn : o.anticipation.trigger_turn;
    pre = anticipation::pullback(amps.anticipation, pull, o.size, dir, turning ? turn : 0.f, turn_pivot);
  }
  const Rigid2 frame = compose(pre, own);
  const glm::vec2 centre = apply(frame, o.grid.centre());

  // 4. Goal shape: the rest shape in the frame, bent and scaled by the amplifiers, in one pass
  // over the nodes (goal_shape.h): the rigid frame, anticipation and arcs as column lines, then
  // per node the time warp, squash & stretch and the secondary-motion lock.
  detail::GoalColumns cols;
  detail::rigid_columns(o.grid, frame, cols);
  if (amps.anticipation.enabled)
    anticipation::add_columns(amps.anticipation, o.anticipation, o.grid, frame, pull, cols);
  if (o.driven()) {
    for (int k = 0; k < o.history_count; ++k) {  // arc lengths back from now, for DrivenPath
      const auto at = [&](int j) { return o.history[std::size_t((o.history_head - j + kHistory) % kHistory)]; };
      o.history_arc[std::size_t(k)] = k == 0 ? 0.f : o.history_arc[std::size_t(k - 1)] + glm::length(at(k) - at(k - 1));
    }
  }
  const RecordedPath recorded_path(o, o.u, pre);
  const DrivenPath driven_path(o, centre, h);
  const CentrePath& path = o.driven() ? static_cast<const CentrePath&>(driven_path) : recorded_path;
  const bool moving = o.recorded() || o.driven();
  if (amps.arcs.enabled && moving) arcs::add_columns(amps.arcs, o.grid, frame, o.tangent, path, cols);
  detail::NodeStages stages;
  if (moving && time_warp::active(amps.time_warp, amps.arcs.enabled, amps.slow_in_out.enabled,
                                  amps.squash_stretch.enabled)) {
    float lo, hi;
    detail::projection_range(o.grid, cols, o.tangent, lo, hi);
    stages.warp = time_warp::prepare(amps.time_warp, o.tangent, path, lo, hi, stages.w);
  }
  if (amps.squash_stretch.enabled && moving) {
    const float v = o.recorded() ? squash_stretch::amount(amps.squash_stretch, o.squash, o.u)
                                 : squash_stretch::amount_driven(amps.squash_stretch, glm::length(o.driven_velocity));
    stages.squash = squash_stretch::matrix(v, o.tangent, stages.m00, stages.m01, stages.m11);
    stages.centre = centre;
  }
  if (amps.secondary_motion.enabled && o.parent_node >= 0) {
    const detail::Transform turn(lock);
    stages.lock = true;
    stages.c = turn.c, stages.s = turn.s, stages.t = turn.t;
  }
  detail::fill_goal(o.grid, cols, stages, o.tx.data(), o.ty.data());
  o.lock = lock;
  // The rigid frame and squash & stretch cannot fold a cell; bending amplifiers can.
  const bool may_fold = (amps.arcs.enabled || (amps.anticipation.enabled && pull > 0.f) ||
                         time_warp::active(amps.time_warp, amps.arcs.enabled, amps.slow_in_out.enabled,
                                           amps.squash_stretch.enabled)) && moving;
  if (may_fold) guard_targets(o, compose(lock, frame));

  // 5. Dynamics: follow-through over the goal shape, or the goal shape itself.
  const bool arcs_rigid = amps.arcs.enabled && moving, follow = amps.follow_through.enabled;
  if (o.roles_dirty || arcs_rigid != o.roles_arcs || follow != o.roles_follow) {
    std::copy(o.roles.begin(), o.roles.end(), o.roles_eff.begin());
    if (arcs_rigid) arcs::mark_line_of_action(o.grid, o.roles_eff);
    if (follow) follow_through::ensure_anchor(o.grid, o.roles_eff);
    o.roles_dirty = false;
    o.roles_arcs = arcs_rigid;
    o.roles_follow = follow;
    o.follow.roles_changed = true;
  }
  int bad_cells = 0;
  if (follow) {
    bad_cells = follow_through::step(amps.follow_through, o.solver, o.grid, o.size, h,
                                     LatticeNodes{o.x, o.y, o.vx, o.vy, o.tx, o.ty, o.rest_x, o.rest_y, o.roles_eff},
                                     o.follow);
  } else {
    o.follow.primed = false;
    o.follow.areas_valid = false;
    take_targets(o.tx.data(), o.ty.data(), o.x.data(), o.y.data(), o.vx.data(), o.vy.data(), n, 1.f / h);
  }
  // Kinematic nodes on checked targets cannot fold; dynamics report their own thin cells.
  if (bad_cells > 0) {
    guard_lattice(o, compose(lock, frame));
    o.follow.areas_valid = false;
  }

  // 6. Bookkeeping: the centre's speed (staging threshold) and the trails' history.
  const glm::vec2 c{o.tx[o.mid()], o.ty[o.mid()]};
  if (o.stepped && !wrapped) o.speed = glm::length(c - o.centre_prev) / h;
  if (!std::isfinite(o.speed)) o.speed = 0.f;
  o.centre_prev = o.centre = c;
  o.stepped = true;
  if (amps.staging.enabled)
    staging::record(amps.staging, o.grid, o.x, o.y, compose(lock, frame), rotate(lock, o.tangent), o.speed,
                    o.staging);
}

// The goal shape must itself be a valid lattice; where an amplifier folds it (arcs on a hairpin
// path, a pose drawn back on itself), its bending is reduced until no cell is thinner than
// kMinTargetRatio. The rigid frame of the rest shape is always valid.
void World::Impl::guard_targets(Object& o, const Rigid2& frame) {
  // A goal that did not fold last step seldom folds now: count first, the cheap check. One that
  // did goes straight to the estimate, which also answers for the goal itself (λ = 1).
  if (!o.goal_folded &&
      detail::count_thin_cells(o.grid, o.tx.data(), o.ty.data(), o.cell_valid, kMinTargetRatio) == 0)
    return;
  // Bending λ = 1, ½, ¼, … 2⁻¹¹, then 0 (the rest shape). Each cell's area is quadratic in λ, so
  // one pass tells which of the first blends unfold every cell: start there, and count again
  // unless the margin is clear. Each blend is relative to the last one.
  const detail::Transform place(frame);
  bool sure = false;
  const int skip = detail::first_unfolded_blend(o.grid, place.c, place.s, o.tx.data(), o.ty.data(), o.cell_valid,
                                                kMinTargetRatio, sure);
  // (Coming from the count, the goal folds: then λ = 1 is not an answer even if estimated so.)
  if (skip == 0 && o.goal_folded &&
      (sure || detail::count_thin_cells(o.grid, o.tx.data(), o.ty.data(), o.cell_valid, kMinTargetRatio) == 0)) {
    o.goal_folded = false;
    return;
  }
  ++stats.guard_events;
  ++stats.goal_blends;
  o.goal_folded = true;
  float lambda = 1.f, applied = 1.f;
  for (int attempt = 1; attempt <= 12; ++attempt) {
    lambda = attempt == 12 ? 0.f : lambda * 0.5f;
    if (attempt < skip) continue;
    blend_toward_rest(frame, lambda / applied, o.rest_x.data(), o.rest_y.data(), o.tx.data(), o.ty.data(), o.n());
    applied = lambda;
    if ((attempt == skip && sure) ||
        detail::count_thin_cells(o.grid, o.tx.data(), o.ty.data(), o.cell_valid, kMinTargetRatio) == 0)
      return;
  }
}

// The hard inversion guarantee (never a NaN, never an inverted cell): if the
// dynamics left a cell thinner than kMinCellAreaRatio, its free nodes move toward their targets,
// first part of the way, then in later rounds all of it for the cells still or newly thin (the
// fix stays local); if that is not enough, the whole lattice takes the goal shape; as a last
// resort the rigid frame of the rest shape (stationary nodes give way for that step).
void World::Impl::guard_lattice(Object& o, const Rigid2& frame) {
  const auto thin = [&] {
    return detail::count_thin_cells(o.grid, o.x.data(), o.y.data(), o.cell_valid, kMinCellAreaRatio);
  };
  const std::size_t n = o.n();
  const float limit = kMinCellAreaRatio * o.grid.cell_size * o.grid.cell_size;
  const float want = 0.5f * (kMinCellAreaRatio + kMinTargetRatio) * o.grid.cell_size * o.grid.cell_size;
  // Each round counts the thin cells before it repairs them: the first round is also the check.
  // (Follow-through's kind array holds the roles as 0 passive, 1 rigid, 2 stationary.)
  for (int round = 0; round < kReleaseRounds; ++round) {
    const auto how = round == 0 ? detail::Release::kPartOfTheWay : detail::Release::kToTargets;
    if (detail::release_thin_cells(o.grid, how, limit, want, o.cell_valid, o.follow.kind.data(), o.tx.data(),
                                   o.ty.data(), o.x.data(), o.y.data(), o.vx.data(), o.vy.data(),
                                   release_scratch.data()) == 0)
      return;
    if (round == 0) ++stats.guard_events, ++stats.lattice_repairs;
  }
  if (thin() == 0) return;
  ++stats.lattice_snaps;
  for (std::size_t i = 0; i < n; ++i) o.x[i] = o.tx[i], o.y[i] = o.ty[i], o.vx[i] = o.vy[i] = 0.f;
  if (thin() == 0) return;
  const detail::Transform place(frame);
  for (std::size_t i = 0; i < n; ++i) {
    const glm::vec2 b = place({o.rest_x[i], o.rest_y[i]});
    o.x[i] = b.x, o.y[i] = b.y;
  }
  if (thin() == 0) return;
  std::copy(o.rest_x.begin(), o.rest_x.end(), o.x.begin());
  std::copy(o.rest_y.begin(), o.rest_y.end(), o.y.begin());
}

// Output stage: the lattice between the last two internal steps, strokes and sprite through the
// embedding, the line of action, the trails.
void World::Impl::write_outputs(Object& o, float alpha) {
  const std::size_t n = o.n();
  if (alpha >= 1.f) {  // at a step: prev_x/prev_y may be older (see World::step)
    std::copy(o.x.begin(), o.x.end(), o.out_x.begin());
    std::copy(o.y.begin(), o.y.end(), o.out_y.begin());
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      o.out_x[i] = o.prev_x[i] + alpha * (o.x[i] - o.prev_x[i]);
      o.out_y[i] = o.prev_y[i] + alpha * (o.y[i] - o.prev_y[i]);
    }
  }
  // Interpolating two valid lattices can fold a cell that turned fast (a spike, a driven jump):
  // then show the newest state as it is.
  if (alpha < 1.f && detail::count_thin_cells(o.grid, o.out_x.data(), o.out_y.data(), o.cell_valid, 0.f)) {
    std::copy(o.x.begin(), o.x.end(), o.out_x.begin());
    std::copy(o.y.begin(), o.y.end(), o.out_y.begin());
  }
  bilinear_coefficients(o.grid, o.out_x, o.out_y, o.used_cells, o.coeffs);
  deform_points(o.stroke_embedding, o.coeffs, o.stroke_out);
  deform_points(o.sprite_embedding, o.coeffs, o.sprite_out);
  const int row = o.grid.line_of_action_row();
  for (int c = 0; c < o.grid.nx; ++c) {
    const std::size_t k = std::size_t(o.grid.index(c, row));
    o.line_out[std::size_t(c)] = {o.out_x[k], o.out_y[k]};
  }
  o.trail_count = o.amps.staging.enabled
                      ? staging::collect(o.amps.staging, o.staging, rotate(o.lock, o.tangent), o.trail_points,
                                         o.trails_out)
                      : 0;
}

void World::Impl::rebuild_order() {
  order.clear();
  std::vector<std::pair<int, std::uint32_t>> depth;
  for (std::uint32_t i = 0; i < slots.size(); ++i) {
    const Object* o = slots[i].get();
    if (!o || !o->alive) continue;
    int d = 0;
    for (const Object* p = get(o->parent); p && d <= int(slots.size()); p = get(p->parent)) ++d;
    depth.push_back({d, i});
  }
  std::sort(depth.begin(), depth.end());
  for (const auto& [d, i] : depth) order.push_back({i, slots[i]->generation});
}

void World::Impl::apply_amplifiers(Object& o, const AmplifierSettings& a) {
  const float u = o.u;
  const bool in_anticipation = o.recorded() && timing_at(o, float(o.phase)).pull > 0.f;
  o.amps = a;
  o.slow_table = slow_in_out::bake(a.slow_in_out);
  squash_stretch::prepare(a.squash_stretch, o.squash);
  anticipation::prepare(a.anticipation, o.grid, o.anticipation);
  staging::reserve(a.staging, o.staging);
  o.trail_points.resize(std::size_t(kMaxTrails) * std::size_t(kMaxTrailLength + 1));
  // Keep the object where it is on its path: only the speed from here on changes.
  if (o.recorded() && !in_anticipation && o.stepped) o.phase = phase_for(o, u);
}

// ---------------------------------------------------------------------------------------------
// World API.

World::World(WorldSettings settings) : impl_(new Impl) {
  if (!std::isfinite(settings.fixed_dt)) settings.fixed_dt = 1.f / 120.f;
  settings.fixed_dt = std::clamp(settings.fixed_dt, 1.f / 1000.f, 1.f / 15.f);
  settings.max_substeps = std::clamp(settings.max_substeps, 1, 1000);
  impl_->settings = settings;
}
World::~World() { delete impl_; }
World::World(World&& other) noexcept : impl_(other.impl_) { other.impl_ = new Impl; }
World& World::operator=(World&& other) noexcept {
  std::swap(impl_, other.impl_);
  return *this;
}

Status World::create_object(const ObjectDesc& desc, ObjectId& out) {
  // Validate and find the box.
  glm::vec2 lo{1e30f}, hi{-1e30f};
  bool any = false;
  for (std::size_t s = 0; s < desc.strokes.size(); ++s)
    for (std::size_t i = 0; i < desc.strokes[s].points.size(); ++i) {
      const StrokePoint& p = desc.strokes[s].points[i];
      if (!detail::finite(p.position) || !std::isfinite(p.width))
        return {StatusCode::kInvalidArgument, "ObjectDesc.strokes[" + std::to_string(s) + "].points[" +
                                                  std::to_string(i) + "] is not finite"};
      const float r = std::clamp(p.width, 0.f, 1e4f) * 0.5f;
      lo = glm::min(lo, p.position - r);
      hi = glm::max(hi, p.position + r);
      any = true;
    }
  if (desc.sprite) {
    if (!detail::finite(desc.sprite->min) || !detail::finite(desc.sprite->max))
      return {StatusCode::kInvalidArgument, "ObjectDesc.sprite rectangle is not finite"};
    lo = glm::min(lo, glm::min(desc.sprite->min, desc.sprite->max));
    hi = glm::max(hi, glm::max(desc.sprite->min, desc.sprite->max));
    any = true;
  }
  if (!any) lo = hi = glm::vec2(0.f);
  if (!detail::finite(lo) || !detail::finite(hi) || glm::length(hi - lo) > 1e7f)
    return {StatusCode::kInvalidArgument, "ObjectDesc: the strokes' box is too large (over 1e7 px)"};

  auto o = impl_->new_object();
  o->strokes = desc.strokes;
  o->sprite = desc.sprite;
  o->motion = desc.motion;
  o->solver = desc.solver;
  o->grid = make_lattice_grid(lo, hi, desc.lattice);
  o->size = std::max({hi.x - lo.x, hi.y - lo.y, 1.f});
  const LatticeGrid& g = o->grid;
  const std::size_t n = std::size_t(g.node_count());
  if (Status s = detail::bake_motion(desc.motion, g.centre(), o->baked); !s) return s;

  {
    constexpr std::size_t kLine = 64 / sizeof(float);
    const std::size_t stride = (n + kLine - 1) / kLine * kLine;
    o->node_block.assign(12 * stride, 0.f);
    float* base = o->node_block.data();
    std::span<float>* arrays[] = {&o->tx, &o->ty, &o->x, &o->y, &o->vx, &o->vy,
                                  &o->rest_x, &o->rest_y, &o->prev_x, &o->prev_y, &o->out_x, &o->out_y};
    for (std::size_t k = 0; k < std::size(arrays); ++k) *arrays[k] = {base + k * stride, n};
  }
  o->cell_valid = impl_->cell_valid_for(g);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const glm::vec2 p = g.rest(i, j);
      o->rest_x[std::size_t(g.index(i, j))] = p.x;
      o->rest_y[std::size_t(g.index(i, j))] = p.y;
    }
  o->roles.assign(n, NodeRole::kPassive);
  o->roles_eff.assign(n, NodeRole::kPassive);
  for (auto* v : {&o->x, &o->prev_x, &o->out_x}) std::copy(o->rest_x.begin(), o->rest_x.end(), v->begin());
  for (auto* v : {&o->y, &o->prev_y, &o->out_y}) std::copy(o->rest_y.begin(), o->rest_y.end(), v->begin());
  o->follow.shared_matcher = impl_->matcher_for(g);
  if (impl_->release_scratch.size() < 2 * n) impl_->release_scratch.resize(2 * n);
  o->follow.shared_cell_valid = o->cell_valid;
  o->follow.resize(g);
  o->coeffs.assign(std::size_t(g.cell_count()) * 8, 0.f);
  o->line_out.resize(std::size_t(g.nx));
  o->history.assign(kHistory, g.centre());
  o->history_arc.assign(kHistory, 0.f);
  o->trails_out.resize(kMaxTrails);
  o->centre = o->centre_prev = g.centre();
  o->driven_velocity = glm::vec2(0.f);

  // Solid cells: every cell a stroke (with its width) or the sprite touches.
  o->solid.assign(std::size_t(g.cell_count()), 0);
  const auto mark = [&](glm::vec2 p) {
    const glm::vec2 q = (p - g.origin) / g.cell_size;
    const int i = std::clamp(int(std::floor(q.x)), 0, g.nx - 2), j = std::clamp(int(std::floor(q.y)), 0, g.ny - 2);
    o->solid[std::size_t(j * (g.nx - 1) + i)] = 1;
  };
  std::vector<glm::vec2> points;
  o->stroke_offset.push_back(0);
  for (const Stroke& s : desc.strokes) {
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      const glm::vec2 a = s.points[i].position;
      const glm::vec2 b = i + 1 < s.points.size() ? s.points[i + 1].position : a;
      const float r = std::clamp(s.points[i].width, 0.f, 1e4f) * 0.5f;
      const int steps = std::clamp(int(glm::length(b - a) / (0.3f * g.cell_size)) + 1, 1, 100000);
      for (int k = 0; k <= steps; ++k) {
        const glm::vec2 p = a + (float(k) / float(steps)) * (b - a);
        mark(p);
        if (r > 0.f) mark(p + glm::vec2(r, 0.f)), mark(p - glm::vec2(r, 0.f)), mark(p + glm::vec2(0.f, r)), mark(p - glm::vec2(0.f, r));
      }
      points.push_back(a);
    }
    o->stroke_offset.push_back(points.size());
  }
  embed_points(g, points, o->stroke_embedding);
  o->stroke_out.resize(points.size());
  points.clear();
  if (desc.sprite) {
    const int cols = std::clamp(desc.sprite->columns, 1, 64), rows = std::clamp(desc.sprite->rows, 1, 64);
    o->sprite->columns = cols;
    o->sprite->rows = rows;
    const glm::vec2 a = glm::min(desc.sprite->min, desc.sprite->max), b = glm::max(desc.sprite->min, desc.sprite->max);
    for (int j = 0; j <= rows; ++j)
      for (int i = 0; i <= cols; ++i) {
        const glm::vec2 uv{float(i) / float(cols), float(j) / float(rows)};
        points.push_back(a + uv * (b - a));
        o->sprite_uv.push_back(uv);
      }
    for (int j = 0; j + 1 < g.ny; ++j)
      for (int i = 0; i + 1 < g.nx; ++i) {
        const glm::vec2 c0 = g.rest(i, j), c1 = g.rest(i + 1, j + 1);
        if (c1.x > a.x && c0.x < b.x && c1.y > a.y && c0.y < b.y) o->solid[std::size_t(j * (g.nx - 1) + i)] = 1;
      }
  }
  embed_points(g, points, o->sprite_embedding);
  o->sprite_out.resize(points.size());
  o->used_cells = used_cells(o->stroke_embedding);
  for (std::uint32_t c : used_cells(o->sprite_embedding)) o->used_cells.push_back(c);
  std::sort(o->used_cells.begin(), o->used_cells.end());
  o->used_cells.erase(std::unique(o->used_cells.begin(), o->used_cells.end()), o->used_cells.end());
  staging::prepare(g, o->solid, o->staging);
  o->path_out.clear();
  if (o->recorded())
    for (int k = 0; k < BakedMotion::kSamples; ++k)
      o->path_out.push_back(detail::centre_at(o->baked, float(k) / float(BakedMotion::kSamples - 1)));
  if (o->driven()) o->driven_from = o->driven_to = o->driven_now = Rigid2{};
  impl_->apply_amplifiers(*o, desc.amplifiers);

  // Place it.
  std::uint32_t index;
  if (!impl_->free_slots.empty()) {
    index = impl_->free_slots.back();
    impl_->free_slots.pop_back();
    o->generation = impl_->slots[index]->generation + 1;
    if (o->generation == 0) o->generation = 1;
    impl_->slots[index] = std::move(o);
  } else {
    index = std::uint32_t(impl_->slots.size());
    o->generation = 1;
    impl_->slots.push_back(std::move(o));
  }
  Object& placed = *impl_->slots[index];
  placed.alive = true;
  impl_->write_outputs(placed, 1.f);
  out = ObjectId{index, placed.generation};
  impl_->rebuild_order();
  return {};
}

Status World::destroy_object(ObjectId id) {
  Object* o = impl_->get(id);
  if (!o) return {StatusCode::kNotFound, "destroy_object: the handle names no live object"};
  o->alive = false;
  // Free its memory now; keep the slot's generation.
  const std::uint32_t gen = o->generation;
  impl_->slots[id.index] = impl_->new_object();
  impl_->slots[id.index]->generation = gen;
  impl_->free_slots.push_back(id.index);
  for (auto& s : impl_->slots)
    if (s && s->alive && s->parent == id) s->parent = {}, s->parent_node = -1;
  impl_->rebuild_order();
  return {};
}

bool World::valid(ObjectId id) const { return impl_->get(id) != nullptr; }
std::span<const ObjectId> World::objects() const { return impl_->order; }

namespace {
Status not_found(const char* what) {
  return {StatusCode::kNotFound, std::string(what) + ": the handle names no live object"};
}
}  // namespace

Status World::set_motion(ObjectId id, const Motion& motion) {
  Object* o = impl_->get(id);
  if (!o) return not_found("set_motion");
  BakedMotion baked;
  if (Status s = detail::bake_motion(motion, o->grid.centre(), baked); !s) return s;
  const bool was_driven = o->driven();
  o->motion = motion;
  o->baked = baked;
  o->path_out.clear();
  if (o->recorded())
    for (int k = 0; k < BakedMotion::kSamples; ++k)
      o->path_out.push_back(detail::centre_at(o->baked, float(k) / float(BakedMotion::kSamples - 1)));
  if (o->driven() && !was_driven) o->driven_from = o->driven_to = o->driven_now = Rigid2{};
  return {};
}

Status World::set_amplifiers(ObjectId id, const AmplifierSettings& settings) {
  Object* o = impl_->get(id);
  if (!o) return not_found("set_amplifiers");
  impl_->apply_amplifiers(*o, settings);
  return {};
}

Status World::set_solver(ObjectId id, const SolverSettings& settings) {
  Object* o = impl_->get(id);
  if (!o) return not_found("set_solver");
  o->solver = settings;
  return {};
}

Status World::paint_roles(ObjectId id, std::span<const glm::vec2> polygon, NodeRole role) {
  Object* o = impl_->get(id);
  if (!o) return not_found("paint_roles");
  o->roles_dirty = true;
  return toonamp::paint_roles(o->grid, polygon, role, o->roles);
}

Status World::paint_roles(ObjectId id, const RoleMask& mask, NodeRole role) {
  Object* o = impl_->get(id);
  if (!o) return not_found("paint_roles");
  o->roles_dirty = true;
  return toonamp::paint_roles(o->grid, mask, role, o->roles);
}

Status World::set_roles(ObjectId id, std::span<const NodeRole> roles) {
  Object* o = impl_->get(id);
  if (!o) return not_found("set_roles");
  if (roles.size() != o->roles.size())
    return {StatusCode::kInvalidArgument, "set_roles: got " + std::to_string(roles.size()) + " roles for " +
                                              std::to_string(o->roles.size()) + " nodes"};
  for (std::size_t i = 0; i < roles.size(); ++i)
    if (std::uint8_t(roles[i]) > 2)
      return {StatusCode::kInvalidArgument, "set_roles: role " + std::to_string(i) + " is not a NodeRole"};
  std::copy(roles.begin(), roles.end(), o->roles.begin());
  o->roles_dirty = true;
  return {};
}

Status World::set_transform(ObjectId id, const Rigid2& transform) {
  Object* o = impl_->get(id);
  if (!o) return not_found("set_transform");
  if (!finite_frame(transform)) return {StatusCode::kInvalidArgument, "set_transform: the transform is not finite"};
  if (!o->driven()) {
    Motion m;
    m.kind = MotionKind::kDriven;
    if (Status s = set_motion(id, m); !s) return s;
  }
  // The transform rotates about the rest centre: as a Rigid2 on canvas points.
  o->driven_to = about_pivot(transform.angle, o->grid.centre(), transform.translation);
  if (!o->stepped) o->driven_from = o->driven_now = o->driven_to;
  return {};
}

Status World::anticipate(ObjectId id, glm::vec2 direction, float duration, float turn) {
  Object* o = impl_->get(id);
  if (!o) return not_found("anticipate");
  if (!detail::finite(direction) || !std::isfinite(duration) || !std::isfinite(turn))
    return {StatusCode::kInvalidArgument, "anticipate: direction, duration and turn must be finite"};
  anticipation::trigger(o->anticipation, direction, turn, duration);
  return {};
}

Status World::set_parent(ObjectId child, ObjectId parent) {
  Object* c = impl_->get(child);
  Object* p = impl_->get(parent);
  if (!c) return not_found("set_parent (child)");
  if (!p) return not_found("set_parent (parent)");
  if (child == parent) return {StatusCode::kCycle, "set_parent: an object cannot be its own parent"};
  for (const Object* a = p; a; a = impl_->get(a->parent))
    if (a == c)
      return {StatusCode::kCycle, "set_parent: object " + std::to_string(parent.index) + " is a descendant of " +
                                      std::to_string(child.index) + "; linking would make a cycle"};
  c->parent = parent;
  c->parent_node = secondary_motion::nearest_node(p->grid, c->grid.centre());
  impl_->rebuild_order();
  return {};
}

Status World::clear_parent(ObjectId child) {
  Object* c = impl_->get(child);
  if (!c) return not_found("clear_parent");
  c->parent = {};
  c->parent_node = -1;
  impl_->rebuild_order();
  return {};
}

void World::step(float dt) {
  Impl& w = *impl_;
  if (!std::isfinite(dt) || dt < 0.f) dt = 0.f;
  const double h = w.h();
  // The clock is the time the caller asked for; the simulation runs ahead of it to the first
  // internal step at or after it, and the outputs interpolate back to the clock exactly.
  w.clock += double(dt);
  const double ahead = double(w.stats.internal_steps) * h;
  long long due = (long long)std::ceil((w.clock - ahead) / h - 1e-6);
  due = std::max(due, 0LL);
  const int steps = int(std::min<long long>(due, w.settings.max_substeps));
  if (due > steps) w.stats.dropped_steps += std::uint64_t(due - steps);
  // Where this call will end: between two internal steps (alpha < 1), the outputs need the state
  // before the last one; at a step (alpha = 1) they are the state itself, and so until the next
  // step, since the clock only moves on.
  const double sim = double(w.stats.internal_steps + std::uint64_t(steps)) * h;
  if (due > steps) w.clock = sim;  // the excess time is dropped
  const bool between = 1.0 - (sim - w.clock) / h < 1.0;
  const float alpha = float(std::clamp(1.0 - (sim - w.clock) / h, 0.0, 1.0));
  // After its last internal step an object's outputs are due and its driven transform is reached:
  // marked there, while the object is in the cache, rather than in two more passes over them all.
  const auto done = [alpha](Object& o) {
    o.outputs_stale = true;
    o.output_alpha = o.stepped ? alpha : 1.f;
  };
  for (int s = 0; s < steps; ++s) {
    const float driven_t = float(s + 1) / float(steps);
    const bool last = s + 1 == steps;
    for (std::size_t k = 0; k < w.order.size(); ++k) {
      // (The slot's pointer unchecked: get() would read the object, the very miss to hide.)
      if (k + 2 < w.order.size())
        if (const Object* later = w.slots[w.order[k + 2].index].get()) prefetch_fields(*later);
      if (k + 1 < w.order.size())
        if (const Object* next = w.get(w.order[k + 1])) prefetch_tables(*next, float(h));
      if (Object* o = w.get(w.order[k])) {
        w.step_object(*o, float(h), driven_t, between && last);
        if (last) o->driven_from = o->driven_to, done(*o);
      }
    }
    ++w.stats.internal_steps;
  }
  if (steps == 0)
    for (const ObjectId id : w.order)
      if (Object* o = w.get(id)) done(*o);
}

std::size_t World::stroke_count(ObjectId id) const {
  const Object* o = impl_->get(id);
  return o ? o->strokes.size() : 0;
}

std::span<const glm::vec2> World::deformed_stroke(ObjectId id, std::size_t k) const {
  const Object* o = impl_->ready(id);
  if (!o || k >= o->strokes.size()) return {};
  return std::span<const glm::vec2>(o->stroke_out).subspan(o->stroke_offset[k], o->stroke_offset[k + 1] - o->stroke_offset[k]);
}

Status World::read_deformed_stroke(ObjectId id, std::size_t k, std::span<glm::vec2> out) const {
  const Object* o = impl_->ready(id);
  if (!o) return not_found("read_deformed_stroke");
  if (k >= o->strokes.size())
    return {StatusCode::kInvalidArgument, "read_deformed_stroke: stroke " + std::to_string(k) + " of " +
                                              std::to_string(o->strokes.size())};
  const auto s = deformed_stroke(id, k);
  if (out.size() != s.size())
    return {StatusCode::kInvalidArgument, "read_deformed_stroke: buffer holds " + std::to_string(out.size()) +
                                              " points, stroke has " + std::to_string(s.size())};
  std::copy(s.begin(), s.end(), out.begin());
  return {};
}

std::span<const Stroke> World::strokes(ObjectId id) const {
  const Object* o = impl_->get(id);
  return o ? std::span<const Stroke>(o->strokes) : std::span<const Stroke>{};
}
std::span<const glm::vec2> World::sprite_vertices(ObjectId id) const {
  const Object* o = impl_->ready(id);
  return o ? std::span<const glm::vec2>(o->sprite_out) : std::span<const glm::vec2>{};
}
std::span<const glm::vec2> World::sprite_uvs(ObjectId id) const {
  const Object* o = impl_->get(id);
  return o ? std::span<const glm::vec2>(o->sprite_uv) : std::span<const glm::vec2>{};
}
LatticeView World::lattice(ObjectId id) const {
  const Object* o = impl_->ready(id);
  if (!o) return {};
  return {o->grid, o->out_x, o->out_y, o->rest_x, o->rest_y, o->roles, o->solid};
}
std::span<const Trail> World::trails(ObjectId id) const {
  const Object* o = impl_->ready(id);
  return o ? std::span<const Trail>(o->trails_out.data(), std::size_t(o->trail_count)) : std::span<const Trail>{};
}
std::span<const glm::vec2> World::line_of_action(ObjectId id) const {
  const Object* o = impl_->ready(id);
  return o ? std::span<const glm::vec2>(o->line_out) : std::span<const glm::vec2>{};
}
std::span<const glm::vec2> World::path(ObjectId id) const {
  const Object* o = impl_->get(id);
  return o ? std::span<const glm::vec2>(o->path_out) : std::span<const glm::vec2>{};
}
ControlPoint World::control_point(ObjectId id) const {
  const Object* o = impl_->get(id);
  if (!o) return {};
  const float u = detail::clamp01(o->amps.slow_in_out.control_point);
  return {u, apply(o->lock, detail::centre_at(o->baked, u))};
}
float World::phase(ObjectId id) const {
  const Object* o = impl_->get(id);
  return o ? float(o->phase) : 0.f;
}
float World::path_parameter(ObjectId id) const {
  const Object* o = impl_->get(id);
  return o ? o->u : 0.f;
}
const AmplifierSettings* World::amplifiers(ObjectId id) const {
  const Object* o = impl_->get(id);
  return o ? &o->amps : nullptr;
}
const SolverSettings* World::solver(ObjectId id) const {
  const Object* o = impl_->get(id);
  return o ? &o->solver : nullptr;
}
const Motion* World::motion(ObjectId id) const {
  const Object* o = impl_->get(id);
  return o ? &o->motion : nullptr;
}

void World::debug_draw(DebugDraw& draw) const {
  for (const ObjectId id : impl_->order) {
    const Object* o = impl_->ready(id);
    if (!o) continue;
    draw.lattice(id, lattice(id));
    if (!o->path_out.empty()) draw.path(id, o->path_out);
    draw.line_of_action(id, o->line_out);
    for (const Trail& t : trails(id)) draw.trail(id, t);
    if (o->recorded()) draw.control_point(id, control_point(id));
  }
}

const WorldSettings& World::settings() const { return impl_->settings; }
const StepStats& World::stats() const { return impl_->stats; }
double World::time() const { return impl_->clock; }

}  // namespace toonamp
