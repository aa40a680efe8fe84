#include "texture_cache.h"

#include <algorithm>
#include <cstring>
#include <string>

namespace toonamp::render {

std::uint64_t hash_pixels(const Image& image) {
  std::uint64_t h = 1469598103934665603ull ^ (std::uint64_t(image.width) << 32 | image.height);
  const std::uint8_t* p = image.rgba.data();
  const std::size_t n = image.rgba.size();
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    std::uint64_t w;
    std::memcpy(&w, p + i, 8);
    h = (h ^ w) * 1099511628211ull;
  }
  for (; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

TextureCache::TextureCache(Device::Impl& dev, VkSamplerAddressMode address) : dev_(dev) {
  white_ = Image{1, 1, {255, 255, 255, 255}};
  VkDevice d = dev_.device;
  try {
    VkDescriptorSetLayoutBinding binding{};
    binding.binding = 0;
    binding.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    binding.descriptorCount = 1;
    binding.stageFlags = VK_SHADER_STAGE_FRAGMENT_BIT;
    VkDescriptorSetLayoutCreateInfo sl{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    sl.bindingCount = 1;
    sl.pBindings = &binding;
    check_vk(vkCreateDescriptorSetLayout(d, &sl, nullptr, &set_layout_), "vkCreateDescriptorSetLayout");

    VkSamplerCreateInfo si{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    si.magFilter = VK_FILTER_LINEAR;
    si.minFilter = VK_FILTER_LINEAR;
    si.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
    si.addressModeU = si.addressModeV = si.addressModeW = address;
    si.maxLod = 0.f;
    check_vk(vkCreateSampler(d, &si, nullptr, &sampler_), "vkCreateSampler");

    create_submit_objects(dev_, command_pool_, cmd_, fence_);
  } catch (...) {
    release();
    throw;
  }
}

TextureCache::~TextureCache() { release(); }

void TextureCache::release() {
  VkDevice d = dev_.device;
  vkDeviceWaitIdle(d);
  for (auto& e : entries_) destroy(*e);
  entries_.clear();
  if (fence_) vkDestroyFence(d, fence_, nullptr);
  if (command_pool_) vkDestroyCommandPool(d, command_pool_, nullptr);
  if (sampler_) vkDestroySampler(d, sampler_, nullptr);
  if (set_layout_) vkDestroyDescriptorSetLayout(d, set_layout_, nullptr);
  fence_ = VK_NULL_HANDLE;
  command_pool_ = VK_NULL_HANDLE;
  sampler_ = VK_NULL_HANDLE;
  set_layout_ = VK_NULL_HANDLE;
}

void TextureCache::destroy(Entry& e) {
  if (e.pool) vkDestroyDescriptorPool(dev_.device, e.pool, nullptr);  // frees its set
  e.pool = VK_NULL_HANDLE;
  e.set = VK_NULL_HANDLE;
  e.texture.reset();
}

VkDescriptorSet TextureCache::get(const Image* image) {
  const Image& img = image ? *image : white_;
  if (img.width == 0 || img.height == 0 || img.rgba.size() != std::size_t(img.width) * img.height * 4)
    throw Error("render: a texture of " + std::to_string(img.width) + "x" + std::to_string(img.height) + " with " +
                std::to_string(img.rgba.size()) + " bytes of RGBA (needs width * height * 4, at least 1x1)");
  const std::uint32_t limit = dev_.properties.limits.maxImageDimension2D;
  if (img.width > limit || img.height > limit)
    throw Error("render: a texture of " + std::to_string(img.width) + "x" + std::to_string(img.height) +
                " is larger than this device takes (" + std::to_string(limit) + " a side)");
  const std::uint64_t h = hash_pixels(img);
  for (auto& e : entries_)
    if (e->image == &img && e->width == img.width && e->height == img.height && e->hash == h) {
      e->last_used = frame_;
      return e->set;
    }
  auto e = std::make_unique<Entry>();
  e->image = &img;
  e->width = img.width;
  e->height = img.height;
  e->hash = h;
  e->last_used = frame_;
  try {
    upload(*e, img);
  } catch (...) {
    destroy(*e);
    throw;
  }
  entries_.push_back(std::move(e));
  ++uploads_;
  return entries_.back()->set;
}

void TextureCache::end_frame(std::uint32_t keep_frames) {
  for (auto& e : entries_)
    if (frame_ - e->last_used >= keep_frames) destroy(*e);
  std::erase_if(entries_, [](const std::unique_ptr<Entry>& e) { return e->set == VK_NULL_HANDLE; });
  ++frame_;
}

void TextureCache::upload(Entry& e, const Image& image) {
  VkDevice d = dev_.device;
  const std::size_t bytes = image.rgba.size();
  GpuBuffer staging(dev_, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true);
  // Premultiply (straight sRGB-encoded in, premultiplied out, as the target stores colour).
  auto* dst = static_cast<std::uint8_t*>(staging.mapped());
  const std::uint8_t* src = image.rgba.data();
  for (std::size_t i = 0; i < bytes; i += 4) {
    const unsigned a = src[i + 3];
    for (int c = 0; c < 3; ++c) dst[i + c] = std::uint8_t((src[i + c] * a + 127) / 255);
    dst[i + 3] = std::uint8_t(a);
  }
  e.texture = GpuImage(dev_, image.width, image.height, VK_FORMAT_R8G8B8A8_UNORM,
                       VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT, VK_IMAGE_ASPECT_COLOR_BIT);

  check_vk(vkResetCommandBuffer(cmd_, 0), "vkResetCommandBuffer");
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  check_vk(vkBeginCommandBuffer(cmd_, &begin), "vkBeginCommandBuffer");
  VkImageMemoryBarrier to_dst{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
  to_dst.srcAccessMask = 0;
  to_dst.dstAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
  to_dst.oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  to_dst.newLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
  to_dst.srcQueueFamilyIndex = to_dst.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  to_dst.image = e.texture.image();
  to_dst.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  vkCmdPipelineBarrier(cmd_, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0, nullptr, 0,
                       nullptr, 1, &to_dst);
  VkBufferImageCopy copy{};
  copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  copy.imageExtent = {image.width, image.height, 1};
  vkCmdCopyBufferToImage(cmd_, staging.buffer(), e.texture.image(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
  VkImageMemoryBarrier to_read = to_dst;
  to_read.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
  to_read.dstAccessMask = VK_ACCESS_SHADER_READ_BIT;
  to_read.oldLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
  to_read.newLayout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
  vkCmdPipelineBarrier(cmd_, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT, 0, 0, nullptr, 0,
                       nullptr, 1, &to_read);
  check_vk(vkEndCommandBuffer(cmd_), "vkEndCommandBuffer");
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &cmd_;
  check_vk(vkQueueSubmit(dev_.queue, 1, &submit, fence_), "vkQueueSubmit");
  check_vk(vkWaitForFences(d, 1, &fence_, VK_TRUE, UINT64_MAX), "vkWaitForFences");
  check_vk(vkResetFences(d, 1, &fence_), "vkResetFences");

  create_single_set(d, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, set_layout_, e.pool, e.set);
  VkDescriptorImageInfo info{sampler_, e.texture.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
  VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
  w.dstSet = e.set;
  w.dstBinding = 0;
  w.descriptorCount = 1;
  w.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  w.pImageInfo = &info;
  vkUpdateDescriptorSets(d, 1, &w, 0, nullptr);
}

}  // namespace toonamp::render
