// Follow-through: the dynamics stage (docs/ARCHITECTURE.md, Follow-through). Passive nodes are
// pulled toward their shape-matching goals (Müller et al. 2005, eq. 3: v += α(g − x)/h, x += h·v),
// rigid nodes are kinematic, stationary nodes stay at rest. The inversion guard ("making the grid
// stiffer when it is close to being inverted", paper "IMPLEMENTATION") raises α toward 1 and damps
// the motion relative to the targets in cells that are thin or, at their nodes' velocities, soon
// will be.

#include "toonamp/amplifiers/follow_through.h"

#include "../inversion_guard.h"
#include "../memory.h"
#include "../numeric.h"
#include "../shape_match_kernel.h"
#include "../simd.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>


namespace toonamp {
namespace detail {

// The context's arrays, in one block, each from a cache line:
//   stiffness   what each cell asks of its nodes (the inversion guard), after guard cells (at
//               least nx + 1, whole cache lines, so the first cell starts one; none thin, so a
//               node reads its four cells without bounds checks); each step writes it for the
//               next from the cell areas it computes anyway (the areas themselves where it was
//               not stiffening)
//   kind        the roles as the solver reads them: 0 passive, 1 rigid, 2 stationary
//   last_tx/ty  the targets of the previous step (the frame's velocity)
//   cell_valid  1 where a node is a cell's top-left corner (unless shared)
// and what a step keeps for the next (FollowThroughContext::Kept):
//   primed           last_tx/ty hold the last step's targets (false: first step, or just enabled)
//   roles_changed    the roles given to step() differ from the last ones
//   areas_valid      thin_cells (and stiffness) are those of the current positions and velocities
//   stiffness_valid  `stiffness` holds stiffness (else the cell areas)
//   thin_cells       how many cells are, or soon will be, at or below the guard's threshold
//   stiffness_thin   the threshold (cell area) both were computed for
struct FollowThroughAccess {
  struct Arrays {
    float* stiffness;  // the first cell (the guard cells before it)
    float* kind;
    float* last_tx;
    float* last_ty;
    const float* cell_valid;
  };
  static std::size_t guard_cells(std::size_t nx) { return (nx + 16) & ~std::size_t(15); }
  static std::size_t block_size(std::size_t nodes, std::size_t nx, bool own_cell_valid) {
    return whole_lines(guard_cells(nx) + nodes) + (own_cell_valid ? 4 : 3) * whole_lines(nodes);
  }
  static Arrays arrays(FollowThroughContext& c) {
    float* base = cache_line_start(c.block_);
    const std::size_t lines = whole_lines(c.nodes_);
    float* kind = base + whole_lines(guard_cells(c.nx_) + c.nodes_);
    return {base + guard_cells(c.nx_), kind, kind + lines, kind + 2 * lines,
            c.shared_cell_valid_ ? c.shared_cell_valid_ : kind + 3 * lines};
  }
  static FollowThroughContext::Kept& kept(FollowThroughContext& c) { return c.kept_; }
  static ShapeMatcher& matcher(FollowThroughContext& c) { return c.shared_matcher_ ? *c.shared_matcher_ : c.matcher_; }
  static std::size_t nodes(const FollowThroughContext& c) { return c.nodes_; }
};

}  // namespace detail

using Access = detail::FollowThroughAccess;

FollowThroughContext::FollowThroughContext(const FollowThroughContext& other)
    : kept_(other.kept_), shared_matcher_(other.shared_matcher_), shared_cell_valid_(other.shared_cell_valid_),
      nodes_(other.nodes_), nx_(other.nx_), block_(other.block_.get_allocator()),
      matcher_(other.block_.get_allocator().resource()) {
  matcher_ = other.matcher_;  // (assigned: its scratch stays in this context's memory)
  if (other.block_.empty()) return;
  const std::size_t count = other.block_.size() - (detail::kLineFloats - 1);
  std::copy_n(detail::cache_line_start(other.block_), count, detail::assign_on_lines(block_, count));
}

FollowThroughContext& FollowThroughContext::operator=(const FollowThroughContext& other) {
  if (this == &other) return *this;
  kept_ = other.kept_;
  shared_matcher_ = other.shared_matcher_;
  shared_cell_valid_ = other.shared_cell_valid_;
  nodes_ = other.nodes_, nx_ = other.nx_;
  matcher_ = other.matcher_;
  block_.clear();
  if (!other.block_.empty()) {
    const std::size_t count = other.block_.size() - (detail::kLineFloats - 1);
    std::copy_n(detail::cache_line_start(other.block_), count, detail::assign_on_lines(block_, count));
  }
  return *this;
}

void FollowThroughContext::resize(const LatticeGrid& grid, ShapeMatcher* shared_matcher,
                                  const float* shared_cell_valid) {
  // The allocations first: if one fails, the context is as it was.
  const std::size_t nodes = std::size_t(grid.node_count()), nx = std::size_t(grid.nx);
  if (!shared_matcher) matcher_.resize(grid.nx, grid.ny);
  detail::assign_on_lines(block_, Access::block_size(nodes, nx, !shared_cell_valid));
  shared_matcher_ = shared_matcher;
  shared_cell_valid_ = shared_cell_valid;
  nodes_ = nodes, nx_ = nx;
  kept_ = Kept{};
  if (shared_cell_valid_) return;
  float* valid = Access::arrays(*this).kind + 3 * detail::whole_lines(nodes_);
  for (int j = 0; j + 1 < grid.ny; ++j)
    for (int i = 0; i + 1 < grid.nx; ++i) valid[std::size_t(grid.index(i, j))] = 1.f;
}

namespace follow_through {

int anchor_half_width(int nodes) { return std::max(1, int(std::lround(float(nodes - 1) / 8.f))); }

void ensure_anchor(const LatticeGrid& grid, std::span<NodeRole> roles) {
  for (NodeRole r : roles)
    if (r == NodeRole::kRigid) return;
  // The anchor carries the whole body, so it keeps the object's proportions whatever the
  // lattice's resolution. A 3x3 anchor in a fine lattice is a pin: a body lagging round a bend
  // shears the few cells beside it flat, and the lattice guard then pops them open.
  const int ci = grid.nx / 2, cj = grid.ny / 2;
  const int hi = anchor_half_width(grid.nx), hj = anchor_half_width(grid.ny);
  for (int j = std::max(0, cj - hj); j <= std::min(grid.ny - 1, cj + hj); ++j)
    for (int i = std::max(0, ci - hi); i <= std::min(grid.nx - 1, ci + hi); ++i)
      if (roles[std::size_t(grid.index(i, j))] == NodeRole::kPassive)
        roles[std::size_t(grid.index(i, j))] = NodeRole::kRigid;
}

namespace {

// The dynamics' share of the inversion guard (inversion_guard.h): the per-cell rule its pass runs.
using detail::cell_stiffness;
using detail::kGuardLookAhead;
using detail::scan_cells;

// The solver's sink (shape_match_kernel.h): each node integrated in the loop that computes its
// goal, and the new cell areas once their nodes are done: this step's inversion check and the
// next step's count of thin cells. With kAlpha also the next step's stiffness, written over this
// step's (a cell's stiffness is read only by its own four nodes, all done by then); without, the
// areas go there (the next step turns them into stiffness if it needs it, which is rare: the
// division would cost more than the rest of the cell).
// kAlpha: some cell is thin; a node's α is base + (1 − base)·(the most its four cells ask for), the
// same bits as the largest of their αs (rounding is monotonic), and that much of its velocity
// relative to the targets is damped away: α → 1 alone keeps the momentum that is closing the cell.
template <bool kAlpha>
struct Integrate {
  float* __restrict px;
  float* __restrict py;
  float* __restrict vx;
  float* __restrict vy;
  float* __restrict ltx;
  float* __restrict lty;
  const float* __restrict tx;
  const float* __restrict ty;
  const float* __restrict rx;
  const float* __restrict ry;
  const float* __restrict kind;
  float* __restrict stiff;  // per cell, guard-banded: stiff[-nx-1 .. n)
  const float* __restrict valid;
  std::size_t nx, ny;
  float base, soft, h, inv_h, keep, vmax, rest_area, thin, hard, ahead;
  int below_thin = 0, below_hard = 0;
  static constexpr bool kStiffness = kAlpha;  // cells() writes the next step's stiffness

