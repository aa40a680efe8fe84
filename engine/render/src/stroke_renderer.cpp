#include "toonamp/render/stroke_renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <new>
#include <string>
#include <vector>

#include "gpu_resources.h"
#include "render_layer.h"
#include "skinned_pass.h"
#include "sprite_pass.h"
#include "toonamp/shaders/raw_triangles.frag.h"
#include "toonamp/shaders/raw_triangles.vert.h"
#include "toonamp/shaders/stroke.frag.h"
#include "toonamp/shaders/stroke.vert.h"
#include "vk_device.h"

namespace toonamp::render {

namespace {

constexpr VkFormat kColorFormat = VK_FORMAT_R8G8B8A8_UNORM;
constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;

struct TilePush {
  float origin[2];
  float to_clip[2];
};

void check_frame(const Frame& frame) {
  const std::string size = std::to_string(frame.width) + "x" + std::to_string(frame.height);
  if (frame.width == 0 || frame.height == 0) throw Error("render target " + size + ": width and height must be at least 1");
  if (frame.width > kMaxTargetSize || frame.height > kMaxTargetSize)
    throw Error("render target " + size + ": larger than the maximum of " + std::to_string(kMaxTargetSize) +
                " pixels a side");
  const std::uint64_t bytes = std::uint64_t(frame.width) * frame.height * 4;
  if (bytes > kMaxImageBytes)
    throw Error("render target " + size + ": " + std::to_string(bytes >> 20) + " MiB of RGBA is over the limit of " +
                std::to_string(kMaxImageBytes >> 20) + " MiB; render it smaller");
  if (!(frame.view.scale > 0.f) || !std::isfinite(frame.view.scale) || !std::isfinite(frame.view.origin.x) ||
      !std::isfinite(frame.view.origin.y))
    throw Error("render view: scale must be a positive finite number and origin finite");
}

// Premultiplied background, as the target stores colour premultiplied.
VkClearColorValue premultiplied(const Color& c) {
  auto q = [](float v) { return std::isfinite(v) ? std::clamp(v, 0.f, 1.f) : 0.f; };
  const float a = q(c.a);
  VkClearColorValue v{};
  v.float32[0] = q(c.r) * a;
  v.float32[1] = q(c.g) * a;
  v.float32[2] = q(c.b) * a;
  v.float32[3] = a;
  return v;
}

}  // namespace

struct StrokeRenderer::Impl {
  Device::Impl& dev;
  RendererOptions options;
  std::uint32_t tile_limit = 0;

  VkRenderPass render_pass = VK_NULL_HANDLE;
  VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
  VkPipelineLayout stroke_layout = VK_NULL_HANDLE;
  VkPipelineLayout raw_layout = VK_NULL_HANDLE;
  VkPipeline stroke_pipeline = VK_NULL_HANDLE;   // segments without competitors: no comparison
  VkPipeline compare_pipeline = VK_NULL_HANDLE;  // the others (stroke.frag's kCompares)
  VkPipeline raw_pipeline = VK_NULL_HANDLE;
  VkDescriptorPool descriptor_pool = VK_NULL_HANDLE;
  VkDescriptorSet descriptor_set = VK_NULL_HANDLE;
  VkCommandPool command_pool = VK_NULL_HANDLE;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  VkFence fence = VK_NULL_HANDLE;

  // The target: reused while the tile size stays the same.
  std::uint32_t target_w = 0, target_h = 0;
  GpuImage color, depth;
  VkFramebuffer framebuffer = VK_NULL_HANDLE;
  GpuBuffer readback;

  GpuBuffer segments;      // StrokeSegment records (storage buffer)
  GpuBuffer competitors;   // StrokeGeometry::competitors (storage buffer)
  GpuBuffer indices;       // 0,1,2, 2,1,3 per quad
  std::size_t index_quads = 0;
  GpuBuffer ordered;       // the same per quad in the plan's order, when it has one
  StrokeGeometry geometry;  // scratch, reused across frames
  DrawPlan plan;

