// The outputs of a step (world/world_impl.h): the lattice between the last two internal steps,
// strokes and sprite through the embedding, the line of action, the trails.
// Before any #include (see simd.h): hot loops vectorised at any build type.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("O3", "no-trapping-math")
#endif

#include <algorithm>

#include "../inversion_guard.h"
#include "../simd.h"
#include "world_impl.h"

namespace toonamp {

TOONAMP_HOT void World::Impl::write_outputs(Object& o, float alpha) {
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
