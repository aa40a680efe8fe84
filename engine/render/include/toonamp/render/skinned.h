#pragma once
// Skinned meshes on the GPU (docs/ARCHITECTURE.md): linear blend skinning in the vertex shader
// with the joint matrices in a storage buffer, four influences per vertex, the skeleton code's
// CPU reference (toonamp::skin, skeleton/skinning.h) being what it must match. Shaded with a soft
// two-tone light, the glTF base colour times its base-colour texture; depth tested.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "toonamp/render/camera.h"
#include "toonamp/render/image.h"
#include "toonamp/stroke.h"

namespace toonamp::render {

// One mesh to draw this frame. Nothing is owned; everything must outlive the render call.
struct SkinnedDraw {
  std::span<const glm::vec3> positions;  // bind pose (morphed, when morph targets are on)
  std::span<const glm::vec3> normals;    // one per position (see smooth_normals); morphed likewise
  std::span<const glm::vec2> uvs;        // one per position, or empty (no texture)
  std::span<const std::array<std::uint16_t, 4>> joints;  // palette indices
  std::span<const glm::vec4> weights;    // summing to 1
  std::span<const std::uint32_t> indices;  // triangles
  std::span<const glm::mat4> matrices;   // the palette: skin_matrices(world, binding)
  Color base_color{1.f, 1.f, 1.f, 1.f};  // straight; multiplies the texture
  const Image* texture = nullptr;        // straight RGBA8 (sRGB-encoded), sampled with repeat
};

// The meshes of a frame and the camera they are seen through.
struct MeshScene {
  Camera camera;
  std::span<const SkinnedDraw> meshes;
};

// Takes triangles; returns area-weighted vertex normals (unit; +Y for a vertex on no triangle
// or only degenerate ones). For meshes without NORMAL (the Fox). Costs O(indices).
std::vector<glm::vec3> smooth_normals(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices);

}  // namespace toonamp::render
