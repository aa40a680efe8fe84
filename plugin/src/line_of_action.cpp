#include "line_of_action.h"

#include <algorithm>

#include "baked_motion.h"
#include "numeric.h"
#include "simd.h"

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

namespace {

// The envelope average that makes `theta` (a direction per segment, `at` its arc position)
// `slope`-Lipschitz near its jumps: (U + L)/2 with U the largest slope-Lipschitz sequence below
// theta and L the smallest above it. Where theta already climbs slower than slope, U = L = theta,
// so it is unchanged; a lone jump becomes a ramp of slope/2 centred on it. Four sweeps.
void envelope_average(float* theta, const float* at, int n, float slope, float* lower, float* upper) {
  for (int j = 0; j < n; ++j) lower[j] = upper[j] = theta[j];
  for (int j = 1; j < n; ++j) {
    const float d = slope * (at[j] - at[j - 1]);
    upper[j] = std::min(upper[j], upper[j - 1] + d);
    lower[j] = std::max(lower[j], lower[j - 1] - d);
  }
  for (int j = n - 2; j >= 0; --j) {
    const float d = slope * (at[j + 1] - at[j]);
    upper[j] = std::min(upper[j], upper[j + 1] + d);
    lower[j] = std::max(lower[j], lower[j + 1] - d);
  }
  for (int j = 0; j < n; ++j) theta[j] = 0.5f * (upper[j] + lower[j]);
}

// `theta` made (1/radius)-Lipschitz: slope 2/radius first (a lone corner becomes an arc of
// `radius`), then 1/radius where corners close together left it steeper; the second pass changes
// nothing that already was.
void limit_turning(float* theta, const float* at, int n, float radius, float* lower, float* upper) {
  envelope_average(theta, at, n, 2.f / radius, lower, upper);
  envelope_average(theta, at, n, 1.f / radius, lower, upper);
}

glm::vec2 turned(glm::vec2 d, float angle) {
  const glm::vec2 cs = poly_cos_sin(angle);
  return {cs.x * d.x - cs.y * d.y, cs.y * d.x + cs.x * d.y};
}

float turn_between(glm::vec2 a, glm::vec2 b) { return poly_atan2(a.x * b.y - a.y * b.x, a.x * b.x + a.y * b.y); }

// A turn sharper than this doubles the path back on itself: a reversal, not a corner.
constexpr float kReversal = 2.967f;  // 170°

constexpr int kPathSamples = BakedMotion::kSamples;
using PathCurve = std::array<glm::vec2, kPathSamples>;

// Turns `curve` (a centre path's samples; `closed`: sample S is sample 0 again) so that it bends
// no tighter than `radius`: its segments' directions, unwrapped, made 1/radius-Lipschitz along it,
// a reversal starting a new run (not smoothed across). A closed path is laid out three times
// over (the loop before, itself, the loop after) so its corners round across the seam as anywhere
// else. `restore`: a segment that turns gets length `restore` if it was shorter (a segment across
// a corner cut it short). `only_if`, `scale`: leave the curve as it is unless somewhere along it
// the direction turns by more than scale/only_if over `scale` px (its own turns over a shorter
// stretch, such as a recorded polyline's at its samples, do not count). Returns whether it
// changed. O(samples).
bool turn_curve(PathCurve& curve, bool closed, float radius, float restore, float only_if, float scale) {
  constexpr int S = kPathSamples - 1;
  const int n = (closed ? 3 : 1) * S;
  std::array<glm::vec2, S> d;
  for (int j = 0; j < S; ++j) d[std::size_t(j)] = curve[std::size_t(j + 1)] - curve[std::size_t(j)];
  std::array<float, 3 * S> theta, at, before, lower, upper;
  std::array<bool, 3 * S> starts{};
  float last = 0.f;  // the length of the segment before
  bool sharp = false;
  for (int i = 0; i < n; ++i) {
    const int j = i % S;
    const float turn = i == 0 ? 0.f : turn_between(d[std::size_t(j > 0 ? j - 1 : S - 1)], d[std::size_t(j)]);
    const glm::vec2 dj = d[std::size_t(j)];
    const float l = std::sqrt(dj.x * dj.x + dj.y * dj.y);
    starts[std::size_t(i)] = i == 0 || std::fabs(turn) > kReversal;
    theta[std::size_t(i)] = i == 0 ? 0.f : theta[std::size_t(i - 1)] + turn;
    at[std::size_t(i)] = i == 0 ? 0.5f * l : at[std::size_t(i - 1)] + 0.5f * (last + l);
    last = l;
  }
  for (int i = 1, a = 0, run = 0; i < n && !sharp; ++i) {  // a: the segment `scale` back, in this run
    if (starts[std::size_t(i)]) run = a = i;
    while (a + 1 < i && at[std::size_t(i)] - at[std::size_t(a + 1)] >= scale) ++a;
    const float span = std::max(at[std::size_t(i)] - at[std::size_t(a)], scale);
    sharp = i > run && std::fabs(theta[std::size_t(i)] - theta[std::size_t(a)]) > span / only_if;
  }
  if (!sharp) return false;
  before = theta;
  for (int a = 0; a < n;) {
    int b = a + 1;
    while (b < n && !starts[std::size_t(b)]) ++b;
    limit_turning(theta.data() + a, at.data() + a, b - a, radius, lower.data() + a, upper.data() + a);
    a = b;
  }
  const int first = closed ? S : 0;  // the middle loop
  bool changed = false;
  for (int j = 0; j < S; ++j) {
    const float change = theta[std::size_t(first + j)] - before[std::size_t(first + j)];
    glm::vec2 seg = d[std::size_t(j)];
    if (change != 0.f) {
      changed = true;
      const float l = std::sqrt(seg.x * seg.x + seg.y * seg.y);
      if (l > 1e-12f && l < restore) seg *= restore / l;
    }
    curve[std::size_t(j + 1)] = curve[std::size_t(j)] + turned(seg, change);
  }
  return changed;
}

// Brings `curve` back toward `path` (the same samples): less the average of its drift from the
// path over `half` samples either side. A closed path's drift over its loop is spread evenly
// along it first, so the curve closes. O(samples).
void bring_back(PathCurve& curve, const PathCurve& path, bool closed, int half) {
  constexpr int K = kPathSamples, S = K - 1;
  PathCurve drift;
  const glm::vec2 loop = curve[S] - curve[0];
  for (int k = 0; k < K; ++k)
    drift[std::size_t(k)] = curve[std::size_t(k)] - path[std::size_t(k)] - (closed ? (float(k) / float(S)) * loop : glm::vec2(0.f));
  std::array<glm::vec2, K + 1> sum;  // prefix sums (of a closed path: over samples 0 … S−1, its
  sum[0] = glm::vec2(0.f);           // sample S being its sample 0 again)
  const int count = closed ? S : K;
  for (int k = 0; k < count; ++k) sum[std::size_t(k + 1)] = sum[std::size_t(k)] + drift[std::size_t(k)];
  const auto unrolled = [&](int i) {  // a closed path's sum over samples [0, i), any i
    const int wraps = i >= 0 ? i / S : -((-i + S - 1) / S);
    return float(wraps) * sum[std::size_t(S)] + sum[std::size_t(i - wraps * S)];
  };
  for (int k = 0; k < K; ++k) {
    glm::vec2 mean;
    if (closed) {
      mean = (unrolled(k + half + 1) - unrolled(k - half)) / float(2 * half + 1);
    } else {
      const int a = std::max(k - half, 0), b = std::min(k + half, S);
      mean = (sum[std::size_t(b + 1)] - sum[std::size_t(a)]) / float(b - a + 1);
    }
    curve[std::size_t(k)] -= mean + (closed ? (float(k) / float(S)) * loop : glm::vec2(0.f));
  }
}

}  // namespace

