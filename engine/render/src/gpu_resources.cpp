#include "gpu_resources.h"

#include <string>

#include <algorithm>

namespace toonamp::render {

GpuBuffer::GpuBuffer(Device::Impl& dev, VkDeviceSize size, VkBufferUsageFlags usage, bool host, bool host_cached)
    : dev_(&dev), size_(size) {
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = size;
  info.usage = usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  check_vk(vkCreateBuffer(dev.device, &info, nullptr, &buffer_), "vkCreateBuffer");
  try {
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(dev.device, buffer_, &req);
    const VkMemoryPropertyFlags required =
        host ? VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT : VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
    const VkMemoryPropertyFlags preferred =
        host ? (host_cached ? VK_MEMORY_PROPERTY_HOST_CACHED_BIT : VK_MEMORY_PROPERTY_HOST_COHERENT_BIT) : 0;
    VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    alloc.allocationSize = req.size;
    alloc.memoryTypeIndex = dev.memory_type(req.memoryTypeBits, required, preferred);
    coherent_ = (dev.memory.memoryTypes[alloc.memoryTypeIndex].propertyFlags & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT) != 0;
    check_vk(vkAllocateMemory(dev.device, &alloc, nullptr, &memory_), "vkAllocateMemory (buffer)");
    check_vk(vkBindBufferMemory(dev.device, buffer_, memory_, 0), "vkBindBufferMemory");
    if (host) check_vk(vkMapMemory(dev.device, memory_, 0, VK_WHOLE_SIZE, 0, &mapped_), "vkMapMemory");
  } catch (...) {
    reset();
    throw;
  }
}

GpuBuffer& GpuBuffer::operator=(GpuBuffer&& o) noexcept {
  if (this != &o) {
    reset();
    std::swap(dev_, o.dev_);
    std::swap(buffer_, o.buffer_);
    std::swap(memory_, o.memory_);
    std::swap(size_, o.size_);
    std::swap(mapped_, o.mapped_);
    std::swap(coherent_, o.coherent_);
  }
  return *this;
}

void GpuBuffer::reset() {
  if (!dev_) return;
  if (buffer_) vkDestroyBuffer(dev_->device, buffer_, nullptr);
  if (memory_) vkFreeMemory(dev_->device, memory_, nullptr);  // unmaps too
  buffer_ = VK_NULL_HANDLE;
  memory_ = VK_NULL_HANDLE;
  mapped_ = nullptr;
  size_ = 0;
  dev_ = nullptr;
}

void GpuBuffer::invalidate() const {
  if (coherent_ || !memory_) return;
  VkMappedMemoryRange range{VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE};
  range.memory = memory_;
  range.size = VK_WHOLE_SIZE;
  check_vk(vkInvalidateMappedMemoryRanges(dev_->device, 1, &range), "vkInvalidateMappedMemoryRanges");
}

GpuImage::GpuImage(Device::Impl& dev, std::uint32_t width, std::uint32_t height, VkFormat format,
                   VkImageUsageFlags usage, VkImageAspectFlags aspect)
    : dev_(&dev) {
  VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  info.imageType = VK_IMAGE_TYPE_2D;
  info.format = format;
  info.extent = {width, height, 1};
  info.mipLevels = 1;
  info.arrayLayers = 1;
  info.samples = VK_SAMPLE_COUNT_1_BIT;
  info.tiling = VK_IMAGE_TILING_OPTIMAL;
  info.usage = usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  check_vk(vkCreateImage(dev.device, &info, nullptr, &image_), "vkCreateImage");
  try {
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(dev.device, image_, &req);
    VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    alloc.allocationSize = req.size;
    alloc.memoryTypeIndex = dev.memory_type(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    check_vk(vkAllocateMemory(dev.device, &alloc, nullptr, &memory_), "vkAllocateMemory (image)");
    check_vk(vkBindImageMemory(dev.device, image_, memory_, 0), "vkBindImageMemory");
    VkImageViewCreateInfo vinfo{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vinfo.image = image_;
    vinfo.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vinfo.format = format;
    vinfo.subresourceRange = {aspect, 0, 1, 0, 1};
    check_vk(vkCreateImageView(dev.device, &vinfo, nullptr, &view_), "vkCreateImageView");
  } catch (...) {
    reset();
    throw;
  }
}

GpuImage& GpuImage::operator=(GpuImage&& o) noexcept {
  if (this != &o) {
    reset();
    std::swap(dev_, o.dev_);
    std::swap(image_, o.image_);
    std::swap(memory_, o.memory_);
    std::swap(view_, o.view_);
  }
  return *this;
}

void GpuImage::reset() {
  if (!dev_) return;
  if (view_) vkDestroyImageView(dev_->device, view_, nullptr);
  if (image_) vkDestroyImage(dev_->device, image_, nullptr);
  if (memory_) vkFreeMemory(dev_->device, memory_, nullptr);
  view_ = VK_NULL_HANDLE;
  image_ = VK_NULL_HANDLE;
  memory_ = VK_NULL_HANDLE;
  dev_ = nullptr;
}

void create_submit_objects(Device::Impl& dev, VkCommandPool& pool, VkCommandBuffer& cmd, VkFence& fence,
                           const char* what) {
  const std::string suffix(what);
  VkCommandPoolCreateInfo cp{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  cp.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  cp.queueFamilyIndex = dev.queue_family;
  check_vk(vkCreateCommandPool(dev.device, &cp, nullptr, &pool), ("vkCreateCommandPool" + suffix).c_str());
  VkCommandBufferAllocateInfo ca{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  ca.commandPool = pool;
  ca.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  ca.commandBufferCount = 1;
  check_vk(vkAllocateCommandBuffers(dev.device, &ca, &cmd), ("vkAllocateCommandBuffers" + suffix).c_str());
  VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  check_vk(vkCreateFence(dev.device, &fi, nullptr, &fence), ("vkCreateFence" + suffix).c_str());
}

void create_single_set(VkDevice device, VkDescriptorType type, std::uint32_t count, VkDescriptorSetLayout layout,
                       VkDescriptorPool& pool, VkDescriptorSet& set) {
  VkDescriptorPoolSize size{type, count};
  VkDescriptorPoolCreateInfo dp{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  dp.maxSets = 1;
  dp.poolSizeCount = 1;
  dp.pPoolSizes = &size;
  check_vk(vkCreateDescriptorPool(device, &dp, nullptr, &pool), "vkCreateDescriptorPool");
  VkDescriptorSetAllocateInfo da{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  da.descriptorPool = pool;
  da.descriptorSetCount = 1;
  da.pSetLayouts = &layout;
  check_vk(vkAllocateDescriptorSets(device, &da, &set), "vkAllocateDescriptorSets");
}

bool grow_buffer(Device::Impl& dev, GpuBuffer& buffer, VkDeviceSize bytes, VkBufferUsageFlags usage) {
  if (bytes <= buffer.size()) return false;
  VkDeviceSize capacity = std::max<VkDeviceSize>(buffer.size() * 2, 64 * 1024);
  while (capacity < bytes) capacity *= 2;
  buffer = GpuBuffer(dev, capacity, usage, true);
  return true;
}

VkResult create_pipeline(VkDevice device, const PipelineDesc& desc, VkPipeline& out) {
  VkPipelineShaderStageCreateInfo stages[2]{};
  stages[0].sType = stages[1].sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
  stages[0].module = desc.vertex;
  stages[0].pName = "main";
  stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
  stages[1].module = desc.fragment;
  stages[1].pName = "main";
  stages[1].pSpecializationInfo = desc.fragment_specialization;
  const VkPipelineVertexInputStateCreateInfo no_input{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  vp.viewportCount = 1;
  vp.scissorCount = 1;
  VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  rs.polygonMode = VK_POLYGON_MODE_FILL;
  rs.cullMode = VK_CULL_MODE_NONE;  // lattices fold cells over; meshes are two-sided
  rs.frontFace = desc.front_face;
  rs.lineWidth = 1.f;
  VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
  VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  ds.depthTestEnable = desc.depth_test ? VK_TRUE : VK_FALSE;
  ds.depthWriteEnable = desc.depth_test ? VK_TRUE : VK_FALSE;
  ds.depthCompareOp = VK_COMPARE_OP_LESS;
  VkPipelineColorBlendAttachmentState blend{};
  blend.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT |
                         VK_COLOR_COMPONENT_A_BIT;
  if (desc.blend) {
    blend.blendEnable = VK_TRUE;
    blend.srcColorBlendFactor = VK_BLEND_FACTOR_ONE;
    blend.dstColorBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
    blend.colorBlendOp = VK_BLEND_OP_ADD;
    blend.srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
    blend.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
    blend.alphaBlendOp = VK_BLEND_OP_ADD;
  }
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
  info.pVertexInputState = desc.vertex_input ? desc.vertex_input : &no_input;
  info.pInputAssemblyState = &ia;
  info.pViewportState = &vp;
  info.pRasterizationState = &rs;
  info.pMultisampleState = &ms;
  info.pDepthStencilState = &ds;
  info.pColorBlendState = &cb;
  info.pDynamicState = &dy;
  info.layout = desc.layout;
  info.renderPass = desc.render_pass;
  return vkCreateGraphicsPipelines(device, VK_NULL_HANDLE, 1, &info, nullptr, &out);
}

}  // namespace toonamp::render
