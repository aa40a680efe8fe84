// One internal step of one object (world/world_impl.h): the stages in their order,
//
//   inputs → timing → rigid frame → goal shape → dynamics → (bookkeeping)
//
// each calling the amplifiers that act in it, and the two guards that keep the lattice valid.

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
TOONAMP_HOT detail::GuardedLattice guarded(Object& o) {
  return {o.grid, o.cell_valid, o.rest_x, o.rest_y, o.tx, o.ty, o.x, o.y, o.vx, o.vy};
}

// What a guard did, in the counters.
TOONAMP_HOT void tally(detail::GuardAction action, StepStats& stats) {
  switch (action) {
    case detail::GuardAction::kNone: return;
    case detail::GuardAction::kBlended: ++stats.goal_blends; break;
    case detail::GuardAction::kSnapped: ++stats.lattice_snaps, ++stats.lattice_repairs; break;
    case detail::GuardAction::kRepaired: ++stats.lattice_repairs; break;
  }
  ++stats.guard_events;
}

// No follow-through: the lattice takes the goal shape; velocities follow from the move.
TOONAMP_HOT TOONAMP_CLONES void take_targets(const float* __restrict tx, const float* __restrict ty, float* __restrict x,
                                 float* __restrict y, float* __restrict vx, float* __restrict vy, std::size_t n,
                                 float inv_h) {
  for (std::size_t i = 0; i < n; ++i) {
    vx[i] = (tx[i] - x[i]) * inv_h;
    vy[i] = (ty[i] - y[i]) * inv_h;
    x[i] = tx[i];
    y[i] = ty[i];
  }
}

// The game's transform at time t, as a frame on the canvas: between the last two it gave, a
// cubic that leaves the older with the speed the last three give there (a game's samples are a
// polyline: its corners would kick the springs differently at each frame rate), and past the
// newer (an internal step that runs ahead of the clock) on at the last segment's speed.
TOONAMP_HOT Rigid2 driven_at(const Object& o, double t) {
  const double span = o.driven_to_time - o.driven_from_time;
  Rigid2 game = o.driven_to;
  if (span > 1e-6) {
    const float u = float((t - o.driven_from_time) / span);
    const Rigid2 chord = detail::lerp_frame(o.driven_from, o.driven_to, 1.f);  // the angle unwrapped
    if (u >= 1.f) {
      game = detail::lerp_frame(o.driven_from, chord, u);
    } else {
      // The speed at `from` (per span), exact for a parabola through the three: the two
      // segments' speeds weighted by the other's length.
      const double back = o.driven_from_time - o.driven_before_time;
      Rigid2 lead = detail::lerp_frame(o.driven_from, chord, 1.f);
      lead = {lead.angle - o.driven_from.angle, lead.translation - o.driven_from.translation};
      Rigid2 start = lead;
      if (back > 1e-6) {
        const Rigid2 before = detail::lerp_frame(o.driven_from, o.driven_before, 1.f);
        const float wb = float(span / (span + back)), wf = float(back / (span + back));
        const float k = float(span / back);
        start.angle = wf * lead.angle + wb * k * (o.driven_from.angle - before.angle);
        start.translation = wf * lead.translation + wb * k * (o.driven_from.translation - before.translation);
      }
      // The speed at `to`: the parabola's too (2·chord − start).
      const Rigid2 end{2.f * lead.angle - start.angle, 2.f * lead.translation - start.translation};
      const float u2 = u * u, u3 = u2 * u;
      const float h01 = 3.f * u2 - 2.f * u3, h10 = u3 - 2.f * u2 + u, h11 = u3 - u2;
      game.angle = o.driven_from.angle + h01 * lead.angle + h10 * start.angle + h11 * end.angle;
      game.translation = o.driven_from.translation + h01 * lead.translation + h10 * start.translation +
                         h11 * end.translation;
    }
  }
  return about_pivot(game.angle, o.grid.centre(), game.translation);
}

// The stages below are each called once, from step_object: inlined there, as one function, so
// what they hand each other stays in registers.
#define TOONAMP_STAGE TOONAMP_HOT inline __attribute__((always_inline))

