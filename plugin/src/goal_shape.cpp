// The goal shape's column lines and its one per-node pass (goal_shape.h).
// Before any #include (see simd.h): hot loops vectorised at any build type.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("O3", "no-trapping-math")
#endif

#include "goal_shape.h"

#include <algorithm>

#include "numeric.h"
#include "simd.h"

namespace toonamp::detail {

namespace {
int padded(int columns) { return (columns + kGoalBlock - 1) / kGoalBlock * kGoalBlock; }
}  // namespace

void GoalColumns::clear(int columns) {
  nx = columns;
  const int all = padded(columns);
  std::fill(px, px + all, 0.f);
  std::fill(py, py + all, 0.f);
  std::fill(qx, qx + all, 0.f);
  std::fill(qy, qy + all, 0.f);
}

void rigid_columns(const LatticeGrid& grid, const Rigid2& frame, GoalColumns& g) {
  const Transform place(frame);
  const glm::vec2 down = place.rotate({0.f, grid.cell_size});
  const int row = grid.line_of_action_row();
  g.nx = grid.nx;
  for (int c = 0; c < grid.nx; ++c) {
    const glm::vec2 p = place(grid.rest(c, row));
    g.px[c] = p.x, g.py[c] = p.y, g.qx[c] = down.x, g.qy[c] = down.y;
  }
  for (int c = grid.nx; c < padded(grid.nx); ++c) g.px[c] = g.py[c] = g.qx[c] = g.qy[c] = 0.f;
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

void projection_range(const LatticeGrid& grid, const GoalColumns& g, glm::vec2 tangent, float& lo, float& hi) {
  // Along a column the goal is linear in the row, so the side columns reach their extremes in
  // the first and last rows: those two rows are the whole boundary's range.
  const float d0 = float(-grid.line_of_action_row()), d1 = float(grid.ny - 1 - grid.line_of_action_row());
  float l0 = 1e30f, l1 = 1e30f, h0 = -1e30f, h1 = -1e30f;  // two chains each (min/max latency)
  for (int c = 0; c < grid.nx; ++c) {
    const float a = (g.px[c] + d0 * g.qx[c]) * tangent.x + (g.py[c] + d0 * g.qy[c]) * tangent.y;
    const float b = (g.px[c] + d1 * g.qx[c]) * tangent.x + (g.py[c] + d1 * g.qy[c]) * tangent.y;
    l0 = std::min(l0, a), h0 = std::max(h0, a);
    l1 = std::min(l1, b), h1 = std::max(h1, b);
  }
  lo = std::min(l0, l1), hi = std::max(h0, h1);
}

namespace {

// The per-node stages in order: time warp, squash & stretch (about the centre), the lock.
template <bool kWarp, bool kSquash, bool kLock>
inline __attribute__((always_inline)) void stage(const time_warp::Warp& w, float cx, float cy, float m00, float m01,
                                                 float m11, float lc, float ls, float ltx, float lty, float& a,
                                                 float& b) {
  if constexpr (kWarp) time_warp::warp(w, a, b);
  if constexpr (kSquash) {
    const float dx = a - cx, dy = b - cy;
    a = cx + m00 * dx + m01 * dy;
    b = cy + m01 * dx + m11 * dy;
  }
  if constexpr (kLock) {
    const float u = a, v = b;
    a = lc * u - ls * v + ltx;
    b = ls * u + lc * v + lty;
  }
}

template <bool kWarp, bool kSquash, bool kLock>
inline __attribute__((always_inline)) void fill(const LatticeGrid& grid, const GoalColumns& g, const NodeStages& st,
                                                float* __restrict tx, float* __restrict ty) {
  const int row = grid.line_of_action_row();
  const std::size_t nx = std::size_t(grid.nx);
  const time_warp::Warp w = st.w;
  const float cx = st.centre.x, cy = st.centre.y, m00 = st.m00, m01 = st.m01, m11 = st.m11;
  const float lc = st.c, ls = st.s, ltx = st.t.x, lty = st.t.y;
  const float* __restrict px = g.px;
  const float* __restrict py = g.py;
  const float* __restrict qx = g.qx;
  const float* __restrict qy = g.qy;
  // Whole blocks of kGoalBlock columns (no remainder loops): a row's extra lanes spill into the
  // next rows, which are written after it; rows whose spill would pass the end are written exactly.
  const std::size_t blocks = (nx + kGoalBlock - 1) / kGoalBlock, n = nx * std::size_t(grid.ny);
  for (int r = 0; r < grid.ny; ++r) {
    const float d = float(r - row);
    float* __restrict x = tx + std::size_t(r) * nx;
    float* __restrict y = ty + std::size_t(r) * nx;
    const std::size_t whole = blocks * std::size_t(kGoalBlock);
    const std::size_t end = std::size_t(r) * nx + whole <= n ? whole : nx;
    if (end % std::size_t(kGoalBlock) == 0) {
      for (std::size_t k = 0; k < end; k += std::size_t(kGoalBlock))
        TOONAMP_IVDEP for (std::size_t l = 0; l < std::size_t(kGoalBlock); ++l) {
          float a = px[k + l] + d * qx[k + l], b = py[k + l] + d * qy[k + l];
          stage<kWarp, kSquash, kLock>(w, cx, cy, m00, m01, m11, lc, ls, ltx, lty, a, b);
          x[k + l] = a;
          y[k + l] = b;
        }
      continue;
    }
    TOONAMP_IVDEP for (std::size_t c = 0; c < end; ++c) {
      float a = px[c] + d * qx[c], b = py[c] + d * qy[c];
      stage<kWarp, kSquash, kLock>(w, cx, cy, m00, m01, m11, lc, ls, ltx, lty, a, b);
      x[c] = a;
      y[c] = b;
    }
  }
}

template <bool kWarp, bool kSquash>
inline __attribute__((always_inline)) void fill_lock(const LatticeGrid& grid, const GoalColumns& g,
                                                     const NodeStages& st, float* tx, float* ty) {
  if (st.lock) fill<kWarp, kSquash, true>(grid, g, st, tx, ty);
  else fill<kWarp, kSquash, false>(grid, g, st, tx, ty);
}

template <bool kWarp>
inline __attribute__((always_inline)) void fill_squash(const LatticeGrid& grid, const GoalColumns& g,
                                                       const NodeStages& st, float* tx, float* ty) {
  if (st.squash) fill_lock<kWarp, true>(grid, g, st, tx, ty);
  else fill_lock<kWarp, false>(grid, g, st, tx, ty);
}

}  // namespace

TOONAMP_CLONES void fill_goal(const LatticeGrid& grid, const GoalColumns& g, const NodeStages& stages, float* tx,
                              float* ty) {
  if (stages.warp) fill_squash<true>(grid, g, stages, tx, ty);
  else fill_squash<false>(grid, g, stages, tx, ty);
}

}  // namespace toonamp::detail
