#pragma once
// Internal: the shape-matching kernel as one pass down the lattice's rows (see solver.cpp for the
// maths). Each box filter is separable; instead of five flat passes over whole-lattice arrays
// (27 arrays, which outgrow L1 at 32×32 and dominate the memory of small lattices), the rows
// stream through three stages with a ring of 2w+1 rows between them:
//
//   A(row a):      centred p, q and their products; x pass        → ring A
//   B(row a − w):  y pass of ring A; each region's rotation; x pass → ring B
//   C(row a − 2w): y pass of ring B; the node's goal               → sink(node, gx, gy)
//
// so everything but the node arrays stays in L1. The operations and their order are exactly those
// of the flat passes (a 0/1 column mask times a neighbour became a zero guard column), so the
// goals are the same bits. The sink runs in stage C's loop: follow-through integrates a node the
// moment its goal exists (stage A has already read every row up to a, so writing row a − 2w is
// safe). Include only from files compiled with the hot-loop options (simd.h).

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
  const float* inv = nullptr;   // 1 / region size, per node
  const float* zero = nullptr;  // a ring row of zeros: rows beyond the lattice
  float* in[6] = {};            // stage A's padded rows: px, py, qx, qy, p·q, p×q (data at +kStreamLead)
  float* rot[4] = {};           // stage B's padded rows: c, s, tx, ty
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

// Goals of positions (x, y) against the reference (qx, qy), both relative to the middle node
// (ox, oy) and (rx, ry), fed node by node to sink.node(index, gx, gy) in row order; after each
// row, sink.row(r). The sink must not write x or y outside rows ≤ r.
template <int W, class Sink>
inline __attribute__((always_inline)) void stream_goals(const StreamView& v, const float* x, const float* y,
                                                        const float* qx, const float* qy, float ox, float oy,
                                                        float rx, float ry, Sink& sink) {
  constexpr std::size_t kRing = 2 * W + 1;
  const std::size_t nx = v.nx, ny = v.ny, R = v.ring_row;
  const auto ring = [&](float* base, std::ptrdiff_t row) -> const float* {
    return row < 0 || row >= std::ptrdiff_t(ny) ? v.zero : base + (std::size_t(row) % kRing) * R;
  };
  for (std::size_t a = 0; a < ny + 2 * W; ++a) {
    // Stage A: row a.
    if (a < ny) {
      const std::size_t base = a * nx;
      const float* __restrict xr = x + base;
      const float* __restrict yr = y + base;
      const float* __restrict qxr = qx + base;
      const float* __restrict qyr = qy + base;
      float* __restrict ppx = v.in[0] + kStreamLead;
      float* __restrict ppy = v.in[1] + kStreamLead;
      float* __restrict pqx = v.in[2] + kStreamLead;
      float* __restrict pqy = v.in[3] + kStreamLead;
      float* __restrict dot = v.in[4] + kStreamLead;
      float* __restrict crs = v.in[5] + kStreamLead;
      TOONAMP_IVDEP for (std::size_t c = 0; c < nx; ++c) {
        const float px = xr[c] - ox, py = yr[c] - oy, sx = qxr[c] - rx, sy = qyr[c] - ry;
        ppx[c] = px;
        ppy[c] = py;
        pqx[c] = sx;
        pqy[c] = sy;
        dot[c] = px * sx + py * sy;
        crs[c] = py * sx - px * sy;
      }
      const std::size_t slot = (a % kRing) * R;
      float* __restrict o0 = v.ring_a[0] + slot;
      float* __restrict o1 = v.ring_a[1] + slot;
      float* __restrict o2 = v.ring_a[2] + slot;
      float* __restrict o3 = v.ring_a[3] + slot;
      float* __restrict o4 = v.ring_a[4] + slot;
      float* __restrict o5 = v.ring_a[5] + slot;
      TOONAMP_IVDEP for (std::size_t c = 0; c < nx; ++c) {
        o0[c] = stream_xsum<W>(ppx, c);
        o1[c] = stream_xsum<W>(ppy, c);
        o2[c] = stream_xsum<W>(pqx, c);
        o3[c] = stream_xsum<W>(pqy, c);
        o4[c] = stream_xsum<W>(dot, c);
        o5[c] = stream_xsum<W>(crs, c);
      }
    }
    // Stage B: row b = a − W.
    const std::ptrdiff_t b = std::ptrdiff_t(a) - W;
    if (b >= 0 && b < std::ptrdiff_t(ny)) {
      const float* r0[kRing];
      const float* r1[kRing];
      const float* r2[kRing];
      const float* r3[kRing];
      const float* r4[kRing];
      const float* r5[kRing];
      for (int k = 0; k < int(kRing); ++k) {
        const std::ptrdiff_t row = b + k - W;
        r0[k] = ring(v.ring_a[0], row), r1[k] = ring(v.ring_a[1], row), r2[k] = ring(v.ring_a[2], row);
        r3[k] = ring(v.ring_a[3], row), r4[k] = ring(v.ring_a[4], row), r5[k] = ring(v.ring_a[5], row);
      }
      const float* __restrict inv_count = v.inv + std::size_t(b) * nx;
      float* __restrict rc = v.rot[0] + kStreamLead;
      float* __restrict rs = v.rot[1] + kStreamLead;
      float* __restrict rtx = v.rot[2] + kStreamLead;
      float* __restrict rty = v.rot[3] + kStreamLead;
      TOONAMP_IVDEP for (std::size_t c = 0; c < nx; ++c) {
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
        rc[c] = cc;
        rs[c] = ss;
        rtx[c] = pcx - (cc * qcx - ss * qcy);
        rty[c] = pcy - (ss * qcx + cc * qcy);
      }
      const std::size_t slot = (std::size_t(b) % kRing) * R;
      float* __restrict o0 = v.ring_b[0] + slot;
      float* __restrict o1 = v.ring_b[1] + slot;
      float* __restrict o2 = v.ring_b[2] + slot;
      float* __restrict o3 = v.ring_b[3] + slot;
      TOONAMP_IVDEP for (std::size_t c = 0; c < nx; ++c) {
        o0[c] = stream_xsum<W>(rc, c);
        o1[c] = stream_xsum<W>(rs, c);
        o2[c] = stream_xsum<W>(rtx, c);
        o3[c] = stream_xsum<W>(rty, c);
      }
    }
    // Stage C: row r = a − 2W.
    const std::ptrdiff_t r = std::ptrdiff_t(a) - 2 * W;
    if (r >= 0 && r < std::ptrdiff_t(ny)) {
      const float* r0[kRing];
      const float* r1[kRing];
      const float* r2[kRing];
      const float* r3[kRing];
      for (int k = 0; k < int(kRing); ++k) {
        const std::ptrdiff_t row = r + k - W;
        r0[k] = ring(v.ring_b[0], row), r1[k] = ring(v.ring_b[1], row);
        r2[k] = ring(v.ring_b[2], row), r3[k] = ring(v.ring_b[3], row);
      }
      const std::size_t base = std::size_t(r) * nx;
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
      sink.row(std::size_t(r));
    }
  }
}

}  // namespace toonamp::detail
