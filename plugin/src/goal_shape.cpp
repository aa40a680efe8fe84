// The goal shape's column lines and its one per-node pass (goal_shape.h).

#include "goal_shape.h"

#include <algorithm>

#include "numeric.h"
#include "simd.h"

namespace toonamp::detail {

void GoalColumns::clear(int columns) {
  nx = columns;
  std::fill(px, px + columns, 0.f);
  std::fill(py, py + columns, 0.f);
  std::fill(qx, qx + columns, 0.f);
  std::fill(qy, qy + columns, 0.f);
}

TOONAMP_HOT void rigid_columns(const LatticeGrid& grid, const Rigid2& frame, GoalColumns& g) {
  const Transform place(frame);
  const glm::vec2 down = place.rotate({0.f, grid.cell_size});
  const int row = grid.line_of_action_row();
  g.nx = grid.nx;
  for (int c = 0; c < grid.nx; ++c) {
    const glm::vec2 p = place(grid.rest(c, row));
    g.px[c] = p.x, g.py[c] = p.y, g.qx[c] = down.x, g.qy[c] = down.y;
  }
}

void add_columns_to(const LatticeGrid& grid, const GoalColumns& g, std::span<float> tx, std::span<float> ty) {
  const int row = grid.line_of_action_row();
  for (int r = 0; r < grid.ny; ++r) {
    const float d = float(r - row);
    float* __restrict x = tx.data() + std::size_t(r) * std::size_t(grid.nx);
    float* __restrict y = ty.data() + std::size_t(r) * std::size_t(grid.nx);
    for (int c = 0; c < grid.nx; ++c) {
      x[c] += g.px[c] + d * g.qx[c];
      y[c] += g.py[c] + d * g.qy[c];
    }
  }
}

namespace {

// The per-node stages in order, each its amplifier's own: squash & stretch (about the centre),
// the lock.
template <bool kSquash, bool kLock>
inline __attribute__((always_inline)) void stage(const squash_stretch::NodeStage& scale,
                                                 const secondary_motion::NodeStage& turn, float& a, float& b) {
  if constexpr (kSquash) scale(a, b);
  if constexpr (kLock) turn(a, b);
}

template <bool kSquash, bool kLock>
inline __attribute__((always_inline)) void fill(const LatticeGrid& grid, const GoalColumns& g, const NodeStages& st,
                                                float* __restrict tx, float* __restrict ty) {
  const int row = grid.line_of_action_row();
  const std::size_t nx = std::size_t(grid.nx);
  // (Copies: the loop reads them from registers, not through `st`.)
  const squash_stretch::NodeStage scale = st.scale;
  const secondary_motion::NodeStage turn = st.turn;
  const float* __restrict px = g.px;
  const float* __restrict py = g.py;
  const float* __restrict qx = g.qx;
  const float* __restrict qy = g.qy;
  const std::size_t n = nx * std::size_t(grid.ny);
  if (nx < std::size_t(kGoalBlock) / 2 || n < std::size_t(kGoalBlock)) {  // (a block would span > 3 rows)
    for (int r = 0; r < grid.ny; ++r) {
      const float d = float(r - row);
      TOONAMP_IVDEP for (std::size_t c = 0; c < nx; ++c) {
        float a = px[c] + d * qx[c], b = py[c] + d * qy[c];
        stage<kSquash, kLock>(scale, turn, a, b);
        tx[std::size_t(r) * nx + c] = a;
        ty[std::size_t(r) * nx + c] = b;
      }
    }
    return;
  }
  // Flat blocks of kGoalBlock nodes, no remainder loops: a block starting at column c0 of row r
  // reads columns c0 … c0 + 15 (fill_goal repeated the first ones after the last) and its lanes
  // past the row's end are one or two rows further down. The last block overlaps the one before
  // (it writes the same values again). The same arithmetic per node as row by row.
  const float nxf = float(nx), nx2f = 2.f * float(nx);
  std::size_t r = 0, c0 = 0;  // where the block starts (kept by steps: a division per block costs more)
  for (std::size_t b0 = 0; b0 < n; b0 += std::size_t(kGoalBlock)) {
    std::size_t start = b0;
    if (b0 + std::size_t(kGoalBlock) > n) {  // the last block: moved back to end at n
      start = n - std::size_t(kGoalBlock);
      r = start / nx, c0 = start - r * nx;
    }
    const float d0 = float(int(r) - row), c0f = float(c0);
    float* __restrict x = tx + start;
    float* __restrict y = ty + start;
    TOONAMP_IVDEP for (std::size_t l = 0; l < std::size_t(kGoalBlock); ++l) {
      const float k = c0f + float(int(l));
      const float d = d0 + ((k >= nxf ? 1.f : 0.f) + (k >= nx2f ? 1.f : 0.f));
      float a = px[c0 + l] + d * qx[c0 + l], b = py[c0 + l] + d * qy[c0 + l];
      stage<kSquash, kLock>(scale, turn, a, b);
      x[l] = a;
      y[l] = b;
    }
    for (c0 += std::size_t(kGoalBlock); c0 >= nx; c0 -= nx) ++r;
  }
}

template <bool kSquash>
inline __attribute__((always_inline)) void fill_lock(const LatticeGrid& grid, const GoalColumns& g,
                                                     const NodeStages& st, float* tx, float* ty) {
  if (st.lock) fill<kSquash, true>(grid, g, st, tx, ty);
  else fill<kSquash, false>(grid, g, st, tx, ty);
}

}  // namespace

TOONAMP_HOT TOONAMP_CLONES void fill_goal(const LatticeGrid& grid, GoalColumns& g, const NodeStages& stages, float* tx,
                              float* ty) {
  for (int j = 0; j < kGoalBlock; ++j) {  // the first columns again after the last (see fill)
    const int c = j < grid.nx ? j : j - grid.nx;
    g.px[grid.nx + j] = g.px[c], g.py[grid.nx + j] = g.py[c], g.qx[grid.nx + j] = g.qx[c], g.qy[grid.nx + j] = g.qy[c];
  }
  if (stages.squash) fill_lock<true>(grid, g, stages, tx, ty);
  else fill_lock<false>(grid, g, stages, tx, ty);
}

}  // namespace toonamp::detail