  GpuBuffer raw_vertices;
  std::uint32_t raw_quads = 0, raw_w = 0, raw_h = 0;

  // Drawn before the strokes of a frame, in order (render/sprite.h); empty but for the calls
  // that pass them.
  std::vector<RenderLayer*> layers;
  std::unique_ptr<SpritePass> sprite_pass;  // made on first use
  std::unique_ptr<SkinnedPass> skinned_pass;  // made on first use

  explicit Impl(Device::Impl& d, RendererOptions o) : dev(d), options(o) {}
  ~Impl();
  void create_objects();
  VkPipeline make_pipeline(bool stroke, bool compares = false);
  void ensure_target(std::uint32_t w, std::uint32_t h);
  void upload(const StrokeGeometry& g);
  // Grows `buffer` to hold `bytes` (doubling); returns true when it was replaced.
  bool reserve(GpuBuffer& buffer, VkDeviceSize bytes);
  void write_descriptors();
  void ensure_indices(std::size_t quads);
  // Draws the tile at (x, y) of size w x h; reads it back into `out` when given. Returns draw calls.
  std::uint32_t draw_tile(const Frame& frame, std::uint32_t x, std::uint32_t y, std::uint32_t w, std::uint32_t h,
                          bool raw, Image* out);
  void submit_and_wait();
};

StrokeRenderer::Impl::~Impl() {
  VkDevice d = dev.device;
  vkDeviceWaitIdle(d);
  if (framebuffer) vkDestroyFramebuffer(d, framebuffer, nullptr);
  if (fence) vkDestroyFence(d, fence, nullptr);
  if (command_pool) vkDestroyCommandPool(d, command_pool, nullptr);
  if (descriptor_pool) vkDestroyDescriptorPool(d, descriptor_pool, nullptr);
  if (stroke_pipeline) vkDestroyPipeline(d, stroke_pipeline, nullptr);
  if (compare_pipeline) vkDestroyPipeline(d, compare_pipeline, nullptr);
  if (raw_pipeline) vkDestroyPipeline(d, raw_pipeline, nullptr);
  if (stroke_layout) vkDestroyPipelineLayout(d, stroke_layout, nullptr);
  if (raw_layout) vkDestroyPipelineLayout(d, raw_layout, nullptr);
  if (set_layout) vkDestroyDescriptorSetLayout(d, set_layout, nullptr);
  if (render_pass) vkDestroyRenderPass(d, render_pass, nullptr);
}

void StrokeRenderer::Impl::create_objects() {
  VkDevice d = dev.device;
  const VkPhysicalDeviceLimits& limits = dev.properties.limits;
  tile_limit = std::min({std::max(options.max_tile_size, 1u), limits.maxImageDimension2D, limits.maxFramebufferWidth,
                         limits.maxFramebufferHeight, limits.maxViewportDimensions[0], limits.maxViewportDimensions[1],
                         kMaxTargetSize});

  VkAttachmentDescription attachments[2]{};
  attachments[0].format = kColorFormat;
  attachments[0].samples = VK_SAMPLE_COUNT_1_BIT;
  attachments[0].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  attachments[0].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  attachments[0].stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  attachments[0].stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  attachments[0].initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  attachments[0].finalLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
  attachments[1] = attachments[0];
  attachments[1].format = kDepthFormat;
  attachments[1].storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  attachments[1].finalLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
  VkAttachmentReference color_ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  VkAttachmentReference depth_ref{1, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
  VkSubpassDescription subpass{};
  subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  subpass.colorAttachmentCount = 1;
  subpass.pColorAttachments = &color_ref;
  subpass.pDepthStencilAttachment = &depth_ref;
  VkSubpassDependency deps[2]{};
  // The previous frame's copy-out and attachment writes finish before this frame clears.
  deps[0].srcSubpass = VK_SUBPASS_EXTERNAL;
  deps[0].dstSubpass = 0;
  deps[0].srcStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT |
                         VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
  deps[0].dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT |
                         VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
  deps[0].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  deps[0].dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT |
                          VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  // Colour writes finish before the copy to the readback buffer.
  deps[1].srcSubpass = 0;
  deps[1].dstSubpass = VK_SUBPASS_EXTERNAL;
  deps[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  deps[1].dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
  deps[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  deps[1].dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
  VkRenderPassCreateInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
  rp.attachmentCount = 2;
  rp.pAttachments = attachments;
  rp.subpassCount = 1;
  rp.pSubpasses = &subpass;
  rp.dependencyCount = 2;
  rp.pDependencies = deps;
  check_vk(vkCreateRenderPass(d, &rp, nullptr, &render_pass), "vkCreateRenderPass");

  // 0: the segments (both stages), 1: the competitor lists (fragment).
  VkDescriptorSetLayoutBinding bindings[2]{};
  bindings[0].binding = 0;
  bindings[0].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  bindings[0].descriptorCount = 1;
  bindings[0].stageFlags = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
  bindings[1] = bindings[0];
  bindings[1].binding = 1;
  bindings[1].stageFlags = VK_SHADER_STAGE_FRAGMENT_BIT;
  VkDescriptorSetLayoutCreateInfo sl{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  sl.bindingCount = 2;
  sl.pBindings = bindings;
  check_vk(vkCreateDescriptorSetLayout(d, &sl, nullptr, &set_layout), "vkCreateDescriptorSetLayout");

  VkPushConstantRange push{VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(TilePush)};
  VkPipelineLayoutCreateInfo pl{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  pl.setLayoutCount = 1;
  pl.pSetLayouts = &set_layout;
  pl.pushConstantRangeCount = 1;
  pl.pPushConstantRanges = &push;
  check_vk(vkCreatePipelineLayout(d, &pl, nullptr, &stroke_layout), "vkCreatePipelineLayout");
  VkPipelineLayoutCreateInfo rl{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  check_vk(vkCreatePipelineLayout(d, &rl, nullptr, &raw_layout), "vkCreatePipelineLayout");

  stroke_pipeline = make_pipeline(true, false);
  compare_pipeline = make_pipeline(true, true);
  raw_pipeline = make_pipeline(false);

  create_single_set(d, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 2, set_layout, descriptor_pool, descriptor_set);
  create_submit_objects(dev, command_pool, cmd, fence);
}

VkPipeline StrokeRenderer::Impl::make_pipeline(bool stroke, bool compares) {
  VkDevice d = dev.device;
  VkShaderModule vs = stroke ? shader_module(d, spv_stroke_vert) : shader_module(d, spv_raw_triangles_vert);
  VkShaderModule fs = VK_NULL_HANDLE;
  try {
    fs = stroke ? shader_module(d, spv_stroke_frag) : shader_module(d, spv_raw_triangles_frag);
  } catch (...) {
    vkDestroyShaderModule(d, vs, nullptr);
    throw;
  }
  VkVertexInputBindingDescription raw_binding{0, sizeof(float) * 2, VK_VERTEX_INPUT_RATE_VERTEX};
  VkVertexInputAttributeDescription raw_attribute{0, 0, VK_FORMAT_R32G32_SFLOAT, 0};
  VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  if (!stroke) {
    vi.vertexBindingDescriptionCount = 1;
    vi.pVertexBindingDescriptions = &raw_binding;
    vi.vertexAttributeDescriptionCount = 1;
    vi.pVertexAttributeDescriptions = &raw_attribute;
  }
  // Neither pipeline tests depth: a stroke's own overlaps are resolved in stroke.frag. The raw
  // ceiling does not blend.
  PipelineDesc pd;
  pd.vertex = vs;
  pd.fragment = fs;
  pd.vertex_input = stroke ? nullptr : &vi;
  pd.blend = stroke;
  const VkBool32 compares_value = compares ? VK_TRUE : VK_FALSE;
  const VkSpecializationMapEntry entry{0, 0, sizeof compares_value};
  const VkSpecializationInfo specialization{1, &entry, sizeof compares_value, &compares_value};
  if (stroke) pd.fragment_specialization = &specialization;
  pd.layout = stroke ? stroke_layout : raw_layout;
  pd.render_pass = render_pass;
  VkPipeline pipeline = VK_NULL_HANDLE;
  const VkResult r = create_pipeline(d, pd, pipeline);
  vkDestroyShaderModule(d, vs, nullptr);
  vkDestroyShaderModule(d, fs, nullptr);
  check_vk(r, "vkCreateGraphicsPipelines");
  return pipeline;
}

void StrokeRenderer::Impl::ensure_target(std::uint32_t w, std::uint32_t h) {
  if (w == target_w && h == target_h) return;
  VkDevice d = dev.device;
  if (framebuffer) vkDestroyFramebuffer(d, framebuffer, nullptr);
  framebuffer = VK_NULL_HANDLE;
  target_w = target_h = 0;
  color.reset();
  depth.reset();
  readback.reset();
  color = GpuImage(dev, w, h, kColorFormat, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                   VK_IMAGE_ASPECT_COLOR_BIT);
  depth = GpuImage(dev, w, h, kDepthFormat, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, VK_IMAGE_ASPECT_DEPTH_BIT);
  readback = GpuBuffer(dev, VkDeviceSize(w) * h * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true, true);
  VkImageView views[2] = {color.view(), depth.view()};
  VkFramebufferCreateInfo fb{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
  fb.renderPass = render_pass;
  fb.attachmentCount = 2;
  fb.pAttachments = views;
  fb.width = w;
  fb.height = h;
  fb.layers = 1;
  check_vk(vkCreateFramebuffer(d, &fb, nullptr, &framebuffer), "vkCreateFramebuffer");
  target_w = w;
  target_h = h;
}

void StrokeRenderer::Impl::ensure_indices(std::size_t quads) {
  if (quads <= index_quads) return;
  std::size_t capacity = std::max<std::size_t>(index_quads * 2, 1024);
  while (capacity < quads) capacity *= 2;
  if (capacity * 4 > 0xffffffffull) throw Error("render: too many stroke segments in one frame");
  indices = GpuBuffer(dev, capacity * 6 * sizeof(std::uint32_t), VK_BUFFER_USAGE_INDEX_BUFFER_BIT, true);
  auto* out = static_cast<std::uint32_t*>(indices.mapped());
  for (std::size_t q = 0; q < capacity; ++q) {
    const std::uint32_t v = std::uint32_t(q * 4);
    out[q * 6 + 0] = v;
    out[q * 6 + 1] = v + 1;
    out[q * 6 + 2] = v + 2;
    out[q * 6 + 3] = v + 2;
    out[q * 6 + 4] = v + 1;
    out[q * 6 + 5] = v + 3;
  }
  index_quads = capacity;
}

bool StrokeRenderer::Impl::reserve(GpuBuffer& buffer, VkDeviceSize bytes) {
  if (bytes <= buffer.size()) return false;
  const VkDeviceSize limit = dev.properties.limits.maxStorageBufferRange;
  VkDeviceSize capacity = std::max<VkDeviceSize>(buffer.size() * 2, 64 * 1024);
  while (capacity < bytes) capacity *= 2;
  capacity = std::max(bytes, std::min(capacity, limit));
  buffer = GpuBuffer(dev, capacity, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
  return true;
}

void StrokeRenderer::Impl::write_descriptors() {
  VkDescriptorBufferInfo infos[2] = {{segments.buffer(), 0, VK_WHOLE_SIZE}, {competitors.buffer(), 0, VK_WHOLE_SIZE}};
  VkWriteDescriptorSet w[2]{};
  for (std::uint32_t i = 0; i < 2; ++i) {
    w[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    w[i].dstSet = descriptor_set;
    w[i].dstBinding = i;
    w[i].descriptorCount = 1;
    w[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    w[i].pBufferInfo = &infos[i];
  }
  vkUpdateDescriptorSets(dev.device, 2, w, 0, nullptr);
}

void StrokeRenderer::Impl::upload(const StrokeGeometry& g) {
  if (g.segments.empty()) return;
  const VkDeviceSize bytes = g.segments.size() * sizeof(StrokeSegment);
  const VkDeviceSize far_bytes = std::max<std::size_t>(g.competitors.size(), 1) * sizeof(std::uint32_t);
  const VkDeviceSize limit = dev.properties.limits.maxStorageBufferRange;
  if (bytes > limit || far_bytes > limit)
    throw Error("render: " + std::to_string(g.segments.size()) + " stroke segments in one frame are more than this device takes (" +
                std::to_string(limit / sizeof(StrokeSegment)) + ")");
  const bool replaced_segments = reserve(segments, bytes);
  const bool replaced_far = reserve(competitors, far_bytes);
  if (replaced_segments || replaced_far) write_descriptors();
  std::memcpy(segments.mapped(), g.segments.data(), bytes);
  if (!g.competitors.empty())
    std::memcpy(competitors.mapped(), g.competitors.data(), g.competitors.size() * sizeof(std::uint32_t));
  ensure_indices(g.segments.size());
  if (!plan.order.empty()) {
    grow_buffer(dev, ordered, plan.order.size() * 6 * sizeof(std::uint32_t), VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
    auto* out = static_cast<std::uint32_t*>(ordered.mapped());
    for (const std::uint32_t q : plan.order) {
      const std::uint32_t v = q * 4;
      *out++ = v;
      *out++ = v + 1;
      *out++ = v + 2;
      *out++ = v + 2;
      *out++ = v + 1;
      *out++ = v + 3;
    }
  }
}

std::uint32_t StrokeRenderer::Impl::draw_tile(const Frame& frame, std::uint32_t x, std::uint32_t y, std::uint32_t w,
                                              std::uint32_t h, bool raw, Image* out) {
  check_vk(vkResetCommandBuffer(cmd, 0), "vkResetCommandBuffer");
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  check_vk(vkBeginCommandBuffer(cmd, &begin), "vkBeginCommandBuffer");

  VkClearValue clears[2]{};
  clears[0].color = premultiplied(frame.background);
  clears[1].depthStencil = {1.f, 0};
  VkRenderPassBeginInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
  rp.renderPass = render_pass;
  rp.framebuffer = framebuffer;
  rp.renderArea = {{0, 0}, {w, h}};
  rp.clearValueCount = 2;
  rp.pClearValues = clears;
  vkCmdBeginRenderPass(cmd, &rp, VK_SUBPASS_CONTENTS_INLINE);
  const VkViewport viewport{0.f, 0.f, float(w), float(h), 0.f, 1.f};
  const VkRect2D scissor{{0, 0}, {w, h}};
  vkCmdSetViewport(cmd, 0, 1, &viewport);
  vkCmdSetScissor(cmd, 0, 1, &scissor);

  std::uint32_t draws = 0;
  bool depth_written = false;
  for (RenderLayer* layer : layers) {
    draws += layer->record(cmd, {x, y, w, h});
    depth_written = depth_written || layer->writes_depth();
  }
  if (depth_written) {
    // The strokes' depth levels start from a cleared depth buffer.
    VkClearAttachment clear{VK_IMAGE_ASPECT_DEPTH_BIT, 0, clears[1]};
    VkClearRect rect{scissor, 0, 1};
    vkCmdClearAttachments(cmd, 1, &clear, 1, &rect);
  }
  if (raw && raw_quads > 0) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, raw_pipeline);
    const VkDeviceSize offset = 0;
    const VkBuffer vb = raw_vertices.buffer();
    vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &offset);
    vkCmdBindIndexBuffer(cmd, indices.buffer(), 0, VK_INDEX_TYPE_UINT32);
    vkCmdDrawIndexed(cmd, raw_quads * 6, 1, 0, 0, 0);
    ++draws;
  } else if (!raw && !geometry.segments.empty()) {
    // The plan's draws (stroke_geometry.h, plan_draws): primitive order is array order within
    // each, later strokes on top wherever they share pixels.
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, stroke_layout, 0, 1, &descriptor_set, 0, nullptr);
    vkCmdBindIndexBuffer(cmd, plan.order.empty() ? indices.buffer() : ordered.buffer(), 0, VK_INDEX_TYPE_UINT32);
    const TilePush push{{float(x), float(y)}, {2.f / float(w), 2.f / float(h)}};
    vkCmdPushConstants(cmd, stroke_layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof push,
                       &push);
    for (const DrawPlan::Draw& d : plan.draws) {
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, d.compares ? compare_pipeline : stroke_pipeline);
      vkCmdDrawIndexed(cmd, d.count * 6, 1, d.first * 6, 0, 0);
      ++draws;
    }
  }
  vkCmdEndRenderPass(cmd);

  if (out) {
    VkBufferImageCopy copy{};
    copy.bufferRowLength = w;
    copy.bufferImageHeight = h;
    copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    copy.imageExtent = {w, h, 1};
    vkCmdCopyImageToBuffer(cmd, color.image(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback.buffer(), 1, &copy);
    VkBufferMemoryBarrier barrier{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER};
    barrier.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    barrier.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    barrier.srcQueueFamilyIndex = barrier.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    barrier.buffer = readback.buffer();
    barrier.size = VK_WHOLE_SIZE;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 0, nullptr, 1, &barrier, 0,
                         nullptr);
  }
  check_vk(vkEndCommandBuffer(cmd), "vkEndCommandBuffer");
  submit_and_wait();

  if (out) {
    readback.invalidate();
    // Premultiplied -> straight, rounding as Cairo does when it writes a PNG.
    const auto* src = static_cast<const std::uint8_t*>(readback.mapped());
    for (std::uint32_t row = 0; row < h; ++row) {
      const std::uint8_t* s = src + std::size_t(row) * w * 4;
      std::uint8_t* dst = out->rgba.data() + (std::size_t(y + row) * out->width + x) * 4;
      for (std::uint32_t i = 0; i < w; ++i, s += 4, dst += 4) {
        const unsigned a = s[3];
        if (a == 255) {
          std::memcpy(dst, s, 4);
        } else if (a == 0) {
          std::memset(dst, 0, 4);
        } else {
          for (int c = 0; c < 3; ++c) dst[c] = std::uint8_t(std::min(255u, (s[c] * 255u + a / 2) / a));
          dst[3] = std::uint8_t(a);
        }
      }
    }
  }
  return draws;
}

void StrokeRenderer::Impl::submit_and_wait() {
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &cmd;
  check_vk(vkQueueSubmit(dev.queue, 1, &submit, fence), "vkQueueSubmit");
  check_vk(vkWaitForFences(dev.device, 1, &fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
  check_vk(vkResetFences(dev.device, 1, &fence), "vkResetFences");
}

StrokeRenderer::StrokeRenderer(Device& device, RendererOptions options)
    : impl_(std::make_unique<Impl>(device.impl(), options)) {
  impl_->create_objects();
}

StrokeRenderer::~StrokeRenderer() = default;

void StrokeRenderer::draw(const Frame& frame, std::span<const Stroke> strokes) {
  check_frame(frame);
  Impl& m = *impl_;
  tessellate_strokes(strokes, frame.view, m.geometry);
  plan_draws(m.geometry, frame.width, frame.height, m.plan);
  m.upload(m.geometry);
  const std::uint32_t tw = std::min(frame.width, m.tile_limit), th = std::min(frame.height, m.tile_limit);
  m.ensure_target(tw, th);
  stats_ = {};
  for (std::uint32_t y = 0; y < frame.height; y += th)
    for (std::uint32_t x = 0; x < frame.width; x += tw) {
      stats_.draw_calls += m.draw_tile(frame, x, y, std::min(tw, frame.width - x), std::min(th, frame.height - y), false,
                                       nullptr);
      ++stats_.tiles;
    }
  stats_.segments = std::uint32_t(m.geometry.segments.size());
  stats_.triangles = std::uint32_t(m.geometry.triangles());
  stats_.strokes = m.geometry.strokes_drawn;
}

Image StrokeRenderer::render(const Frame& frame, std::span<const Stroke> strokes) {
  check_frame(frame);
  Impl& m = *impl_;
  Image image;
  try {
    image.rgba.resize(std::size_t(frame.width) * frame.height * 4);
  } catch (const std::bad_alloc&) {
    throw Error("render target " + std::to_string(frame.width) + "x" + std::to_string(frame.height) +
                ": not enough memory for the image");
  }
  image.width = frame.width;
  image.height = frame.height;
  tessellate_strokes(strokes, frame.view, m.geometry);
  plan_draws(m.geometry, frame.width, frame.height, m.plan);
  m.upload(m.geometry);
  const std::uint32_t tw = std::min(frame.width, m.tile_limit), th = std::min(frame.height, m.tile_limit);
  m.ensure_target(tw, th);
  stats_ = {};
  for (std::uint32_t y = 0; y < frame.height; y += th)
    for (std::uint32_t x = 0; x < frame.width; x += tw) {
      stats_.draw_calls += m.draw_tile(frame, x, y, std::min(tw, frame.width - x), std::min(th, frame.height - y), false,
                                       &image);
      ++stats_.tiles;
    }
  stats_.segments = std::uint32_t(m.geometry.segments.size());
  stats_.triangles = std::uint32_t(m.geometry.triangles());
  stats_.strokes = m.geometry.strokes_drawn;
  return image;
}

namespace {
// Layers are set for one call; cleared however it ends.
struct LayerScope {
  std::vector<RenderLayer*>& layers;
  ~LayerScope() { layers.clear(); }
};
}  // namespace

Image StrokeRenderer::render(const Frame& frame, std::span<const SpriteMesh> sprites, std::span<const Stroke> strokes) {
  check_frame(frame);
  Impl& m = *impl_;
  if (!m.sprite_pass) m.sprite_pass = std::make_unique<SpritePass>(m.dev, m.render_pass);
  const std::uint64_t uploads = m.sprite_pass->textures().uploads();
  m.sprite_pass->prepare(sprites, frame.view);
  LayerScope scope{m.layers};
  m.layers.push_back(m.sprite_pass.get());
  Image image = render(frame, strokes);
  stats_.sprites = m.sprite_pass->sprites_drawn();
  stats_.texture_uploads = std::uint32_t(m.sprite_pass->textures().uploads() - uploads);
  m.sprite_pass->end_frame();
  return image;
}

void StrokeRenderer::draw(const Frame& frame, std::span<const SpriteMesh> sprites, std::span<const Stroke> strokes) {
  check_frame(frame);
  Impl& m = *impl_;
  if (!m.sprite_pass) m.sprite_pass = std::make_unique<SpritePass>(m.dev, m.render_pass);
  const std::uint64_t uploads = m.sprite_pass->textures().uploads();
  m.sprite_pass->prepare(sprites, frame.view);
  LayerScope scope{m.layers};
  m.layers.push_back(m.sprite_pass.get());
  draw(frame, strokes);
  stats_.sprites = m.sprite_pass->sprites_drawn();
  stats_.texture_uploads = std::uint32_t(m.sprite_pass->textures().uploads() - uploads);
  m.sprite_pass->end_frame();
}

Image StrokeRenderer::render(const Frame& frame, std::span<const SpriteMesh> sprites, const MeshScene& meshes,
                             std::span<const Stroke> strokes) {
  check_frame(frame);
  Impl& m = *impl_;
  if (!m.sprite_pass) m.sprite_pass = std::make_unique<SpritePass>(m.dev, m.render_pass);
  if (!m.skinned_pass) m.skinned_pass = std::make_unique<SkinnedPass>(m.dev, m.render_pass);
  const std::uint64_t uploads = m.sprite_pass->textures().uploads() + m.skinned_pass->texture_uploads();
  m.sprite_pass->prepare(sprites, frame.view);
  m.skinned_pass->prepare(meshes);
  LayerScope scope{m.layers};
  m.layers.push_back(m.sprite_pass.get());
  m.layers.push_back(m.skinned_pass.get());
  Image image = render(frame, strokes);
  stats_.sprites = m.sprite_pass->sprites_drawn();
  stats_.meshes = m.skinned_pass->meshes_drawn();
  stats_.texture_uploads =
      std::uint32_t(m.sprite_pass->textures().uploads() + m.skinned_pass->texture_uploads() - uploads);
  m.sprite_pass->end_frame();
  m.skinned_pass->end_frame();
  return image;
}

void StrokeRenderer::draw(const Frame& frame, std::span<const SpriteMesh> sprites, const MeshScene& meshes,
                          std::span<const Stroke> strokes) {
  check_frame(frame);
  Impl& m = *impl_;
  if (!m.sprite_pass) m.sprite_pass = std::make_unique<SpritePass>(m.dev, m.render_pass);
  if (!m.skinned_pass) m.skinned_pass = std::make_unique<SkinnedPass>(m.dev, m.render_pass);
  m.sprite_pass->prepare(sprites, frame.view);
  m.skinned_pass->prepare(meshes);
  LayerScope scope{m.layers};
  m.layers.push_back(m.sprite_pass.get());
  m.layers.push_back(m.skinned_pass.get());
  draw(frame, strokes);
  stats_.sprites = m.sprite_pass->sprites_drawn();
  stats_.meshes = m.skinned_pass->meshes_drawn();
  m.sprite_pass->end_frame();
  m.skinned_pass->end_frame();
}

void StrokeRenderer::set_raw_triangles(const Frame& frame, std::span<const Stroke> strokes) {
  check_frame(frame);
  Impl& m = *impl_;
  if (frame.width > m.tile_limit || frame.height > m.tile_limit)
    throw Error("set_raw_triangles: the frame must fit one tile");
  const StrokeGeometry g = tessellate_strokes(strokes, frame.view);
  m.raw_vertices.reset();
  m.raw_quads = std::uint32_t(g.segments.size());
  m.raw_w = frame.width;
  m.raw_h = frame.height;
  m.ensure_target(frame.width, frame.height);
  if (g.segments.empty()) return;
  m.raw_vertices = GpuBuffer(m.dev, g.segments.size() * 4 * sizeof(float) * 2, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, true);
  auto* out = static_cast<float*>(m.raw_vertices.mapped());
  for (const StrokeSegment& s : g.segments)
    for (const glm::vec2& c : s.corners) {
      *out++ = c.x * (2.f / float(frame.width)) - 1.f;
      *out++ = c.y * (2.f / float(frame.height)) - 1.f;
    }
  m.ensure_indices(g.segments.size());
}

void StrokeRenderer::draw_raw_triangles() {
  Impl& m = *impl_;
  if (m.raw_w == 0) throw Error("draw_raw_triangles: call set_raw_triangles first");
  m.ensure_target(m.raw_w, m.raw_h);
  Frame frame;
  frame.width = m.raw_w;
  frame.height = m.raw_h;
  stats_ = {};
  stats_.draw_calls = m.draw_tile(frame, 0, 0, m.raw_w, m.raw_h, true, nullptr);
  stats_.tiles = 1;
  stats_.segments = m.raw_quads;
  stats_.triangles = m.raw_quads * 2;
}

StrokeRenderer::Target StrokeRenderer::target() const {
  return {reinterpret_cast<std::uint64_t>(impl_->color.image()), impl_->target_w, impl_->target_h};
}

}  // namespace toonamp::render
