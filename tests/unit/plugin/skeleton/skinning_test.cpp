#include "toonamp/skeleton/skinning.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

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
