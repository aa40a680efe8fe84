// The inversion guard (inversion_guard.h): the goal-shape and lattice guards the world calls, and
// the flat-loop kernels they run.

#include "inversion_guard.h"

#include <algorithm>

#include <glm/vec2.hpp>

#include "numeric.h"

namespace toonamp::detail {
namespace {

// t = b + λ·(t − b) in place, with b the rest shape carried by `frame`.
TOONAMP_CLONES void blend_toward_rest(const Rigid2& frame, float lambda, const float* __restrict rx,
                                      const float* __restrict ry, float* __restrict tx, float* __restrict ty,
                                      std::size_t n) {
  const Transform place(frame);
  const float c = place.c, s = place.s, ox = place.t.x, oy = place.t.y;
  for (std::size_t i = 0; i < n; ++i) {
    const float bx = c * rx[i] - s * ry[i] + ox, by = s * rx[i] + c * ry[i] + oy;
    tx[i] = bx + lambda * (tx[i] - bx);
    ty[i] = by + lambda * (ty[i] - by);
  }
}

}  // namespace

TOONAMP_HOT GuardAction unfold_goal_shape(const GuardedLattice& l, const Rigid2& frame, bool& folded) {
  const auto thin = [&] { return count_thin_cells(l.grid, l.tx.data(), l.ty.data(), l.cell_valid, kMinTargetRatio); };
  // Each cell's area is quadratic in λ, so one pass tells which of the first blends unfold every
  // cell: start there, and count again unless the margin is clear. Each blend is relative to the
  // last one.
  const Transform place(frame);
  bool sure = false;
  const int skip =
      first_unfolded_blend(l.grid, place.c, place.s, l.tx.data(), l.ty.data(), l.cell_valid, kMinTargetRatio, sure);
  // (Coming from the count, the goal folds: then λ = 1 is not an answer even if estimated so.)
  if (skip == 0 && folded && (sure || thin() == 0)) {
    folded = false;
    return GuardAction::kNone;
  }
  folded = true;
  float lambda = 1.f, applied = 1.f;
  for (int attempt = 1; attempt <= 12; ++attempt) {
    lambda = attempt == 12 ? 0.f : lambda * 0.5f;
    if (attempt < skip) continue;
    blend_toward_rest(frame, lambda / applied, l.rest_x.data(), l.rest_y.data(), l.tx.data(), l.ty.data(),
                      l.tx.size());
    applied = lambda;
    if ((attempt == skip && sure) || thin() == 0) break;
  }
  return GuardAction::kBlended;
}

TOONAMP_HOT GuardAction guard_lattice(const GuardedLattice& l, const Rigid2& frame, const float* fixed, std::span<float> scratch) {
  const LatticeGrid& g = l.grid;
  const auto thin = [&] { return count_thin_cells(g, l.x.data(), l.y.data(), l.cell_valid, kMinCellAreaRatio); };
  const std::size_t n = l.x.size();
  const float limit = kMinCellAreaRatio * g.cell_size * g.cell_size;
  const float want = 0.5f * (kMinCellAreaRatio + kMinTargetRatio) * g.cell_size * g.cell_size;
  // Each round counts the thin cells before it repairs them: the first round is also the check.
  for (int round = 0; round < kReleaseRounds; ++round) {
    const auto how = round == 0 ? Release::kPartOfTheWay : Release::kToTargets;
    if (release_thin_cells(g, how, limit, want, l.cell_valid, fixed, l.tx.data(), l.ty.data(), l.x.data(),
                           l.y.data(), l.vx.data(), l.vy.data(), scratch.data()) == 0)
      return round == 0 ? GuardAction::kNone : GuardAction::kRepaired;
  }
  if (thin() == 0) return GuardAction::kRepaired;
  // The whole lattice on its goal, at rest; then the rest shape in the rigid frame; then the rest
  // shape itself (stationary nodes give way for that step).
  for (std::size_t i = 0; i < n; ++i) l.x[i] = l.tx[i], l.y[i] = l.ty[i], l.vx[i] = l.vy[i] = 0.f;
  if (thin() == 0) return GuardAction::kSnapped;
  const Transform place(frame);
  for (std::size_t i = 0; i < n; ++i) {
    const glm::vec2 b = place({l.rest_x[i], l.rest_y[i]});
    l.x[i] = b.x, l.y[i] = b.y;
  }
  if (thin() == 0) return GuardAction::kSnapped;
  std::copy(l.rest_x.begin(), l.rest_x.end(), l.x.begin());
  std::copy(l.rest_y.begin(), l.rest_y.end(), l.y.begin());
  return GuardAction::kSnapped;
}

TOONAMP_HOT TOONAMP_CLONES int count_thin_cells(const LatticeGrid& g, const float* __restrict x, const float* __restrict y,
                     const float* __restrict valid, float min_ratio) {
  const std::size_t n = std::size_t(g.node_count()), nx = std::size_t(g.nx);
  const float limit = min_ratio * g.cell_size * g.cell_size;
  int thin = 0;
  for (std::size_t i = 0; i + nx + 1 < n; ++i) {
    const float a = 0.5f * ((x[i + nx + 1] - x[i]) * (y[i + nx] - y[i + 1]) -
                            (y[i + nx + 1] - y[i]) * (x[i + nx] - x[i + 1]));
    // NaN compares false: counted as thin.
    thin += (valid[i] > 0.f && !(a > limit)) ? 1 : 0;
  }
  return thin;
}

TOONAMP_HOT TOONAMP_CLONES int first_unfolded_blend(const LatticeGrid& g, float c, float s, const float* __restrict x,
                                           const float* __restrict y, const float* __restrict valid,
                                           float min_ratio, bool& sure) {
  sure = false;
  const std::size_t n = std::size_t(g.node_count()), nx = std::size_t(g.nx);
  if (n <= nx + 1) return 0;
  const std::size_t cells = n - nx - 1;
  const float h = g.cell_size, rest = h * h;
  const float c0 = rest - min_ratio * rest;  // the area's margin at λ = 0
  // The rest cell's diagonals (h, h) and (−h, h), turned.
  const float d1bx = h * (c - s), d1by = h * (s + c), d2bx = -h * (c + s), d2by = h * (c - s);
  // The smallest margin at each λ, over 16 lanes of cells (a plain `m = min(m, v)` reduction does
  // not vectorise without fast-math).
  float m[kBlendsEstimated][16];
  for (auto& row : m)
    for (float& v : row) v = 1e30f;
  const auto margins = [&](std::size_t i, float* out) __attribute__((always_inline)) {
    // area(λ) − limit = c0 + λ·(a1 + λ·a2), with e the diagonals' change from rest to the targets.
    const float d1ex = (x[i + nx + 1] - x[i]) - d1bx, d1ey = (y[i + nx + 1] - y[i]) - d1by;
    const float d2ex = (x[i + nx] - x[i + 1]) - d2bx, d2ey = (y[i + nx] - y[i + 1]) - d2by;
    float a1 = 0.5f * ((d1bx * d2ey - d1by * d2ex) + (d1ex * d2by - d1ey * d2bx));
    float a2 = 0.5f * (d1ex * d2ey - d1ey * d2ex);
    // Once per cell rather than per λ: a cell that is no cell always passes (its margin stays
    // c0), a NaN always fails.
    const bool ok = valid[i] > 0.f, nan = !(a1 == a1) || !(a2 == a2);
    a1 = ok ? (nan ? -1e30f : a1) : 0.f;
    a2 = ok && !nan ? a2 : 0.f;
    float lambda = 2.f;
    for (int k = 0; k < kBlendsEstimated; ++k) {
      lambda *= 0.5f;  // 1, ½, ¼, …
      out[k] = c0 + lambda * (a1 + lambda * a2);
    }
  };
  std::size_t i = 0;
  for (; i + 16 <= cells; i += 16) {
    TOONAMP_IVDEP for (int l = 0; l < 16; ++l) {
      float q[kBlendsEstimated];
      margins(i + std::size_t(l), q);
      for (int k = 0; k < kBlendsEstimated; ++k) m[k][l] = q[k] < m[k][l] ? q[k] : m[k][l];
    }
  }
  for (; i < cells; ++i) {
    float q[kBlendsEstimated];
    margins(i, q);
    for (int k = 0; k < kBlendsEstimated; ++k) m[k][0] = q[k] < m[k][0] ? q[k] : m[k][0];
  }
  for (int k = 0; k < kBlendsEstimated; ++k) {
    float least = 1e30f;
    for (float v : m[k]) least = v < least ? v : least;
    if (least > 0.f) {
      sure = least > 0.01f * rest;
      return k;
    }
  }
  return kBlendsEstimated;
}

// Part of the way first, not to the targets: all the way pops a squash back (a landing jelly's by
// nearly two cells in one step). Every cell is judged on the positions as they came, then every
// node moved by the most its cells ask: cell by cell in order, a node shared by two thin cells
// would go where the first one sent it, and a mirrored lattice come out lopsided. To the targets,
// in order (each cell sees what the one before moved), for what that does not repair: a goal
// that jumps (arcs turning the row round) thins cells faster than part of the way can follow.
// The areas come from one vectorised pass; only thin cells, and the cells after one whose nodes
// moved, are looked at again.
TOONAMP_HOT TOONAMP_CLONES int release_thin_cells(const LatticeGrid& g, Release how, float limit, float want,
                                       const float* __restrict valid, const float* __restrict fixed,
                                       const float* __restrict tx, const float* __restrict ty, float* __restrict x,
                                       float* __restrict y, float* __restrict vx, float* __restrict vy,
                                       float* __restrict scratch) {
  const std::size_t nx = std::size_t(g.nx), n = std::size_t(g.node_count());
  if (n <= nx + 1) return 0;
  const std::size_t cells = n - nx - 1;
  float* __restrict ar = scratch;      // per cell: its area, or −1 to look again
  float* __restrict t = scratch + n;   // per node: how far it moves (part of the way)
  int thin = 0;
  TOONAMP_IVDEP for (std::size_t i = 0; i < cells; ++i) {
    const float a = 0.5f * ((x[i + nx + 1] - x[i]) * (y[i + nx] - y[i + 1]) -
                            (y[i + nx + 1] - y[i]) * (x[i + nx] - x[i + 1]));
    const float v = valid[i] > 0.f ? (a == a ? a : -1.f) : 1e30f;  // (a NaN area is thin)
    ar[i] = v;
    thin += v > limit ? 0 : 1;
  }
  if (thin == 0) return 0;
  const auto area = [&](const std::size_t* k, float f) {  // the free corners moved by f toward their targets
    float px[4], py[4];
    for (int c = 0; c < 4; ++c) {
      const float m = fixed[k[c]] == 0.f ? f : 0.f;
      px[c] = x[k[c]] + m * (tx[k[c]] - x[k[c]]);
      py[c] = y[k[c]] + m * (ty[k[c]] - y[k[c]]);
    }
    return 0.5f * ((px[3] - px[0]) * (py[2] - py[1]) - (py[3] - py[0]) * (px[2] - px[1]));
  };
  if (how == Release::kToTargets) {
    for (std::size_t i = 0; i < cells; ++i) {
      if (ar[i] > limit) continue;
      const std::size_t k[4] = {i, i + 1, i + nx, i + nx + 1};
      if (ar[i] < 0.f && area(k, 0.f) > limit) continue;  // looked at again: fine after all
      for (std::size_t c : k)
        if (fixed[c] == 0.f) x[c] = tx[c], y[c] = ty[c], vx[c] = vy[c] = 0.f;
      for (std::size_t c : {i + 1, i + nx - 1, i + nx, i + nx + 1})  // the later cells on those nodes
        if (c < cells && ar[c] < 1e30f) ar[c] = -1.f;
    }
    return thin;
  }
  std::fill(t, t + n, 0.f);
  for (std::size_t i = 0; i < cells; ++i) {
    if (ar[i] > limit) continue;
    const std::size_t k[4] = {i, i + 1, i + nx, i + nx + 1};
    float f = 1.f;
    for (int s = 1; s < 16; ++s)
      if (area(k, float(s) / 16.f) >= want) {
        f = float(s) / 16.f;
        break;
      }
    for (std::size_t c : k) t[c] = std::max(t[c], f);
  }
  for (std::size_t c = 0; c < n; ++c) {
    if (fixed[c] != 0.f || t[c] == 0.f) continue;
    if (t[c] < 1.f) {
      x[c] += t[c] * (tx[c] - x[c]), y[c] += t[c] * (ty[c] - y[c]);
      vx[c] *= 1.f - t[c], vy[c] *= 1.f - t[c];
    } else {  // (exactly, so that a NaN node comes back)
      x[c] = tx[c], y[c] = ty[c], vx[c] = vy[c] = 0.f;
    }
  }
  return thin;
}

}  // namespace toonamp::detail
