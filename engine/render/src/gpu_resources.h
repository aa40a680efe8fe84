#pragma once
// Small owning wrappers for the few buffers and images the renderer needs; each frees what it
// holds on destruction (the validation layer reports leaks when the device is destroyed).

#include <cstddef>
#include <cstdint>
#include <utility>

#include "vk_device.h"

namespace toonamp::render {

class GpuBuffer {
 public:
  GpuBuffer() = default;
  // Host-visible (and mapped) when `host` is true, else device-local.
  GpuBuffer(Device::Impl& dev, VkDeviceSize size, VkBufferUsageFlags usage, bool host, bool host_cached = false);
  ~GpuBuffer() { reset(); }
  GpuBuffer(GpuBuffer&& o) noexcept { *this = std::move(o); }
  GpuBuffer& operator=(GpuBuffer&& o) noexcept;
  GpuBuffer(const GpuBuffer&) = delete;
  GpuBuffer& operator=(const GpuBuffer&) = delete;

  void reset();
  VkBuffer buffer() const { return buffer_; }
  VkDeviceSize size() const { return size_; }
  void* mapped() const { return mapped_; }
  // Makes device writes visible to the host (no-op for coherent memory).
  void invalidate() const;

 private:
  Device::Impl* dev_ = nullptr;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  VkDeviceSize size_ = 0;
  void* mapped_ = nullptr;
  bool coherent_ = true;
};

// A shader module from embedded SPIR-V (the arrays shaders/CMakeLists.txt generates).
template <std::size_t N>
VkShaderModule shader_module(VkDevice device, const std::uint32_t (&code)[N]) {
  VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  info.codeSize = sizeof(code);
  info.pCode = code;
  VkShaderModule module = VK_NULL_HANDLE;
  check_vk(vkCreateShaderModule(device, &info, nullptr, &module), "vkCreateShaderModule");
  return module;
}

// What differs between toonamp's triangle pipelines (strokes, raw ceiling, sprites, skinned
// meshes). Everything else is shared: triangle lists, no culling, one sample, one colour
// attachment, dynamic viewport and scissor.
struct PipelineDesc {
  VkShaderModule vertex = VK_NULL_HANDLE, fragment = VK_NULL_HANDLE;
  const VkSpecializationInfo* fragment_specialization = nullptr;  // the fragment shader's constants
  const VkPipelineVertexInputStateCreateInfo* vertex_input = nullptr;  // nullptr: none (vertex pulling)
  VkFrontFace front_face = VK_FRONT_FACE_COUNTER_CLOCKWISE;            // only gl_FrontFacing reads it
  bool depth_test = false;   // LESS, writing depth
  bool blend = true;         // premultiplied "over", as every layer composes
  VkPipelineLayout layout = VK_NULL_HANDLE;
  VkRenderPass render_pass = VK_NULL_HANDLE;
};

// Creates the pipeline; returns the Vulkan result (the caller owns the shader modules).
VkResult create_pipeline(VkDevice device, const PipelineDesc& desc, VkPipeline& out);

// What each of the renderer's submitters (stroke frames, texture uploads, the window) records
// into and waits on: a resettable command pool, one primary command buffer from it, and an
// unsignalled fence. `what` ends the error messages, e.g. " (window)".
void create_submit_objects(Device::Impl& dev, VkCommandPool& pool, VkCommandBuffer& cmd, VkFence& fence,
                           const char* what = "");

// A descriptor pool for one set of `count` descriptors of `type`, and that set of `layout`.
void create_single_set(VkDevice device, VkDescriptorType type, std::uint32_t count, VkDescriptorSetLayout layout,
                       VkDescriptorPool& pool, VkDescriptorSet& set);

// Grows a host-visible buffer (doubling, from 64 KiB) to hold `bytes`; true when it was
// replaced, so descriptors pointing at it must be written again.
bool grow_buffer(Device::Impl& dev, GpuBuffer& buffer, VkDeviceSize bytes, VkBufferUsageFlags usage);

class GpuImage {
 public:
  GpuImage() = default;
  GpuImage(Device::Impl& dev, std::uint32_t width, std::uint32_t height, VkFormat format, VkImageUsageFlags usage,
           VkImageAspectFlags aspect);
  ~GpuImage() { reset(); }
  GpuImage(GpuImage&& o) noexcept { *this = std::move(o); }
  GpuImage& operator=(GpuImage&& o) noexcept;
  GpuImage(const GpuImage&) = delete;
  GpuImage& operator=(const GpuImage&) = delete;

  void reset();
  VkImage image() const { return image_; }
  VkImageView view() const { return view_; }

 private:
  Device::Impl* dev_ = nullptr;
  VkImage image_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  VkImageView view_ = VK_NULL_HANDLE;
};

}  // namespace toonamp::render
