// Lattice shape matching (Müller et al. 2005, FastLSM: Rivers & James 2007).
//
// For node j's region R_j (the (2w+1)² box around it, clipped to the lattice) with current
// positions p and reference shape q, the best rigid fit is p ≈ R(q − q̄) + p̄ with R the polar
// rotation of A = Σ (p − p̄)(q − q̄)ᵀ. A 2×2 rotation needs only a = A00 + A11 and b = A10 − A01,
// which are box sums of p·q and p×q minus the centroid terms — so every region sum is a box filter
// (separable: a pass along x, then along y). The goal of node i averages the predictions of the
// regions containing it: g_i = (Σ_r R_r q_i + Σ_r (p̄_r − R_r q̄_r)) / |{r}|, again box sums.
//
// Hot loop: structure-of-arrays floats with zero guard bands (so the y pass needs no bounds) and
// 0/1 column masks (so the x pass needs none); each pass is one flat loop the compiler vectorises.
// Before any #include, so inline helpers from headers get the same options (else GCC will not
// inline them into the hot loops). See simd.h.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("O3", "no-trapping-math")
#endif

#include "toonamp/solver.h"

#include "simd.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>


namespace toonamp {

glm::vec2 polar_rotation(float a00, float a01, float a10, float a11) {
  const float a = a00 + a11, b = a10 - a01;
  const float r2 = a * a + b * b;
  if (!(r2 > 1e-30f) || !std::isfinite(r2)) return {1.f, 0.f};
  const float inv = 1.f / std::sqrt(r2);
  return {a * inv, b * inv};
}

namespace {

// Buffer slots of ShapeMatcher::storage_.
enum Slot : int {
  kPx, kPy, kQx, kQy, kDot, kCross,            // inputs and products
  kXPx, kXPy, kXQx, kXQy, kXDot, kXCross,      // after the x pass
  kC, kS, kTx, kTy,                            // per region: rotation and translation
  kXC, kXS, kXTx, kXTy,                        // after the x pass
  kInvCount,                                   // 1 / region size
  kMaskPlus1, kMaskPlus2, kMaskPlus3,          // column i + k exists
  kMaskMinus1, kMaskMinus2, kMaskMinus3,       // column i − k exists
  kSlotCount
};

struct Buffers {
  float* s[kSlotCount];
};

// 1/√x for x in [1e-30, 1e30] by three Newton steps from the classic bit-level guess (relative
// error ~2e-7). std::sqrt would not vectorise here: it may set errno, which -fno-math-errno
// cannot be enabled for one function. The same operations in every clone: the same bits.
inline __attribute__((always_inline)) float inverse_sqrt(float x) {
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
inline __attribute__((always_inline)) float xsum(const float* __restrict in, const Buffers& b,
                                                 std::size_t i) {
  float v = in[i];
  if constexpr (W >= 1) v += b.s[kMaskPlus1][i] * in[i + 1] + b.s[kMaskMinus1][i] * in[i - 1];
  if constexpr (W >= 2) v += b.s[kMaskPlus2][i] * in[i + 2] + b.s[kMaskMinus2][i] * in[i - 2];
  if constexpr (W >= 3) v += b.s[kMaskPlus3][i] * in[i + 3] + b.s[kMaskMinus3][i] * in[i - 3];
  return v;
}

// y pass: Σ_{|k|≤W} in[i + k·nx]; rows beyond the lattice read the zero guard band.
template <int W>
inline __attribute__((always_inline)) float ysum(const float* __restrict in, std::size_t i,
                                                 std::size_t nx) {
  float v = in[i];
  if constexpr (W >= 1) v += in[i + nx] + in[i - nx];
  if constexpr (W >= 2) v += in[i + 2 * nx] + in[i - 2 * nx];
  if constexpr (W >= 3) v += in[i + 3 * nx] + in[i - 3 * nx];
  return v;
}

template <int W>
inline __attribute__((always_inline)) void kernel(const Buffers& b, std::size_t n, std::size_t nx,
                                                  float* __restrict gx, float* __restrict gy,
                                                  float ox, float oy) {
  float* __restrict px = b.s[kPx];
  float* __restrict py = b.s[kPy];
  float* __restrict qx = b.s[kQx];
  float* __restrict qy = b.s[kQy];
  float* __restrict dot = b.s[kDot];
  float* __restrict crs = b.s[kCross];
  TOONAMP_IVDEP for (std::size_t i = 0; i < n; ++i) {
    dot[i] = px[i] * qx[i] + py[i] * qy[i];
    crs[i] = py[i] * qx[i] - px[i] * qy[i];
  }
  float* __restrict xpx = b.s[kXPx];
  float* __restrict xpy = b.s[kXPy];
  float* __restrict xqx = b.s[kXQx];
  float* __restrict xqy = b.s[kXQy];
  float* __restrict xdot = b.s[kXDot];
  float* __restrict xcrs = b.s[kXCross];
  TOONAMP_IVDEP for (std::size_t i = 0; i < n; ++i) {
    xpx[i] = xsum<W>(px, b, i);
    xpy[i] = xsum<W>(py, b, i);
    xqx[i] = xsum<W>(qx, b, i);
    xqy[i] = xsum<W>(qy, b, i);
    xdot[i] = xsum<W>(dot, b, i);
    xcrs[i] = xsum<W>(crs, b, i);
  }
  float* __restrict rc = b.s[kC];
  float* __restrict rs = b.s[kS];
  float* __restrict rtx = b.s[kTx];
  float* __restrict rty = b.s[kTy];
  const float* __restrict inv_count = b.s[kInvCount];
  TOONAMP_IVDEP for (std::size_t i = 0; i < n; ++i) {
    const float spx = ysum<W>(xpx, i, nx), spy = ysum<W>(xpy, i, nx);
    const float sqx = ysum<W>(xqx, i, nx), sqy = ysum<W>(xqy, i, nx);
    const float sd = ysum<W>(xdot, i, nx), sc = ysum<W>(xcrs, i, nx);
    const float inv = inv_count[i];
    // a = A00 + A11, b = A10 − A01 of the centred covariance.
    const float a = sd - (spx * sqx + spy * sqy) * inv;
    const float bb = sc - (spy * sqx - spx * sqy) * inv;
    const float r2 = a * a + bb * bb;
    const bool ok = (r2 > 1e-30f) & (r2 < 1e30f);  // no short-circuit: no branch
    const float ir = inverse_sqrt(ok ? r2 : 1.f);
    const float c = ok ? a * ir : 1.f;
    const float s = ok ? bb * ir : 0.f;
    const float pcx = spx * inv, pcy = spy * inv, qcx = sqx * inv, qcy = sqy * inv;
    rc[i] = c;
    rs[i] = s;
    rtx[i] = pcx - (c * qcx - s * qcy);
    rty[i] = pcy - (s * qcx + c * qcy);
  }
  float* __restrict xc = b.s[kXC];
  float* __restrict xs = b.s[kXS];
  float* __restrict xtx = b.s[kXTx];
  float* __restrict xty = b.s[kXTy];
  TOONAMP_IVDEP for (std::size_t i = 0; i < n; ++i) {
    xc[i] = xsum<W>(rc, b, i);
    xs[i] = xsum<W>(rs, b, i);
    xtx[i] = xsum<W>(rtx, b, i);
    xty[i] = xsum<W>(rty, b, i);
  }
  TOONAMP_IVDEP for (std::size_t i = 0; i < n; ++i) {
    const float sc = ysum<W>(xc, i, nx), ss = ysum<W>(xs, i, nx);
    const float stx = ysum<W>(xtx, i, nx), sty = ysum<W>(xty, i, nx);
    const float inv = inv_count[i];
    gx[i] = (sc * qx[i] - ss * qy[i] + stx) * inv + ox;
    gy[i] = (ss * qx[i] + sc * qy[i] + sty) * inv + oy;
  }
}

TOONAMP_CLONES void kernel_w1(const Buffers& b, std::size_t n, std::size_t nx, float* gx, float* gy,
                              float ox, float oy) {
  kernel<1>(b, n, nx, gx, gy, ox, oy);
}
TOONAMP_CLONES void kernel_w2(const Buffers& b, std::size_t n, std::size_t nx, float* gx, float* gy,
                              float ox, float oy) {
  kernel<2>(b, n, nx, gx, gy, ox, oy);
}
TOONAMP_CLONES void kernel_w3(const Buffers& b, std::size_t n, std::size_t nx, float* gx, float* gy,
                              float ox, float oy) {
  kernel<3>(b, n, nx, gx, gy, ox, oy);
}

}  // namespace

void ShapeMatcher::resize(int nx, int ny) {
  nx_ = std::max(nx, 1);
  ny_ = std::max(ny, 1);
  n_ = nx_ * ny_;
  // Guard band: w rows (+ w floats) on both sides, rounded to a cache line.
  pad_ = (kMaxRegionHalfWidth * (nx_ + 1) + 15) / 16 * 16;
  stride_ = (n_ + 2 * pad_ + 15) / 16 * 16;
  storage_.assign(std::size_t(stride_) * kSlotCount, 0.f);
  for (int k = 1; k <= kMaxRegionHalfWidth; ++k) {
    float* plus = buf(kMaskPlus1 + k - 1);
    float* minus = buf(kMaskMinus1 + k - 1);
    for (int i = 0; i < n_; ++i) {
      const int col = i % nx_;
      plus[i] = col + k < nx_ ? 1.f : 0.f;
      minus[i] = col - k >= 0 ? 1.f : 0.f;
    }
  }
  cached_w_ = 0;
}

void ShapeMatcher::goals(int w, std::span<const float> x, std::span<const float> y,
                         std::span<const float> qx, std::span<const float> qy, std::span<float> gx,
                         std::span<float> gy) {
  w = std::clamp(w, 1, kMaxRegionHalfWidth);
  const std::size_t n = std::size_t(n_);
  if (w != cached_w_) {
    float* inv = buf(kInvCount);
    for (int j = 0; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i) {
        const int cx = std::min(i + w, nx_ - 1) - std::max(i - w, 0) + 1;
        const int cy = std::min(j + w, ny_ - 1) - std::max(j - w, 0) + 1;
        inv[j * nx_ + i] = 1.f / float(cx * cy);
      }
    cached_w_ = w;
  }
  // Centre both shapes on their middle node: the region sums then stay small and exact enough
  // (shape matching is blind to a translation of p or of q).
  const std::size_t mid = std::size_t((ny_ / 2) * nx_ + nx_ / 2);
  const float ox = x[mid], oy = y[mid], rx = qx[mid], ry = qy[mid];
  float* px = buf(kPx);
  float* py = buf(kPy);
  float* pqx = buf(kQx);
  float* pqy = buf(kQy);
  TOONAMP_IVDEP for (std::size_t i = 0; i < n; ++i) {
    px[i] = x[i] - ox;
    py[i] = y[i] - oy;
    pqx[i] = qx[i] - rx;
    pqy[i] = qy[i] - ry;
  }
  Buffers b;
  for (int k = 0; k < kSlotCount; ++k) b.s[k] = buf(k);
  const std::size_t nx = std::size_t(nx_);
  switch (w) {
    case 1: kernel_w1(b, n, nx, gx.data(), gy.data(), ox, oy); break;
    case 2: kernel_w2(b, n, nx, gx.data(), gy.data(), ox, oy); break;
    default: kernel_w3(b, n, nx, gx.data(), gy.data(), ox, oy); break;
  }
}

}  // namespace toonamp
