#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "vk_device.h"

namespace toonamp::render {

namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

std::atomic<std::uint32_t> g_process_messages{0};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

const char* type_name(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete GPU";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated GPU";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual GPU";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "CPU";
    default: return "other";
  }
}

// Real GPUs first, software last (lavapipe only when there is no GPU).
int type_rank(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 4;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 3;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 1;
    default: return 0;
  }
}

VKAPI_ATTR VkBool32 VKAPI_CALL on_debug_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                               VkDebugUtilsMessageTypeFlagsEXT,
                                               const VkDebugUtilsMessengerCallbackDataEXT* data,
                                               void* user) {
  auto* impl = static_cast<Device::Impl*>(user);
  impl->messages.fetch_add(1);
  g_process_messages.fetch_add(1);
  const char* level = (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) ? "error" : "warning";
  std::fprintf(stderr, "toonamp: Vulkan validation %s: %s\n", level,
               data && data->pMessage ? data->pMessage : "(no message)");
  return VK_FALSE;
}

VkDebugUtilsMessengerCreateInfoEXT messenger_info(Device::Impl* impl) {
  VkDebugUtilsMessengerCreateInfoEXT info{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
  info.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                     VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  info.pfnUserCallback = on_debug_message;
  info.pUserData = impl;
  return info;
}

bool has_layer(const char* name) {
  std::uint32_t n = 0;
  vkEnumerateInstanceLayerProperties(&n, nullptr);
  std::vector<VkLayerProperties> layers(n);
  vkEnumerateInstanceLayerProperties(&n, layers.data());
  for (const auto& l : layers)
    if (std::strcmp(l.layerName, name) == 0) return true;
  return false;
}

bool has_instance_extension(const char* name, const char* layer = nullptr) {
  std::uint32_t n = 0;
  vkEnumerateInstanceExtensionProperties(layer, &n, nullptr);
  std::vector<VkExtensionProperties> exts(n);
  vkEnumerateInstanceExtensionProperties(layer, &n, exts.data());
  for (const auto& e : exts)
    if (std::strcmp(e.extensionName, name) == 0) return true;
  return false;
}

struct Candidate {
  VkPhysicalDevice physical = VK_NULL_HANDLE;
  VkPhysicalDeviceProperties properties{};
  std::uint32_t queue_family = 0;
  std::string unusable;  // why it cannot draw for us; empty when it can
};

bool has_device_extension(VkPhysicalDevice physical, const char* name) {
  std::uint32_t n = 0;
  vkEnumerateDeviceExtensionProperties(physical, nullptr, &n, nullptr);
  std::vector<VkExtensionProperties> exts(n);
  vkEnumerateDeviceExtensionProperties(physical, nullptr, &n, exts.data());
  for (const auto& e : exts)
    if (std::strcmp(e.extensionName, name) == 0) return true;
  return false;
}

Candidate inspect(VkPhysicalDevice physical) {
  Candidate c;
  c.physical = physical;
  vkGetPhysicalDeviceProperties(physical, &c.properties);
  if (c.properties.apiVersion < VK_API_VERSION_1_2) {
    c.unusable = "supports Vulkan " + std::to_string(VK_API_VERSION_MAJOR(c.properties.apiVersion)) + "." +
                 std::to_string(VK_API_VERSION_MINOR(c.properties.apiVersion)) + ", toonamp needs 1.2";
    return c;
  }
  std::uint32_t n = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(physical, &n, nullptr);
  std::vector<VkQueueFamilyProperties> families(n);
  vkGetPhysicalDeviceQueueFamilyProperties(physical, &n, families.data());
  bool found = false;
  for (std::uint32_t i = 0; i < n && !found; ++i)
    if (families[i].queueFlags & VK_QUEUE_GRAPHICS_BIT) {
      c.queue_family = i;
      found = true;
    }
  if (!found) {
    c.unusable = "has no graphics queue";
    return c;
  }
  VkFormatProperties color{}, depth{};
  vkGetPhysicalDeviceFormatProperties(physical, VK_FORMAT_R8G8B8A8_UNORM, &color);
  vkGetPhysicalDeviceFormatProperties(physical, VK_FORMAT_D32_SFLOAT, &depth);
  if (!(color.optimalTilingFeatures & VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BLEND_BIT))
    c.unusable = "cannot blend into R8G8B8A8_UNORM";
  else if (!(depth.optimalTilingFeatures & VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT))
    c.unusable = "has no D32_SFLOAT depth attachment";
  return c;
}

bool env_flag(const char* name) {
  const char* v = std::getenv(name);
  return v && *v && std::strcmp(v, "0") != 0 && lower(v) != "false" && lower(v) != "off";
}

}  // namespace

