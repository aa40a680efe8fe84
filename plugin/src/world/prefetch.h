#pragma once
// Internal: cache hints while the world steps its objects one after another. With many objects
// each table lookup of a step (timing, path, profile) is a miss to memory, and each depends on the
// one before (phase → u → path), so they cannot overlap by themselves. Two objects ahead the
// fields these addresses come from, one object ahead the table entries (its fields are in by
// then). Hints only: they change no result.

#include <algorithm>
#include <cmath>

#include "object.h"

namespace toonamp::detail {

// Every field of `o` before the outputs (settings, grid, node spans, the amplifiers' contexts, the
// state: some of each is read in every step), then the tables' first lines.
inline void prefetch_fields(const Object& o) {
  const char* b = reinterpret_cast<const char*>(&o);
  const char* e = reinterpret_cast<const char*>(&o.stroke_out);
  for (; b < e; b += 64) __builtin_prefetch(b, 0, 3);
  for (const void* p : {static_cast<const void*>(&o.baked), static_cast<const void*>(o.slow_table.get()),
                        static_cast<const void*>(&o.squash)})
    __builtin_prefetch(p, 0, 3);
}

// The table entries `o`'s next internal step (of h seconds) reads.
inline void prefetch_tables(const Object& o, float h) {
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
    __builtin_prefetch(&st.history[std::size_t((st.head + 1) % st.capacity) * std::size_t(st.slots)], 1, 3);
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
  if (o.baked.kind == MotionKind::kTranslation)  // (a rotation reads its angles, a small table)
    around(o.baked.offset.data(), sizeof(glm::vec2), BakedMotion::kSamples, double(o.u), entries);
  if (o.baked.rounded.changed)  // what arcs reads instead where the path's corners were rounded
    around(o.baked.rounded.curve.data(), sizeof(glm::vec2), RoundedPath::kSamples, double(o.u), entries);
  around(o.squash.table.values.data(), sizeof(float), ProfileTable::kSamples, double(o.u), 16);
}

}  // namespace toonamp::detail
