#include "toonamp/skeleton/skinning.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define TOONAMP_SKIN_X86 1
#endif

namespace toonamp {

void skin_matrices(std::span<const glm::mat4> world, const SkinBinding& binding,
                   std::span<glm::mat4> out) {
  for (size_t i = 0; i < binding.joints.size(); ++i)
    out[i] = world[binding.joints[i]] * binding.inverse_bind[i];
}

#if defined(TOONAMP_SKIN_X86)
namespace {
// AVX (no FMA, so every product and sum is the same IEEE operation as in the SSE and scalar
// paths: bit-identical results on every CPU): two matrix columns per 256-bit register. Normals
// are normalised eight vertices at a time (one vector square root and division for eight
// instead of a scalar pair each, which bound the per-vertex loop).
__attribute__((target("avx"))) inline __m128 blend_vertex(const float* mf, const std::array<std::uint16_t, 4>& j,
                                                         const glm::vec4& w, const glm::vec3& p, __m128* c0,
                                                         __m128* c1, __m128* c2) {
  const __m256 wx = _mm256_set1_ps(w.x), wy = _mm256_set1_ps(w.y);
  const __m256 wz = _mm256_set1_ps(w.z), ww = _mm256_set1_ps(w.w);
  const float* a = mf + static_cast<size_t>(j[0]) * 16;
  const float* b = mf + static_cast<size_t>(j[1]) * 16;
  const float* c = mf + static_cast<size_t>(j[2]) * 16;
  const float* d = mf + static_cast<size_t>(j[3]) * 16;
  const __m256 c01 = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(_mm256_loadu_ps(a), wx), _mm256_mul_ps(_mm256_loadu_ps(b), wy)),
                                   _mm256_add_ps(_mm256_mul_ps(_mm256_loadu_ps(c), wz), _mm256_mul_ps(_mm256_loadu_ps(d), ww)));
  const __m256 c23 = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(_mm256_loadu_ps(a + 8), wx), _mm256_mul_ps(_mm256_loadu_ps(b + 8), wy)),
                                   _mm256_add_ps(_mm256_mul_ps(_mm256_loadu_ps(c + 8), wz), _mm256_mul_ps(_mm256_loadu_ps(d + 8), ww)));
  *c0 = _mm256_castps256_ps128(c01);
  *c1 = _mm256_extractf128_ps(c01, 1);
  *c2 = _mm256_castps256_ps128(c23);
  const __m128 c3 = _mm256_extractf128_ps(c23, 1);
  return _mm_add_ps(_mm_add_ps(_mm_mul_ps(*c0, _mm_set1_ps(p.x)), _mm_mul_ps(*c1, _mm_set1_ps(p.y))),
                    _mm_add_ps(_mm_mul_ps(*c2, _mm_set1_ps(p.z)), c3));
}

// The blended 3x3 times the normal, unnormalised, and its squared length (scalar order as below).
__attribute__((target("avx"))) inline __m128 blend_normal(__m128 c0, __m128 c1, __m128 c2, const glm::vec3& nv,
                                                         float* len2) {
  const __m128 r = _mm_add_ps(_mm_add_ps(_mm_mul_ps(c0, _mm_set1_ps(nv.x)), _mm_mul_ps(c1, _mm_set1_ps(nv.y))),
                              _mm_mul_ps(c2, _mm_set1_ps(nv.z)));
  const __m128 r2 = _mm_mul_ps(r, r);
  _mm_store_ss(len2, _mm_add_ss(_mm_add_ss(r2, _mm_shuffle_ps(r2, r2, 0x55)), _mm_shuffle_ps(r2, r2, 0xAA)));
  return r;
}

