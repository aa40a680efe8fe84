#pragma once
// The skinned-mesh pipeline (not a public header): drawn in StrokeRenderer's render pass after
// the sprites and before the strokes, depth tested (see toonamp/render/skinned.h).

#include <cstdint>
#include <span>
#include <vector>

#include "gpu_resources.h"
#include "render_layer.h"
#include "texture_cache.h"
#include "toonamp/render/skinned.h"

namespace toonamp::render {

class SkinnedPass final : public RenderLayer {
 public:
  SkinnedPass(Device::Impl& dev, VkRenderPass render_pass);
  ~SkinnedPass() override;
  SkinnedPass(const SkinnedPass&) = delete;
  SkinnedPass& operator=(const SkinnedPass&) = delete;

  // Checks the meshes (every span sized to the positions, indices and joint indices in range:
  // Error otherwise), uploads vertices, indices, palettes and new textures.
  void prepare(const MeshScene& scene);
  std::uint32_t record(VkCommandBuffer cmd, const TileRect& tile) override;
  bool writes_depth() const override { return !draws_.empty(); }
  void end_frame() { textures_.end_frame(); }
  std::uint32_t meshes_drawn() const { return std::uint32_t(draws_.size()); }
  std::uint64_t texture_uploads() const { return textures_.uploads(); }

  struct Vertex {  // as skinned.vert reads it
    float position[3];
    float normal[3];
    float uv[2];
    std::uint16_t joints[4];
    float weights[4];
  };

 private:
  struct Draw {
    VkDescriptorSet texture = VK_NULL_HANDLE;
    std::uint32_t first_index = 0, index_count = 0, vertex_offset = 0, palette_offset = 0;
    bool textured = false;
    float base_color[4];
  };
  void write_palette_descriptor();

  Device::Impl& dev_;
  TextureCache textures_;
  VkDescriptorSetLayout palette_layout_ = VK_NULL_HANDLE;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
  VkDescriptorSet palette_set_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
  GpuBuffer vertices_, indices_, palette_;
  std::vector<Vertex> vertex_scratch_;
  std::vector<std::uint32_t> index_scratch_;
  std::vector<glm::mat4> palette_scratch_;
  std::vector<Draw> draws_;
  Camera camera_;
};

}  // namespace toonamp::render
