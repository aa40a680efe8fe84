#pragma once
// Internal: the shape-matching kernel (see solver.cpp for the maths) with a sink for the goals.
//
// Five flat passes over structure-of-arrays floats: centred p, q and their products; the x pass of
// the six region sums; the y pass and each region's rotation and translation; the x pass of those
// four; the y pass and each node's goal, handed to sink.node(i, gx, gy) as it is computed, so
// follow-through integrates a node in the same loop (no goal arrays, no extra pass). Then
// sink.done(). Zero guard bands (the y passes need no bounds checks) and 0/1 column masks (the x
// passes need none) keep every pass a plain vectorised loop. Include only from files compiled
// with the hot-loop options (simd.h).

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "simd.h"
#include "toonamp/solver.h"

namespace toonamp::detail {

// Buffer slots of a ShapeMatcher's scratch.
enum ShapeSlot : int {
  kPx, kPy, kQx, kQy, kDot, kCross,            // inputs and products
  kXPx, kXPy, kXQx, kXQy, kXDot, kXCross,      // after the x pass
  kC, kS, kTx, kTy,                            // per region: rotation and translation
  kXC, kXS, kXTx, kXTy,                        // after the x pass
  kInvCount,                                   // 1 / region size
  kMaskPlus1, kMaskPlus2, kMaskPlus3,          // column i + k exists
  kMaskMinus1, kMaskMinus2, kMaskMinus3,       // column i − k exists
  kShapeSlotCount
};

struct ShapeBuffers {
  std::size_t n = 0, nx = 0, ny = 0;
  float* s[kShapeSlotCount] = {};
};

// The buffers of a matcher's scratch, with its region sizes for half-width w (already clamped).
struct ShapeMatcherAccess {
  static ShapeBuffers buffers(ShapeMatcher& m, int w);
};

// 1/√x for x in [1e-30, 1e30] by three Newton steps from the classic bit-level guess (relative
// error ~2e-7). std::sqrt would not vectorise here: it may set errno, which -fno-math-errno
// cannot be enabled for one function. The same operations in every clone: the same bits.
inline __attribute__((always_inline)) float shape_inverse_sqrt(float x) {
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

// x pass of one array: out[i] = Σ_{|k|≤W} in[i+k] over the same row.
template <int W>
inline __attribute__((always_inline)) float shape_xsum(const float* __restrict in, const ShapeBuffers& b,
                                                       std::size_t i) {
  float v = in[i];
  if constexpr (W >= 1) v += b.s[kMaskPlus1][i] * in[i + 1] + b.s[kMaskMinus1][i] * in[i - 1];
  if constexpr (W >= 2) v += b.s[kMaskPlus2][i] * in[i + 2] + b.s[kMaskMinus2][i] * in[i - 2];
  if constexpr (W >= 3) v += b.s[kMaskPlus3][i] * in[i + 3] + b.s[kMaskMinus3][i] * in[i - 3];
  return v;
}

// y pass: Σ_{|k|≤W} in[i + k·nx]; rows beyond the lattice read the zero guard band.
template <int W>
inline __attribute__((always_inline)) float shape_ysum(const float* __restrict in, std::size_t i, std::size_t nx) {
  float v = in[i];
  if constexpr (W >= 1) v += in[i + nx] + in[i - nx];
  if constexpr (W >= 2) v += in[i + 2 * nx] + in[i - 2 * nx];
  if constexpr (W >= 3) v += in[i + 3 * nx] + in[i - 3 * nx];
  return v;
}

// Goals of positions (x, y) against the reference (qx, qy), both centred on the middle node
// (shape matching is blind to a translation of p or of q, and the region sums stay small and
// exact enough), fed node by node to sink.node(i, gx, gy) in index order; then sink.done(). The
// sink may write x and y at the node it is given.
template <int W, class Sink>
inline __attribute__((always_inline)) void shape_goals(const ShapeBuffers& b, const float* x, const float* y,
                                                       const float* qx, const float* qy, Sink& sink) {
  const std::size_t n = b.n, nx = b.nx;
  const std::size_t mid = (b.ny / 2) * nx + nx / 2;
  const float ox = x[mid], oy = y[mid], rx = qx[mid], ry = qy[mid];
  {
    const float* __restrict ix = x;
    const float* __restrict iy = y;
    const float* __restrict iqx = qx;
    const float* __restrict iqy = qy;
    float* __restrict px = b.s[kPx];
    float* __restrict py = b.s[kPy];
    float* __restrict pqx = b.s[kQx];
    float* __restrict pqy = b.s[kQy];
    float* __restrict dot = b.s[kDot];
    float* __restrict crs = b.s[kCross];
    TOONAMP_IVDEP for (std::size_t i = 0; i < n; ++i) {
      const float ux = ix[i] - ox, uy = iy[i] - oy, sx = iqx[i] - rx, sy = iqy[i] - ry;
      px[i] = ux;
      py[i] = uy;
      pqx[i] = sx;
      pqy[i] = sy;
      dot[i] = ux * sx + uy * sy;
      crs[i] = uy * sx - ux * sy;
    }
  }
  {
    const float* __restrict px = b.s[kPx];
    const float* __restrict py = b.s[kPy];
    const float* __restrict pqx = b.s[kQx];
    const float* __restrict pqy = b.s[kQy];
    const float* __restrict dot = b.s[kDot];
    const float* __restrict crs = b.s[kCross];
    float* __restrict xpx = b.s[kXPx];
    float* __restrict xpy = b.s[kXPy];
    float* __restrict xqx = b.s[kXQx];
    float* __restrict xqy = b.s[kXQy];
    float* __restrict xdot = b.s[kXDot];
    float* __restrict xcrs = b.s[kXCross];
    TOONAMP_IVDEP for (std::size_t i = 0; i < n; ++i) {
      xpx[i] = shape_xsum<W>(px, b, i);
      xpy[i] = shape_xsum<W>(py, b, i);
      xqx[i] = shape_xsum<W>(pqx, b, i);
      xqy[i] = shape_xsum<W>(pqy, b, i);
      xdot[i] = shape_xsum<W>(dot, b, i);
      xcrs[i] = shape_xsum<W>(crs, b, i);
    }
  }
  {
    const float* __restrict xpx = b.s[kXPx];
    const float* __restrict xpy = b.s[kXPy];
    const float* __restrict xqx = b.s[kXQx];
    const float* __restrict xqy = b.s[kXQy];
    const float* __restrict xdot = b.s[kXDot];
    const float* __restrict xcrs = b.s[kXCross];
    const float* __restrict inv_count = b.s[kInvCount];
    float* __restrict rc = b.s[kC];
    float* __restrict rs = b.s[kS];
    float* __restrict rtx = b.s[kTx];
    float* __restrict rty = b.s[kTy];
    TOONAMP_IVDEP for (std::size_t i = 0; i < n; ++i) {
      const float spx = shape_ysum<W>(xpx, i, nx), spy = shape_ysum<W>(xpy, i, nx);
      const float sqx = shape_ysum<W>(xqx, i, nx), sqy = shape_ysum<W>(xqy, i, nx);
      const float sd = shape_ysum<W>(xdot, i, nx), sc = shape_ysum<W>(xcrs, i, nx);
      const float inv = inv_count[i];
      // a = A00 + A11, b = A10 − A01 of the centred covariance.
      const float a = sd - (spx * sqx + spy * sqy) * inv;
      const float bb = sc - (spy * sqx - spx * sqy) * inv;
      const float r2 = a * a + bb * bb;
      const bool ok = (r2 > 1e-30f) & (r2 < 1e30f);  // no short-circuit: no branch
      const float ir = shape_inverse_sqrt(ok ? r2 : 1.f);
      const float c = ok ? a * ir : 1.f;
      const float s = ok ? bb * ir : 0.f;
      const float pcx = spx * inv, pcy = spy * inv, qcx = sqx * inv, qcy = sqy * inv;
      rc[i] = c;
      rs[i] = s;
      rtx[i] = pcx - (c * qcx - s * qcy);
      rty[i] = pcy - (s * qcx + c * qcy);
    }
  }
  {
    const float* __restrict rc = b.s[kC];
    const float* __restrict rs = b.s[kS];
    const float* __restrict rtx = b.s[kTx];
    const float* __restrict rty = b.s[kTy];
    float* __restrict xc = b.s[kXC];
    float* __restrict xs = b.s[kXS];
    float* __restrict xtx = b.s[kXTx];
    float* __restrict xty = b.s[kXTy];
    TOONAMP_IVDEP for (std::size_t i = 0; i < n; ++i) {
      xc[i] = shape_xsum<W>(rc, b, i);
      xs[i] = shape_xsum<W>(rs, b, i);
      xtx[i] = shape_xsum<W>(rtx, b, i);
      xty[i] = shape_xsum<W>(rty, b, i);
    }
  }
  {
    const float* __restrict xc = b.s[kXC];
    const float* __restrict xs = b.s[kXS];
    const float* __restrict xtx = b.s[kXTx];
    const float* __restrict xty = b.s[kXTy];
    const float* __restrict pqx = b.s[kQx];
    const float* __restrict pqy = b.s[kQy];
    const float* __restrict inv_count = b.s[kInvCount];
    TOONAMP_IVDEP for (std::size_t i = 0; i < n; ++i) {
      const float sc = shape_ysum<W>(xc, i, nx), ss = shape_ysum<W>(xs, i, nx);
      const float stx = shape_ysum<W>(xtx, i, nx), sty = shape_ysum<W>(xty, i, nx);
      const float inv = inv_count[i];
      sink.node(i, (sc * pqx[i] - ss * pqy[i] + stx) * inv + ox, (ss * pqx[i] + sc * pqy[i] + sty) * inv + oy);
    }
  }
  sink.done();
}

}  // namespace toonamp::detail
