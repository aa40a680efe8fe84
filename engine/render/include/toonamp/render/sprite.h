#pragma once
// Sprites (docs/ARCHITECTURE.md, Sprites): a PNG drawn on the object's lattice-deformed mesh, under
// the strokes.

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec2.hpp>

#include "toonamp/render/image.h"

namespace toonamp::render {

// One sprite to draw this frame. The mesh is a grid of (columns + 1) * (rows + 1) vertices,
// row-major (vertex (i, j) at j * (columns + 1) + i), in canvas units like stroke points (the
// Frame's View maps them to pixels). uvs are texture coordinates, (0, 0) the image's top-left
// corner, (1, 1) its bottom-right. Each cell is two triangles split along its diagonal from
// vertex (i, j) to (i + 1, j + 1); inside a triangle the texture is mapped affinely.
// The texture is straight-alpha sRGB-encoded RGBA8 (what read_png returns); the renderer
// premultiplies it on upload, samples it with linear filtering clamped to its edges, and
// blends it premultiplied "over" in sRGB-encoded space, as the strokes are.
// Nothing here is owned: the spans and the image must outlive the render call.
struct SpriteMesh {
  std::span<const glm::vec2> positions, uvs;
  int columns = 0, rows = 0;
  const Image* texture = nullptr;
};

// Takes a grid size; writes its triangles as vertex indices, three per triangle, per cell
// row-major: (i,j) (i+1,j) (i+1,j+1), then (i,j) (i+1,j+1) (i,j+1). What the GPU draws.
void sprite_triangles(int columns, int rows, std::vector<std::uint32_t>& out);

}  // namespace toonamp::render