// What one internal step of an object carries from stage to stage.
struct StepState {
  float h = 0.f;             // the internal step (s)
  Rigid2 lock{};             // inputs: the parent node's frame (secondary motion)
  float pull = 0.f;          // timing: anticipation's pull-back now, 0..1
  bool wrapped = false;      // timing: the loop passed its end in this step
  Rigid2 own{};              // rigid frame: the recorded or driven transform alone
  Rigid2 pre{}, frame{};     // rigid frame: anticipation's pull-back, and the whole frame after it
  glm::vec2 centre{0.f};     // the lattice centre in that frame
  bool moving = false;       // a recorded or driven motion (path amplifiers need one)
  Rigid2 placed() const { return compose(lock, frame); }  // where the rest shape is, all told
};

// 1. Inputs: the game's transform at this internal step's time t (driven), the parent's lock.
TOONAMP_STAGE void inputs(const World::Impl& w, Object& o, double t, StepState& s) {
  if (o.driven()) o.driven_now = driven_at(o, t);
  if (o.amps.secondary_motion.enabled && o.parent_node >= 0)
    if (const Object* p = w.get(o.parent)) s.lock = secondary_motion::node_frame(p->grid, p->x, p->y, o.parent_node);
  s.moving = o.recorded() || o.driven();
}

// 2. Timing: loop phase → anticipation → slow-in/out → u (a recording); a driven anticipation's
// own clock.
TOONAMP_STAGE void timing(Object& o, StepState& s) {
  if (o.recorded()) {
    o.phase += double(s.h) / double(o.baked.period);
    if (o.phase >= 1.0) {
      o.phase -= std::floor(o.phase);
      s.wrapped = true;
    }
    const Timing t = timing_at(o, float(o.phase));
    o.u = t.u;
    s.pull = t.pull;
  } else if (o.amps.anticipation.enabled) {
    s.pull = anticipation::advance(o.anticipation, s.h);
  }
}

// A driven object's motion from the game's transforms: the centre's smoothed velocity, its
// direction, and the history (with arc lengths back from now) its path answers from.
TOONAMP_STAGE void follow_the_game(Object& o, glm::vec2 c, float h) {
  if (o.stepped) {
    const glm::vec2 v = (c - o.history_at(0)) / h;
    o.driven_velocity += 0.35f * (v - o.driven_velocity);  // light smoothing of the game's input
  }
  o.tangent = detail::safe_normalize(o.driven_velocity, o.tangent);
  o.history_head = (o.history_head + 1) % kHistory;
  o.history[std::size_t(o.history_head)] = c;
  o.history_count = std::min(o.history_count + 1, kHistory);
  for (int k = 0; k < o.history_count; ++k)
    o.history_arc[std::size_t(k)] =
        k == 0 ? 0.f : o.history_arc[std::size_t(k - 1)] + glm::length(o.history_at(k) - o.history_at(k - 1));
}

// 3. Rigid frame: the recorded or driven transform, preceded by the anticipation pull-back.
TOONAMP_STAGE void rigid_frame(Object& o, StepState& s) {
  Rigid2 own{};
  glm::vec2 turn_pivot = o.baked.pivot;
  if (o.recorded()) {
    own = detail::frame_at(o.baked, o.u);
    o.tangent = detail::tangent_at(o.baked, o.u, o.tangent);
    if (s.wrapped && !o.baked.closed) {
      // An open loop jumps back to its start: carry the lattice along so nothing springs.
      const Rigid2 jump = compose(own, inverse(detail::frame_at(o.baked, 1.f)));
      detail::move_state(o, compose(s.lock, compose(jump, inverse(o.lock))));
    }
  } else if (o.driven()) {
    own = o.driven_now;
    turn_pivot = apply(own, o.grid.centre());
    follow_the_game(o, turn_pivot, s.h);
  }
  const AnticipationSettings& ant = o.amps.anticipation;
  if (ant.enabled && s.pull > 0.f) {
    const bool turning = o.recorded() ? o.baked.kind == MotionKind::kRotation : o.anticipation.trigger_turn != 0.f;
    const glm::vec2 dir = o.recorded() ? o.baked.start_direction : o.anticipation.trigger_direction;
    const float turn = o.recorded() ? o.baked.start_turn : o.anticipation.trigger_turn;
    s.pre = anticipation::pullback(ant, s.pull, o.size, dir, turning ? turn : 0.f, turn_pivot);
  }
  s.own = own;
  s.frame = compose(s.pre, own);
  s.centre = apply(s.frame, o.grid.centre());
}