void round_corners(const BakedMotion& m, float fold, float radius, float scale, RoundedPath& out) {
  constexpr int K = kPathSamples, S = K - 1;
  out.radius = radius;
  out.fold = fold;
  out.changed = false;
  PathCurve path, curve;
  for (int k = 0; k < K; ++k) path[std::size_t(k)] = centre_at(m, float(k) / float(S));
  curve = path;
  out.loop = path[S] - path[0];
  out.end_direction[0] = m.end_tangent[0], out.end_direction[1] = m.end_tangent[1];
  const auto keep = [&] { out.curve.assign(curve.begin(), curve.end()); };
  if (!(radius > 0.f) || !std::isfinite(radius) || !(fold > 0.f) || !(m.length > 1e-4f)) return keep();
  // 1. A path with a corner tighter than `fold` has every corner tighter than 1.3 radii turned at
  // that (a lone corner becomes an arc of that radius centred on it). Turned so, the curve
  // leaves each corner offset from the path (about 1.2 radii for a 150° corner, all outside).
  const float ds = m.length / float(S);
  if (!turn_curve(curve, m.closed, 1.3f * radius, ds, fold, std::max(scale, ds))) return keep();
  out.changed = true;
  // 2. Brought back to the path: less the drift's average over 12 radii, so the rounded corner
  // cuts inside the sharp one as much as it swings outside it and runs on the path again between
  // corners. That bends it a little more again (at a 150° corner about a quarter), which the
  // 1.3 above leaves room for.
  bring_back(curve, path, m.closed, std::clamp(int(6.f * radius / ds), 1, S / 2));
  out.loop = curve[S] - curve[0];
  const auto direction = [&](int j) { return safe_normalize(curve[std::size_t(j + 1)] - curve[std::size_t(j)], glm::vec2(0.f)); };
  out.end_direction[0] = m.end_tangent[0] == glm::vec2(0.f) ? glm::vec2(0.f) : direction(0);
  out.end_direction[1] = m.end_tangent[1] == glm::vec2(0.f) ? glm::vec2(0.f) : direction(S - 1);
  keep();
}

