// Anticipation: pull back before the action, bend the line of action toward the anticipation
// pose, keep the area (paper "IMPLEMENTATION", Fig. 17: p(s) interpolated between
// the rest row i(s) and the pose resampled at the row's nodes t(s)).

#include "toonamp/amplifiers/anticipation.h"

#include "anticipation_stage.h"

#include <algorithm>
#include <cmath>

#include "../line_of_action.h"
#include "../numeric.h"
#include "../simd.h"

namespace toonamp::anticipation {
namespace {
float smoothstep(float t) {
  t = std::clamp(t, 0.f, 1.f);
  return t * t * (3.f - 2.f * t);
}
float finite_or(float v, float d) { return std::isfinite(v) ? v : d; }
}  // namespace

TOONAMP_HOT float pull_curve(float p) {
  if (!(p > 0.f) || !(p < 1.f)) return 0.f;
  constexpr float kPeak = 0.75f;
  return p < kPeak ? smoothstep(p / kPeak) : 1.f - smoothstep((p - kPeak) / (1.f - kPeak));
}

TOONAMP_HOT Phase timing(const AnticipationSettings& settings, float tau) {
  tau = detail::clamp01(tau);
  const float lead = std::clamp(finite_or(settings.lead, 0.2f), 0.f, 0.9f);
  if (!settings.enabled || lead <= 0.f) return {tau, 0.f};
  if (tau < lead) return {0.f, pull_curve(tau / lead)};
  return {(tau - lead) / (1.f - lead), 0.f};
}

void prepare(const AnticipationSettings& settings, const LatticeGrid& grid, AnticipationContext& ctx) {
  const int n = grid.nx;
  ctx.pose.resize(std::size_t(n));
  const int row = grid.line_of_action_row();
  const glm::vec2 left = grid.rest(0, row), right = grid.rest(n - 1, row);
  ctx.rest_length = glm::length(right - left);
  // The pose polyline: the sketched one (finite points only), or the row squashed to 80 %.
  std::pmr::vector<glm::vec2> p(ctx.pose.get_allocator());
  for (glm::vec2 q : settings.pose)
    if (detail::finite(q) && (p.empty() || glm::length(q - p.back()) > 1e-6f)) p.push_back(q);
  if (p.size() < 2) {
    const glm::vec2 c = grid.centre();
    p = {c + 0.8f * (left - c), c + 0.8f * (right - c)};
  }
  // Drawn right to left? Then it starts at the row's right end.
  if (glm::length(p.front() - left) + glm::length(p.back() - right) >
      glm::length(p.back() - left) + glm::length(p.front() - right))
    std::reverse(p.begin(), p.end());
  std::pmr::vector<float> arc(p.size(), 0.f, ctx.pose.get_allocator());
  for (std::size_t i = 1; i < p.size(); ++i) arc[i] = arc[i - 1] + glm::length(p[i] - p[i - 1]);
  ctx.pose_length = arc.back();
  // Uniformly resampled into n − 1 segments (paper: "uniformly segment the anticipation pose").
  std::size_t j = 0;
  for (int c = 0; c < n; ++c) {
    const float target = ctx.pose_length * float(c) / float(n - 1);
    while (j + 2 < p.size() && arc[j + 1] < target) ++j;
    const float d = arc[j + 1] - arc[j];
    const float f = d > 1e-9f ? std::clamp((target - arc[j]) / d, 0.f, 1.f) : 0.f;
    ctx.pose[std::size_t(c)] = p[j] + f * (p[j + 1] - p[j]);
  }
}

void trigger(AnticipationContext& ctx, glm::vec2 direction, float turn, float duration) {
  ctx.trigger_direction = detail::safe_normalize(direction, ctx.trigger_direction);
  ctx.trigger_turn = std::isfinite(turn) && turn != 0.f ? (turn > 0.f ? 1.f : -1.f) : 0.f;
  ctx.trigger_duration = std::clamp(finite_or(duration, 0.3f), 1.f / 120.f, 10.f);
  ctx.trigger_elapsed = 0.f;
  ctx.trigger_active = true;
}

void cancel(AnticipationContext& ctx) {
  ctx.trigger_active = false;
  ctx.trigger_elapsed = 0.f;
}

TOONAMP_HOT float advance(AnticipationContext& ctx, float h) {
  if (!ctx.trigger_active) return 0.f;
  ctx.trigger_elapsed += h;
  if (ctx.trigger_elapsed >= ctx.trigger_duration) {
    ctx.trigger_active = false;
    return 0.f;
  }
  return pull_curve(ctx.trigger_elapsed / ctx.trigger_duration);
}

TOONAMP_HOT Rigid2 pullback(const AnticipationSettings& settings, float pull, float object_size,
                glm::vec2 direction, float turn, glm::vec2 pivot) {
  if (!(pull > 0.f)) return {};
  if (turn != 0.f) {
    const float a = -(turn > 0.f ? 1.f : -1.f) * finite_or(settings.angle, 0.f) * pull;
    return about_pivot(std::clamp(a, -3.f, 3.f), pivot);
  }
  const float d = std::clamp(finite_or(settings.distance, 0.f), -2.f, 2.f) * object_size * pull;
  return {0.f, -d * detail::safe_normalize(direction, glm::vec2(0.f))};
}

TOONAMP_HOT void add_columns(const AnticipationSettings& settings, const AnticipationContext& ctx, const LatticeGrid& grid,
                 const Rigid2& frame, float pull, detail::GoalColumns& g) {
  const float k = std::clamp(finite_or(settings.strength, 0.f), 0.f, 1.f) * std::clamp(pull, 0.f, 1.f);
  if (k == 0.f || ctx.pose.size() != std::size_t(grid.nx)) return;
  // The interpolated line of action p(s) = i(s) + k·(t(s) − i(s)), rest frame. A scratch of nx
  // points on the stack: lattices are at most kMaxLatticeSide wide.
  glm::vec2 line[kMaxLatticeSide];
  const int row = grid.line_of_action_row();
  float length = 0.f;
  for (int c = 0; c < grid.nx; ++c) {
    const glm::vec2 i = grid.rest(c, row);
    line[c] = i + k * (ctx.pose[std::size_t(c)] - i);
    if (c) length += glm::length(line[c] - line[c - 1]);
  }
  // Area kept: the columns' heights scale inversely with the line's length.
  const float across = std::clamp(ctx.rest_length / std::max(length, 1e-3f * ctx.rest_length), 0.25f, 4.f);
  // Each column laid along the line's normal at `across` times its rest spacing; the targets move
  // by that minus the rest place, turned by the frame.
  const detail::Transform place(frame);
  const std::span<const glm::vec2> curve(line, std::size_t(grid.nx));
  for (int c = 0; c < grid.nx; ++c) {
    const glm::vec2 t = detail::curve_tangent(curve, c, glm::vec2(1.f, 0.f));
    const glm::vec2 at = place.rotate(line[c] - grid.rest(c, row));
    const glm::vec2 step = place.rotate(grid.cell_size * across * glm::vec2(-t.y, t.x) - glm::vec2(0.f, grid.cell_size));
    g.px[c] += at.x, g.py[c] += at.y, g.qx[c] += step.x, g.qy[c] += step.y;
  }
}

void shape(const AnticipationSettings& settings, const AnticipationContext& ctx, const LatticeGrid& grid,
           const Rigid2& frame, float pull, std::span<float> tx, std::span<float> ty) {
  detail::GoalColumns g;
  g.clear(grid.nx);
  add_columns(settings, ctx, grid, frame, pull, g);
  detail::add_columns_to(grid, g, tx, ty);
}

}  // namespace toonamp::anticipation
