// Moving an object's state without motion (world/world_impl.h): the rigid move an open loop and a
// teleport make, and a reset to rest.
#include <algorithm>
#include <cmath>

#include "../numeric.h"
#include "world_impl.h"

namespace toonamp {

namespace detail {

__attribute__((cold, noinline)) void move_state(Object& o, const Rigid2& d) {
  const Transform move(d);
  for (std::size_t i = 0; i < o.n(); ++i) {
    const glm::vec2 p = move({o.x[i], o.y[i]}), q = move({o.prev_x[i], o.prev_y[i]});
    const glm::vec2 t = move({o.tx[i], o.ty[i]}), v = move.rotate({o.vx[i], o.vy[i]});
    o.x[i] = p.x, o.y[i] = p.y, o.prev_x[i] = q.x, o.prev_y[i] = q.y;
    o.tx[i] = t.x, o.ty[i] = t.y, o.vx[i] = v.x, o.vy[i] = v.y;
  }
  follow_through::carry(o.follow, d);
  staging::shift(o.staging, d);
  o.centre = move(o.centre);
  o.centre_prev = move(o.centre_prev);
  for (int k = 0; k < o.history_count; ++k) {
    glm::vec2& h = o.history[std::size_t((o.history_head - k + kHistory) % kHistory)];
    h = move(h);
  }
  o.driven_velocity = move.rotate(o.driven_velocity);
  o.tangent = move.rotate(o.tangent);
  o.placed_now = compose(d, o.placed_now);
  o.placed_prev = compose(d, o.placed_prev);
}

}  // namespace detail

void World::Impl::jump_to(Object& o, const Rigid2& game) {
  const Rigid2 own = about_pivot(game.angle, o.grid.centre(), game.translation);
  // The state sits in placed_now = L ∘ own_now (L: the parent's lock and the pull-back); the
  // same L with the new own frame is where it goes.
  const Rigid2 lead = compose(o.placed_now, inverse(o.own_now));
  const Rigid2 to_own = compose(own, inverse(o.own_now));
  detail::move_state(o, compose(lead, compose(to_own, inverse(lead))));
  o.own_prev = compose(to_own, o.own_prev);
  o.own_now = o.driven_now = own;
  o.driven_before = o.driven_from = o.driven_to = o.driven_next = game;
  o.driven_before_time = o.driven_from_time = o.driven_to_time = clock;
  o.driven_fresh = false;
  o.outputs_stale = true;
  ++stats.teleports;
}

void World::Impl::rest_in_place(Object& o) {
  const detail::Transform place(o.placed_now);
  for (std::size_t i = 0; i < o.n(); ++i) {
    const glm::vec2 p = place({o.rest_x[i], o.rest_y[i]});
    o.x[i] = o.prev_x[i] = o.tx[i] = p.x;
    o.y[i] = o.prev_y[i] = o.ty[i] = p.y;
    o.vx[i] = o.vy[i] = 0.f;
  }
  o.placed_prev = o.placed_now;
  o.own_prev = o.own_now;
  follow_through::pause(o.follow);
  staging::clear(o.staging);
  anticipation::cancel(o.anticipation);
  impact::cancel(o.impact);
  o.centre = o.centre_prev = place(o.grid.centre());
  o.history_count = 0;
  o.driven_velocity = glm::vec2(0.f);
  o.speed = 0.f;
  o.goal_folded = false;
  if (o.driven() && !o.driven_fresh) {  // the game's transform stays, held from now on
    o.driven_before = o.driven_from = o.driven_to;
    o.driven_before_time = o.driven_from_time = o.driven_to_time = clock;
  }
  o.outputs_stale = true;
}

}  // namespace toonamp
