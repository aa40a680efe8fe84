// Follow-through: the dynamics stage (DESIGN.md §3.3). Passive nodes are pulled toward their
// shape-matching goals (Müller et al. 2005, eq. 3: v += α(g − x)/h, x += h·v), rigid nodes are
// kinematic, stationary nodes stay at rest. The inversion guard ("making the grid stiffer when it
// is close to being inverted", paper "IMPLEMENTATION") raises α toward 1 in thin cells.
// Before any #include, so inline helpers from headers get the same options (else GCC will not
// inline them into the hot loops). See simd.h.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("O3", "no-trapping-math")
#endif

#include "toonamp/amplifiers/follow_through.h"

#include "../simd.h"

#include <algorithm>
#include <cmath>


namespace toonamp {

void FollowThroughContext::resize(const LatticeGrid& grid) {
  const std::size_t n = std::size_t(grid.node_count());
  matcher.resize(grid.nx, grid.ny);
  gx.assign(n, 0.f);
  gy.assign(n, 0.f);
  alpha.assign(n, 0.f);
  kind.assign(n, 0.f);
  area.assign(n, 0.f);
  cell_valid.assign(n, 0.f);
  last_tx.assign(n, 0.f);
  last_ty.assign(n, 0.f);
  primed = false;
  for (int j = 0; j + 1 < grid.ny; ++j)
    for (int i = 0; i + 1 < grid.nx; ++i) cell_valid[std::size_t(grid.index(i, j))] = 1.f;
}

namespace follow_through {

void ensure_anchor(const LatticeGrid& grid, std::span<NodeRole> roles) {
  for (NodeRole r : roles)
    if (r == NodeRole::kRigid) return;
  const int ci = grid.nx / 2, cj = grid.ny / 2;
  for (int j = std::max(0, cj - 1); j <= std::min(grid.ny - 1, cj + 1); ++j)
    for (int i = std::max(0, ci - 1); i <= std::min(grid.nx - 1, ci + 1); ++i)
      if (roles[std::size_t(grid.index(i, j))] == NodeRole::kPassive)
        roles[std::size_t(grid.index(i, j))] = NodeRole::kRigid;
}

TOONAMP_CLONES int step(const FollowThroughSettings& settings, const SolverSettings& solver,
          const LatticeGrid& grid, float object_size, float h, LatticeNodes nodes,
          FollowThroughContext& ctx) {
  const std::size_t n = std::size_t(grid.node_count());
  const std::size_t nx = std::size_t(grid.nx);
  ctx.matcher.goals(solver.region_half_width, nodes.x, nodes.y, nodes.tx, nodes.ty, ctx.gx, ctx.gy);

  const float base = std::isfinite(settings.strength) ? std::clamp(settings.strength, 1e-3f, 1.f) : 0.3f;
  const float guard =
      std::isfinite(solver.inversion_guard) ? std::clamp(solver.inversion_guard, 0.f, 0.95f) : 0.3f;

  // Inversion guard: the cell areas of the current positions (kept from the end of the last step
  // when nothing moved the nodes since), then, only if some cell is thin, stiffness for its nodes.
  // The cells of the last column are not cells and are masked to "fine".
  float* __restrict area = ctx.area.data();
  const float* __restrict valid = ctx.cell_valid.data();
  const float rest_area = grid.cell_size * grid.cell_size;
  const float thin = guard * rest_area;
  const std::size_t cells = n - nx - 1;
  const float hard = kMinCellAreaRatio * rest_area;
  // Fills `area`, counts the thin cells into ctx.thin_cells, returns the cells at the hard limit.
  const auto measure = [&] {
    const float* __restrict x = nodes.x.data();
    const float* __restrict y = nodes.y.data();
    int below_thin = 0, below_hard = 0;
    TOONAMP_IVDEP
    for (std::size_t i = 0; i < cells; ++i) {
      const float a = 0.5f * ((x[i + nx + 1] - x[i]) * (y[i + nx] - y[i + 1]) -
                              (y[i + nx + 1] - y[i]) * (x[i + nx] - x[i + 1]));
      const float v = valid[i] > 0.f ? a : rest_area;
      area[i] = v;
      below_thin += v > thin ? 0 : 1;  // NaN counts
      below_hard += v > hard ? 0 : 1;
    }
    ctx.thin_cells = below_thin;
    return below_hard;
  };
  if (!ctx.areas_valid) measure();
  const int any_thin = ctx.thin_cells;
  float* __restrict alpha = ctx.alpha.data();
  std::fill(alpha, alpha + n, base);
  if (any_thin && guard > 0.f) {
    for (int j = 0; j + 1 < grid.ny; ++j)
      for (int i = 0; i + 1 < grid.nx; ++i) {
        const std::size_t c = std::size_t(grid.index(i, j));
        if (!(area[c] < thin)) continue;
        const float t = std::isfinite(area[c]) ? std::clamp(area[c] / thin, 0.f, 1.f) : 0.f;
        const float a = base + (1.f - base) * (1.f - t);
        for (std::size_t k : {c, c + 1, c + nx, c + nx + 1}) alpha[k] = std::max(alpha[k], a);
      }
  }

  float* __restrict kind = ctx.kind.data();
  if (ctx.roles_changed) {
    for (std::size_t i = 0; i < n; ++i) kind[i] = float(std::uint8_t(nodes.roles[i]));
    ctx.roles_changed = false;
  }

  const float keep = 1.f - (std::isfinite(solver.damping) ? std::clamp(solver.damping, 0.f, 1.f) : 0.1f);
  const float vmax = std::max(1.f, (std::isfinite(solver.max_speed) ? std::max(solver.max_speed, 0.f) : 60.f) *
                                       std::max(object_size, 1.f));
  const float inv_h = 1.f / h;
  if (!ctx.primed) {
    std::copy(nodes.tx.begin(), nodes.tx.end(), ctx.last_tx.begin());
    std::copy(nodes.ty.begin(), nodes.ty.end(), ctx.last_ty.begin());
    ctx.primed = true;
  }
  float* __restrict ltx = ctx.last_tx.data();
  float* __restrict lty = ctx.last_ty.data();
  float* __restrict px = nodes.x.data();
  float* __restrict py = nodes.y.data();
  float* __restrict vx = nodes.vx.data();
  float* __restrict vy = nodes.vy.data();
  const float* __restrict gx = ctx.gx.data();
  const float* __restrict gy = ctx.gy.data();
  const float* __restrict tx = nodes.tx.data();
  const float* __restrict ty = nodes.ty.data();
  const float* __restrict rx = nodes.rest_x.data();
  const float* __restrict ry = nodes.rest_y.data();
TOONAMP_IVDEP
  for (std::size_t i = 0; i < n; ++i) {
    // Every load up front (so the selects below are plain blends and the loop vectorises).
    const float xi = px[i], yi = py[i], txi = tx[i], tyi = ty[i], rxi = rx[i], ryi = ry[i];
    const float k = kind[i];
    // Passive: pulled toward the goal; the velocity relative to the target's is damped.
    const float rvx = (txi - ltx[i]) * inv_h, rvy = (tyi - lty[i]) * inv_h;
    float pvx = rvx + (vx[i] + alpha[i] * (gx[i] - xi) * inv_h - rvx) * keep;
    float pvy = rvy + (vy[i] + alpha[i] * (gy[i] - yi) * inv_h - rvy) * keep;
    pvx = pvx > vmax ? vmax : (pvx < -vmax ? -vmax : pvx);
    pvy = pvy > vmax ? vmax : (pvy < -vmax ? -vmax : pvy);
    const float pxn = xi + h * pvx, pyn = yi + h * pvy;
    // Rigid: on the target. Stationary: at rest.
    const bool rigid = k == 1.f, kin = k != 0.f;
    const float kx = rigid ? txi : rxi, ky = rigid ? tyi : ryi;
    const float nxp = kin ? kx : pxn, nyp = kin ? ky : pyn;
    const float nvx = kin ? (kx - xi) * inv_h : pvx, nvy = kin ? (ky - yi) * inv_h : pvy;
    px[i] = nxp;
    py[i] = nyp;
    vx[i] = nvx;
    vy[i] = nvy;
    ltx[i] = txi;
    lty[i] = tyi;
  }
  // Never NaN: a non-finite result snaps to the target, at rest. (A second pass: one loop with
  // every select is too much for the vectoriser's if-conversion.)
TOONAMP_IVDEP
  for (std::size_t i = 0; i < n; ++i) {
    const float xi = px[i], yi = py[i], vxi = vx[i], vyi = vy[i], txi = tx[i], tyi = ty[i];
    const bool ok = std::fabs(xi) + std::fabs(yi) + std::fabs(vxi) + std::fabs(vyi) < 1e30f;
    px[i] = ok ? xi : txi;
    py[i] = ok ? yi : tyi;
    vx[i] = ok ? vxi : 0.f;
    vy[i] = ok ? vyi : 0.f;
  }
  // The new areas: this step's inversion check, and the next step's guard.
  ctx.areas_valid = true;
  return measure();
}

}  // namespace follow_through
}  // namespace toonamp
