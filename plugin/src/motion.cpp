// Motion: rigid transforms, timing tables, and baking recordings into arc-length tables.
#include <algorithm>
#include <cmath>
#include <memory_resource>
#include <numeric>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "baked_motion.h"
#include "numeric.h"
#include "stable_sort.h"

namespace toonamp {

Rigid2 inverse(const Rigid2& t) {
  const Rigid2 r{-t.angle, {0.f, 0.f}};
  return {-t.angle, -rotate(r, t.translation)};
}

Rigid2 about_pivot(float angle, glm::vec2 pivot, glm::vec2 translation) {
  const Rigid2 r{angle, {0.f, 0.f}};
  return {angle, pivot - rotate(r, pivot) + translation};
}

float TimingTable::u_at(float tau) const { return detail::lerp_table(u_of_tau, tau); }
float TimingTable::tau_at(float u) const { return detail::lerp_table(tau_of_u, u); }

TimingTable uniform_timing() {
  TimingTable t;
  for (int i = 0; i < TimingTable::kSamples; ++i)
    t.u_of_tau[std::size_t(i)] = t.tau_of_u[std::size_t(i)] = float(i) / float(TimingTable::kSamples - 1);
  return t;
}

namespace detail {

template <std::size_t N>
void invert_monotone(const std::array<float, N>& f, std::array<float, N>& inv) {
  std::size_t j = 0;
  for (std::size_t k = 0; k < N; ++k) {
    const float y = float(k) / float(N - 1);
    while (j + 2 < N && f[j + 1] < y) ++j;
    const float d = f[j + 1] - f[j];
    float t = d > 1e-12f ? (y - f[j]) / d : 0.f;
    t = std::clamp(t, 0.f, 1.f);
    inv[k] = std::clamp((float(j) + t) / float(N - 1), 0.f, 1.f);
  }
  inv[0] = 0.f;
  inv[N - 1] = 1.f;
}
template void invert_monotone<TimingTable::kSamples>(const std::array<float, TimingTable::kSamples>&,
                                                     std::array<float, TimingTable::kSamples>&);

namespace {

// u_of_tau from monotone samples (tau_i, u_i), both running from 0 to 1.
TimingTable timing_from_samples(std::span<const float> tau, std::span<const float> u) {
  TimingTable t;
  constexpr int K = TimingTable::kSamples;
  std::size_t j = 0;
  for (int k = 0; k < K; ++k) {
    const float x = float(k) / float(K - 1);
    while (j + 2 < tau.size() && tau[j + 1] < x) ++j;
    const float d = tau[j + 1] - tau[j];
    const float f = d > 1e-12f ? std::clamp((x - tau[j]) / d, 0.f, 1.f) : 1.f;
    t.u_of_tau[std::size_t(k)] = std::clamp(u[j] + f * (u[j + 1] - u[j]), 0.f, 1.f);
  }
  t.u_of_tau[0] = 0.f;
  t.u_of_tau[K - 1] = 1.f;
  for (int k = 1; k < K; ++k)  // keep it monotone against rounding
    t.u_of_tau[std::size_t(k)] = std::max(t.u_of_tau[std::size_t(k)], t.u_of_tau[std::size_t(k) - 1]);
  invert_monotone(t.u_of_tau, t.tau_of_u);
  return t;
}

// Sorted, finite times spread evenly when they carry no information (in times' memory).
std::pmr::vector<float> normalised_times(const std::pmr::vector<float>& times, float& duration) {
  const std::size_t n = times.size();
  std::pmr::vector<float> tau(n, 0.f, times.get_allocator());
  duration = n > 1 ? times.back() - times.front() : 0.f;
  if (n > 1 && duration > 1e-6f) {
    for (std::size_t i = 0; i < n; ++i) tau[i] = (times[i] - times.front()) / duration;
  } else {
    for (std::size_t i = 0; i < n; ++i) tau[i] = n > 1 ? float(i) / float(n - 1) : 0.f;
    duration = 0.f;
  }
  for (std::size_t i = 1; i < n; ++i) tau[i] = std::max(tau[i], tau[i - 1]);
  return tau;
}

}  // namespace

Status bake_motion(const Motion& motion, glm::vec2 centre0, BakedMotion& out, std::pmr::memory_resource* scratch) {
  BakedMotion m(out.offset.get_allocator().resource());
  m.kind = motion.kind;
  if (m.kind == MotionKind::kTranslation) m.offset.assign(BakedMotion::kSamples, glm::vec2(0.f));
  if (m.kind == MotionKind::kRotation) m.angle.assign(BakedMotion::kSamples, 0.f);
  m.pivot = motion.pivot;
  m.centre0 = centre0;
  if (!std::isfinite(motion.period) || motion.period < 0.f)
    return {StatusCode::kInvalidArgument, "Motion.period must be finite and ≥ 0"};
  if (!std::isfinite(motion.pivot.x) || !std::isfinite(motion.pivot.y))
    return {StatusCode::kInvalidArgument, "Motion.pivot is not finite"};
  constexpr int K = BakedMotion::kSamples;
  float duration = 0.f;

  if (motion.kind == MotionKind::kTranslation && !motion.translation.empty()) {
    for (std::size_t i = 0; i < motion.translation.size(); ++i) {
      const TranslationSample& q = motion.translation[i];
      if (!std::isfinite(q.t) || !std::isfinite(q.position.x) || !std::isfinite(q.position.y))
        return {StatusCode::kInvalidArgument,
                "Motion.translation[" + std::to_string(i) + "] is not finite"};
    }
    std::pmr::vector<TranslationSample> s(motion.translation, scratch);
    stable_sort_by(s, [](const TranslationSample& a) { return a.t; });
    std::pmr::vector<float> times(s.size(), scratch), arc(s.size(), 0.f, scratch);
    for (std::size_t i = 0; i < s.size(); ++i) times[i] = s[i].t;
    for (std::size_t i = 1; i < s.size(); ++i)
      arc[i] = arc[i - 1] + glm::length(s[i].position - s[i - 1].position);
    const std::pmr::vector<float> tau = normalised_times(times, duration);
    m.length = arc.back();
    if (m.length > 1e-4f) {
      std::pmr::vector<float> u(s.size(), scratch);
      for (std::size_t i = 0; i < s.size(); ++i) u[i] = arc[i] / m.length;
      u.back() = 1.f;
      m.recorded.assign(1, timing_from_samples(tau, u));
      std::size_t j = 0;
      for (int k = 0; k < K; ++k) {
        const float target = m.length * float(k) / float(K - 1);
        while (j + 2 < s.size() && arc[j + 1] < target) ++j;
        const float d = arc[j + 1] - arc[j];
        const float f = d > 1e-9f ? std::clamp((target - arc[j]) / d, 0.f, 1.f) : 1.f;
        m.offset[std::size_t(k)] = s[j].position + f * (s[j + 1].position - s[j].position) - s[0].position;
      }
      m.closed = glm::length(m.offset[K - 1]) < 1e-3f * std::max(m.length, 1.f);
    }
  } else if (motion.kind == MotionKind::kRotation && !motion.rotation.empty()) {
    for (std::size_t i = 0; i < motion.rotation.size(); ++i)
      if (!std::isfinite(motion.rotation[i].t) || !std::isfinite(motion.rotation[i].angle))
        return {StatusCode::kInvalidArgument, "Motion.rotation[" + std::to_string(i) + "] is not finite"};
    std::pmr::vector<RotationSample> s(motion.rotation, scratch);
    stable_sort_by(s, [](const RotationSample& a) { return a.t; });
    std::pmr::vector<float> times(s.size(), scratch), arc(s.size(), 0.f, scratch);
    for (std::size_t i = 0; i < s.size(); ++i) times[i] = s[i].t;
    for (std::size_t i = 1; i < s.size(); ++i) arc[i] = arc[i - 1] + std::fabs(s[i].angle - s[i - 1].angle);
    const std::pmr::vector<float> tau = normalised_times(times, duration);
    m.turn = arc.back();
    if (m.turn > 1e-6f) {
      std::pmr::vector<float> u(s.size(), scratch);
      for (std::size_t i = 0; i < s.size(); ++i) u[i] = arc[i] / m.turn;
      u.back() = 1.f;
      m.recorded.assign(1, timing_from_samples(tau, u));
      std::size_t j = 0;
      for (int k = 0; k < K; ++k) {
        const float target = m.turn * float(k) / float(K - 1);
        while (j + 2 < s.size() && arc[j + 1] < target) ++j;
        const float d = arc[j + 1] - arc[j];
        const float f = d > 1e-9f ? std::clamp((target - arc[j]) / d, 0.f, 1.f) : 1.f;
        m.angle[std::size_t(k)] = s[j].angle + f * (s[j + 1].angle - s[j].angle) - s[0].angle;
      }
      m.length = m.turn * glm::length(centre0 - m.pivot);
      m.closed = std::fabs(m.angle[K - 1]) < 1e-4f;
      for (int k = 1; k < K && m.start_turn == 0.f; ++k)
        if (std::fabs(m.angle[std::size_t(k)]) > 1e-6f) m.start_turn = m.angle[std::size_t(k)] > 0.f ? 1.f : -1.f;
    }
  }
  m.period = motion.period > 0.f ? motion.period : (duration > 1e-3f ? duration : 1.f);
  m.start_direction = tangent_at(m, 0.f, glm::vec2(1.f, 0.f));
  m.end_tangent[0] = tangent_at(m, 0.f, glm::vec2(0.f));
  m.end_tangent[1] = tangent_at(m, 1.f, glm::vec2(0.f));
  out = std::move(m);
  return {};
}

glm::vec2 tangent_at(const BakedMotion& m, float u, glm::vec2 fallback) {
  if (m.length <= 1e-4f) return fallback;
  constexpr float du = 1.f / float(BakedMotion::kSamples - 1);
  float a = std::clamp(u, 0.f, 1.f) - du, b = std::clamp(u, 0.f, 1.f) + du;
  if (!m.closed) a = std::max(a, 0.f), b = std::min(b, 1.f);
  auto at = [&](float x) {
    if (m.closed) x -= std::floor(x);
    return apply(frame_at(m, x), m.centre0);
  };
  // Central difference; at a turning point (the path doubles back) it cancels, so fall back to a
  // one-sided difference, then to the caller's direction.
  const float enough = 0.25f * du * m.length;
  const glm::vec2 c = at(std::clamp(u, 0.f, 1.f));
  for (const glm::vec2& d : {at(b) - at(a), at(b) - c, c - at(a)})
    if (glm::length(d) > enough) return safe_normalize(d, fallback);
  return fallback;
}

}  // namespace detail
}  // namespace toonamp