  inline __attribute__((always_inline)) void node(std::size_t i, float gx, float gy) {
    // Every load up front (so the selects below are plain blends and the loop vectorises).
    const float xi = px[i], yi = py[i], txi = tx[i], tyi = ty[i], rxi = rx[i], ryi = ry[i];
    const float k = kind[i];
    float a = base, most = 0.f;
    if constexpr (kAlpha) {
      // (stiff − k)[i], not stiff[i − k]: i − k wraps below 0 (into the guard cells): undefined.
      const float* __restrict w = stiff - 1;
      const float* __restrict n = stiff - nx;
      const float* __restrict nw = stiff - nx - 1;
      const float s0 = stiff[i] > w[i] ? stiff[i] : w[i];
      const float s1 = n[i] > nw[i] ? n[i] : nw[i];
      most = s0 > s1 ? s0 : s1;
      a = base + soft * most;
    }
    // Passive: pulled toward the goal; the velocity relative to the target's is damped.
    const float rvx = (txi - ltx[i]) * inv_h, rvy = (tyi - lty[i]) * inv_h;
    float pvx = rvx + (vx[i] + a * (gx - xi) * inv_h - rvx) * keep;
    float pvy = rvy + (vy[i] + a * (gy - yi) * inv_h - rvy) * keep;
    if constexpr (kAlpha) {
      pvx -= (vx[i] - rvx) * (keep * most * most);
      pvy -= (vy[i] - rvy) * (keep * most * most);
    }
    // (As max then min: one instruction each; the same bits as the nested selects, NaN included.)
    pvx = std::min(std::max(pvx, -vmax), vmax);
    pvy = std::min(std::max(pvy, -vmax), vmax);
    const float pxn = xi + h * pvx, pyn = yi + h * pvy;
    // Rigid: on the target. Stationary: at rest.
    const bool rigid = k == 1.f, kin = k != 0.f;
    const float kx = rigid ? txi : rxi, ky = rigid ? tyi : ryi;
    const float nxi = kin ? kx : pxn, nyi = kin ? ky : pyn;
    const float nvx = kin ? (kx - xi) * inv_h : pvx, nvy = kin ? (ky - yi) * inv_h : pvy;
    // Never NaN: a non-finite result snaps to the target, at rest.
    const bool ok = std::fabs(nxi) + std::fabs(nyi) + std::fabs(nvx) + std::fabs(nvy) < 1e30f;
    px[i] = ok ? nxi : txi;
    py[i] = ok ? nyi : tyi;
    vx[i] = ok ? nvx : 0.f;
    vy[i] = ok ? nvy : 0.f;
    ltx[i] = txi;
    lty[i] = tyi;
  }

