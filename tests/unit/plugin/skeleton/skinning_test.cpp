#include "toonamp/skeleton/skinning.h"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <random>
#include <span>

namespace toonamp {
namespace {

TEST(Skinning, BlendsFourInfluencesAndKeepsNormalsUnit) {
  SkinnedMesh mesh;
  mesh.positions = {glm::vec3(1, 0, 0), glm::vec3(0, 2, 0)};
  mesh.normals = {glm::vec3(0, 1, 0), glm::vec3(1, 0, 0)};
  mesh.joints = {{0, 1, 0, 0}, {1, 1, 1, 1}};
  mesh.weights = {glm::vec4(0.5f, 0.5f, 0.f, 0.f), glm::vec4(0.25f)};
  const glm::mat4 m[2] = {glm::mat4(1.f),
                          glm::rotate(glm::mat4(1.f), glm::radians(90.f), glm::vec3(0, 0, 1))};
  std::vector<glm::vec3> p(2), n(2);
  skin(mesh, m, p, n);
  // Half identity, half a quarter turn about Z: (1,0,0) -> ((1,0,0) + (0,1,0)) / 2.
  EXPECT_NEAR(p[0].x, 0.5f, 1e-6f);
  EXPECT_NEAR(p[0].y, 0.5f, 1e-6f);
  EXPECT_NEAR(glm::length(n[0]), 1.f, 1e-6f);
  EXPECT_NEAR(n[0].x, -std::sqrt(0.5f), 1e-6f);
  // All four influences on joint 1: the full quarter turn.
  EXPECT_NEAR(p[1].x, -2.f, 1e-6f);
  EXPECT_NEAR(n[1].y, 1.f, 1e-6f);
}

// The vectorised paths (eight vertices at a time, then one by one, the last vertex portable;
// the palette copied to aligned memory when small) give the reference formula's exact bits,
// and a vertex whose blended normal vanishes keeps its bind normal.
TEST(Skinning, EveryPathGivesTheReferenceBits) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  for (const int palette : {5, 300}) {
    std::uniform_int_distribution<int> joint(0, palette - 1);
    std::vector<glm::mat4> m(static_cast<size_t>(palette) + 1);
    for (glm::mat4& x : m)
      x = glm::translate(glm::rotate(glm::mat4(1.f), u(rng) * 3.f, glm::normalize(glm::vec3(u(rng), u(rng), 1.f))),
                         glm::vec3(u(rng), u(rng), u(rng)));
    m[1] = glm::mat4(0.f);  // collapses a vertex bound to it alone: no normal direction left
    const std::span<const glm::mat4> matrices(m.data() + 1, static_cast<size_t>(palette));  // off a 64-byte line
    SkinnedMesh mesh;
    const int vertices = 1037;  // not a multiple of 8
    for (int v = 0; v < vertices; ++v) {
      mesh.positions.emplace_back(u(rng), u(rng), u(rng));
      mesh.normals.push_back(glm::normalize(glm::vec3(u(rng), u(rng), 2.f)));
      glm::vec4 w(u(rng) + 1.1f, u(rng) + 1.1f, u(rng) + 1.1f, u(rng) + 1.1f);
      std::array<std::uint16_t, 4> j{};
      for (auto& k : j) k = static_cast<std::uint16_t>(joint(rng));
      if (v % 97 == 3) {
        j = {0, 0, 0, 0};
        w = glm::vec4(1.f, 0.f, 0.f, 0.f);
      }
      mesh.joints.push_back(j);
      mesh.weights.push_back(w / (w.x + w.y + w.z + w.w));
    }
    std::vector<glm::vec3> p(vertices), n(vertices);
    skin(mesh, matrices, p, n);
    for (int v = 0; v < vertices; ++v) {
      const auto& j = mesh.joints[v];
      const glm::vec4 w = mesh.weights[v];
      glm::vec4 c[4];
      for (int k = 0; k < 4; ++k)
        c[k] = (matrices[j[0]][k] * w.x + matrices[j[1]][k] * w.y) + (matrices[j[2]][k] * w.z + matrices[j[3]][k] * w.w);
      const glm::vec3 q = mesh.positions[v], nv = mesh.normals[v];
      const glm::vec3 expect_p = glm::vec3((c[0] * q.x + c[1] * q.y) + (c[2] * q.z + c[3]));
      const glm::vec3 r = glm::vec3((c[0] * nv.x + c[1] * nv.y) + c[2] * nv.z);
      const float len2 = (r.x * r.x + r.y * r.y) + r.z * r.z;
      const glm::vec3 expect_n = len2 > 0.f ? r * (1.f / std::sqrt(len2)) : nv;
      ASSERT_EQ(p[v], expect_p) << "palette " << palette << ", vertex " << v;
      ASSERT_EQ(n[v], expect_n) << "palette " << palette << ", vertex " << v;
      if (v % 97 == 3) {
        ASSERT_EQ(n[v], nv);
      }
    }
  }
}

TEST(Skinning, PaletteFromWorldAndInverseBind) {
  SkinBinding b;
  b.joints = {1, 0};
  b.inverse_bind = {glm::translate(glm::mat4(1.f), glm::vec3(0, -1, 0)), glm::mat4(1.f)};
  const glm::mat4 world[2] = {glm::mat4(1.f), glm::translate(glm::mat4(1.f), glm::vec3(0, 1, 0))};
  std::vector<glm::mat4> out(2);
  skin_matrices(world, b, out);
  EXPECT_EQ(out[0], glm::mat4(1.f));  // a joint in its bind pose skins to identity
  EXPECT_EQ(out[1], glm::mat4(1.f));
}

TEST(Skinning, NormaliseWeights) {
  SkinnedMesh mesh;
  mesh.weights = {glm::vec4(2, 2, 0, 0), glm::vec4(0.f), glm::vec4(0.5f, 0.5f, 0, 0)};
  EXPECT_EQ(normalise_weights(mesh), 2);
  EXPECT_EQ(mesh.weights[0], glm::vec4(0.5f, 0.5f, 0, 0));
  EXPECT_EQ(mesh.weights[1], glm::vec4(1, 0, 0, 0));
}

}  // namespace
}  // namespace toonamp
