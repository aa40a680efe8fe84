#include "toonamp/skeleton/rotation.h"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

namespace toonamp {
namespace {

double quat_angle_between(const glm::dquat& a, const glm::dquat& b) {
  const double d = std::fabs(glm::dot(glm::normalize(a), glm::normalize(b)));
  return 2.0 * std::acos(std::fmin(1.0, d));
}

TEST(Rotation, EulerRoundTripEveryOrder) {
  const int orders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-3.1, 3.1);
  for (const auto& axes : orders) {
    for (int i = 0; i < 500; ++i) {
      const glm::dvec3 a(angle(rng), angle(rng) * 0.5, angle(rng));
      const glm::dquat q = euler_to_quat(axes, a);
      const glm::dvec3 back = quat_to_euler(q, axes, a);
      EXPECT_LT(quat_angle_between(q, euler_to_quat(axes, back)), 1e-6);
      // With the true angles as the hint the same angles come back (continuity).
      EXPECT_NEAR(back.x, a.x, 1e-7);
      EXPECT_NEAR(back.y, a.y, 1e-7);
      EXPECT_NEAR(back.z, a.z, 1e-7);
    }
  }
}

TEST(Rotation, EulerGimbalLockStillReproducesTheRotation) {
  const int axes[3] = {2, 0, 1};
  const glm::dvec3 a(0.3, std::numbers::pi / 2, -0.2);
  const glm::dquat q = euler_to_quat(axes, a);
  const glm::dvec3 back = quat_to_euler(q, axes, glm::dvec3(0.0));
  EXPECT_LT(quat_angle_between(q, euler_to_quat(axes, back)), 1e-6);
}

TEST(Rotation, EulerStaysContinuousPastHalfTurn) {
  // A joint spinning about Y through 180 degrees: the decomposition must not jump by 360.
  const int axes[3] = {2, 1, 0};
  glm::dvec3 near(0.0);
  double previous = 0.0;
  for (int f = 0; f <= 400; ++f) {
    const double y = f * 0.01;  // 0 .. 4 rad (past pi)
    const glm::dvec3 a = quat_to_euler(euler_to_quat(axes, glm::dvec3(0.1, 0.0, 0.0) +
                                                                glm::dvec3(0.0, 0.0, y)),
                                       axes, near);
    if (f > 0) {
      EXPECT_LT(std::fabs(a.z - previous), 0.05) << "frame " << f;
    }
    previous = a.z;
    near = a;
  }
}

TEST(Rotation, RotationVectorRoundTrip) {
  std::mt19937 rng(3);
  std::normal_distribution<float> n(0.f, 1.f);
  for (int i = 0; i < 1000; ++i) {
    const glm::quat q = glm::normalize(glm::quat(n(rng), n(rng), n(rng), n(rng)));
    const glm::vec3 v = rotation_vector(q);
    EXPECT_LE(glm::length(v), std::numbers::pi_v<float> + 1e-4f);
    const glm::quat back = from_rotation_vector(v);
    EXPECT_GT(std::fabs(glm::dot(q, back)), 1.f - 1e-6f);
  }
}

TEST(Rotation, MedianRotationOfAFanIsItsCentre) {
  // Rotations about Z at -40..40 degrees plus one outlier: the median is near 0, not pulled.
  std::vector<glm::quat> qs;
  for (int d = -40; d <= 40; d += 10)
    qs.push_back(glm::angleAxis(glm::radians(float(d)), glm::vec3(0, 0, 1)));
  qs.push_back(glm::angleAxis(glm::radians(170.f), glm::vec3(1, 0, 0)));
  const glm::quat m = median_rotation(qs);
  EXPECT_LT(glm::length(rotation_vector(m)), glm::radians(5.f));
}

}  // namespace
}  // namespace toonamp