TOONAMP_HOT bool bends_too_sharply(std::span<const glm::vec2> curve, float radius) {
  const int n = int(curve.size());
  if (n < 3 || n > kMaxLatticeSide || !(radius > 0.f) || !std::isfinite(radius)) return false;
  // sin t ≥ t − t³/6, so a turn passes only when it is within its share of the limit.
  const float k = 1.f / radius;
  bool sharp = false;
  for (int c = 1; c + 1 < n; ++c) {
    const glm::vec2 a = curve[std::size_t(c)] - curve[std::size_t(c - 1)];
    const glm::vec2 b = curve[std::size_t(c + 1)] - curve[std::size_t(c)];
    const float la = std::sqrt(a.x * a.x + a.y * a.y), lb = std::sqrt(b.x * b.x + b.y * b.y);
    const float cross = a.x * b.y - a.y * b.x, dot = a.x * b.x + a.y * b.y;
    const float cap = std::min(0.5f * k * (la + lb), 1.5f);
    const float sine_cap = cap - cap * cap * cap * (1.f / 6.f);
    sharp = sharp || !(dot > 0.f && std::fabs(cross) <= la * lb * sine_cap);
  }
  return sharp;
}

TOONAMP_HOT bool limit_bend(std::span<glm::vec2> curve, std::span<const float> arc, int centre, float radius) {
  const int n = int(curve.size());
  if (n < 3 || n > kMaxLatticeSide || arc.size() != curve.size() || centre < 0 || centre >= n || !(radius > 0.f) ||
      !std::isfinite(radius))
    return false;
  const int segments = n - 1;
  // Each chord, its length (chord) and its length along the path (len); the turn between chords,
  // unwrapped from the first chord (theta), and the position of each chord's middle along the
  // line (at, in chord lengths: a chord that cuts a corner short counts as short, so the corner
  // spreads further).
  float dx[kMaxLatticeSide], dy[kMaxLatticeSide], chord[kMaxLatticeSide], len[kMaxLatticeSide];
  float theta[kMaxLatticeSide], at[kMaxLatticeSide], before[kMaxLatticeSide];
  float lower[kMaxLatticeSide], upper[kMaxLatticeSide];
  float total = 0.f;
  for (int j = 0; j < segments; ++j) {
    dx[j] = curve[std::size_t(j + 1)].x - curve[std::size_t(j)].x;
    dy[j] = curve[std::size_t(j + 1)].y - curve[std::size_t(j)].y;
    chord[j] = std::sqrt(dx[j] * dx[j] + dy[j] * dy[j]);
    len[j] = std::max(std::fabs(arc[std::size_t(j + 1)] - arc[std::size_t(j)]), chord[j]);
    total += len[j];
  }
  if (!std::isfinite(total)) return false;  // (the caller's fallback handles a curve that is not)
  const float k = 1.f / radius;
  theta[0] = 0.f, at[0] = 0.5f * chord[0];
  bool over = false;
  for (int j = 1; j < segments; ++j) {
    const float turn = turn_between({dx[j - 1], dy[j - 1]}, {dx[j], dy[j]});  // 0 across a chord of no length
    theta[j] = theta[j - 1] + turn;
    at[j] = at[j - 1] + 0.5f * (chord[j - 1] + chord[j]);
    over = over || std::fabs(turn) > k * (at[j] - at[j - 1]);
  }
  if (!over) return false;
  std::copy(theta, theta + segments, before);
  limit_turning(theta, at, segments, radius, lower, upper);
  // The line again from the centre column: each chord turned by its change of direction and
  // given its length along the path.
  glm::vec2 step[kMaxLatticeSide];
  for (int j = 0; j < segments; ++j)
    step[j] = chord[j] > 1e-12f ? turned(glm::vec2(dx[j], dy[j]) * (len[j] / chord[j]), theta[j] - before[j])
                                : glm::vec2(0.f);
  for (int j = centre; j < segments; ++j) curve[std::size_t(j + 1)] = curve[std::size_t(j)] + step[j];
  for (int j = centre - 1; j >= 0; --j) curve[std::size_t(j)] = curve[std::size_t(j + 1)] - step[j];
  return true;
}

}  // namespace toonamp::detail
