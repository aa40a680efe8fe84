#pragma once
// The Vulkan side of Device, shared by the renderer's sources (not a public header).

#include <vulkan/vulkan.h>

#include <atomic>
#include <cstdint>
#include <string>

#include "toonamp/render/device.h"
#include "toonamp/render/error.h"

namespace toonamp::render {

struct Device::Impl {
  VkInstance instance = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
  VkPhysicalDevice physical = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  VkQueue queue = VK_NULL_HANDLE;
  std::uint32_t queue_family = 0;
  VkPhysicalDeviceProperties properties{};
  VkPhysicalDeviceMemoryProperties memory{};
  bool validation = false;
  std::atomic<std::uint32_t> messages{0};

  Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  ~Impl();

  // A memory type index allowed by `type_bits` with all of `required`, preferring one that
  // also has `preferred`. Throws Error when there is none.
  std::uint32_t memory_type(std::uint32_t type_bits, VkMemoryPropertyFlags required,
                            VkMemoryPropertyFlags preferred = 0) const;
};

// Throws Error("<what>: <VkResult name>") unless result is VK_SUCCESS.
void check_vk(VkResult result, const char* what);
const char* vk_result_name(VkResult result);

}  // namespace toonamp::render