const char* vk_result_name(VkResult result) {
  switch (result) {
#define TOONAMP_CASE(x) \
  case x: return #x;
    TOONAMP_CASE(VK_SUCCESS)
    TOONAMP_CASE(VK_NOT_READY)
    TOONAMP_CASE(VK_TIMEOUT)
    TOONAMP_CASE(VK_INCOMPLETE)
    TOONAMP_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
    TOONAMP_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    TOONAMP_CASE(VK_ERROR_INITIALIZATION_FAILED)
    TOONAMP_CASE(VK_ERROR_DEVICE_LOST)
    TOONAMP_CASE(VK_ERROR_MEMORY_MAP_FAILED)
    TOONAMP_CASE(VK_ERROR_LAYER_NOT_PRESENT)
    TOONAMP_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
    TOONAMP_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
    TOONAMP_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
    TOONAMP_CASE(VK_ERROR_TOO_MANY_OBJECTS)
    TOONAMP_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
    TOONAMP_CASE(VK_ERROR_OUT_OF_POOL_MEMORY)
#undef TOONAMP_CASE
    default: return "VkResult error";
  }
}

void check_vk(VkResult result, const char* what) {
  if (result != VK_SUCCESS)
    throw Error(std::string("Vulkan: ") + what + " failed: " + vk_result_name(result) + " (" +
                std::to_string(int(result)) + ")");
}

std::uint32_t Device::Impl::memory_type(std::uint32_t type_bits, VkMemoryPropertyFlags required,
                                        VkMemoryPropertyFlags preferred) const {
  for (int pass = 0; pass < 2; ++pass) {
    const VkMemoryPropertyFlags want = pass == 0 ? (required | preferred) : required;
    for (std::uint32_t i = 0; i < memory.memoryTypeCount; ++i)
      if ((type_bits & (1u << i)) && (memory.memoryTypes[i].propertyFlags & want) == want) return i;
  }
  throw Error("Vulkan: no memory type with the properties needed (flags " + std::to_string(required) + ")");
}

Device::Impl::~Impl() {
  if (device) {
    vkDeviceWaitIdle(device);
    vkDestroyDevice(device, nullptr);
  }
  if (messenger) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy) destroy(instance, messenger, nullptr);
  }
  if (instance) vkDestroyInstance(instance, nullptr);
}

DeviceOptions DeviceOptions::from_environment() {
  DeviceOptions o;
  if (const char* d = std::getenv("TOONAMP_DEVICE")) o.device_filter = d;
  o.validation = env_flag("TOONAMP_VALIDATION");
  return o;
}

