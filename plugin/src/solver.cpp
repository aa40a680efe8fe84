// Lattice shape matching (Müller et al. 2005, FastLSM: Rivers & James 2007).
//
// For node j's region R_j (the (2w+1)² box around it, clipped to the lattice) with current
// positions p and reference shape q, the best rigid fit is p ≈ R(q − q̄) + p̄ with R the polar
// rotation of A = Σ (p − p̄)(q − q̄)ᵀ. A 2×2 rotation needs only a = A00 + A11 and b = A10 − A01,
// which are box sums of p·q and p×q minus the centroid terms — so every region sum is a box filter
// (separable: a pass along x, then along y). The goal of node i averages the predictions of the
// regions containing it: g_i = (Σ_r R_r q_i + Σ_r (p̄_r − R_r q̄_r)) / |{r}|, again box sums.
//
// Hot loop: the rows stream through the filters (shape_match_stream.h) in structure-of-arrays
// floats with zero guard columns; each pass is one flat loop the compiler vectorises.
// Before any #include, so inline helpers from headers get the same options (else GCC will not
// inline them into the hot loops). See simd.h.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("O3", "no-trapping-math")
#endif

#include "toonamp/solver.h"

#include "shape_match_stream.h"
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

// Scratch layout (floats): region sizes (n, rounded to a vector; stage B reads up to 7 past the
// last row's end, which land in the zero row), a ring row of zeros, two sets
// of stage A's six and stage B's four padded rows, then ring A (6 arrays) and ring B (4 arrays) of
// 2·kMaxRegionHalfWidth + 1 rows each.
constexpr std::size_t kRingRows = 2 * kMaxRegionHalfWidth + 1;
std::size_t round8(std::size_t v) { return (v + 7) / 8 * 8; }
// Room for the lead, the row rounded up to whole vectors and the guard after it.
std::size_t padded_row(std::size_t nx) { return round8(detail::kStreamLead + round8(nx) + kMaxRegionHalfWidth); }

struct GoalSink {
  float* __restrict gx;
  float* __restrict gy;
  inline __attribute__((always_inline)) void node(std::size_t i, float x, float y) {
    gx[i] = x;
    gy[i] = y;
  }
  inline __attribute__((always_inline)) void row(std::size_t) {}
};

template <int W>
inline __attribute__((always_inline)) void goals_w(const detail::StreamView& v, const float* x, const float* y,
                                                   const float* qx, const float* qy, float* gx, float* gy) {
  // Centre both shapes on their middle node: the region sums then stay small and exact enough
  // (shape matching is blind to a translation of p or of q).
  const std::size_t mid = (v.ny / 2) * v.nx + v.nx / 2;
  GoalSink sink{gx, gy};
  detail::stream_goals<W>(v, x, y, qx, qy, x[mid], y[mid], qx[mid], qy[mid], sink);
}

TOONAMP_CLONES void goals_w1(const detail::StreamView& v, const float* x, const float* y, const float* qx,
                             const float* qy, float* gx, float* gy) {
  goals_w<1>(v, x, y, qx, qy, gx, gy);
}
TOONAMP_CLONES void goals_w2(const detail::StreamView& v, const float* x, const float* y, const float* qx,
                             const float* qy, float* gx, float* gy) {
  goals_w<2>(v, x, y, qx, qy, gx, gy);
}
TOONAMP_CLONES void goals_w3(const detail::StreamView& v, const float* x, const float* y, const float* qx,
                             const float* qy, float* gx, float* gy) {
  goals_w<3>(v, x, y, qx, qy, gx, gy);
}

}  // namespace

detail::StreamView detail::ShapeMatcherAccess::view(ShapeMatcher& m, int w) {
  const std::size_t nx = std::size_t(m.nx_), ny = std::size_t(m.ny_), n = std::size_t(m.n_);
  float* inv = m.storage_.data();
  if (w != m.cached_w_) {
    for (int j = 0; j < m.ny_; ++j)
      for (int i = 0; i < m.nx_; ++i) {
        const int cx = std::min(i + w, m.nx_ - 1) - std::max(i - w, 0) + 1;
        const int cy = std::min(j + w, m.ny_ - 1) - std::max(j - w, 0) + 1;
        inv[j * m.nx_ + i] = 1.f / float(cx * cy);
      }
    m.cached_w_ = w;
  }
  StreamView v;
  v.nx = nx;
  v.ny = ny;
  v.nx8 = round8(nx);
  v.inv = inv;
  const std::size_t row = padded_row(nx), ring = round8(nx);
  float* p = inv + round8(n);
  v.zero = p;
  p += ring;
  for (auto& set : v.in)
    for (float*& r : set) r = p, p += row;
  for (auto& set : v.rot)
    for (float*& r : set) r = p, p += row;
  for (float*& r : v.ring_a) r = p, p += kRingRows * ring;
  for (float*& r : v.ring_b) r = p, p += kRingRows * ring;
  v.ring_row = ring;
  return v;
}

void ShapeMatcher::resize(int nx, int ny) {
  nx_ = std::max(nx, 1);
  ny_ = std::max(ny, 1);
  n_ = nx_ * ny_;
  const std::size_t row = padded_row(std::size_t(nx_)), ring = round8(std::size_t(nx_));
  // Zeros everywhere: the guard columns and the zero row are never written.
  storage_.assign(round8(std::size_t(n_)) + ring + 20 * row + 10 * kRingRows * ring, 0.f);
  cached_w_ = 0;
}

void ShapeMatcher::goals(int w, std::span<const float> x, std::span<const float> y,
                         std::span<const float> qx, std::span<const float> qy, std::span<float> gx,
                         std::span<float> gy) {
  w = std::clamp(w, 1, kMaxRegionHalfWidth);
  const detail::StreamView v = detail::ShapeMatcherAccess::view(*this, w);
  switch (w) {
    case 1: goals_w1(v, x.data(), y.data(), qx.data(), qy.data(), gx.data(), gy.data()); break;
    case 2: goals_w2(v, x.data(), y.data(), qx.data(), qy.data(), gx.data(), gy.data()); break;
    default: goals_w3(v, x.data(), y.data(), qx.data(), qy.data(), gx.data(), gy.data()); break;
  }
}

}  // namespace toonamp
