#include "toonamp/skeleton/rotation.h"

#include <cmath>
#include <numbers>

namespace toonamp {

namespace {
glm::dvec3 axis_vector(int axis) {
  glm::dvec3 v(0.0);
  v[axis] = 1.0;
  return v;
}
double nearest_copy(double angle, double near) {
  const double two_pi = 2.0 * std::numbers::pi;
  return angle + two_pi * std::round((near - angle) / two_pi);
}
double distance2(const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 d = a - b;
  return glm::dot(d, d);
}
}  // namespace

glm::dquat euler_to_quat(const int axes[3], const glm::dvec3& angles) {
  return glm::angleAxis(angles[0], axis_vector(axes[0])) *
         glm::angleAxis(angles[1], axis_vector(axes[1])) *
         glm::angleAxis(angles[2], axis_vector(axes[2]));
}

glm::dvec3 quat_to_euler(const glm::dquat& q, const int axes[3], const glm::dvec3& near) {
  const int i = axes[0], j = axes[1], k = axes[2];
  // R = R_i(a) R_j(b) R_k(c), i j k distinct. s = +1 for the cyclic orders XYZ, YZX, ZXY.
  const double s = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
  const glm::dmat3 m = glm::mat3_cast(glm::normalize(q));
  auto M = [&](int row, int col) { return m[col][row]; };
  const double cos_b = std::sqrt(M(i, i) * M(i, i) + M(i, j) * M(i, j));
  const double b = std::atan2(s * M(i, k), cos_b);
  double a, c;
  if (cos_b > 1e-9) {
    a = std::atan2(-s * M(j, k), M(k, k));
    c = std::atan2(-s * M(i, j), M(i, i));
  } else {
    // Gimbal lock: only a combination of a and c is defined; put it all on a.
    c = 0.0;
    a = std::atan2(s * M(k, j), M(j, j));
  }
  const double pi = std::numbers::pi;
  glm::dvec3 first(nearest_copy(a, near.x), nearest_copy(b, near.y), nearest_copy(c, near.z));
  glm::dvec3 second(nearest_copy(a + pi, near.x), nearest_copy(pi - b, near.y),
                    nearest_copy(c + pi, near.z));
  return distance2(first, near) <= distance2(second, near) ? first : second;
}

glm::vec3 rotation_vector(const glm::quat& q_in) {
  const glm::quat q = q_in.w < 0.f ? -q_in : q_in;
  const glm::vec3 v(q.x, q.y, q.z);
  const float s = glm::length(v);
  if (s < 1e-7f) return 2.f * v;
  const float angle = 2.f * std::atan2(s, q.w);
  return v * (angle / s);
}

glm::quat from_rotation_vector(const glm::vec3& v) {
  const float angle = glm::length(v);
  if (angle < 1e-6f) return glm::normalize(glm::quat(1.f, 0.5f * v.x, 0.5f * v.y, 0.5f * v.z));
  const float s = std::sin(0.5f * angle) / angle;
  return glm::quat(std::cos(0.5f * angle), v.x * s, v.y * s, v.z * s);
}

glm::quat median_rotation(std::span<const glm::quat> rotations) {
  if (rotations.empty()) return glm::quat(1.f, 0.f, 0.f, 0.f);
  glm::quat sum(0.f, 0.f, 0.f, 0.f);
  for (const glm::quat& q : rotations) sum += glm::dot(q, rotations[0]) < 0.f ? -q : q;
  glm::quat m = glm::length(sum) > 1e-12f ? glm::normalize(sum) : rotations[0];
  for (int step = 0; step < 8; ++step) {
    const glm::quat inv = glm::conjugate(m);
    glm::vec3 num(0.f);
    float den = 0.f;
    for (const glm::quat& q : rotations) {
      const glm::vec3 v = rotation_vector(inv * q);
      const float w = 1.f / std::fmax(glm::length(v), 1e-6f);
      num += w * v;
      den += w;
    }
    m = glm::normalize(m * from_rotation_vector(num / den));
  }
  return m;
}

}  // namespace toonamp