__attribute__((target("avx"))) size_t skin_avx(const SkinnedMesh& mesh, const glm::vec3* in_p,
                                               const glm::vec3* in_n, const float* mf,
                                               glm::vec3* positions, glm::vec3* normals,
                                               size_t n, bool with_normals) {
  const std::array<std::uint16_t, 4>* joints = mesh.joints.data();
  const glm::vec4* weights = mesh.weights.data();
  size_t v = 0;
  __m128 c0, c1, c2;
  if (with_normals) {
    alignas(32) float r[8][4];
    for (; v + 8 < n; v += 8) {
      for (size_t i = 0; i < 8; ++i) {
        _mm_storeu_ps(&positions[v + i].x, blend_vertex(mf, joints[v + i], weights[v + i], in_p[v + i], &c0, &c1, &c2));
        const glm::vec3& nv = in_n[v + i];
        _mm_store_ps(r[i], _mm_add_ps(_mm_add_ps(_mm_mul_ps(c0, _mm_set1_ps(nv.x)), _mm_mul_ps(c1, _mm_set1_ps(nv.y))),
                                      _mm_mul_ps(c2, _mm_set1_ps(nv.z))));
      }
      // Squared lengths of the eight, transposed to x, y, z planes (lanes i and i + 4 per row).
      const __m256 r04 = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_load_ps(r[0])), _mm_load_ps(r[4]), 1);
      const __m256 r15 = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_load_ps(r[1])), _mm_load_ps(r[5]), 1);
      const __m256 r26 = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_load_ps(r[2])), _mm_load_ps(r[6]), 1);
      const __m256 r37 = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_load_ps(r[3])), _mm_load_ps(r[7]), 1);
      const __m256 t0 = _mm256_unpacklo_ps(r04, r15), t1 = _mm256_unpackhi_ps(r04, r15);  // x0 x1 y0 y1, z0 z1 . .
      const __m256 t2 = _mm256_unpacklo_ps(r26, r37), t3 = _mm256_unpackhi_ps(r26, r37);
      const __m256 x = _mm256_shuffle_ps(t0, t2, 0x44), y = _mm256_shuffle_ps(t0, t2, 0xEE);
      const __m256 z = _mm256_shuffle_ps(t1, t3, 0x44);
      const __m256 len2 = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(x, x), _mm256_mul_ps(y, y)), _mm256_mul_ps(z, z));
      alignas(32) float inv[8];
      _mm256_store_ps(inv, _mm256_div_ps(_mm256_set1_ps(1.f), _mm256_sqrt_ps(len2)));
      const int positive = _mm256_movemask_ps(_mm256_cmp_ps(len2, _mm256_setzero_ps(), _CMP_GT_OQ));
      // After the transpose lane i is vertex i.
      for (size_t i = 0; i < 8; ++i) {
        if (positive & (1 << i))
          _mm_storeu_ps(&normals[v + i].x, _mm_mul_ps(_mm_load_ps(r[i]), _mm_broadcast_ss(&inv[i])));
        else
          normals[v + i] = in_n[v + i];
      }
    }
    // The rest one by one, all but the last vertex (a 16-byte store writes one float past it).
    for (; v + 1 < n; ++v) {
      _mm_storeu_ps(&positions[v].x, blend_vertex(mf, joints[v], weights[v], in_p[v], &c0, &c1, &c2));
      float l2;
      const __m128 r1 = blend_normal(c0, c1, c2, in_n[v], &l2);
      if (l2 > 0.f)
        _mm_storeu_ps(&normals[v].x, _mm_mul_ps(r1, _mm_set1_ps(1.f / std::sqrt(l2))));
      else
        normals[v] = in_n[v];
    }
  } else {
    for (; v + 1 < n; ++v)
      _mm_storeu_ps(&positions[v].x, blend_vertex(mf, joints[v], weights[v], in_p[v], &c0, &c1, &c2));
  }
  return v;
}

bool has_avx() {
  static const bool yes = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx") != 0;
  }();
  return yes;
}
}  // namespace
#endif

void skin(const SkinnedMesh& mesh, std::span<const glm::mat4> matrices,
          std::span<glm::vec3> positions, std::span<glm::vec3> normals) {
  skin(mesh, mesh.positions, mesh.normals, matrices, positions, normals);
}

