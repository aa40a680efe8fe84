#include "sprite_pass.h"

#include <cmath>
#include <cstring>
#include <string>

#include "toonamp/shaders/sprite.frag.h"
#include "toonamp/shaders/sprite.vert.h"

namespace toonamp::render {

namespace {

template <std::size_t N>
VkShaderModule shader_module(VkDevice device, const std::uint32_t (&code)[N]) {
  VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  info.codeSize = sizeof(code);
  info.pCode = code;
  VkShaderModule module = VK_NULL_HANDLE;
  check_vk(vkCreateShaderModule(device, &info, nullptr, &module), "vkCreateShaderModule");
  return module;
}

// Grows a host-visible buffer (doubling) to hold `bytes`.
void grow(Device::Impl& dev, GpuBuffer& buffer, VkDeviceSize bytes, VkBufferUsageFlags usage) {
  if (bytes <= buffer.size()) return;
  VkDeviceSize capacity = std::max<VkDeviceSize>(buffer.size() * 2, 16 * 1024);
  while (capacity < bytes) capacity *= 2;
  buffer = GpuBuffer(dev, capacity, usage, true);
}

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
  VkPipelineShaderStageCreateInfo stages[2]{};
  stages[0].sType = stages[1].sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
  stages[0].module = vs;
  stages[0].pName = "main";
  stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
  stages[1].module = fs;
  stages[1].pName = "main";
  VkVertexInputBindingDescription binding{0, sizeof(float) * 4, VK_VERTEX_INPUT_RATE_VERTEX};
  VkVertexInputAttributeDescription attributes[2] = {{0, 0, VK_FORMAT_R32G32_SFLOAT, 0},
                                                     {1, 0, VK_FORMAT_R32G32_SFLOAT, sizeof(float) * 2}};
  VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  vi.vertexBindingDescriptionCount = 1;
  vi.pVertexBindingDescriptions = &binding;
  vi.vertexAttributeDescriptionCount = 2;
  vi.pVertexAttributeDescriptions = attributes;
  VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  vp.viewportCount = 1;
  vp.scissorCount = 1;
  VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  rs.polygonMode = VK_POLYGON_MODE_FILL;
  rs.cullMode = VK_CULL_MODE_NONE;  // a lattice may fold a cell over
  rs.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
  rs.lineWidth = 1.f;
  VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
  VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  ds.depthTestEnable = VK_FALSE;  // sprites in array order; the strokes' depth starts after
  ds.depthWriteEnable = VK_FALSE;
  VkPipelineColorBlendAttachmentState blend{};
  blend.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT |
                         VK_COLOR_COMPONENT_A_BIT;
  blend.blendEnable = VK_TRUE;  // premultiplied "over", as the strokes
  blend.srcColorBlendFactor = VK_BLEND_FACTOR_ONE;
  blend.dstColorBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
  blend.colorBlendOp = VK_BLEND_OP_ADD;
  blend.srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
  blend.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
  blend.alphaBlendOp = VK_BLEND_OP_ADD;
  VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  cb.attachmentCount = 1;
  cb.pAttachments = &blend;
  const VkDynamicState dynamic[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
  VkPipelineDynamicStateCreateInfo dy{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
  dy.dynamicStateCount = 2;
  dy.pDynamicStates = dynamic;
  VkGraphicsPipelineCreateInfo info{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
  info.stageCount = 2;
  info.pStages = stages;
  info.pVertexInputState = &vi;
  info.pInputAssemblyState = &ia;
  info.pViewportState = &vp;
  info.pRasterizationState = &rs;
  info.pMultisampleState = &ms;
  info.pDepthStencilState = &ds;
  info.pColorBlendState = &cb;
  info.pDynamicState = &dy;
  info.layout = layout_;
  info.renderPass = render_pass;
  const VkResult r = vkCreateGraphicsPipelines(d, VK_NULL_HANDLE, 1, &info, nullptr, &pipeline_);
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
  grow(dev_, vertices_, vertex_scratch_.size() * sizeof(float), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
  grow(dev_, indices_, index_scratch_.size() * sizeof(std::uint32_t), VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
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