// Squash & stretch's v this step (0 when it is off or nothing moves).
TOONAMP_STAGE float squash_amount(const Object& o, const StepState& s) {
  const SquashStretchSettings& squash = o.amps.squash_stretch;
  if (!squash.enabled || !s.moving) return 0.f;
  return o.recorded() ? squash_stretch::amount(squash, o.squash, o.u)
                      : squash_stretch::amount_driven(squash, glm::length(o.driven_velocity));
}

// The per-node stages of the goal shape, each its amplifier's (the columns are already laid).
// `squash`: squash & stretch's v for the straight stage (0 where it went along the path instead).
TOONAMP_STAGE detail::NodeStages node_stages(const Object& o, const StepState& s, float squash) {
  const AmplifierSettings& amps = o.amps;
  detail::NodeStages stages;
  if (squash != 0.f) stages.squash = squash_stretch::make_stage(squash, s.centre, o.tangent, stages.scale);
  if (amps.secondary_motion.enabled && o.parent_node >= 0) {
    stages.lock = true;
    stages.turn = secondary_motion::make_stage(s.lock);
  }
  return stages;
}

// The squash of an impact in flight, about the side that touched (a scale with positive factors:
// it cannot fold the goal). Rare: kept out of the hot path's code.
__attribute__((cold, noinline)) void impact_squash(Object& o, const StepState& s) {
  const float a = o.amps.impact.enabled ? impact::advance(o.amps.impact, o.impact, s.h) : 0.f;
  if (!o.amps.impact.enabled) impact::cancel(o.impact);
  const glm::vec2 contact = apply(s.placed(), o.grid.centre()) - o.impact.reach * o.impact.normal;
  impact::apply(a, contact, o.impact.normal, o.tx, o.ty);
}

// Arcs as they act now. A driven object has no path to follow while it stands still, and the
// direction of a crawl is noise: its arc fades in with its speed, full from two of its sizes a
// second (else a start from rest swings the object round to whatever way it first moved).
TOONAMP_STAGE ArcsSettings arcs_now(const Object& o) {
  ArcsSettings a = o.amps.arcs;
  if (o.driven()) {
    const float f = std::min(glm::length(o.driven_velocity) / (2.f * o.size), 1.f);
    a.strength *= std::isfinite(f) ? f * f * (3.f - 2.f * f) : 0.f;
  }
  return a;
}

// 4. Goal shape: the rest shape in the frame, bent and scaled by the amplifiers, in one pass over
// the nodes (goal_shape.h): the rigid frame, anticipation and arcs as column lines, then per node
// squash & stretch and the secondary-motion lock. Where arcs lays the line of action along the
// path, it lays it along the path as the others see it: stretched by squash & stretch (and its
// rows 1/s apart) and retimed by the time warp. Then the goal-shape guard, where an
// amplifier that bends may have folded it (the rigid frame and squash & stretch cannot).
TOONAMP_STAGE detail::GuardAction goal_shape(Object& o, const StepState& s) {
  const AmplifierSettings& amps = o.amps;
  detail::GoalColumns cols;
  detail::rigid_columns(o.grid, s.frame, cols);
  if (amps.anticipation.enabled)
    anticipation::add_columns(amps.anticipation, o.anticipation, o.grid, s.frame, s.pull, cols);
  // Arcs lays a recorded object's line along its path rounded to the object's thickness, made with
  // the object and its motion (arcs::prepare_path; here only when arcs was switched on since).
  if (amps.arcs.enabled && s.moving && o.recorded()) arcs::prepare_path(o.grid, o.baked);
  const RecordedPath recorded_path(o, o.u, s.pre);
  const DrivenPath driven_path(o, s.centre, s.h);
  const CentrePath& path = o.driven() ? static_cast<const CentrePath&>(driven_path) : recorded_path;
  const bool warps = time_warp::active(amps.time_warp, amps.arcs.enabled, amps.slow_in_out.enabled,
                                       amps.squash_stretch.enabled);
  float squash = squash_amount(o, s);
  const ArcsSettings arcs = arcs_now(o);
  if (amps.arcs.enabled && s.moving && arcs::bends(arcs)) {
    const float reach = squash_stretch::stretch(squash) * float(o.grid.nx / 2) * o.grid.cell_size;
    time_warp::Retiming retiming;
    const bool warped = warps && time_warp::retime(amps.time_warp, reach, path, retiming);
    const time_warp::RetimedPath retimed(path, retiming);
    const CentrePath& timed = warped ? static_cast<const CentrePath&>(retimed) : path;
    const squash_stretch::StretchedPath stretched(timed, squash);
    arcs::add_columns(arcs, o.grid, s.frame, o.tangent, squash != 0.f ? stretched : timed, cols,
                      1.f / stretched.scale());
    squash = 0.f;
  }
  detail::fill_goal(o.grid, cols, node_stages(o, s, squash), o.tx.data(), o.ty.data());
  if (o.impact.active) impact_squash(o, s);
  const bool may_fold = (amps.arcs.enabled || (amps.anticipation.enabled && s.pull > 0.f) || warps) && s.moving;
  return may_fold ? detail::guard_goal_shape(guarded(o), s.placed(), o.goal_folded) : detail::GuardAction::kNone;
}