void skin(const SkinnedMesh& mesh, std::span<const glm::vec3> bind_positions,
          std::span<const glm::vec3> bind_normals, std::span<const glm::mat4> matrices,
          std::span<glm::vec3> positions, std::span<glm::vec3> normals) {
  const size_t n = std::min(bind_positions.size(), mesh.joints.size());
  const bool with_normals = bind_normals.size() >= n && n > 0 && normals.size() >= n;
  const glm::vec3* in_p = bind_positions.data();
  const glm::vec3* in_n = bind_normals.data();
  size_t v = 0;
#if defined(TOONAMP_SKIN_X86)
  if (n > 0 && has_avx()) {
    // A small palette is copied to cache-line-aligned stack memory first: a matrix is then one
    // line, and no 32-byte load of it straddles two.
    constexpr size_t kStackPalette = 256;
    alignas(64) float aligned[kStackPalette * 16];
    const float* mf = &matrices[0][0][0];
    if (matrices.size() <= kStackPalette && (reinterpret_cast<std::uintptr_t>(mf) & 63) != 0) {
      std::memcpy(aligned, mf, matrices.size() * sizeof(glm::mat4));
      mf = aligned;
    }
    v = skin_avx(mesh, in_p, in_n, mf, positions.data(), with_normals ? normals.data() : nullptr, n, with_normals);
  }
  // SSE: a matrix column is four floats, so blending and transforming are whole-register
  // operations. Exact sqrt and divide (no rsqrt estimate), so results do not depend on the CPU
  // model. A 16-byte store writes one float past a vec3: safe for every vertex but the last,
  // which takes the portable path below.
  const float* mf = n > 0 ? &matrices[0][0][0] : nullptr;
  auto column = [&](std::uint16_t j, int c) { return _mm_loadu_ps(mf + (static_cast<size_t>(j) * 16 + c * 4)); };
  for (; v + 1 < n; ++v) {
    const std::array<std::uint16_t, 4>& j = mesh.joints[v];
    const __m128 w = _mm_loadu_ps(&mesh.weights[v].x);
    const __m128 wx = _mm_shuffle_ps(w, w, 0x00), wy = _mm_shuffle_ps(w, w, 0x55);
    const __m128 wz = _mm_shuffle_ps(w, w, 0xAA), ww = _mm_shuffle_ps(w, w, 0xFF);
    __m128 c[4];
    for (int k = 0; k < 4; ++k)
      c[k] = _mm_add_ps(_mm_add_ps(_mm_mul_ps(column(j[0], k), wx), _mm_mul_ps(column(j[1], k), wy)),
                        _mm_add_ps(_mm_mul_ps(column(j[2], k), wz), _mm_mul_ps(column(j[3], k), ww)));
    const glm::vec3& p = in_p[v];
    const __m128 q = _mm_add_ps(_mm_add_ps(_mm_mul_ps(c[0], _mm_set1_ps(p.x)), _mm_mul_ps(c[1], _mm_set1_ps(p.y))),
                                _mm_add_ps(_mm_mul_ps(c[2], _mm_set1_ps(p.z)), c[3]));
    _mm_storeu_ps(&positions[v].x, q);
    if (with_normals) {
      const glm::vec3& nv = in_n[v];
      const __m128 r = _mm_add_ps(_mm_add_ps(_mm_mul_ps(c[0], _mm_set1_ps(nv.x)), _mm_mul_ps(c[1], _mm_set1_ps(nv.y))),
                                  _mm_mul_ps(c[2], _mm_set1_ps(nv.z)));
      const __m128 r2 = _mm_mul_ps(r, r);
      const __m128 len2 = _mm_add_ss(_mm_add_ss(r2, _mm_shuffle_ps(r2, r2, 0x55)), _mm_shuffle_ps(r2, r2, 0xAA));
      const float l2 = _mm_cvtss_f32(len2);
      if (l2 > 0.f) {
        const __m128 inv = _mm_div_ss(_mm_set_ss(1.f), _mm_sqrt_ss(len2));
        _mm_storeu_ps(&normals[v].x, _mm_mul_ps(r, _mm_shuffle_ps(inv, inv, 0x00)));
      } else {
        normals[v] = nv;
      }
    }
  }
#endif
  for (; v < n; ++v) {
    const std::array<std::uint16_t, 4>& j = mesh.joints[v];
    const glm::vec4 w = mesh.weights[v];
    const glm::mat4& m0 = matrices[j[0]];
    const glm::mat4& m1 = matrices[j[1]];
    const glm::mat4& m2 = matrices[j[2]];
    const glm::mat4& m3 = matrices[j[3]];
    const glm::vec4 c0 = (m0[0] * w.x + m1[0] * w.y) + (m2[0] * w.z + m3[0] * w.w);
    const glm::vec4 c1 = (m0[1] * w.x + m1[1] * w.y) + (m2[1] * w.z + m3[1] * w.w);
    const glm::vec4 c2 = (m0[2] * w.x + m1[2] * w.y) + (m2[2] * w.z + m3[2] * w.w);
    const glm::vec4 c3 = (m0[3] * w.x + m1[3] * w.y) + (m2[3] * w.z + m3[3] * w.w);
    const glm::vec3 p = in_p[v];
    const glm::vec4 q = (c0 * p.x + c1 * p.y) + (c2 * p.z + c3);
    positions[v] = glm::vec3(q);
    if (with_normals) {
      const glm::vec3 nv = in_n[v];
      const glm::vec4 r = (c0 * nv.x + c1 * nv.y) + c2 * nv.z;
      const float len2 = (r.x * r.x + r.y * r.y) + r.z * r.z;
      normals[v] = len2 > 0.f ? glm::vec3(r) * (1.f / std::sqrt(len2)) : nv;
    }
  }
}

