#pragma once
// What StrokeRenderer draws before its strokes, in the same render pass and target (not a
// public header): sprites, meshes. A layer is prepared for a frame before the tiles are drawn
// and records its draws into each tile's command buffer.

#include <cstdint>

#include "vk_device.h"

namespace toonamp::render {

struct TileRect {
  std::uint32_t x = 0, y = 0, w = 0, h = 0;  // the tile's rectangle in frame pixels
};

class RenderLayer {
 public:
  virtual ~RenderLayer() = default;
  // Records this layer's draws for one tile; the render pass is begun and the viewport and
  // scissor cover the tile. Returns the number of draw calls recorded.
  virtual std::uint32_t record(VkCommandBuffer cmd, const TileRect& tile) = 0;
  // True when record() writes depth: the renderer clears depth before the strokes then.
  virtual bool writes_depth() const { return false; }
};

// Push constants shared by the 2D pipelines (stroke.vert's Tile block).
struct TilePushConstants {
  float origin[2];
  float to_clip[2];
};

}  // namespace toonamp::render
