// Impact (toonamp/amplifiers/impact.h): a squash against a collision's normal, area kept, that
// springs back over a set time.
#include "toonamp/amplifiers/impact.h"

#include <algorithm>
#include <cmath>

#include "../numeric.h"

namespace toonamp::impact {
namespace {

float finite_in(float v, float lo, float hi, float fallback) { return std::isfinite(v) ? std::clamp(v, lo, hi) : fallback; }
float recovery_of(const ImpactSettings& s) { return finite_in(s.recovery, 1.f / 120.f, 10.f, 0.4f); }

}  // namespace

float squash_for(const ImpactSettings& s, float speed) {
  if (!std::isfinite(speed) || speed <= 0.f) return 0.f;
  const float full = finite_in(s.full_speed, 1e-3f, 1e7f, 1500.f);
  const float most = finite_in(s.max_squash, 0.f, 0.9f, 0.6f);
  return std::clamp(finite_in(s.strength, 0.f, 10.f, 0.f) * speed / full, 0.f, most);
}

float profile(const ImpactSettings& s, float a0, float t) {
  const float T = recovery_of(s);
  if (!(t >= 0.f) || t >= T) return 0.f;
  const float left = 1.f - t / T;
  const float wobble = finite_in(s.wobble, 0.f, 8.f, 0.f);
  return a0 * left * left * left * std::cos(6.28318531f * wobble * t / T);
}

void trigger(const ImpactSettings& s, ImpactContext& ctx, glm::vec2 normal, float speed, float reach) {
  const float a0 = squash_for(s, speed);
  ctx.normal = detail::safe_normalize(normal, ctx.normal);
  ctx.reach = std::isfinite(reach) ? std::max(reach, 0.f) : 0.f;
  // A soft bump while a hard landing is still squashing must not cut the landing short.
  if (ctx.active && std::abs(profile(s, ctx.squash, ctx.elapsed)) >= a0) return;
  ctx.squash = a0;
  ctx.elapsed = 0.f;
  ctx.active = a0 > 0.f;
}

float advance(const ImpactSettings& s, ImpactContext& ctx, float h) {
  if (!ctx.active) return 0.f;
  ctx.elapsed += h;
  if (ctx.elapsed >= recovery_of(s)) {
    ctx.active = false;
    return 0.f;
  }
  return profile(s, ctx.squash, ctx.elapsed);
}

void cancel(ImpactContext& ctx) {
  ctx.active = false;
  ctx.elapsed = 0.f;
  ctx.squash = 0.f;
}

void apply(float a, glm::vec2 contact, glm::vec2 n, std::span<float> x, std::span<float> y) {
  if (!std::isfinite(a) || a == 0.f) return;
  n = detail::safe_normalize(n, glm::vec2(0.f, -1.f));
  const float along = 1.f - std::clamp(a, -0.9f, 0.9f), across = 1.f / along;
  // S = along·n nᵀ + across·(I − n nᵀ), about the contact point.
  const float sxx = across + (along - across) * n.x * n.x;
  const float syy = across + (along - across) * n.y * n.y;
  const float sxy = (along - across) * n.x * n.y;
  const std::size_t count = std::min(x.size(), y.size());
  for (std::size_t i = 0; i < count; ++i) {
    const float dx = x[i] - contact.x, dy = y[i] - contact.y;
    x[i] = contact.x + sxx * dx + sxy * dy;
    y[i] = contact.y + sxy * dx + syy * dy;
  }
}

}  // namespace toonamp::impact