void apply_morph_targets(const SkinnedMesh& mesh, std::span<const float> weights,
                         std::span<glm::vec3> positions, std::span<glm::vec3> normals) {
  const size_t n = mesh.positions.size();
  if (positions.size() < n) return;
  const bool with_normals = !mesh.normals.empty() && normals.size() >= n;
  std::copy(mesh.positions.begin(), mesh.positions.end(), positions.begin());
  if (with_normals) std::copy(mesh.normals.begin(), mesh.normals.end(), normals.begin());
  bool turned = false;
  for (size_t t = 0; t < mesh.targets.size() && t < weights.size(); ++t) {
    const float w = weights[t];
    if (w == 0.f) continue;  // most targets are off most of the time
    const MorphTarget& target = mesh.targets[t];
    if (target.positions.size() == n)
      for (size_t v = 0; v < n; ++v) positions[v] += target.positions[v] * w;
    if (with_normals && target.normals.size() == n) {
      for (size_t v = 0; v < n; ++v) normals[v] += target.normals[v] * w;
      turned = true;
    }
  }
  if (turned)
    for (size_t v = 0; v < n; ++v) {
      const float len2 = glm::dot(normals[v], normals[v]);
      normals[v] = len2 > 0.f ? normals[v] * (1.f / std::sqrt(len2)) : mesh.normals[v];
    }
}

int normalise_weights(SkinnedMesh& mesh) {
  int fixed = 0;
  for (glm::vec4& w : mesh.weights) {
    const float sum = w.x + w.y + w.z + w.w;
    if (!(sum > 1e-8f) || !std::isfinite(sum)) {
      w = glm::vec4(1.f, 0.f, 0.f, 0.f);
      ++fixed;
      continue;
    }
    if (std::fabs(sum - 1.f) > 1e-3f) ++fixed;
    w /= sum;
  }
  return fixed;
}

}  // namespace toonamp
