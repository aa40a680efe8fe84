// The outputs of a step (world/world_impl.h): the lattice between the last two internal steps,
// strokes and sprite through the embedding, the line of action, the trails.

#include <algorithm>

#include "../inversion_guard.h"
#include "../simd.h"
#include "world_impl.h"

namespace toonamp {

namespace {

// The points (x, y) moved by `a` and weighted by `wa`, plus (x2, y2) moved by `b` and weighted by
// `wb`, into (ox, oy).
TOONAMP_HOT TOONAMP_CLONES void blend_moved(const Rigid2& a, float wa, const float* __restrict x, const float* __restrict y,
                                     const Rigid2& b, float wb, const float* __restrict x2,
                                     const float* __restrict y2, float* __restrict ox, float* __restrict oy,
                                     std::size_t n) {
  const detail::Transform ta(a), tb(b);
  const float ac = wa * ta.c, as = wa * ta.s, bc = wb * tb.c, bs = wb * tb.s;
  const glm::vec2 k = wa * ta.t + wb * tb.t;
  for (std::size_t i = 0; i < n; ++i) {
    ox[i] = ac * x[i] - as * y[i] + bc * x2[i] - bs * y2[i] + k.x;
    oy[i] = as * x[i] + ac * y[i] + bs * x2[i] + bc * y2[i] + k.y;
  }
}

}  // namespace

TOONAMP_HOT void World::Impl::write_outputs(Object& o, float alpha) {
  const std::size_t n = o.n();
  // The shape is interpolated in the frames the two internal steps placed it in, and shown in the
  // frame of the clock's moment: for a driven object the game's own transform now, so with no
  // amplifier the object is drawn exactly where the game put it, whatever the frame rate.
  const Rigid2 game_now = about_pivot(o.driven_to.angle, o.grid.centre(), o.driven_to.translation);
  const bool at_game = !o.driven() || !o.stepped || o.own_now == game_now;
  if (alpha >= 1.f && at_game) {  // at a step: prev_x/prev_y may be older (see World::step)
    std::copy(o.x.begin(), o.x.end(), o.out_x.begin());
    std::copy(o.y.begin(), o.y.end(), o.out_y.begin());
  } else {
    const float a = std::min(alpha, 1.f);
    Rigid2 shown = detail::lerp_frame(o.placed_prev, o.placed_now, a);
    if (o.driven()) shown = compose(shown, compose(inverse(detail::lerp_frame(o.own_prev, o.own_now, a)), game_now));
    const Rigid2 from_prev = compose(shown, inverse(o.placed_prev)), from_now = compose(shown, inverse(o.placed_now));
    blend_moved(from_prev, 1.f - a, o.prev_x.data(), o.prev_y.data(), from_now, a, o.x.data(), o.y.data(),
                o.out_x.data(), o.out_y.data(), a < 1.f ? n : 0);
    if (a >= 1.f) blend_moved(from_now, 1.f, o.x.data(), o.y.data(), from_now, 0.f, o.x.data(), o.y.data(),
                              o.out_x.data(), o.out_y.data(), n);
    // Interpolating two valid lattices can fold a cell that turned fast (a spike): then show the
    // nearer of the two states as it is, in the same frame (a jump of at most half a step).
    if (a < 1.f && detail::count_thin_cells(o.grid, o.out_x.data(), o.out_y.data(), o.cell_valid, 0.f)) {
      if (a < 0.5f)
        blend_moved(from_prev, 1.f, o.prev_x.data(), o.prev_y.data(), from_prev, 0.f, o.prev_x.data(),
                    o.prev_y.data(), o.out_x.data(), o.out_y.data(), n);
      else
        blend_moved(from_now, 1.f, o.x.data(), o.y.data(), from_now, 0.f, o.x.data(), o.y.data(), o.out_x.data(),
                    o.out_y.data(), n);
    }
  }
  // (Only the used cells' coefficients are written, and only they are read.)
  bilinear_coefficients(o.grid, o.out_x, o.out_y, o.used_cells, coeff_scratch);
  deform_points(o.stroke_embedding, coeff_scratch, o.stroke_out);
  deform_points(o.sprite_embedding, coeff_scratch, o.sprite_out);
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

}  // namespace toonamp
