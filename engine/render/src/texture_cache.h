#pragma once
// Textures on the GPU for the sprite and mesh pipelines (not a public header): an Image is
// premultiplied, uploaded once and kept across frames, keyed by its address and a hash of its
// pixels (so an Image changed or freed and reallocated at the same address is uploaded again).
// Each texture has its own descriptor set (binding 0: combined image sampler, linear filter)
// in set_layout().

#include <cstdint>
#include <memory>
#include <vector>

#include "gpu_resources.h"
#include "toonamp/render/image.h"
#include "vk_device.h"

namespace toonamp::render {

class TextureCache {
 public:
  // `address`: how coordinates outside [0, 1] are treated (sprites clamp, glTF meshes repeat).
  explicit TextureCache(Device::Impl& dev, VkSamplerAddressMode address = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);
  ~TextureCache();
  TextureCache(const TextureCache&) = delete;
  TextureCache& operator=(const TextureCache&) = delete;

  VkDescriptorSetLayout set_layout() const { return set_layout_; }

  // The descriptor set of `image`, uploading it first when it is new or changed. A null image
  // is a 1x1 opaque white texture. Throws Error for an image whose rgba size does not match its
  // size, or larger than the device takes. Waits for the upload (a queue submission).
  VkDescriptorSet get(const Image* image);

  // Call once per frame: textures not used in the last `keep_frames` frames are freed. Only
  // while the GPU is idle (the renderer waits for every frame).
  void end_frame(std::uint32_t keep_frames = 16);

  std::size_t size() const { return entries_.size(); }
  std::uint64_t uploads() const { return uploads_; }

 private:
  struct Entry {
    const Image* image = nullptr;
    std::uint32_t width = 0, height = 0;
    std::uint64_t hash = 0;
    std::uint64_t last_used = 0;
    GpuImage texture;
    VkDescriptorPool pool = VK_NULL_HANDLE;
    VkDescriptorSet set = VK_NULL_HANDLE;
  };
  void upload(Entry& e, const Image& image);
  void destroy(Entry& e);
  void release();

  Device::Impl& dev_;
  VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
  VkSampler sampler_ = VK_NULL_HANDLE;
  VkCommandPool command_pool_ = VK_NULL_HANDLE;
  VkCommandBuffer cmd_ = VK_NULL_HANDLE;
  VkFence fence_ = VK_NULL_HANDLE;
  std::vector<std::unique_ptr<Entry>> entries_;
  Image white_;
  std::uint64_t frame_ = 1;
  std::uint64_t uploads_ = 0;
};

// FNV-1a over the pixels, 8 bytes at a time: cheap next to an upload (64 KiB in ~20 µs).
std::uint64_t hash_pixels(const Image& image);

}  // namespace toonamp::render
