#include "line_of_action.h"

#include "numeric.h"

namespace toonamp::detail {

glm::vec2 curve_tangent(std::span<const glm::vec2> curve, int c, glm::vec2 fallback) {
  const int n = int(curve.size());
  if (n < 2) return fallback;
  const int a = c > 0 ? c - 1 : 0, b = c + 1 < n ? c + 1 : n - 1;
  glm::vec2 t = safe_normalize(curve[std::size_t(b)] - curve[std::size_t(a)], glm::vec2(0.f));
  if (t == glm::vec2(0.f)) {
    // A collapsed stretch: use the nearest neighbours that differ.
    for (int s = 1; s < n && t == glm::vec2(0.f); ++s)
      t = safe_normalize(curve[std::size_t(std::min(n - 1, c + s))] - curve[std::size_t(std::max(0, c - s))],
                         glm::vec2(0.f));
  }
  return t == glm::vec2(0.f) ? fallback : t;
}

}  // namespace toonamp::detail
