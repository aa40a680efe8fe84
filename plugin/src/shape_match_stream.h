#pragma once
// Internal: the shape-matching kernel as one pass down the lattice's rows (see solver.cpp for the
// maths). Each box filter is separable; instead of five flat passes over whole-lattice arrays
// (27 arrays, which outgrow L1 at 32×32 and dominate the memory of small lattices), the rows
// stream through three stages with a ring of 2w+1 rows between them:
//
//   A(row a):  centred p, q and their products; x pass            → ring A
//   B(row b):  y pass of ring A (rows b ± w); each region's rotation; x pass → ring B
//   C(row r):  y pass of ring B (rows r ± w); the node's goal     → sink(node, gx, gy)
//
// so everything but the node arrays stays in L1. The operations and their order are exactly those
// of the flat passes (a 0/1 column mask times a neighbour became a zero guard column), so the
// goals are the same bits. The sink runs in stage C's loop: follow-through integrates a node the
// moment its goal exists (stage A is rows ahead, so writing row r is safe). Include only from
// files compiled with the hot-loop options (simd.h).

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "simd.h"
#include "toonamp/solver.h"

namespace toonamp::detail {

// Zero floats before a padded row's data (≥ kMaxRegionHalfWidth, a whole vector for alignment).
inline constexpr std::size_t kStreamLead = 8;

struct StreamView {
  std::size_t nx = 0, ny = 0;
  std::size_t nx8 = 0;          // nx rounded up to a multiple of 8: the scratch-only loops run
                                // this far (no scalar remainder); the padding columns are masked
  const float* inv = nullptr;   // 1 / region size, per node
  const float* zero = nullptr;  // a ring row of zeros: rows beyond the lattice
  float* in[2][6] = {};         // stage A's padded rows, two sets: px, py, qx, qy, p·q, p×q
                                // (data at +kStreamLead)
  float* rot[2][4] = {};        // stage B's padded rows, two sets: c, s, tx, ty
  float* ring_a[6] = {};        // 2·kMaxRegionHalfWidth + 1 rows of ring_row floats each
  float* ring_b[4] = {};
  std::size_t ring_row = 0;
};

// The view of a matcher's scratch, with its region sizes for half-width w (already clamped).
struct ShapeMatcherAccess {
  static StreamView view(ShapeMatcher& m, int w);
};

// 1/√x for x in [1e-30, 1e30] by three Newton steps from the classic bit-level guess (relative
// error ~2e-7). std::sqrt would not vectorise here: it may set errno, which -fno-math-errno
// cannot be enabled for one function. The same operations in every clone: the same bits.
inline __attribute__((always_inline)) float stream_inverse_sqrt(float x) {
  std::uint32_t i;
  std::memcpy(&i, &x, sizeof i);
  i = 0x5f3759dfu - (i >> 1);
  float y;
  std::memcpy(&y, &i, sizeof y);
  const float half = 0.5f * x;
  y = y * (1.5f - half * y * y);
  y = y * (1.5f - half * y * y);
  y = y * (1.5f - half * y * y);
  return y;
}

// Σ_{|k|≤W} p[c+k] along a padded row (the guard columns are zero).
template <int W>
inline __attribute__((always_inline)) float stream_xsum(const float* __restrict p, std::size_t c) {
  float v = p[c];
  if constexpr (W >= 1) v += p[c + 1] + p[c - 1];
  if constexpr (W >= 2) v += p[c + 2] + p[c - 2];
  if constexpr (W >= 3) v += p[c + 3] + p[c - 3];
  return v;
}

// Σ_{|k|≤W} over the rows r[W + k] (r[W] is the centre row).
template <int W>
inline __attribute__((always_inline)) float stream_ysum(const float* const* r, std::size_t c) {
  float v = r[W][c];
  if constexpr (W >= 1) v += r[W + 1][c] + r[W - 1][c];
  if constexpr (W >= 2) v += r[W + 2][c] + r[W - 2][c];
  if constexpr (W >= 3) v += r[W + 3][c] + r[W - 3][c];
  return v;
}

template <int W>
inline __attribute__((always_inline)) const float* stream_ring(const StreamView& v, float* base, std::ptrdiff_t row) {
  return row < 0 || row >= std::ptrdiff_t(v.ny) ? v.zero : base + (std::size_t(row) % (2 * W + 1)) * v.ring_row;
}

// Stage A1 (row a): centred p and q and their products, into padded rows set `buf`.
inline __attribute__((always_inline)) void stream_products(const StreamView& v, std::size_t a, int buf, const float* x,
                                                           const float* y, const float* qx, const float* qy, float ox,
                                                           float oy, float rx, float ry) {
  const std::size_t nx = v.nx, base = a * nx;
  const float* __restrict xr = x + base;
  const float* __restrict yr = y + base;
  const float* __restrict qxr = qx + base;
  const float* __restrict qyr = qy + base;
  float* __restrict ppx = v.in[buf][0] + kStreamLead;
  float* __restrict ppy = v.in[buf][1] + kStreamLead;
  float* __restrict pqx = v.in[buf][2] + kStreamLead;
  float* __restrict pqy = v.in[buf][3] + kStreamLead;
  float* __restrict dot = v.in[buf][4] + kStreamLead;
  float* __restrict crs = v.in[buf][5] + kStreamLead;
  TOONAMP_IVDEP for (std::size_t c = 0; c < nx; ++c) {
    const float px = xr[c] - ox, py = yr[c] - oy, sx = qxr[c] - rx, sy = qyr[c] - ry;
    ppx[c] = px;
    ppy[c] = py;
    pqx[c] = sx;
    pqy[c] = sy;
    dot[c] = px * sx + py * sy;
    crs[c] = py * sx - px * sy;
  }
}

// Stage A2 (row a): the x pass of padded rows set `buf` into ring A. Scratch only: whole vectors
// (the padding columns read the zero guards).
template <int W>
inline __attribute__((always_inline)) void stream_xpass_a(const StreamView& v, std::size_t a, int buf) {
  const std::size_t slot = (a % (2 * W + 1)) * v.ring_row, nx8 = v.nx8;
  const float* __restrict ppx = v.in[buf][0] + kStreamLead;
  const float* __restrict ppy = v.in[buf][1] + kStreamLead;
  const float* __restrict pqx = v.in[buf][2] + kStreamLead;
  const float* __restrict pqy = v.in[buf][3] + kStreamLead;
  const float* __restrict dot = v.in[buf][4] + kStreamLead;
  const float* __restrict crs = v.in[buf][5] + kStreamLead;
  float* __restrict o0 = v.ring_a[0] + slot;
  float* __restrict o1 = v.ring_a[1] + slot;
  float* __restrict o2 = v.ring_a[2] + slot;
  float* __restrict o3 = v.ring_a[3] + slot;
  float* __restrict o4 = v.ring_a[4] + slot;
  float* __restrict o5 = v.ring_a[5] + slot;
  TOONAMP_IVDEP for (std::size_t c = 0; c < nx8; ++c) {
    o0[c] = stream_xsum<W>(ppx, c);
    o1[c] = stream_xsum<W>(ppy, c);
    o2[c] = stream_xsum<W>(pqx, c);
    o3[c] = stream_xsum<W>(pqy, c);
    o4[c] = stream_xsum<W>(dot, c);
    o5[c] = stream_xsum<W>(crs, c);
  }
}

// Stage B1 (row b): y pass of ring A, each region's rotation and translation, into padded rows
// set `buf`.
template <int W>
inline __attribute__((always_inline)) void stream_rotations(const StreamView& v, std::size_t b, int buf) {
  constexpr int kRing = 2 * W + 1;
  const float* r0[kRing];
  const float* r1[kRing];
  const float* r2[kRing];
  const float* r3[kRing];
  const float* r4[kRing];
  const float* r5[kRing];
  for (int k = 0; k < kRing; ++k) {
    const std::ptrdiff_t row = std::ptrdiff_t(b) + k - W;
    r0[k] = stream_ring<W>(v, v.ring_a[0], row), r1[k] = stream_ring<W>(v, v.ring_a[1], row);
    r2[k] = stream_ring<W>(v, v.ring_a[2], row), r3[k] = stream_ring<W>(v, v.ring_a[3], row);
    r4[k] = stream_ring<W>(v, v.ring_a[4], row), r5[k] = stream_ring<W>(v, v.ring_a[5], row);
  }
  const std::size_t nx = v.nx, nx8 = v.nx8;
  const float* __restrict inv_count = v.inv + b * nx;
  float* __restrict rc = v.rot[buf][0] + kStreamLead;
  float* __restrict rs = v.rot[buf][1] + kStreamLead;
  float* __restrict rtx = v.rot[buf][2] + kStreamLead;
  float* __restrict rty = v.rot[buf][3] + kStreamLead;
  TOONAMP_IVDEP for (std::size_t c = 0; c < nx8; ++c) {
    const float spx = stream_ysum<W>(r0, c), spy = stream_ysum<W>(r1, c);
    const float sqx = stream_ysum<W>(r2, c), sqy = stream_ysum<W>(r3, c);
    const float sd = stream_ysum<W>(r4, c), sc = stream_ysum<W>(r5, c);
    const float inv = inv_count[c];
    // a = A00 + A11, b = A10 − A01 of the centred covariance.
    const float ca = sd - (spx * sqx + spy * sqy) * inv;
    const float cb = sc - (spy * sqx - spx * sqy) * inv;
    const float r2s = ca * ca + cb * cb;
    const bool ok = (r2s > 1e-30f) & (r2s < 1e30f);  // no short-circuit: no branch
    const float ir = stream_inverse_sqrt(ok ? r2s : 1.f);
    const float cc = ok ? ca * ir : 1.f;
    const float ss = ok ? cb * ir : 0.f;
    const float pcx = spx * inv, pcy = spy * inv, qcx = sqx * inv, qcy = sqy * inv;
    // Padding columns stay zero: they are the next pass's guard.
    const bool real = c < nx;
    rc[c] = real ? cc : 0.f;
    rs[c] = real ? ss : 0.f;
    rtx[c] = real ? pcx - (cc * qcx - ss * qcy) : 0.f;
    rty[c] = real ? pcy - (ss * qcx + cc * qcy) : 0.f;
  }
}

// Stage B2 (row b): the x pass of rotation rows set `buf` into ring B.
template <int W>
inline __attribute__((always_inline)) void stream_xpass_b(const StreamView& v, std::size_t b, int buf) {
  const std::size_t slot = (b % (2 * W + 1)) * v.ring_row, nx8 = v.nx8;
  const float* __restrict rc = v.rot[buf][0] + kStreamLead;
  const float* __restrict rs = v.rot[buf][1] + kStreamLead;
  const float* __restrict rtx = v.rot[buf][2] + kStreamLead;
  const float* __restrict rty = v.rot[buf][3] + kStreamLead;
  float* __restrict o0 = v.ring_b[0] + slot;
  float* __restrict o1 = v.ring_b[1] + slot;
  float* __restrict o2 = v.ring_b[2] + slot;
  float* __restrict o3 = v.ring_b[3] + slot;
  TOONAMP_IVDEP for (std::size_t c = 0; c < nx8; ++c) {
    o0[c] = stream_xsum<W>(rc, c);
    o1[c] = stream_xsum<W>(rs, c);
    o2[c] = stream_xsum<W>(rtx, c);
    o3[c] = stream_xsum<W>(rty, c);
  }
}

// Stage C (row r): y pass of ring B and the goals, to the sink.
template <int W, class Sink>
inline __attribute__((always_inline)) void stream_goal_row(const StreamView& v, std::size_t r, const float* qx,
                                                           const float* qy, float ox, float oy, float rx, float ry,
                                                           Sink& sink) {
  constexpr int kRing = 2 * W + 1;
  const float* r0[kRing];
  const float* r1[kRing];
  const float* r2[kRing];
  const float* r3[kRing];
  for (int k = 0; k < kRing; ++k) {
    const std::ptrdiff_t row = std::ptrdiff_t(r) + k - W;
    r0[k] = stream_ring<W>(v, v.ring_b[0], row), r1[k] = stream_ring<W>(v, v.ring_b[1], row);
    r2[k] = stream_ring<W>(v, v.ring_b[2], row), r3[k] = stream_ring<W>(v, v.ring_b[3], row);
  }
  const std::size_t nx = v.nx, base = r * nx;
  const float* __restrict inv_count = v.inv + base;
  const float* __restrict qxr = qx + base;
  const float* __restrict qyr = qy + base;
  TOONAMP_IVDEP for (std::size_t c = 0; c < nx; ++c) {
    const float sc = stream_ysum<W>(r0, c), ss = stream_ysum<W>(r1, c);
    const float stx = stream_ysum<W>(r2, c), sty = stream_ysum<W>(r3, c);
    const float inv = inv_count[c];
    const float sx = qxr[c] - rx, sy = qyr[c] - ry;
    sink.node(base + c, (sc * sx - ss * sy + stx) * inv + ox, (ss * sx + sc * sy + sty) * inv + oy);
  }
  sink.row(r);
}

// Goals of positions (x, y) against the reference (qx, qy), both relative to the middle node
// (ox, oy) and (rx, ry), fed node by node to sink.node(index, gx, gy) in row order; after each
// row, sink.row(r). The sink must not write x or y outside rows ≤ r.
//
// Each x pass reads its padded rows one row after they were written (two sets, alternating): read
// at once, the unaligned neighbour loads would wait on the stores just issued (a failed
// store-to-load forward costs more than the pass).
template <int W, class Sink>
inline __attribute__((always_inline)) void stream_goals(const StreamView& v, const float* x, const float* y,
                                                        const float* qx, const float* qy, float ox, float oy,
                                                        float rx, float ry, Sink& sink) {
  const std::ptrdiff_t ny = std::ptrdiff_t(v.ny);
  const auto in = [ny](std::ptrdiff_t row) { return row >= 0 && row < ny; };
  for (std::ptrdiff_t a = 0; a < ny + 2 + 2 * W; ++a) {
    if (in(a)) stream_products(v, std::size_t(a), int(a & 1), x, y, qx, qy, ox, oy, rx, ry);
    if (in(a - 1)) stream_xpass_a<W>(v, std::size_t(a - 1), int((a - 1) & 1));
    const std::ptrdiff_t b = a - 1 - W;
    if (in(b)) stream_rotations<W>(v, std::size_t(b), int(b & 1));
    if (in(b - 1)) stream_xpass_b<W>(v, std::size_t(b - 1), int((b - 1) & 1));
    const std::ptrdiff_t r = b - 1 - W;
    if (in(r)) stream_goal_row<W>(v, std::size_t(r), qx, qy, ox, oy, rx, ry, sink);
  }
}

}  // namespace toonamp::detail
