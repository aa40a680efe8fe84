#include "skinned_pass.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "toonamp/shaders/skinned.frag.h"
#include "toonamp/shaders/skinned.vert.h"

namespace toonamp::render {

namespace {

struct DrawPush {  // skinned.vert's Draw block: 128 bytes, the guaranteed push-constant size
  glm::mat4 world_to_pixels;
  float tile[4];
  float base_color[4];
  float light[4];
  std::uint32_t info[4];
};
static_assert(sizeof(DrawPush) == 128);

float unit(float v) { return std::isfinite(v) ? std::clamp(v, 0.f, 1.f) : 0.f; }

}  // namespace

SkinnedPass::SkinnedPass(Device::Impl& dev, VkRenderPass render_pass)
    : dev_(dev), textures_(dev, VK_SAMPLER_ADDRESS_MODE_REPEAT) {
  VkDevice d = dev_.device;
  VkDescriptorSetLayoutBinding binding{};
  binding.binding = 0;
  binding.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  binding.descriptorCount = 1;
  binding.stageFlags = VK_SHADER_STAGE_VERTEX_BIT;
  VkDescriptorSetLayoutCreateInfo sl{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  sl.bindingCount = 1;
  sl.pBindings = &binding;
  check_vk(vkCreateDescriptorSetLayout(d, &sl, nullptr, &palette_layout_), "vkCreateDescriptorSetLayout");
  create_single_set(d, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, palette_layout_, pool_, palette_set_);

  const VkDescriptorSetLayout sets[2] = {palette_layout_, textures_.set_layout()};
  VkPushConstantRange push{VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(DrawPush)};
  VkPipelineLayoutCreateInfo pl{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  pl.setLayoutCount = 2;
  pl.pSetLayouts = sets;
  pl.pushConstantRangeCount = 1;
  pl.pPushConstantRanges = &push;
  check_vk(vkCreatePipelineLayout(d, &pl, nullptr, &layout_), "vkCreatePipelineLayout");

  VkShaderModule vs = shader_module(d, spv_skinned_vert);
  VkShaderModule fs = VK_NULL_HANDLE;
  try {
    fs = shader_module(d, spv_skinned_frag);
  } catch (...) {
    vkDestroyShaderModule(d, vs, nullptr);
    throw;
  }
  VkVertexInputBindingDescription vb{0, sizeof(Vertex), VK_VERTEX_INPUT_RATE_VERTEX};
  const VkVertexInputAttributeDescription attributes[5] = {
      {0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, position)},
      {1, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, normal)},
      {2, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(Vertex, uv)},
      {3, 0, VK_FORMAT_R16G16B16A16_UINT, offsetof(Vertex, joints)},
      {4, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(Vertex, weights)}};
  VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  vi.vertexBindingDescriptionCount = 1;
  vi.pVertexBindingDescriptions = &vb;
  vi.vertexAttributeDescriptionCount = 5;
  vi.pVertexAttributeDescriptions = attributes;
  PipelineDesc pd;
  pd.vertex = vs;
  pd.fragment = fs;
  pd.vertex_input = &vi;
  pd.front_face = VK_FRONT_FACE_CLOCKWISE;  // glTF's counter-clockwise, seen through a y-down frame
  pd.depth_test = true;
  pd.layout = layout_;
  pd.render_pass = render_pass;
  const VkResult r = create_pipeline(d, pd, pipeline_);
  vkDestroyShaderModule(d, vs, nullptr);
  vkDestroyShaderModule(d, fs, nullptr);
  check_vk(r, "vkCreateGraphicsPipelines (skinned)");
}

SkinnedPass::~SkinnedPass() {
  VkDevice d = dev_.device;
  vkDeviceWaitIdle(d);
  if (pipeline_) vkDestroyPipeline(d, pipeline_, nullptr);
  if (layout_) vkDestroyPipelineLayout(d, layout_, nullptr);
  if (pool_) vkDestroyDescriptorPool(d, pool_, nullptr);
  if (palette_layout_) vkDestroyDescriptorSetLayout(d, palette_layout_, nullptr);
}

void SkinnedPass::write_palette_descriptor() {
  VkDescriptorBufferInfo info{palette_.buffer(), 0, VK_WHOLE_SIZE};
  VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
  w.dstSet = palette_set_;
  w.dstBinding = 0;
  w.descriptorCount = 1;
  w.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  w.pBufferInfo = &info;
  vkUpdateDescriptorSets(dev_.device, 1, &w, 0, nullptr);
}

void SkinnedPass::prepare(const MeshScene& scene) {
  draws_.clear();
  vertex_scratch_.clear();
  index_scratch_.clear();
  palette_scratch_.clear();
  camera_ = scene.camera;
  for (std::size_t k = 0; k < scene.meshes.size(); ++k) {
    const SkinnedDraw& m = scene.meshes[k];
    const std::string which = "skinned mesh " + std::to_string(k);
    const std::size_t n = m.positions.size();
    if (m.normals.size() != n || m.joints.size() != n || m.weights.size() != n || (!m.uvs.empty() && m.uvs.size() != n))
      throw Error("render: " + which + ": normals, joints, weights (and uvs, if any) need one entry per position (" +
                  std::to_string(n) + ")");
    if (m.matrices.empty()) throw Error("render: " + which + " has an empty palette");
    if (m.indices.size() % 3 != 0) throw Error("render: " + which + ": the index count is not a multiple of 3");
    for (std::uint32_t i : m.indices)
      if (i >= n) throw Error("render: " + which + ": index " + std::to_string(i) + " is past its vertices");
    for (const auto& j : m.joints)
      for (std::uint16_t v : j)
        if (v >= m.matrices.size())
          throw Error("render: " + which + ": joint " + std::to_string(v) + " is past its palette of " +
                      std::to_string(m.matrices.size()));
    if (n == 0 || m.indices.empty()) continue;
    Draw draw;
    draw.textured = m.texture != nullptr && !m.uvs.empty();
    draw.texture = textures_.get(draw.textured ? m.texture : nullptr);
    draw.first_index = std::uint32_t(index_scratch_.size());
    draw.index_count = std::uint32_t(m.indices.size());
    draw.vertex_offset = std::uint32_t(vertex_scratch_.size());
    draw.palette_offset = std::uint32_t(palette_scratch_.size());
    draw.base_color[0] = unit(m.base_color.r);
    draw.base_color[1] = unit(m.base_color.g);
    draw.base_color[2] = unit(m.base_color.b);
    draw.base_color[3] = unit(m.base_color.a);
    for (std::size_t v = 0; v < n; ++v) {
      Vertex out{};
      for (int c = 0; c < 3; ++c) {
        out.position[c] = m.positions[v][c];
        out.normal[c] = m.normals[v][c];
      }
      if (!m.uvs.empty()) {
        out.uv[0] = m.uvs[v].x;
        out.uv[1] = m.uvs[v].y;
      }
      for (int c = 0; c < 4; ++c) {
        out.joints[c] = m.joints[v][c];
        out.weights[c] = m.weights[v][c];
      }
      vertex_scratch_.push_back(out);
    }
    index_scratch_.insert(index_scratch_.end(), m.indices.begin(), m.indices.end());
    palette_scratch_.insert(palette_scratch_.end(), m.matrices.begin(), m.matrices.end());
    draws_.push_back(draw);
  }
  if (draws_.empty()) return;
  const VkDeviceSize palette_bytes = palette_scratch_.size() * sizeof(glm::mat4);
  if (palette_bytes > dev_.properties.limits.maxStorageBufferRange)
    throw Error("render: " + std::to_string(palette_scratch_.size()) + " joint matrices in one frame are more than this device takes");
  grow_buffer(dev_, vertices_, vertex_scratch_.size() * sizeof(Vertex), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
  grow_buffer(dev_, indices_, index_scratch_.size() * sizeof(std::uint32_t), VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
  if (grow_buffer(dev_, palette_, palette_bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT)) write_palette_descriptor();
  std::memcpy(vertices_.mapped(), vertex_scratch_.data(), vertex_scratch_.size() * sizeof(Vertex));
  std::memcpy(indices_.mapped(), index_scratch_.data(), index_scratch_.size() * sizeof(std::uint32_t));
  std::memcpy(palette_.mapped(), palette_scratch_.data(), palette_bytes);
}

std::uint32_t SkinnedPass::record(VkCommandBuffer cmd, const TileRect& tile) {
  if (draws_.empty()) return 0;
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_);
  const VkDeviceSize offset = 0;
  const VkBuffer vb = vertices_.buffer();
  vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &offset);
  vkCmdBindIndexBuffer(cmd, indices_.buffer(), 0, VK_INDEX_TYPE_UINT32);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_, 0, 1, &palette_set_, 0, nullptr);
  DrawPush push{};
  push.world_to_pixels = camera_.world_to_pixels;
  push.tile[0] = float(tile.x);
  push.tile[1] = float(tile.y);
  push.tile[2] = 2.f / float(tile.w);
  push.tile[3] = 2.f / float(tile.h);
  push.light[0] = camera_.light.x;
  push.light[1] = camera_.light.y;
  push.light[2] = camera_.light.z;
  for (const Draw& d : draws_) {
    std::memcpy(push.base_color, d.base_color, sizeof push.base_color);
    push.info[0] = d.palette_offset;
    push.info[1] = d.textured ? 1u : 0u;
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_, 1, 1, &d.texture, 0, nullptr);
    vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof push, &push);
    vkCmdDrawIndexed(cmd, d.index_count, 1, d.first_index, std::int32_t(d.vertex_offset), 0);
  }
  return std::uint32_t(draws_.size());
}

}  // namespace toonamp::render