// The roles the dynamics see: the painted ones, the line of action rigid under arcs, an anchor
// under follow-through. Rebuilt only when one of those changed.
TOONAMP_STAGE void effective_roles(Object& o, bool arcs_rigid, bool follow) {
  if (!o.roles_dirty && arcs_rigid == o.roles_arcs && follow == o.roles_follow) return;
  std::copy(o.roles.begin(), o.roles.end(), o.roles_eff.begin());
  if (arcs_rigid) arcs::mark_line_of_action(o.grid, o.roles_eff);
  if (follow) follow_through::ensure_anchor(o.grid, o.roles_eff);
  o.roles_dirty = false;
  o.roles_arcs = arcs_rigid;
  o.roles_follow = follow;
  follow_through::roles_changed(o.follow);
}

// 5. Dynamics: follow-through over the goal shape, or the goal shape itself. Then the lattice
// guard, for the thin cells the dynamics report (kinematic nodes on checked targets cannot fold).
TOONAMP_STAGE detail::GuardAction dynamics(Object& o, const StepState& s, std::span<float> guard_scratch) {
  const bool follow = o.amps.follow_through.enabled;
  effective_roles(o, o.amps.arcs.enabled && s.moving, follow);
  if (!follow) {
    follow_through::pause(o.follow);
    take_targets(o.tx.data(), o.ty.data(), o.x.data(), o.y.data(), o.vx.data(), o.vy.data(), o.n(), 1.f / s.h);
    return detail::GuardAction::kNone;
  }
  const int bad_cells =
      follow_through::step(o.amps.follow_through, o.solver, o.grid, o.size, s.h,
                           LatticeNodes{o.x, o.y, o.vx, o.vy, o.tx, o.ty, o.rest_x, o.rest_y, o.roles_eff}, o.follow);
  if (bad_cells == 0) return detail::GuardAction::kNone;
  const detail::GuardAction action =
      detail::guard_lattice(guarded(o), s.placed(), follow_through::fixed_nodes(o.follow).data(), guard_scratch);
  follow_through::nodes_moved(o.follow);
  return action;
}

// 6. Bookkeeping: the lock this step used, the centre's speed (staging threshold) and the trails'
// history.
TOONAMP_STAGE void bookkeeping(Object& o, const StepState& s) {
  o.lock = s.lock;
  o.placed_now = s.placed();
  o.own_now = s.own;
  const glm::vec2 c{o.tx[o.mid()], o.ty[o.mid()]};
  if (o.stepped && !s.wrapped) o.speed = glm::length(c - o.centre_prev) / s.h;
  if (!std::isfinite(o.speed)) o.speed = 0.f;
  o.centre_prev = o.centre = c;
  o.stepped = true;
  if (o.amps.staging.enabled)
    staging::record(o.amps.staging, o.grid, o.x, o.y, s.placed(), rotate(s.lock, o.tangent), o.speed, o.staging);
}

}  // namespace

TOONAMP_HOT void World::Impl::step_object(Object& o, float h, double t, bool keep_previous) {
  if (keep_previous) {
    std::copy(o.x.begin(), o.x.end(), o.prev_x.begin());
    std::copy(o.y.begin(), o.y.end(), o.prev_y.begin());
    o.placed_prev = o.placed_now;
    o.own_prev = o.own_now;
  }
  StepState s;
  s.h = h;
  inputs(*this, o, t, s);
  timing(o, s);
  rigid_frame(o, s);
  tally(goal_shape(o, s), stats);
  tally(dynamics(o, s, release_scratch), stats);
  bookkeeping(o, s);
}

#undef TOONAMP_STAGE

}  // namespace toonamp
