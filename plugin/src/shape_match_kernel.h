#pragma once
// Internal: the shape-matching kernel (see solver.cpp for the maths) with a sink for the goals.
//
// Flat passes over structure-of-arrays floats: centred p, q and their products; the x pass of the
// six region sums (for w = 1 on big lattices one pass, the terms computed from the node arrays);
// the y pass and each region's rotation and translation; the x pass of those four; the y pass and
// each node's goal, handed to sink.node(i, gx, gy) as it is computed, so follow-through integrates
// a node in the same loop (no goal arrays, no extra pass). Then sink.cells(lo, hi) over the cells
// whose nodes are done (follow-through's new areas). Zero guard bands (the y passes need no bounds
// checks) and 0/1 column masks (the x passes need none) keep every pass a plain vectorised loop.
// Include only from files compiled with the hot-loop options (simd.h).

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "simd.h"
#include "toonamp/solver.h"

namespace toonamp::detail {

// Buffer slots of a ShapeMatcher's scratch.
enum ShapeSlot : int {
  kPx, kPy, kQx, kQy, kDot, kCross,            // inputs and products (small lattices)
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
  // (in − k)[i], not in[i − k]: i − k wraps below index 0 (where the guard band is) to a huge
  // offset, which is undefined behaviour even though the address comes out the same.
  float v = in[i];
  if constexpr (W >= 1) v += b.s[kMaskPlus1][i] * in[i + 1] + b.s[kMaskMinus1][i] * (in - 1)[i];
  if constexpr (W >= 2) v += b.s[kMaskPlus2][i] * in[i + 2] + b.s[kMaskMinus2][i] * (in - 2)[i];
  if constexpr (W >= 3) v += b.s[kMaskPlus3][i] * in[i + 3] + b.s[kMaskMinus3][i] * (in - 3)[i];
  return v;
}

// y pass: Σ_{|k|≤W} in[i + k·nx]; rows beyond the lattice read the zero guard band.
template <int W>
inline __attribute__((always_inline)) float shape_ysum(const float* __restrict in, std::size_t i, std::size_t nx) {
  float v = in[i];  // (in − k·nx)[i]: see shape_xsum
  if constexpr (W >= 1) v += in[i + nx] + (in - nx)[i];
  if constexpr (W >= 2) v += in[i + 2 * nx] + (in - 2 * nx)[i];
  if constexpr (W >= 3) v += in[i + 3 * nx] + (in - 3 * nx)[i];
  return v;
}

// The passes over the index range [lo, hi); each reads its input at most W (x passes) or W·nx
// (y passes) indices ahead of hi.

// Centred p, q and their products at node j (what the x pass sums).
struct ShapeTerms {
  float px, py, qx, qy, dot, crs;
};
struct ShapeNodes {
  const float* x;
  const float* y;
  const float* qx;
  const float* qy;
  float ox, oy, rx, ry;
};
inline __attribute__((always_inline)) ShapeTerms shape_terms(const ShapeNodes& p, std::size_t j) {
  const float ux = p.x[j] - p.ox, uy = p.y[j] - p.oy, sx = p.qx[j] - p.rx, sy = p.qy[j] - p.ry;
  return {ux, uy, sx, sy, ux * sx + uy * sy, uy * sx - ux * sy};
}
// v += ma·a + mc·c, term by term, in the order of shape_xsum (the same bits as summing stored terms).
inline __attribute__((always_inline)) void shape_add(ShapeTerms& v, const ShapeTerms& a, const ShapeTerms& c,
                                                     float ma, float mc) {
  v.px += ma * a.px + mc * c.px;
  v.py += ma * a.py + mc * c.py;
  v.qx += ma * a.qx + mc * c.qx;
  v.qy += ma * a.qy + mc * c.qy;
  v.dot += ma * a.dot + mc * c.dot;
  v.crs += ma * a.crs + mc * c.crs;
}

// The x pass of the six terms, straight from the node arrays (the terms of a node are computed
// once per neighbour instead of stored and reloaded: six fewer arrays through the cache; for
// w = 1). Inside [W, n − W) only: the node arrays have no guard band.
template <int W>
inline __attribute__((always_inline)) void shape_xterms(const ShapeBuffers& b, const ShapeNodes& p, std::size_t lo,
                                                        std::size_t hi) {
  float* __restrict xpx = b.s[kXPx];
  float* __restrict xpy = b.s[kXPy];
  float* __restrict xqx = b.s[kXQx];
  float* __restrict xqy = b.s[kXQy];
  float* __restrict xdot = b.s[kXDot];
  float* __restrict xcrs = b.s[kXCross];
  TOONAMP_IVDEP for (std::size_t i = lo; i < hi; ++i) {
    ShapeTerms v = shape_terms(p, i);
    if constexpr (W >= 1)
      shape_add(v, shape_terms(p, i + 1), shape_terms(p, i - 1), b.s[kMaskPlus1][i], b.s[kMaskMinus1][i]);
    if constexpr (W >= 2)
      shape_add(v, shape_terms(p, i + 2), shape_terms(p, i - 2), b.s[kMaskPlus2][i], b.s[kMaskMinus2][i]);
    if constexpr (W >= 3)
      shape_add(v, shape_terms(p, i + 3), shape_terms(p, i - 3), b.s[kMaskPlus3][i], b.s[kMaskMinus3][i]);
    xpx[i] = v.px;
    xpy[i] = v.py;
    xqx[i] = v.qx;
    xqy[i] = v.qy;
    xdot[i] = v.dot;
    xcrs[i] = v.crs;
  }
}

// The same within W of either end of the lattice, where a missing node's terms are 0.
template <int W>
inline void shape_xterms_edge(const ShapeBuffers& b, const ShapeNodes& p, std::size_t lo, std::size_t hi) {
  for (std::size_t i = lo; i < hi; ++i) {
    ShapeTerms v = shape_terms(p, i);
    for (std::size_t k = 1; k <= std::size_t(W); ++k) {
      const ShapeTerms a = i + k < b.n ? shape_terms(p, i + k) : ShapeTerms{};
      const ShapeTerms c = i >= k ? shape_terms(p, i - k) : ShapeTerms{};
      shape_add(v, a, c, b.s[kMaskPlus1 + k - 1][i], b.s[kMaskMinus1 + k - 1][i]);
    }
    b.s[kXPx][i] = v.px, b.s[kXPy][i] = v.py, b.s[kXQx][i] = v.qx, b.s[kXQy][i] = v.qy;
    b.s[kXDot][i] = v.dot, b.s[kXCross][i] = v.crs;
  }
}

template <int W>
inline __attribute__((always_inline)) void shape_xterms_range(const ShapeBuffers& b, const ShapeNodes& p,
                                                              std::size_t lo, std::size_t hi) {
  const std::size_t a = std::min(std::max(lo, std::size_t(W)), hi);
  const std::size_t c = std::max(std::min(hi, b.n - W), a);
  if (lo < a) shape_xterms_edge<W>(b, p, lo, a);
  shape_xterms<W>(b, p, a, c);
  if (c < hi) shape_xterms_edge<W>(b, p, c, hi);
}

// The terms stored, then their x pass: fewer instructions, more memory (small lattices, w > 1).
inline __attribute__((always_inline)) void shape_centre(const ShapeBuffers& b, const ShapeNodes& p, std::size_t lo,
                                                        std::size_t hi) {
  const float* __restrict ix = p.x;
  const float* __restrict iy = p.y;
  const float* __restrict iqx = p.qx;
  const float* __restrict iqy = p.qy;
  const float ox = p.ox, oy = p.oy, rx = p.rx, ry = p.ry;
  float* __restrict px = b.s[kPx];
  float* __restrict py = b.s[kPy];
  float* __restrict pqx = b.s[kQx];
  float* __restrict pqy = b.s[kQy];
  float* __restrict dot = b.s[kDot];
  float* __restrict crs = b.s[kCross];
  TOONAMP_IVDEP for (std::size_t i = lo; i < hi; ++i) {
    const float ux = ix[i] - ox, uy = iy[i] - oy, sx = iqx[i] - rx, sy = iqy[i] - ry;
    px[i] = ux;
    py[i] = uy;
    pqx[i] = sx;
    pqy[i] = sy;
    dot[i] = ux * sx + uy * sy;
    crs[i] = uy * sx - ux * sy;
  }
}

// The x pass of N consecutive slots from `in` into N consecutive slots from `out`, one array at a
// time (each loop names its two arrays as restrict pointers, which lets GCC vectorise it).
template <int W, int In, int Out, int N>
inline __attribute__((always_inline)) void shape_xsums(const ShapeBuffers& b, std::size_t lo, std::size_t hi) {
  for (int k = 0; k < N; ++k) {
    const float* __restrict in = b.s[In + k];
    float* __restrict out = b.s[Out + k];
    TOONAMP_IVDEP for (std::size_t i = lo; i < hi; ++i) out[i] = shape_xsum<W>(in, b, i);
  }
}
template <int W>
inline __attribute__((always_inline)) void shape_xsums6(const ShapeBuffers& b, std::size_t lo, std::size_t hi) {
  shape_xsums<W, kPx, kXPx, 6>(b, lo, hi);
}

template <int W>
inline __attribute__((always_inline)) void shape_rotations(const ShapeBuffers& b, std::size_t lo, std::size_t hi) {
  const std::size_t nx = b.nx;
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
  TOONAMP_IVDEP for (std::size_t i = lo; i < hi; ++i) {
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

template <int W>
inline __attribute__((always_inline)) void shape_xsums4(const ShapeBuffers& b, std::size_t lo, std::size_t hi) {
  shape_xsums<W, kC, kXC, 4>(b, lo, hi);
}

template <int W, class Sink>
inline __attribute__((always_inline)) void shape_goal_pass(const ShapeBuffers& b, const ShapeNodes& p, Sink& sink,
                                                           std::size_t lo, std::size_t hi) {
  const std::size_t nx = b.nx;
  const float* __restrict xc = b.s[kXC];
  const float* __restrict xs = b.s[kXS];
  const float* __restrict xtx = b.s[kXTx];
  const float* __restrict xty = b.s[kXTy];
  const float* __restrict qx = p.qx;
  const float* __restrict qy = p.qy;
  const float* __restrict inv_count = b.s[kInvCount];
  const float ox = p.ox, oy = p.oy, rx = p.rx, ry = p.ry;
  TOONAMP_IVDEP for (std::size_t i = lo; i < hi; ++i) {
    const float sc = shape_ysum<W>(xc, i, nx), ss = shape_ysum<W>(xs, i, nx);
    const float stx = shape_ysum<W>(xtx, i, nx), sty = shape_ysum<W>(xty, i, nx);
    const float inv = inv_count[i];
    const float sx = qx[i] - rx, sy = qy[i] - ry;
    sink.node(i, (sc * sx - ss * sy + stx) * inv + ox, (ss * sx + sc * sy + sty) * inv + oy);
  }
}

// The plain sink: goals into two arrays (ShapeMatcher::goals, the kernel's benchmarks).
struct ShapeGoalArrays {
  float* __restrict gx;
  float* __restrict gy;
  inline __attribute__((always_inline)) void node(std::size_t i, float x, float y) {
    gx[i] = x;
    gy[i] = y;
  }
  std::size_t cell_count() const { return 0; }
  void cells(std::size_t, std::size_t) {}
};

// Chunked passes (shape_goals): a pass runs up to a multiple of 16 (whole vectors) `lag` indices
// behind the pass it reads, and one more chunk behind: reading what was just stored stalls on
// loads that overlap stores still in flight.
inline constexpr std::size_t kShapeChunk = 128;
// A lattice of one chunk runs the passes flat, terms stored: everything is in L1 there, and
// storing the terms takes fewer instructions than the fused x pass.
inline constexpr std::size_t kShapeSmall = kShapeChunk;
inline std::size_t shape_behind(std::size_t ahead, std::size_t lag) {
  return ahead > lag + kShapeChunk ? (ahead - lag - kShapeChunk) & ~std::size_t(15) : 0;
}

// Goals of positions (x, y) against the reference (qx, qy), both centred on the middle node
// (shape matching is blind to a translation of p or of q, and the region sums stay small and
// exact enough), fed node by node to sink.node(i, gx, gy) in index order; then the cells, whose
// four nodes have all been fed, to sink.cells(lo, hi) in order, up to sink.cell_count(). The sink
// may write x and y at the node it is given.
// Big lattices run the passes over chunks of kChunk indices, each pass lagging behind the one it
// reads: every pass then finds its input in L1 (at 33×33 the scratch arrays are ~100 KB, the
// window a few chunks of each). Each element is computed as in whole-lattice passes: the same bits.
template <int W, class Sink>
inline __attribute__((always_inline)) void shape_goals(const ShapeBuffers& b, const float* x, const float* y,
                                                       const float* qx, const float* qy, Sink& sink) {
  constexpr std::size_t kChunk = kShapeChunk;
  const std::size_t n = b.n, nx = b.nx, cells = sink.cell_count();
  const std::size_t mid = (b.ny / 2) * nx + nx / 2;
  const ShapeNodes p{x, y, qx, qy, x[mid], y[mid], qx[mid], qy[mid]};
  if (n <= kShapeSmall) {
    shape_centre(b, p, 0, n);
    shape_xsums6<W>(b, 0, n);
    shape_rotations<W>(b, 0, n);
    shape_xsums4<W>(b, 0, n);
    shape_goal_pass<W>(b, p, sink, 0, n);
    if (cells > 0) sink.cells(0, cells);
    return;
  }
  // The x pass of the terms: from the node arrays for w = 1; for wider regions each term would be
  // computed 2w + 1 times, so they are stored first (one chunk ahead) and read back.
  std::size_t h1 = 0, h2 = 0, h3 = 0, h4 = 0, h5 = 0, h6 = 0;
  for (; h1 + kChunk < n; h1 += kChunk) {
    std::size_t t = h1 + kChunk;
    if constexpr (W == 1) {
      shape_xterms_range<W>(b, p, h2, t), h2 = t;
    } else {
      shape_centre(b, p, h1, t);
      t = shape_behind(t, W);
      if (t > h2) shape_xsums6<W>(b, h2, t), h2 = t;
    }
    t = shape_behind(h2, W * nx);
    if (t > h3) shape_rotations<W>(b, h3, t), h3 = t;
    t = shape_behind(h3, W);
    if (t > h4) shape_xsums4<W>(b, h4, t), h4 = t;
    t = shape_behind(h4, W * nx);
    if (t > h5) shape_goal_pass<W>(b, p, sink, h5, t), h5 = t;
    t = std::min(shape_behind(h5, nx + 1), cells);
    if (t > h6) sink.cells(h6, t), h6 = t;
  }
  if constexpr (W == 1) {
    shape_xterms_range<W>(b, p, h2, n);
  } else {
    shape_centre(b, p, h1, n);
    shape_xsums6<W>(b, h2, n);
  }
  shape_rotations<W>(b, h3, n);
  shape_xsums4<W>(b, h4, n);
  shape_goal_pass<W>(b, p, sink, h5, n);
  if (cells > h6) sink.cells(h6, cells);
}

}  // namespace toonamp::detail
