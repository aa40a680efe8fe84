#include "sprite_pass.h"

#include <cmath>
#include <cstring>
#include <string>

#include "toonamp/shaders/sprite.frag.h"
#include "toonamp/shaders/sprite.vert.h"

namespace toonamp::render {

namespace {

bool usable(glm::vec2 p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::fabs(p.x) <= kMaxCoordinate &&
         std::fabs(p.y) <= kMaxCoordinate;
}

}  // namespace

void sprite_triangles(int columns, int rows, std::vector<std::uint32_t>& out) {
  out.clear();
  if (columns < 1 || rows < 1) return;
  const std::uint32_t stride = std::uint32_t(columns) + 1;
  for (std::uint32_t j = 0; j < std::uint32_t(rows); ++j)
    for (std::uint32_t i = 0; i < std::uint32_t(columns); ++i) {
      const std::uint32_t v00 = j * stride + i, v10 = v00 + 1, v01 = v00 + stride, v11 = v01 + 1;
      out.insert(out.end(), {v00, v10, v11, v00, v11, v01});
    }
}

SpritePass::SpritePass(Device::Impl& dev, VkRenderPass render_pass) : dev_(dev), textures_(dev) {
  VkDevice d = dev_.device;
  VkPushConstantRange push{VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof(TilePushConstants)};
  const VkDescriptorSetLayout set_layout = textures_.set_layout();
  VkPipelineLayoutCreateInfo pl{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  pl.setLayoutCount = 1;
  pl.pSetLayouts = &set_layout;
  pl.pushConstantRangeCount = 1;
  pl.pPushConstantRanges = &push;
  check_vk(vkCreatePipelineLayout(d, &pl, nullptr, &layout_), "vkCreatePipelineLayout");

  VkShaderModule vs = VK_NULL_HANDLE, fs = VK_NULL_HANDLE;
  try {
    vs = shader_module(d, spv_sprite_vert);
    fs = shader_module(d, spv_sprite_frag);
  } catch (...) {
    if (vs) vkDestroyShaderModule(d, vs, nullptr);
    vkDestroyPipelineLayout(d, layout_, nullptr);
    throw;
  }
  VkVertexInputBindingDescription binding{0, sizeof(float) * 4, VK_VERTEX_INPUT_RATE_VERTEX};
  VkVertexInputAttributeDescription attributes[2] = {{0, 0, VK_FORMAT_R32G32_SFLOAT, 0},
                                                     {1, 0, VK_FORMAT_R32G32_SFLOAT, sizeof(float) * 2}};
  VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  vi.vertexBindingDescriptionCount = 1;
  vi.pVertexBindingDescriptions = &binding;
  vi.vertexAttributeDescriptionCount = 2;
  vi.pVertexAttributeDescriptions = attributes;
  PipelineDesc pd;
  pd.vertex = vs;
  pd.fragment = fs;
  pd.vertex_input = &vi;
  pd.depth_test = false;  // sprites in array order, under the strokes
  pd.layout = layout_;
  pd.render_pass = render_pass;
  const VkResult r = create_pipeline(d, pd, pipeline_);
  vkDestroyShaderModule(d, vs, nullptr);
  vkDestroyShaderModule(d, fs, nullptr);
  if (r != VK_SUCCESS) {
    vkDestroyPipelineLayout(d, layout_, nullptr);
    check_vk(r, "vkCreateGraphicsPipelines (sprite)");
  }
}

SpritePass::~SpritePass() {
  VkDevice d = dev_.device;
  vkDeviceWaitIdle(d);
  if (pipeline_) vkDestroyPipeline(d, pipeline_, nullptr);
  if (layout_) vkDestroyPipelineLayout(d, layout_, nullptr);
}

void SpritePass::prepare(std::span<const SpriteMesh> sprites, const View& view) {
  draws_.clear();
  vertex_scratch_.clear();
  index_scratch_.clear();
  std::vector<std::uint32_t> cell;
  for (std::size_t s = 0; s < sprites.size(); ++s) {
    const SpriteMesh& m = sprites[s];
    const std::string which = "sprite " + std::to_string(s);
    if (m.columns < 1 || m.rows < 1 || m.columns > 4096 || m.rows > 4096)
      throw Error("render: " + which + ": columns and rows must be 1 to 4096 (got " + std::to_string(m.columns) +
                  "x" + std::to_string(m.rows) + ")");
    const std::size_t n = std::size_t(m.columns + 1) * std::size_t(m.rows + 1);
    if (m.positions.size() != n || m.uvs.size() != n)
      throw Error("render: " + which + ": a " + std::to_string(m.columns) + "x" + std::to_string(m.rows) +
                  " grid needs " + std::to_string(n) + " positions and uvs (got " +
                  std::to_string(m.positions.size()) + " and " + std::to_string(m.uvs.size()) + ")");
    if (!m.texture) throw Error("render: " + which + " has no texture");
    Draw draw;
    draw.texture = textures_.get(m.texture);
    const std::uint32_t base = std::uint32_t(vertex_scratch_.size() / 4);
    for (std::size_t v = 0; v < n; ++v) {
      const glm::vec2 p = (m.positions[v] - view.origin) * view.scale;
      const glm::vec2 uv = m.uvs[v];
      vertex_scratch_.insert(vertex_scratch_.end(), {p.x, p.y, std::isfinite(uv.x) ? uv.x : 0.f,
                                                     std::isfinite(uv.y) ? uv.y : 0.f});
    }
    draw.first_index = std::uint32_t(index_scratch_.size());
    sprite_triangles(m.columns, m.rows, cell);
    for (std::size_t t = 0; t < cell.size(); t += 3) {
      bool ok = true;
      for (int k = 0; k < 3; ++k) {
        const float* p = &vertex_scratch_[std::size_t(base + cell[t + k]) * 4];
        ok = ok && usable({p[0], p[1]});
      }
      if (!ok) continue;
      for (int k = 0; k < 3; ++k) index_scratch_.push_back(base + cell[t + k]);
    }
    draw.index_count = std::uint32_t(index_scratch_.size()) - draw.first_index;
    if (draw.index_count > 0) draws_.push_back(draw);
  }
  if (draws_.empty()) return;
  grow_buffer(dev_, vertices_, vertex_scratch_.size() * sizeof(float), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
  grow_buffer(dev_, indices_, index_scratch_.size() * sizeof(std::uint32_t), VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
  std::memcpy(vertices_.mapped(), vertex_scratch_.data(), vertex_scratch_.size() * sizeof(float));
  std::memcpy(indices_.mapped(), index_scratch_.data(), index_scratch_.size() * sizeof(std::uint32_t));
}

std::uint32_t SpritePass::record(VkCommandBuffer cmd, const TileRect& tile) {
  if (draws_.empty()) return 0;
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_);
  const VkDeviceSize offset = 0;
  const VkBuffer vb = vertices_.buffer();
  vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &offset);
  vkCmdBindIndexBuffer(cmd, indices_.buffer(), 0, VK_INDEX_TYPE_UINT32);
  const TilePushConstants push{{float(tile.x), float(tile.y)}, {2.f / float(tile.w), 2.f / float(tile.h)}};
  vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof push, &push);
  for (const Draw& d : draws_) {
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_, 0, 1, &d.texture, 0, nullptr);
    vkCmdDrawIndexed(cmd, d.index_count, 1, d.first_index, 0, 0);
  }
  return std::uint32_t(draws_.size());
}

}  // namespace toonamp::render
