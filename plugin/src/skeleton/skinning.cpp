#include "toonamp/skeleton/skinning.h"

#include <cmath>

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
// paths: bit-identical results on every CPU): two matrix columns per 256-bit register.
__attribute__((target("avx"))) size_t skin_avx(const SkinnedMesh& mesh, const float* mf,
                                               glm::vec3* positions, glm::vec3* normals,
                                               size_t n, bool with_normals) {
  size_t v = 0;
  for (; v + 1 < n; ++v) {
    const std::array<std::uint16_t, 4>& j = mesh.joints[v];
    const glm::vec4& w = mesh.weights[v];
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
    const __m128 c0 = _mm256_castps256_ps128(c01), c1 = _mm256_extractf128_ps(c01, 1);
    const __m128 c2 = _mm256_castps256_ps128(c23), c3 = _mm256_extractf128_ps(c23, 1);
    const glm::vec3& p = mesh.positions[v];
    const __m128 q = _mm_add_ps(_mm_add_ps(_mm_mul_ps(c0, _mm_set1_ps(p.x)), _mm_mul_ps(c1, _mm_set1_ps(p.y))),
                                _mm_add_ps(_mm_mul_ps(c2, _mm_set1_ps(p.z)), c3));
    _mm_storeu_ps(&positions[v].x, q);
    if (with_normals) {
      const glm::vec3& nv = mesh.normals[v];
      const __m128 r = _mm_add_ps(_mm_add_ps(_mm_mul_ps(c0, _mm_set1_ps(nv.x)), _mm_mul_ps(c1, _mm_set1_ps(nv.y))),
                                  _mm_mul_ps(c2, _mm_set1_ps(nv.z)));
      const __m128 r2 = _mm_mul_ps(r, r);
      const __m128 len2 = _mm_add_ss(_mm_add_ss(r2, _mm_shuffle_ps(r2, r2, 0x55)), _mm_shuffle_ps(r2, r2, 0xAA));
      if (_mm_cvtss_f32(len2) > 0.f) {
        const __m128 inv = _mm_div_ss(_mm_set_ss(1.f), _mm_sqrt_ss(len2));
        _mm_storeu_ps(&normals[v].x, _mm_mul_ps(r, _mm_shuffle_ps(inv, inv, 0x00)));
      } else {
        normals[v] = nv;
      }
    }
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
  const size_t n = mesh.positions.size();
  const bool with_normals = !mesh.normals.empty() && normals.size() >= n;
  size_t v = 0;
#if defined(TOONAMP_SKIN_X86)
  if (n > 0 && has_avx())
    v = skin_avx(mesh, &matrices[0][0][0], positions.data(), with_normals ? normals.data() : nullptr, n,
                 with_normals);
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
    const glm::vec3& p = mesh.positions[v];
    const __m128 q = _mm_add_ps(_mm_add_ps(_mm_mul_ps(c[0], _mm_set1_ps(p.x)), _mm_mul_ps(c[1], _mm_set1_ps(p.y))),
                                _mm_add_ps(_mm_mul_ps(c[2], _mm_set1_ps(p.z)), c[3]));
    _mm_storeu_ps(&positions[v].x, q);
    if (with_normals) {
      const glm::vec3& nv = mesh.normals[v];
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
    const glm::vec3 p = mesh.positions[v];
    const glm::vec4 q = (c0 * p.x + c1 * p.y) + (c2 * p.z + c3);
    positions[v] = glm::vec3(q);
    if (with_normals) {
      const glm::vec3 nv = mesh.normals[v];
      const glm::vec4 r = (c0 * nv.x + c1 * nv.y) + c2 * nv.z;
      const float len2 = (r.x * r.x + r.y * r.y) + r.z * r.z;
      normals[v] = len2 > 0.f ? glm::vec3(r) * (1.f / std::sqrt(len2)) : nv;
    }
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