Device::Device(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Device::~Device() = default;

std::unique_ptr<Device> Device::create(const DeviceOptions& options) {
  auto impl = std::make_unique<Impl>();
  impl->validation = options.validation;

  std::vector<const char*> layers, extensions;
  if (options.validation) {
    if (!has_layer(kValidationLayer))
      throw Error(std::string("validation was asked for (TOONAMP_VALIDATION=1) but the Vulkan layer ") +
                  kValidationLayer +
                  " is not installed: install the Debian package 'vulkan-validationlayers', or unset "
                  "TOONAMP_VALIDATION");
    layers.push_back(kValidationLayer);
    if (!has_instance_extension(VK_EXT_DEBUG_UTILS_EXTENSION_NAME) &&
        !has_instance_extension(VK_EXT_DEBUG_UTILS_EXTENSION_NAME, kValidationLayer))
      throw Error("validation was asked for but the Vulkan loader offers no VK_EXT_debug_utils");
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  }
  for (const std::string& e : options.instance_extensions) {
    if (!has_instance_extension(e.c_str()))
      throw Error("the window system needs the Vulkan instance extension " + e + ", which the Vulkan loader does not offer");
    extensions.push_back(e.c_str());
  }
  const bool portability = has_instance_extension(VK_KHR_PORTABILITY_ENUMERATION_EXTENSION_NAME);
  if (portability) extensions.push_back(VK_KHR_PORTABILITY_ENUMERATION_EXTENSION_NAME);

  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "toonamp";
  app.pEngineName = "toonamp";
  app.apiVersion = VK_API_VERSION_1_2;

  VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  info.pApplicationInfo = &app;
  info.enabledLayerCount = std::uint32_t(layers.size());
  info.ppEnabledLayerNames = layers.data();
  info.enabledExtensionCount = std::uint32_t(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  if (portability) info.flags |= VK_INSTANCE_CREATE_ENUMERATE_PORTABILITY_BIT_KHR;
  // Messages sent while the instance itself is created or destroyed reach the callback too.
  VkDebugUtilsMessengerCreateInfoEXT messenger = messenger_info(impl.get());
  if (options.validation) info.pNext = &messenger;

  const VkResult created = vkCreateInstance(&info, nullptr, &impl->instance);
  if (created == VK_ERROR_INCOMPATIBLE_DRIVER || created == VK_ERROR_INITIALIZATION_FAILED)
    throw Error(std::string("no Vulkan device: the Vulkan loader found no driver (") + vk_result_name(created) +
                "); for the CPU renderer install the Debian package 'mesa-vulkan-drivers' (lavapipe)");
  check_vk(created, "vkCreateInstance");

  if (options.validation) {
    auto create_messenger = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(impl->instance, "vkCreateDebugUtilsMessengerEXT"));
    if (!create_messenger) throw Error("Vulkan: vkCreateDebugUtilsMessengerEXT is missing");
    check_vk(create_messenger(impl->instance, &messenger, nullptr, &impl->messenger),
             "vkCreateDebugUtilsMessengerEXT");
  }

  std::uint32_t count = 0;
  check_vk(vkEnumeratePhysicalDevices(impl->instance, &count, nullptr), "vkEnumeratePhysicalDevices");
  std::vector<VkPhysicalDevice> physicals(count);
  check_vk(vkEnumeratePhysicalDevices(impl->instance, &count, physicals.data()), "vkEnumeratePhysicalDevices");
  if (count == 0)
    throw Error("no Vulkan device: the Vulkan driver lists no device; for the CPU renderer install the "
                "Debian package 'mesa-vulkan-drivers' (lavapipe)");

  std::vector<Candidate> candidates;
  for (VkPhysicalDevice p : physicals) {
    candidates.push_back(inspect(p));
    if (options.swapchain && candidates.back().unusable.empty() && !has_device_extension(p, VK_KHR_SWAPCHAIN_EXTENSION_NAME))
      candidates.back().unusable = "has no VK_KHR_swapchain (cannot present to a window)";
  }
  std::string listing;
  for (const auto& c : candidates) {
    listing += "\n  ";
    listing += c.properties.deviceName;
    listing += std::string(" (") + type_name(c.properties.deviceType) + ")";
    if (!c.unusable.empty()) listing += ": unusable, " + c.unusable;
  }

  const std::string filter = lower(options.device_filter);
  const Candidate* best = nullptr;
  for (const auto& c : candidates) {
    if (!c.unusable.empty()) continue;
    if (!filter.empty() && lower(c.properties.deviceName).find(filter) == std::string::npos) continue;
    if (!best || type_rank(c.properties.deviceType) > type_rank(best->properties.deviceType)) best = &c;
  }
  if (!best) {
    if (!filter.empty())
      throw Error("no usable Vulkan device matches TOONAMP_DEVICE=\"" + options.device_filter +
                  "\"; the devices are:" + listing);
    throw Error("no usable Vulkan device; the devices are:" + listing);
  }

  impl->physical = best->physical;
  impl->properties = best->properties;
  impl->queue_family = best->queue_family;
  vkGetPhysicalDeviceMemoryProperties(impl->physical, &impl->memory);

  const float priority = 1.f;
  VkDeviceQueueCreateInfo queue{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  queue.queueFamilyIndex = impl->queue_family;
  queue.queueCount = 1;
  queue.pQueuePriorities = &priority;
  VkDeviceCreateInfo dinfo{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  dinfo.queueCreateInfoCount = 1;
  dinfo.pQueueCreateInfos = &queue;
  const char* swapchain_extension = VK_KHR_SWAPCHAIN_EXTENSION_NAME;
  if (options.swapchain) {
    dinfo.enabledExtensionCount = 1;
    dinfo.ppEnabledExtensionNames = &swapchain_extension;
  }
  check_vk(vkCreateDevice(impl->physical, &dinfo, nullptr, &impl->device), "vkCreateDevice");
  vkGetDeviceQueue(impl->device, impl->queue_family, 0, &impl->queue);
  return std::unique_ptr<Device>(new Device(std::move(impl)));
}

std::string Device::name() const { return impl_->properties.deviceName; }
bool Device::is_cpu() const { return impl_->properties.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU; }
bool Device::validation_enabled() const { return impl_->validation; }
std::uint32_t Device::validation_messages() const { return impl_->messages.load(); }
std::uint32_t validation_messages_in_process() { return g_process_messages.load(); }

}  // namespace toonamp::render
