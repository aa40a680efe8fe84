#pragma once
// The Vulkan device everything in toonamp::render draws with (docs/ARCHITECTURE.md, Renderer).
//
// Picking: a real GPU (discrete, then integrated, then virtual) when there is one, else a CPU
// implementation (lavapipe). TOONAMP_DEVICE=<substring> picks by name instead. With
// TOONAMP_VALIDATION=1 the Khronos validation layer runs, and every message it sends is printed
// to stderr and counted: tests assert the count is zero.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace toonamp::render {

struct DeviceOptions {
  std::string device_filter;  // case-insensitive substring of the device name; "" = best device
  bool validation = false;    // VK_LAYER_KHRONOS_validation + a VK_EXT_debug_utils messenger
  // For a window (render/swapchain.h): the instance extensions its surface needs (e.g.
  // glfwGetRequiredInstanceExtensions), and swapchain = true to require and enable
  // VK_KHR_swapchain on the device. Empty/false: offscreen only, as before.
  std::vector<std::string> instance_extensions;
  bool swapchain = false;
  // TOONAMP_DEVICE -> device_filter, TOONAMP_VALIDATION=1 -> validation.
  static DeviceOptions from_environment();
};

class Device {
 public:
  // Creates the instance and the logical device. Throws Error with a message a user can act
  // on: no Vulkan driver, no device matching the filter (listing the devices there are), the
  // validation layer asked for but not installed, a device too old (needs Vulkan 1.2).
  static std::unique_ptr<Device> create(const DeviceOptions& options = DeviceOptions::from_environment());
  ~Device();
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;

  std::string name() const;
  bool is_cpu() const;                      // a software rasteriser such as lavapipe
  bool validation_enabled() const;
  std::uint32_t validation_messages() const;  // warnings and errors so far, each also on stderr

  struct Impl;  // the Vulkan handles; defined in src/vk_device.h for the renderer's sources
  Impl& impl() const { return *impl_; }

 private:
  explicit Device(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Validation messages of every Device this process created, destroyed ones included: the
// layer reports leaked Vulkan objects while a device is destroyed, after its own counter is
// gone, so a leak test reads this one.
std::uint32_t validation_messages_in_process();

}  // namespace toonamp::render
