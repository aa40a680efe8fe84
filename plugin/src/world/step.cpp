// One internal step of one object (world/world_impl.h): the stages in their order,
//
//   inputs → timing → rigid frame → goal shape → dynamics → (bookkeeping)
//
// each calling the amplifiers that act in it, and the two guards that keep the lattice valid.
// Before any #include, so inline helpers from headers get the same options (else GCC will not
// inline them into the hot loops). See simd.h.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("O3", "no-trapping-math")
#endif

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "../amplifiers/anticipation_stage.h"
#include "../amplifiers/arcs_stage.h"
#include "../goal_shape.h"
#include "../inversion_guard.h"
#include "../numeric.h"
#include "../simd.h"
#include "centre_paths.h"
#include "timing.h"
#include "world_impl.h"

namespace toonamp {
namespace {

using detail::DrivenPath;
using detail::kHistory;
using detail::Object;
using detail::RecordedPath;
using detail::Timing;
using detail::timing_at;

// What the lattice guards act on.
detail::GuardedLattice guarded(Object& o) {
  return {o.grid, o.cell_valid, o.rest_x, o.rest_y, o.tx, o.ty, o.x, o.y, o.vx, o.vy};
}

// What a guard did, in the counters.
void tally(detail::GuardAction action, StepStats& stats) {
  switch (action) {
    case detail::GuardAction::kNone: return;
    case detail::GuardAction::kBlended: ++stats.goal_blends; break;
    case detail::GuardAction::kSnapped: ++stats.lattice_snaps, ++stats.lattice_repairs; break;
    case detail::GuardAction::kRepaired: ++stats.lattice_repairs; break;
  }
  ++stats.guard_events;
}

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

Rigid2 lerp_frame(const Rigid2& a, const Rigid2& b, float t) {
  return {a.angle + t * (b.angle - a.angle), a.translation + t * (b.translation - a.translation)};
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
  follow_through::carry(o.follow, d);
  o.centre_prev = apply(d, o.centre_prev);
  staging::shift(o.staging, d);
}

}  // namespace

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
    stages.warp = time_warp::make_stage(amps.time_warp, o.tangent, path, lo, hi, stages.w);
  }
  if (amps.squash_stretch.enabled && moving) {
    const float v = o.recorded() ? squash_stretch::amount(amps.squash_stretch, o.squash, o.u)
                                 : squash_stretch::amount_driven(amps.squash_stretch, glm::length(o.driven_velocity));
    stages.squash = squash_stretch::make_stage(v, centre, o.tangent, stages.scale);
  }
  if (amps.secondary_motion.enabled && o.parent_node >= 0) {
    stages.lock = true;
    stages.turn = secondary_motion::make_stage(lock);
  }
  detail::fill_goal(o.grid, cols, stages, o.tx.data(), o.ty.data());
  o.lock = lock;
  // The rigid frame and squash & stretch cannot fold a cell; bending amplifiers can.
  const bool may_fold = (amps.arcs.enabled || (amps.anticipation.enabled && pull > 0.f) ||
                         time_warp::active(amps.time_warp, amps.arcs.enabled, amps.slow_in_out.enabled,
                                           amps.squash_stretch.enabled)) && moving;
  if (may_fold) tally(detail::guard_goal_shape(guarded(o), compose(lock, frame), o.goal_folded), stats);

  // 5. Dynamics: follow-through over the goal shape, or the goal shape itself.
  const bool arcs_rigid = amps.arcs.enabled && moving, follow = amps.follow_through.enabled;
  if (o.roles_dirty || arcs_rigid != o.roles_arcs || follow != o.roles_follow) {
    std::copy(o.roles.begin(), o.roles.end(), o.roles_eff.begin());
    if (arcs_rigid) arcs::mark_line_of_action(o.grid, o.roles_eff);
    if (follow) follow_through::ensure_anchor(o.grid, o.roles_eff);
    o.roles_dirty = false;
    o.roles_arcs = arcs_rigid;
    o.roles_follow = follow;
    follow_through::roles_changed(o.follow);
  }
  int bad_cells = 0;
  if (follow) {
    bad_cells = follow_through::step(amps.follow_through, o.solver, o.grid, o.size, h,
                                     LatticeNodes{o.x, o.y, o.vx, o.vy, o.tx, o.ty, o.rest_x, o.rest_y, o.roles_eff},
                                     o.follow);
  } else {
    follow_through::pause(o.follow);
    take_targets(o.tx.data(), o.ty.data(), o.x.data(), o.y.data(), o.vx.data(), o.vy.data(), n, 1.f / h);
  }
  // Kinematic nodes on checked targets cannot fold; dynamics report their own thin cells.
  if (bad_cells > 0) {
    tally(detail::guard_lattice(guarded(o), compose(lock, frame), follow_through::fixed_nodes(o.follow).data(), release_scratch), stats);
    follow_through::nodes_moved(o.follow);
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

}  // namespace toonamp
