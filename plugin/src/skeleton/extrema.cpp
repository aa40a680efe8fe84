#include "toonamp/skeleton/extrema.h"

#include <algorithm>
#include <cmath>

namespace toonamp {

namespace {
// The hysteresis search on an already smoothed curve.
std::vector<int> zig_zag(std::span<const float> x, const ExtremaSettings& settings) {
  std::vector<int> out;
  const int n = static_cast<int>(x.size());
  if (n < 3) return out;
  const auto [lo_it, hi_it] = std::minmax_element(x.begin(), x.end());
  const float range = *hi_it - *lo_it;
  const float h = std::fmax(settings.relative_prominence * range, settings.minimum_prominence);
  if (!(range > 0.f) || !(h > 0.f) || h > range) return out;
  // Hysteresis (a zig-zag): a peak candidate is confirmed once the curve falls h below it, a
  // trough once it rises h above it; candidates alternate, so jitter below h never counts.
  int dir = 0;  // +1 tracking a peak, -1 tracking a trough, 0 not yet known
  int peak = 0, trough = 0;
  for (int i = 1; i < n; ++i) {
    const float v = x[i];
    if (dir == 0) {
      if (v > x[peak]) peak = i;
      if (v < x[trough]) trough = i;
      if (v - x[trough] >= h && trough < i) {
        if (trough > 0) out.push_back(trough);
        dir = +1;
        peak = i;
      } else if (x[peak] - v >= h && peak < i) {
        if (peak > 0) out.push_back(peak);
        dir = -1;
        trough = i;
      }
    } else if (dir > 0) {
      if (v > x[peak]) {
        peak = i;
      } else if (x[peak] - v >= h) {
        out.push_back(peak);
        dir = -1;
        trough = i;
      }
    } else {
      if (v < x[trough]) {
        trough = i;
      } else if (v - x[trough] >= h) {
        out.push_back(trough);
        dir = +1;
        peak = i;
      }
    }
  }
  // The last candidate is the highest (lowest) point of the tail: an extreme unless it is the
  // final frame itself.
  const int last = dir > 0 ? peak : (dir < 0 ? trough : -1);
  if (last > 0 && last < n - 1 && (out.empty() || out.back() != last)) out.push_back(last);
  return out;
}
}  // namespace

std::vector<int> find_extrema(std::span<const float> x, const ExtremaSettings& settings,
                              double frame_time) {
  const int n = static_cast<int>(x.size());
  const float sigma = frame_time > 0.0 ? static_cast<float>(settings.smoothing / frame_time) : 0.f;
  if (n < 3) return {};
  if (!(sigma >= 0.5f)) return zig_zag(x, settings);
  // Gaussian smoothing (edges: renormalised kernel) ...
  const int radius = static_cast<int>(std::ceil(3.f * sigma));
  std::vector<float> kernel(static_cast<size_t>(radius) + 1);
  for (int k = 0; k <= radius; ++k) kernel[k] = std::exp(-0.5f * float(k * k) / (sigma * sigma));
  std::vector<float> smooth(x.size());
  for (int i = 0; i < n; ++i) {
    float sum = 0.f, weight = 0.f;
    for (int k = -radius; k <= radius; ++k) {
      const int j = i + k;
      if (j < 0 || j >= n) continue;
      sum += kernel[std::abs(k)] * x[j];
      weight += kernel[std::abs(k)];
    }
    smooth[i] = sum / weight;
  }
  // ... with the threshold taken from the raw curve's range, then each extreme moved to the
  // raw sample it stands for (never past its neighbours, never onto the end frames).
  ExtremaSettings s = settings;
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  const auto [slo, shi] = std::minmax_element(smooth.begin(), smooth.end());
  if (*shi - *slo > 0.f) s.relative_prominence *= (*hi - *lo) / (*shi - *slo);
  std::vector<int> out = zig_zag(smooth, s);
  const int reach = static_cast<int>(std::lround(2.f * sigma));
  for (size_t e = 0; e < out.size(); ++e) {
    const bool peak = e + 1 < out.size() ? smooth[out[e]] > smooth[out[e + 1]]
                                         : (e > 0 ? smooth[out[e]] > smooth[out[e - 1]] : true);
    const int from = std::max({1, out[e] - reach, e > 0 ? out[e - 1] + 1 : 1});
    const int to = std::min({n - 2, out[e] + reach, e + 1 < out.size() ? out[e + 1] - 1 : n - 2});
    int best = out[e];
    for (int i = from; i <= to; ++i)
      if (peak ? x[i] > x[best] : x[i] < x[best]) best = i;
    out[e] = best;
  }
  return out;
}

void unwrap_degrees(std::span<float> x) {
  for (size_t i = 1; i < x.size(); ++i) {
    const float d = x[i] - x[i - 1];
    if (std::fabs(d) > 180.f) x[i] -= 360.f * std::round(d / 360.f);
  }
}

namespace {
// Fritsch-Carlson / Fritsch-Butland slope at knot i (shape preserving, as in PCHIP).
float knot_slope(std::span<const int> t, std::span<const float> y, size_t i) {
  const size_t k = t.size();
  auto secant = [&](size_t a) { return (y[a + 1] - y[a]) / float(t[a + 1] - t[a]); };
  if (k < 2) return 0.f;
  if (k == 2) return secant(0);
  if (i == 0 || i == k - 1) {
    // One-sided three-point estimate, clipped so the end segment stays monotone.
    const size_t a = i == 0 ? 0 : k - 2, b = i == 0 ? 1 : k - 3;
    const float h0 = float(t[a + 1] - t[a]), h1 = float(t[b + 1] - t[b]);
    const float d0 = secant(a), d1 = secant(b);
    float m = ((2.f * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
    if (m * d0 <= 0.f) m = 0.f;
    else if (d0 * d1 <= 0.f && std::fabs(m) > 3.f * std::fabs(d0)) m = 3.f * d0;
    return m;
  }
  const float d0 = secant(i - 1), d1 = secant(i);
  if (d0 * d1 <= 0.f) return 0.f;
  const float h0 = float(t[i] - t[i - 1]), h1 = float(t[i + 1] - t[i]);
  const float w1 = 2.f * h1 + h0, w2 = h1 + 2.f * h0;
  return (w1 + w2) / (w1 / d0 + w2 / d1);
}
}  // namespace

void interpolate_knots(std::span<const int> t, std::span<const float> y, std::span<float> out) {
  const int n = static_cast<int>(out.size());
  if (t.empty()) {
    std::fill(out.begin(), out.end(), 0.f);
    return;
  }
  for (int f = 0; f < n && f <= t.front(); ++f) out[f] = y.front();
  for (int f = std::max(0, t.back()); f < n; ++f) out[f] = y.back();
  for (size_t i = 0; i + 1 < t.size(); ++i) {
    const float h = float(t[i + 1] - t[i]);
    const float m0 = knot_slope(t, y, i) * h, m1 = knot_slope(t, y, i + 1) * h;
    for (int f = std::max(t[i], 0); f <= t[i + 1] && f < n; ++f) {
      const float s = float(f - t[i]) / h, s2 = s * s, s3 = s2 * s;
      out[f] = (2.f * s3 - 3.f * s2 + 1.f) * y[i] + (s3 - 2.f * s2 + s) * m0 +
               (-2.f * s3 + 3.f * s2) * y[i + 1] + (s3 - s2) * m1;
    }
  }
}

std::vector<int> rebuild_curve(std::span<const float> x, std::span<const int> extremes, float tolerance,
                               std::span<float> out) {
  const int n = static_cast<int>(x.size());
  std::vector<int> knots;
  if (n == 0) return knots;
  knots.reserve(extremes.size() + 2);
  knots.push_back(0);
  for (int e : extremes)
    if (e > knots.back() && e < n - 1) knots.push_back(e);
  if (n > 1) knots.push_back(n - 1);
  std::vector<float> values;
  std::vector<int> added, merged;
  // Spans roughly halve each pass; past this many, a span still off takes all its frames.
  constexpr int kPasses = 24;
  for (int pass = 0;; ++pass) {
    values.resize(knots.size());
    for (size_t k = 0; k < knots.size(); ++k) values[k] = x[knots[k]];
    interpolate_knots(knots, values, out);
    added.clear();
    for (size_t k = 0; k + 1 < knots.size(); ++k) {
      int worst = -1;
      float error = tolerance;
      for (int f = knots[k] + 1; f < knots[k + 1]; ++f) {
        const float d = std::fabs(out[f] - x[f]);
        if (d > error) {
          error = d;
          worst = f;
        }
      }
      if (worst < 0) continue;
      if (pass < kPasses) added.push_back(worst);
      else
        for (int f = knots[k] + 1; f < knots[k + 1]; ++f) added.push_back(f);
    }
    if (added.empty()) break;
    merged.resize(knots.size() + added.size());
    std::merge(knots.begin(), knots.end(), added.begin(), added.end(), merged.begin());
    knots.swap(merged);
  }
  return knots;
}

}  // namespace toonamp
