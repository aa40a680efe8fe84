// Lattice shape matching (Müller et al. 2005, FastLSM: Rivers & James 2007).
//
// For node j's region R_j (the (2w+1)² box around it, clipped to the lattice) with current
// positions p and reference shape q, the best rigid fit is p ≈ R(q − q̄) + p̄ with R the polar
// rotation of A = Σ (p − p̄)(q − q̄)ᵀ. A 2×2 rotation needs only a = A00 + A11 and b = A10 − A01,
// which are box sums of p·q and p×q minus the centroid terms — so every region sum is a box filter
// (separable: a pass along x, then along y). The goal of node i averages the predictions of the
// regions containing it: g_i = (Σ_r R_r q_i + Σ_r (p̄_r − R_r q̄_r)) / |{r}|, again box sums.
//
// Hot loop: shape_match_kernel.h, flat passes over structure-of-arrays floats (in lagging chunks
// on big lattices).

#include "toonamp/solver.h"

#include "shape_match_kernel.h"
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

TOONAMP_CLONES void goals_w1(const detail::ShapeBuffers& b, const float* x, const float* y, const float* qx,
                             const float* qy, float* gx, float* gy) {
  detail::ShapeGoalArrays sink{gx, gy};
  detail::shape_goals<1>(b, x, y, qx, qy, sink);
}
TOONAMP_CLONES void goals_w2(const detail::ShapeBuffers& b, const float* x, const float* y, const float* qx,
                             const float* qy, float* gx, float* gy) {
  detail::ShapeGoalArrays sink{gx, gy};
  detail::shape_goals<2>(b, x, y, qx, qy, sink);
}
TOONAMP_CLONES void goals_w3(const detail::ShapeBuffers& b, const float* x, const float* y, const float* qx,
                             const float* qy, float* gx, float* gy) {
  detail::ShapeGoalArrays sink{gx, gy};
  detail::shape_goals<3>(b, x, y, qx, qy, sink);
}

}  // namespace

detail::ShapeBuffers detail::ShapeMatcherAccess::buffers(ShapeMatcher& m, int w) {
  ShapeBuffers b;
  b.n = std::size_t(m.n_), b.nx = std::size_t(m.nx_), b.ny = std::size_t(m.ny_);
  for (int k = 0; k < kShapeSlotCount; ++k) b.s[k] = m.buf(k);
  if (w != m.cached_w_) {
    float* inv = b.s[kInvCount];
    for (int j = 0; j < m.ny_; ++j)
      for (int i = 0; i < m.nx_; ++i) {
        const int cx = std::min(i + w, m.nx_ - 1) - std::max(i - w, 0) + 1;
        const int cy = std::min(j + w, m.ny_ - 1) - std::max(j - w, 0) + 1;
        inv[j * m.nx_ + i] = 1.f / float(cx * cy);
      }
    m.cached_w_ = w;
  }
  return b;
}

void ShapeMatcher::resize(int nx, int ny) {
  nx = std::max(nx, 1);
  ny = std::max(ny, 1);
  // Guard band: w rows (+ w floats) on both sides, rounded to a cache line.
  const int pad = (kMaxRegionHalfWidth * (nx + 1) + 15) / 16 * 16;
  const int stride = (nx * ny + 2 * pad + 15) / 16 * 16;
  storage_.assign(std::size_t(stride) * detail::kShapeSlotCount, 0.f);  // first: if it fails, nothing changed
  nx_ = nx, ny_ = ny, n_ = nx * ny, pad_ = pad, stride_ = stride;
  for (int k = 1; k <= kMaxRegionHalfWidth; ++k) {
    float* plus = buf(detail::kMaskPlus1 + k - 1);
    float* minus = buf(detail::kMaskMinus1 + k - 1);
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
  const detail::ShapeBuffers b = detail::ShapeMatcherAccess::buffers(*this, w);
  switch (w) {
    case 1: goals_w1(b, x.data(), y.data(), qx.data(), qy.data(), gx.data(), gy.data()); break;
    case 2: goals_w2(b, x.data(), y.data(), qx.data(), qy.data(), gx.data(), gy.data()); break;
    default: goals_w3(b, x.data(), y.data(), qx.data(), qy.data(), gx.data(), gy.data()); break;
  }
}

}  // namespace toonamp