  std::size_t cell_count() const { return nx * ny - nx - 1; }
  inline __attribute__((always_inline)) void cells(std::size_t lo, std::size_t hi) {
    scan_cells<kAlpha>(px, py, vx, vy, ahead, valid, stiff, nx, lo, hi, rest_area, thin, hard, &below_thin,
                       &below_hard);
  }
};

template <bool kAlpha>
inline __attribute__((always_inline)) void integrate_w(int w, const detail::ShapeBuffers& b, const float* qx,
                                                       const float* qy, Integrate<kAlpha>& sink) {
  switch (w) {
    case 1: detail::shape_goals<1>(b, sink.px, sink.py, qx, qy, sink); break;
    case 2: detail::shape_goals<2>(b, sink.px, sink.py, qx, qy, sink); break;
    default: detail::shape_goals<3>(b, sink.px, sink.py, qx, qy, sink); break;
  }
}

}  // namespace

TOONAMP_HOT TOONAMP_CLONES int step(const FollowThroughSettings& settings, const SolverSettings& solver,
          const LatticeGrid& grid, float object_size, float h, LatticeNodes nodes,
          FollowThroughContext& ctx) {
  const std::size_t n = std::size_t(grid.node_count());
  const std::size_t nx = std::size_t(grid.nx);
  const int w = std::clamp(solver.region_half_width, 1, kMaxRegionHalfWidth);

  const float base = std::isfinite(settings.strength) ? std::clamp(settings.strength, 1e-3f, 1.f) : 0.3f;
  const float guard =
      std::isfinite(solver.inversion_guard) ? std::clamp(solver.inversion_guard, 0.f, 0.95f) : 0.3f;

  // Inversion guard: the number of thin cells and, only if there are any, the stiffness of each
  // cell, both of the current positions. The end of the last step left the count, and in
  // `stiffness` the stiffness if it was stiffening, else the areas. Both are computed afresh where
  // something moved the nodes since (the world's guard replaced cells that were too thin: the same
  // cells are thin now) or the threshold changed. The cells of the last column are not cells:
  // masked to "fine"; the cells past the last valid one stay 0.
  auto& kept = Access::kept(ctx);
  const Access::Arrays arrays = Access::arrays(ctx);
  const float* __restrict valid = arrays.cell_valid;
  const float rest_area = grid.cell_size * grid.cell_size;
  const float thin = guard * rest_area;
  const float hard = kMinCellAreaRatio * rest_area;
  float* __restrict stiff = arrays.stiffness;
  const std::size_t cells = n - nx - 1;
  if (!kept.areas_valid || std::bit_cast<std::uint32_t>(kept.stiffness_thin) != std::bit_cast<std::uint32_t>(thin)) {
    int below_thin = 0, below_hard = 0;
    scan_cells<true>(nodes.x.data(), nodes.y.data(), nodes.vx.data(), nodes.vy.data(), kGuardLookAhead * h, valid,
                     stiff, nx, 0, cells, rest_area, thin, hard, &below_thin, &below_hard);
    kept.thin_cells = below_thin;
    kept.stiffness_valid = true;
  }
  const bool stiffen = kept.thin_cells > 0 && guard > 0.f;
  if (stiffen && !kept.stiffness_valid) {
    TOONAMP_IVDEP for (std::size_t c = 0; c < cells; ++c) stiff[c] = cell_stiffness(stiff[c], thin);
  }

  float* __restrict kind = arrays.kind;
  if (kept.roles_changed) {
    for (std::size_t i = 0; i < n; ++i) kind[i] = float(std::uint8_t(nodes.roles[i]));
    kept.roles_changed = false;
  }

  const float keep = 1.f - (std::isfinite(solver.damping) ? std::clamp(solver.damping, 0.f, 1.f) : 0.1f);
  const float vmax = std::max(1.f, (std::isfinite(solver.max_speed) ? std::max(solver.max_speed, 0.f) : 60.f) *
                                       std::max(object_size, 1.f));
  if (!kept.primed) {
    std::copy(nodes.tx.begin(), nodes.tx.end(), arrays.last_tx);
    std::copy(nodes.ty.begin(), nodes.ty.end(), arrays.last_ty);
    kept.primed = true;
  }
  const detail::ShapeBuffers buffers =
      detail::ShapeMatcherAccess::buffers(Access::matcher(ctx), w);
  // (A macro, not a lambda: a lambda's body would be compiled for the baseline target only.)
#define TOONAMP_INTEGRATE(sink)                                                                          \
  sink.px = nodes.x.data(), sink.py = nodes.y.data(), sink.vx = nodes.vx.data(), sink.vy = nodes.vy.data(); \
  sink.ltx = arrays.last_tx, sink.lty = arrays.last_ty;                                                  \
  sink.tx = nodes.tx.data(), sink.ty = nodes.ty.data();                                                   \
  sink.rx = nodes.rest_x.data(), sink.ry = nodes.rest_y.data();                                           \
  sink.kind = kind, sink.stiff = stiff, sink.valid = valid;                                               \
  sink.nx = nx, sink.ny = std::size_t(grid.ny);                                                           \
  sink.base = base, sink.soft = 1.f - base, sink.h = h, sink.inv_h = 1.f / h, sink.keep = keep, sink.vmax = vmax;                 \
  sink.rest_area = rest_area, sink.thin = thin, sink.hard = hard, sink.ahead = kGuardLookAhead * h;       \
  integrate_w(w, buffers, nodes.tx.data(), nodes.ty.data(), sink);                                           \
  kept.thin_cells = sink.below_thin;                                                                      \
  kept.stiffness_thin = thin;                                                                             \
  kept.stiffness_valid = sink.kStiffness;                                                                 \
  kept.areas_valid = true;                                                                                \
  return sink.below_hard;
  if (stiffen) {
    Integrate<true> sink;
    TOONAMP_INTEGRATE(sink)
  }
  Integrate<false> sink;
  TOONAMP_INTEGRATE(sink)
#undef TOONAMP_INTEGRATE
}

void pause(FollowThroughContext& ctx) {
  auto& kept = Access::kept(ctx);
  kept.primed = false;
  kept.areas_valid = false;
}

void nodes_moved(FollowThroughContext& ctx) { Access::kept(ctx).areas_valid = false; }

void roles_changed(FollowThroughContext& ctx) { Access::kept(ctx).roles_changed = true; }

void carry(FollowThroughContext& ctx, const Rigid2& move) {
  if (!Access::kept(ctx).primed) return;
  const Access::Arrays a = Access::arrays(ctx);
  const detail::Transform place(move);
  for (std::size_t i = 0; i < Access::nodes(ctx); ++i) {
    const glm::vec2 t = place({a.last_tx[i], a.last_ty[i]});
    a.last_tx[i] = t.x, a.last_ty[i] = t.y;
  }
}

std::span<const float> fixed_nodes(const FollowThroughContext& ctx) {
  FollowThroughContext& c = const_cast<FollowThroughContext&>(ctx);
  return {Access::arrays(c).kind, Access::nodes(ctx)};
}

}  // namespace follow_through
}  // namespace toonamp
