// Motion profiles: monotone cubic interpolation (Fritsch & Carlson 1980), fitting a sketched
// polyline (Douglas–Peucker), baking into tables.
#include "toonamp/profile.h"

#include "stable_sort.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace toonamp {
namespace {

float clamp01(float u) { return std::isfinite(u) ? std::clamp(u, 0.f, 1.f) : 0.f; }
float clamp_value(float v) { return std::isfinite(v) ? std::clamp(v, -1.f, 1.f) : 0.f; }

// Fritsch–Carlson tangents for knots sorted by u (strictly increasing).
float fc_tangent(std::span<const ProfileKnot> k, std::size_t i) {
  const std::size_t n = k.size();
  auto secant = [&](std::size_t a) {
    const float du = k[a + 1].u - k[a].u;
    return du > 1e-9f ? (k[a + 1].value - k[a].value) / du : 0.f;
  };
  if (i == 0) return secant(0);
  if (i == n - 1) return secant(n - 2);
  const float d0 = secant(i - 1), d1 = secant(i);
  if (d0 * d1 <= 0.f) return 0.f;  // extremum: flat, so the curve does not overshoot
  // Harmonic mean of the secants (Fritsch–Butland form of the monotone condition).
  return 2.f * d0 * d1 / (d0 + d1);
}

float evaluate_sorted(std::span<const ProfileKnot> k, float u) {
  if (k.empty()) return 0.f;
  if (k.size() == 1 || u <= k.front().u) return clamp_value(k.front().value);
  if (u >= k.back().u) return clamp_value(k.back().value);
  auto it = std::upper_bound(k.begin(), k.end(), u,
                             [](float x, const ProfileKnot& knot) { return x < knot.u; });
  const std::size_t i = std::size_t(it - k.begin()) - 1;
  const float du = k[i + 1].u - k[i].u;
  if (!(du > 1e-9f)) return clamp_value(k[i + 1].value);
  const float t = (u - k[i].u) / du;
  const float m0 = fc_tangent(k, i) * du, m1 = fc_tangent(k, i + 1) * du;
  const float t2 = t * t, t3 = t2 * t;
  const float v = (2.f * t3 - 3.f * t2 + 1.f) * k[i].value + (t3 - 2.f * t2 + t) * m0 +
                  (-2.f * t3 + 3.f * t2) * k[i + 1].value + (t3 - t2) * m1;
  return clamp_value(v);
}

bool sorted_strict(std::span<const ProfileKnot> k) {
  for (std::size_t i = 1; i < k.size(); ++i)
    if (!(k[i].u > k[i - 1].u)) return false;
  return true;
}

// Sorted, clamped, one knot per u; the arrays from the knots' own memory.
std::pmr::vector<ProfileKnot> normalised(const std::pmr::vector<ProfileKnot>& in) {
  std::pmr::vector<ProfileKnot> k(in.get_allocator());
  k.reserve(in.size());
  for (const ProfileKnot& p : in) k.push_back({clamp01(p.u), clamp_value(p.value)});
  detail::stable_sort_by(k, [](const ProfileKnot& p) { return p.u; });
  // Knots at the same u: keep the last one.
  std::pmr::vector<ProfileKnot> out(in.get_allocator());
  for (const ProfileKnot& p : k) {
    if (!out.empty() && p.u - out.back().u <= 1e-9f) out.back() = p;
    else out.push_back(p);
  }
  return out;
}

void douglas_peucker(const std::vector<glm::vec2>& p, std::size_t a, std::size_t b, float tol,
                     std::vector<char>& keep) {
  if (b <= a + 1) return;
  float worst = -1.f;
  std::size_t at = a;
  for (std::size_t i = a + 1; i < b; ++i) {
    // Vertical distance to the chord (a profile is a function of u).
    const float du = p[b].x - p[a].x;
    const float t = du > 1e-9f ? (p[i].x - p[a].x) / du : 0.f;
    const float d = std::fabs(p[i].y - (p[a].y + t * (p[b].y - p[a].y)));
    if (d > worst) worst = d, at = i;
  }
  if (worst > tol) {
    keep[at] = 1;
    douglas_peucker(p, a, at, tol, keep);
    douglas_peucker(p, at, b, tol, keep);
  }
}

}  // namespace

Profile Profile::bell() {
  Profile p;
  constexpr int n = 9;
  for (int i = 0; i < n; ++i) {
    const float u = float(i) / float(n - 1);
    const float s = std::sin(3.14159265358979f * u);
    p.knots.push_back({u, i == 0 || i == n - 1 ? 0.f : s * s});
  }
  return p;
}

Profile Profile::flat(float value) { return Profile{{{0.f, clamp_value(value)}, {1.f, clamp_value(value)}}}; }

Profile Profile::ramp(float from, float to) {
  return Profile{{{0.f, clamp_value(from)}, {1.f, clamp_value(to)}}};
}

float Profile::evaluate(float u) const {
  u = clamp01(u);
  if (sorted_strict(knots)) {
    // Values may still be out of range or NaN: evaluate_sorted clamps the result, and a NaN knot
    // would poison only its own interval; normalise in that (rare) case.
    bool finite = true;
    for (const ProfileKnot& k : knots) finite = finite && std::isfinite(k.value) && std::isfinite(k.u);
    if (finite) return evaluate_sorted(knots, u);
  }
  return evaluate_sorted(normalised(knots), u);
}

Status fit_profile(std::span<const glm::vec2> polyline, Profile& out, ProfileFitOptions options) {
  if (polyline.empty())
    return {StatusCode::kInvalidArgument, "fit_profile: the sketched polyline has no points"};
  for (std::size_t i = 0; i < polyline.size(); ++i)
    if (!std::isfinite(polyline[i].x) || !std::isfinite(polyline[i].y))
      return {StatusCode::kInvalidArgument,
              "fit_profile: point " + std::to_string(i) + " of the sketched polyline is not finite"};
  // Keep the points that move forward in u (a shaky pen goes back a little).
  std::vector<glm::vec2> p;
  for (glm::vec2 q : polyline) {
    q.x = std::clamp(q.x, 0.f, 1.f);
    q.y = clamp_value(q.y);
    if (p.empty() || q.x > p.back().x + 1e-6f) p.push_back(q);
  }
  if (p.front().x > 0.f) p.insert(p.begin(), glm::vec2(0.f, p.front().y));
  if (p.back().x < 1.f) p.push_back(glm::vec2(1.f, p.back().y));
  std::vector<char> keep(p.size(), 0);
  keep.front() = keep.back() = 1;
  const int max_knots = std::max(2, options.max_knots);
  float tol = std::max(options.tolerance, 1e-5f);
  for (;;) {
    std::fill(keep.begin() + 1, keep.end() - 1, 0);
    douglas_peucker(p, 0, p.size() - 1, tol, keep);
    if (std::count(keep.begin(), keep.end(), 1) <= max_knots) break;
    tol *= 1.5f;
  }
  out.knots.clear();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (keep[i]) out.knots.push_back({p[i].x, p[i].y});
  return {};
}

float ProfileTable::at(float u) const {
  u = clamp01(u);
  const float f = u * float(kSamples - 1);
  const int i = std::min(int(f), kSamples - 2);
  const float t = f - float(i);
  return values[std::size_t(i)] + t * (values[std::size_t(i) + 1] - values[std::size_t(i)]);
}

ProfileTable bake(const Profile& profile) {
  ProfileTable t;
  for (int i = 0; i < ProfileTable::kSamples; ++i)
    t.values[std::size_t(i)] = profile.evaluate(float(i) / float(ProfileTable::kSamples - 1));
  return t;
}

}  // namespace toonamp
