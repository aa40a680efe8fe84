// Squash & stretch: area-preserving scale along the true motion tangent (docs/ARCHITECTURE.md).

#include "toonamp/amplifiers/squash_stretch.h"

#include "../simd.h"
#include "squash_stretch_stage.h"

#include <algorithm>
#include <cmath>

namespace toonamp::squash_stretch {
namespace {
float clamp_v(float v) { return std::isfinite(v) ? std::clamp(v, -0.5f, 0.5f) : 0.f; }
float finite_or(float v, float d) { return std::isfinite(v) ? v : d; }
}  // namespace

void prepare(const SquashStretchSettings& settings, SquashStretchContext& context) {
  context.table = bake(settings.profile);
}

TOONAMP_HOT float amount(const SquashStretchSettings& settings, const SquashStretchContext& context, float u) {
  return clamp_v(finite_or(settings.strength, 0.f) * context.table.at(u));
}

TOONAMP_HOT float amount_driven(const SquashStretchSettings& settings, float speed) {
  const float full = std::max(finite_or(settings.driven_full_speed, 900.f), 1e-3f);
  return clamp_v(finite_or(settings.strength, 0.f) * std::clamp(finite_or(speed, 0.f) / full, 0.f, 1.f));
}

TOONAMP_HOT bool make_stage(float v, glm::vec2 centre, glm::vec2 tangent, NodeStage& out) {
  v = clamp_v(v);
  const float len2 = tangent.x * tangent.x + tangent.y * tangent.y;
  if (v == 0.f || !(std::fabs(len2 - 1.f) < 1e-3f)) return false;
  // M = s·t·tᵀ + (1/s)·n·nᵀ with n ⟂ t: det M = 1.
  const float s = 1.f + v, inv_s = 1.f / s;
  const float tx = tangent.x, ty = tangent.y;
  out.centre = centre;
  out.m00 = s * tx * tx + inv_s * ty * ty;
  out.m01 = (s - inv_s) * tx * ty;
  out.m11 = s * ty * ty + inv_s * tx * tx;
  return true;
}

void apply(float v, glm::vec2 centre, glm::vec2 tangent, std::span<float> x, std::span<float> y) {
  NodeStage scale;
  if (!make_stage(v, centre, tangent, scale)) return;
  for (std::size_t i = 0; i < x.size(); ++i) scale(x[i], y[i]);
}

TOONAMP_HOT float stretch(float v) { return 1.f + clamp_v(v); }

StretchedPath::StretchedPath(const CentrePath& path, float v) : path_(path), s_(stretch(v)) {}

}  // namespace toonamp::squash_stretch
