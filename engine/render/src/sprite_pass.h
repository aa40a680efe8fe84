#pragma once
// The sprite pipeline (not a public header): textured, lattice-deformed meshes drawn in
// StrokeRenderer's render pass before the strokes (see toonamp/render/sprite.h).

#include <cstdint>
#include <span>
#include <vector>

#include "gpu_resources.h"
#include "render_layer.h"
#include "texture_cache.h"
#include "toonamp/render/sprite.h"
#include "toonamp/render/stroke_geometry.h"

namespace toonamp::render {

class SpritePass final : public RenderLayer {
 public:
  // `render_pass` is the pass the pipeline draws in (StrokeRenderer's: RGBA8 + D32).
  SpritePass(Device::Impl& dev, VkRenderPass render_pass);
  ~SpritePass() override;
  SpritePass(const SpritePass&) = delete;
  SpritePass& operator=(const SpritePass&) = delete;

  // Checks the sprites, maps their vertices to pixels with `view`, uploads vertices, indices
  // and (new or changed) textures. Throws Error for a mesh whose sizes do not agree. Triangles
  // with a non-finite vertex, or one further than kMaxCoordinate pixels away, are dropped.
  void prepare(std::span<const SpriteMesh> sprites, const View& view);
  std::uint32_t record(VkCommandBuffer cmd, const TileRect& tile) override;
  // Frees textures no longer drawn (see TextureCache::end_frame); after the frame's tiles.
  void end_frame() { textures_.end_frame(); }

  const TextureCache& textures() const { return textures_; }
  std::uint32_t sprites_drawn() const { return std::uint32_t(draws_.size()); }

 private:
  struct Draw {
    VkDescriptorSet texture = VK_NULL_HANDLE;
    std::uint32_t first_index = 0, index_count = 0;
  };
  Device::Impl& dev_;
  TextureCache textures_;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
  GpuBuffer vertices_, indices_;
  std::vector<float> vertex_scratch_;
  std::vector<std::uint32_t> index_scratch_;
  std::vector<Draw> draws_;
};

}  // namespace toonamp::render
