#include "toonamp/render/swapchain.h"

#include <backends/imgui_impl_vulkan.h>
#include <imgui.h>

#include <algorithm>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <thread>
#include <vector>

#include "gpu_resources.h"
#include "vk_device.h"

namespace toonamp::render {

namespace {

// The stroke renderer's target format (stroke_renderer.cpp): sRGB-encoded values in UNORM.
constexpr VkFormat kCanvasFormat = VK_FORMAT_R8G8B8A8_UNORM;

const char* present_mode_name(VkPresentModeKHR mode) {
  switch (mode) {
    case VK_PRESENT_MODE_IMMEDIATE_KHR: return "IMMEDIATE";
    case VK_PRESENT_MODE_MAILBOX_KHR: return "MAILBOX";
    case VK_PRESENT_MODE_FIFO_KHR: return "FIFO";
    case VK_PRESENT_MODE_FIFO_RELAXED_KHR: return "FIFO_RELAXED";
    default: return "other";
  }
}

void check_imgui_vk(VkResult result) {
  if (result < 0) throw Error(std::string("Vulkan (Dear ImGui backend) failed: ") + vk_result_name(result));
}

void image_barrier(VkCommandBuffer cmd, VkImage image, VkImageLayout from, VkImageLayout to, VkPipelineStageFlags src_stage,
                   VkAccessFlags src_access, VkPipelineStageFlags dst_stage, VkAccessFlags dst_access) {
  VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
  b.srcAccessMask = src_access;
  b.dstAccessMask = dst_access;
  b.oldLayout = from;
  b.newLayout = to;
  b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.image = image;
  b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  vkCmdPipelineBarrier(cmd, src_stage, dst_stage, 0, 0, nullptr, 0, nullptr, 1, &b);
}

}  // namespace

struct Swapchain::Impl {
  Device::Impl& dev;
  SwapchainOptions options;
  VkSurfaceKHR surface = VK_NULL_HANDLE;
  VkSurfaceFormatKHR surface_format{};
  VkPresentModeKHR present_mode = VK_PRESENT_MODE_FIFO_KHR;
  VkImageUsageFlags usage = 0;
  VkSwapchainKHR swapchain = VK_NULL_HANDLE;
  VkExtent2D extent{0, 0};
  std::uint32_t min_image_count = 2;
  std::vector<VkImage> images;
  std::vector<VkImageView> views;
  std::vector<VkFramebuffer> framebuffers;
  std::vector<VkSemaphore> rendered;  // per swapchain image: its frame is drawn, present may go
  VkSemaphore acquired = VK_NULL_HANDLE;
  VkRenderPass ui_pass = VK_NULL_HANDLE;  // loads the canvas, draws ImGui, ends in PRESENT_SRC
  VkCommandPool pool = VK_NULL_HANDLE;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  VkFence fence = VK_NULL_HANDLE;  // the last submitted frame
  bool fence_pending = false;
  VkDescriptorPool imgui_pool = VK_NULL_HANDLE;
  bool imgui = false;
  bool stale = false;  // the swapchain must be recreated before the next frame
  bool in_frame = false, canvas_drawn = false;
  std::uint32_t index = 0;
  std::uint32_t made = 0;
  std::uint32_t asked_w = 0, asked_h = 0;  // the framebuffer size the swapchain was made for
  GpuBuffer capture;

  // Presenting waits for the frame's rendering and then, on a software device, writes the
  // whole frame into the window system (xcb_put_image: 3.7 MB at 1280x720): milliseconds in
  // which the next frame's UI and simulation can run. So a worker thread presents, and what
  // uses the queue or the swapchain again (begin_frame, wait_idle, submits, the destructor)
  // joins it first: the queue and the swapchain are never used from two threads at once.
  std::thread presenter;
  std::mutex present_mutex;
  std::condition_variable present_cv;
  bool present_queued = false, present_quit = false;
  std::uint32_t present_index = 0;
  VkResult present_result = VK_SUCCESS;

  Impl(Device::Impl& d, SwapchainOptions o) : dev(d), options(o) {}
  ~Impl();
  VkResult present_now(std::uint32_t image);
  void present(std::uint32_t image);  // on the worker (options.present_thread) or here
  void join_present();                // waits for a present in flight and takes its result
  void choose_formats();
  void create_objects();
  void destroy_swapchain_objects();
  // (Re)creates the swapchain for the window's size now; false when it is zero (minimised).
  bool recreate(std::uint32_t width, std::uint32_t height);
  void wait_previous();
  void submit_one_time(const std::function<void(VkCommandBuffer)>& record);
};

Swapchain::Impl::~Impl() {
  VkDevice d = dev.device;
  try {
    join_present();
  } catch (const Error&) {
    // The window is going away: a failed last present changes nothing.
  }
  if (presenter.joinable()) {
    {
      std::lock_guard lock(present_mutex);
      present_quit = true;
    }
    present_cv.notify_all();
    presenter.join();
  }
  vkDeviceWaitIdle(d);
  if (imgui) ImGui_ImplVulkan_Shutdown();
  if (imgui_pool) vkDestroyDescriptorPool(d, imgui_pool, nullptr);
  destroy_swapchain_objects();
  if (swapchain) vkDestroySwapchainKHR(d, swapchain, nullptr);
  if (acquired) vkDestroySemaphore(d, acquired, nullptr);
  if (fence) vkDestroyFence(d, fence, nullptr);
  if (pool) vkDestroyCommandPool(d, pool, nullptr);
  if (ui_pass) vkDestroyRenderPass(d, ui_pass, nullptr);
  if (surface) vkDestroySurfaceKHR(dev.instance, surface, nullptr);
}

void Swapchain::Impl::choose_formats() {
  VkBool32 supported = VK_FALSE;
  check_vk(vkGetPhysicalDeviceSurfaceSupportKHR(dev.physical, dev.queue_family, surface, &supported),
           "vkGetPhysicalDeviceSurfaceSupportKHR");
  if (!supported)
    throw Error(std::string("the Vulkan device ") + dev.properties.deviceName +
                " cannot present to this window (its graphics queue has no present support)");

  std::uint32_t n = 0;
  check_vk(vkGetPhysicalDeviceSurfaceFormatsKHR(dev.physical, surface, &n, nullptr), "vkGetPhysicalDeviceSurfaceFormatsKHR");
  std::vector<VkSurfaceFormatKHR> formats(n);
  check_vk(vkGetPhysicalDeviceSurfaceFormatsKHR(dev.physical, surface, &n, formats.data()),
           "vkGetPhysicalDeviceSurfaceFormatsKHR");
  // UNORM, not SRGB: the canvas and ImGui's colours are already sRGB-encoded values.
  const VkFormat wanted[] = {VK_FORMAT_B8G8R8A8_UNORM, VK_FORMAT_R8G8B8A8_UNORM};
  bool found = false;
  for (VkFormat w : wanted) {
    for (const auto& f : formats)
      if (f.format == w && f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR) {
        surface_format = f;
        found = true;
        break;
      }
    if (found) break;
  }
  if (!found) throw Error("the window's Vulkan surface offers no B8G8R8A8_UNORM or R8G8B8A8_UNORM format");

  if (surface_format.format != kCanvasFormat) {
    VkFormatProperties src{}, dst{};
    vkGetPhysicalDeviceFormatProperties(dev.physical, kCanvasFormat, &src);
    vkGetPhysicalDeviceFormatProperties(dev.physical, surface_format.format, &dst);
    if (!(src.optimalTilingFeatures & VK_FORMAT_FEATURE_BLIT_SRC_BIT) ||
        !(dst.optimalTilingFeatures & VK_FORMAT_FEATURE_BLIT_DST_BIT))
      throw Error("the Vulkan device cannot blit the canvas into the window's format");
  }

  std::uint32_t m = 0;
  check_vk(vkGetPhysicalDeviceSurfacePresentModesKHR(dev.physical, surface, &m, nullptr),
           "vkGetPhysicalDeviceSurfacePresentModesKHR");
  std::vector<VkPresentModeKHR> modes(m);
  check_vk(vkGetPhysicalDeviceSurfacePresentModesKHR(dev.physical, surface, &m, modes.data()),
           "vkGetPhysicalDeviceSurfacePresentModesKHR");
  present_mode = VK_PRESENT_MODE_FIFO_KHR;  // always there
  std::vector<VkPresentModeKHR> order;
  if (options.present_mode == "mailbox") order = {VK_PRESENT_MODE_MAILBOX_KHR};
  else if (options.present_mode == "immediate") order = {VK_PRESENT_MODE_IMMEDIATE_KHR};
  else if (options.present_mode.empty() && !options.vsync) order = {VK_PRESENT_MODE_IMMEDIATE_KHR, VK_PRESENT_MODE_MAILBOX_KHR};
  {
    for (VkPresentModeKHR want : order)
      if (std::find(modes.begin(), modes.end(), want) != modes.end()) {
        present_mode = want;
        break;
      }
  }
}

void Swapchain::Impl::create_objects() {
  VkDevice d = dev.device;
  VkAttachmentDescription color{};
  color.format = surface_format.format;
  color.samples = VK_SAMPLE_COUNT_1_BIT;
  color.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;  // the canvas is already in the image
  color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  color.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  color.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  color.initialLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  color.finalLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
  VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  VkSubpassDescription subpass{};
  subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  subpass.colorAttachmentCount = 1;
  subpass.pColorAttachments = &ref;
  VkSubpassDependency deps[2]{};
  // The canvas copy (and its layout change, done by a barrier before the pass) comes first.
  deps[0].srcSubpass = VK_SUBPASS_EXTERNAL;
  deps[0].dstSubpass = 0;
  deps[0].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT;
  deps[0].dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  deps[0].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
  deps[0].dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  // The UI's writes finish before a capture copies the image out (present waits on a semaphore).
  deps[1].srcSubpass = 0;
  deps[1].dstSubpass = VK_SUBPASS_EXTERNAL;
  deps[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  deps[1].dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
  deps[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  deps[1].dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
  VkRenderPassCreateInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
  rp.attachmentCount = 1;
  rp.pAttachments = &color;
  rp.subpassCount = 1;
  rp.pSubpasses = &subpass;
  rp.dependencyCount = 2;
  rp.pDependencies = deps;
  check_vk(vkCreateRenderPass(d, &rp, nullptr, &ui_pass), "vkCreateRenderPass (window)");

  create_submit_objects(dev, pool, cmd, fence, " (window)");
  VkSemaphoreCreateInfo si{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
  check_vk(vkCreateSemaphore(d, &si, nullptr, &acquired), "vkCreateSemaphore");
}

void Swapchain::Impl::destroy_swapchain_objects() {
  VkDevice d = dev.device;
  for (VkFramebuffer f : framebuffers) vkDestroyFramebuffer(d, f, nullptr);
  for (VkImageView v : views) vkDestroyImageView(d, v, nullptr);
  for (VkSemaphore s : rendered) vkDestroySemaphore(d, s, nullptr);
  framebuffers.clear();
  views.clear();
  rendered.clear();
  images.clear();
}

bool Swapchain::Impl::recreate(std::uint32_t width, std::uint32_t height) {
  VkDevice d = dev.device;
  asked_w = width;
  asked_h = height;
  VkSurfaceCapabilitiesKHR caps{};
  check_vk(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(dev.physical, surface, &caps),
           "vkGetPhysicalDeviceSurfaceCapabilitiesKHR");
  VkExtent2D want{width, height};
  if (caps.currentExtent.width != 0xffffffffu) want = caps.currentExtent;  // the window decides
  want.width = std::clamp(want.width, caps.minImageExtent.width, caps.maxImageExtent.width);
  want.height = std::clamp(want.height, caps.minImageExtent.height, caps.maxImageExtent.height);
  if (want.width == 0 || want.height == 0 || width == 0 || height == 0) return false;

  wait_previous();
  vkDeviceWaitIdle(d);  // the old images may still be presenting
  destroy_swapchain_objects();

  const VkImageUsageFlags required = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  if ((caps.supportedUsageFlags & required) != required)
    throw Error("the window's swapchain images cannot be both copied to and drawn into");
  usage = required | (caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
  std::uint32_t count = std::max(caps.minImageCount + 1, 2u);
  if (caps.maxImageCount > 0) count = std::min(count, caps.maxImageCount);
  min_image_count = std::max(caps.minImageCount, 2u);

  VkSwapchainCreateInfoKHR info{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
  info.surface = surface;
  info.minImageCount = count;
  info.imageFormat = surface_format.format;
  info.imageColorSpace = surface_format.colorSpace;
  info.imageExtent = want;
  info.imageArrayLayers = 1;
  info.imageUsage = usage;
  info.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
  info.preTransform = (caps.supportedTransforms & VK_SURFACE_TRANSFORM_IDENTITY_BIT_KHR)
                          ? VK_SURFACE_TRANSFORM_IDENTITY_BIT_KHR
                          : caps.currentTransform;
  info.compositeAlpha = (caps.supportedCompositeAlpha & VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR)
                            ? VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR
                            : VkCompositeAlphaFlagBitsKHR(caps.supportedCompositeAlpha & -caps.supportedCompositeAlpha);
  info.presentMode = present_mode;
  info.clipped = VK_TRUE;
  info.oldSwapchain = swapchain;
  VkSwapchainKHR created = VK_NULL_HANDLE;
  check_vk(vkCreateSwapchainKHR(d, &info, nullptr, &created), "vkCreateSwapchainKHR");
  if (swapchain) vkDestroySwapchainKHR(d, swapchain, nullptr);
  swapchain = created;
  extent = want;
  ++made;

  std::uint32_t n = 0;
  check_vk(vkGetSwapchainImagesKHR(d, swapchain, &n, nullptr), "vkGetSwapchainImagesKHR");
  images.resize(n);
  check_vk(vkGetSwapchainImagesKHR(d, swapchain, &n, images.data()), "vkGetSwapchainImagesKHR");
  for (VkImage image : images) {
    VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vi.image = image;
    vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vi.format = surface_format.format;
    vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    VkImageView view = VK_NULL_HANDLE;
    check_vk(vkCreateImageView(d, &vi, nullptr, &view), "vkCreateImageView (window)");
    views.push_back(view);
    VkFramebufferCreateInfo fb{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
    fb.renderPass = ui_pass;
    fb.attachmentCount = 1;
    fb.pAttachments = &view;
    fb.width = extent.width;
    fb.height = extent.height;
    fb.layers = 1;
    VkFramebuffer framebuffer = VK_NULL_HANDLE;
    check_vk(vkCreateFramebuffer(d, &fb, nullptr, &framebuffer), "vkCreateFramebuffer (window)");
    framebuffers.push_back(framebuffer);
    VkSemaphoreCreateInfo si{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    VkSemaphore s = VK_NULL_HANDLE;
    check_vk(vkCreateSemaphore(d, &si, nullptr, &s), "vkCreateSemaphore");
    rendered.push_back(s);
  }
  if (imgui) ImGui_ImplVulkan_SetMinImageCount(min_image_count);
  stale = false;
  return true;
}

VkResult Swapchain::Impl::present_now(std::uint32_t image) {
  VkPresentInfoKHR info{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
  info.waitSemaphoreCount = 1;
  info.pWaitSemaphores = &rendered[image];
  info.swapchainCount = 1;
  info.pSwapchains = &swapchain;
  info.pImageIndices = &image;
  return vkQueuePresentKHR(dev.queue, &info);
}

void Swapchain::Impl::present(std::uint32_t image) {
  if (!options.present_thread) {
    present_result = present_now(image);
    return;
  }
  if (!presenter.joinable()) {
    presenter = std::thread([this] {
      std::unique_lock lock(present_mutex);
      while (true) {
        present_cv.wait(lock, [this] { return present_quit || present_queued; });
        if (present_quit) return;
        const std::uint32_t i = present_index;
        lock.unlock();
        const VkResult r = present_now(i);
        lock.lock();
        present_result = r;
        present_queued = false;
        present_cv.notify_all();
      }
    });
  }
  {
    std::lock_guard lock(present_mutex);
    present_index = image;
    present_queued = true;
  }
  present_cv.notify_all();
}

void Swapchain::Impl::join_present() {
  VkResult r = VK_SUCCESS;
  {
    std::unique_lock lock(present_mutex);
    present_cv.wait(lock, [this] { return !present_queued; });
    r = present_result;
    present_result = VK_SUCCESS;
  }
  if (r == VK_ERROR_OUT_OF_DATE_KHR || r == VK_SUBOPTIMAL_KHR) stale = true;
  else check_vk(r, "vkQueuePresentKHR");
}

void Swapchain::Impl::wait_previous() {
  if (!fence_pending) return;
  check_vk(vkWaitForFences(dev.device, 1, &fence, VK_TRUE, UINT64_MAX), "vkWaitForFences (window)");
  check_vk(vkResetFences(dev.device, 1, &fence), "vkResetFences (window)");
  fence_pending = false;
}

void Swapchain::Impl::submit_one_time(const std::function<void(VkCommandBuffer)>& record) {
  join_present();
  wait_previous();
  check_vk(vkResetCommandBuffer(cmd, 0), "vkResetCommandBuffer");
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  check_vk(vkBeginCommandBuffer(cmd, &begin), "vkBeginCommandBuffer");
  record(cmd);
  check_vk(vkEndCommandBuffer(cmd), "vkEndCommandBuffer");
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &cmd;
  check_vk(vkQueueSubmit(dev.queue, 1, &submit, fence), "vkQueueSubmit");
  fence_pending = true;
  wait_previous();
}

Swapchain::Swapchain(Device& device, const SurfaceFactory& make_surface, std::uint32_t width, std::uint32_t height,
                     SwapchainOptions options)
    : impl_(std::make_unique<Impl>(device.impl(), options)) {
  Impl& m = *impl_;
  m.surface = reinterpret_cast<VkSurfaceKHR>(make_surface(m.dev.instance));
  if (!m.surface) throw Error("could not create a Vulkan surface for the window");
  m.choose_formats();
  m.create_objects();
  m.recreate(width, height);
}

Swapchain::~Swapchain() = default;

void Swapchain::init_imgui() {
  Impl& m = *impl_;
  if (m.imgui) return;
  const VkDescriptorPoolSize sizes[] = {{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 16}};
  VkDescriptorPoolCreateInfo dp{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  dp.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
  dp.maxSets = 16;
  dp.poolSizeCount = 1;
  dp.pPoolSizes = sizes;
  check_vk(vkCreateDescriptorPool(m.dev.device, &dp, nullptr, &m.imgui_pool), "vkCreateDescriptorPool (ImGui)");

  ImGui_ImplVulkan_InitInfo info{};
  info.Instance = m.dev.instance;
  info.PhysicalDevice = m.dev.physical;
  info.Device = m.dev.device;
  info.QueueFamily = m.dev.queue_family;
  info.Queue = m.dev.queue;
  info.DescriptorPool = m.imgui_pool;
  info.Subpass = 0;
  info.MinImageCount = m.min_image_count;
  // ImGui keeps this many vertex/index buffer pairs in a ring; we wait for each frame before
  // the next, so any count >= 2 is safe across swapchain recreations.
  info.ImageCount = std::max<std::uint32_t>(m.min_image_count, std::uint32_t(std::max<std::size_t>(m.images.size(), 2)));
  info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
  info.CheckVkResultFn = check_imgui_vk;
  if (!ImGui_ImplVulkan_Init(&info, m.ui_pass)) throw Error("Dear ImGui's Vulkan backend failed to start");
  m.imgui = true;
  m.submit_one_time([](VkCommandBuffer c) { ImGui_ImplVulkan_CreateFontsTexture(c); });
  ImGui_ImplVulkan_DestroyFontUploadObjects();
}

bool Swapchain::begin_frame(std::uint32_t width, std::uint32_t height) {
  Impl& m = *impl_;
  if (m.in_frame) throw Error("Swapchain::begin_frame: the previous frame was not ended");
  m.join_present();  // the swapchain and the queue are ours again
  if (width == 0 || height == 0) return false;
  if (m.stale || !m.swapchain || m.images.empty() || width != m.asked_w || height != m.asked_h) {
    if (!m.recreate(width, height)) return false;
  }
  m.wait_previous();
  const VkResult r = vkAcquireNextImageKHR(m.dev.device, m.swapchain, UINT64_MAX, m.acquired, VK_NULL_HANDLE, &m.index);
  if (r == VK_ERROR_OUT_OF_DATE_KHR) {
    m.stale = true;
    return false;
  }
  if (r == VK_SUBOPTIMAL_KHR) m.stale = true;  // still acquired (and signalled): draw this one, recreate after
  else check_vk(r, "vkAcquireNextImageKHR");

  check_vk(vkResetCommandBuffer(m.cmd, 0), "vkResetCommandBuffer");
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  check_vk(vkBeginCommandBuffer(m.cmd, &begin), "vkBeginCommandBuffer");
  // The acquire semaphore is waited on at the transfer stage; this barrier chains to it.
  image_barrier(m.cmd, m.images[m.index], VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                VK_PIPELINE_STAGE_TRANSFER_BIT, 0, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT);
  m.in_frame = true;
  m.canvas_drawn = false;
  return true;
}

void Swapchain::copy_canvas(const StrokeRenderer& renderer, const Frame& frame, bool red_blue_swapped) {
  Impl& m = *impl_;
  if (!m.in_frame) throw Error("Swapchain::copy_canvas: call begin_frame first");
  if (red_blue_swapped && !blue_first())
    throw Error("Swapchain::copy_canvas: a red/blue-swapped canvas needs a blue-first (B8G8R8A8) window format");
  // draw() submitted and finished; it left the target in TRANSFER_SRC_OPTIMAL.
  const StrokeRenderer::Target t = renderer.target();
  const VkImage src = reinterpret_cast<VkImage>(t.image);
  VkImage dst = m.images[m.index];
  const std::uint32_t w = std::min({t.width, frame.width, m.extent.width});
  const std::uint32_t h = std::min({t.height, frame.height, m.extent.height});
  if (w < m.extent.width || h < m.extent.height) {
    VkClearColorValue clear{};
    const float a = std::clamp(frame.background.a, 0.f, 1.f);
    clear.float32[0] = std::clamp(frame.background.r, 0.f, 1.f) * a;
    clear.float32[1] = std::clamp(frame.background.g, 0.f, 1.f) * a;
    clear.float32[2] = std::clamp(frame.background.b, 0.f, 1.f) * a;
    clear.float32[3] = 1.f;
    const VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    vkCmdClearColorImage(m.cmd, dst, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &clear, 1, &range);
    image_barrier(m.cmd, dst, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                  VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                  VK_ACCESS_TRANSFER_WRITE_BIT);
  }
  if (w > 0 && h > 0) {
    if (m.surface_format.format == kCanvasFormat || red_blue_swapped) {
      // The same bytes: R8G8B8A8 and B8G8R8A8 are size-compatible, so a raw copy is valid.
      VkImageCopy copy{};
      copy.srcSubresource = copy.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
      copy.extent = {w, h, 1};
      vkCmdCopyImage(m.cmd, src, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, dst, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
    } else {
      // Same size, nearest: an exact copy that swaps the channel order.
      VkImageBlit blit{};
      blit.srcSubresource = blit.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
      blit.srcOffsets[1] = blit.dstOffsets[1] = {std::int32_t(w), std::int32_t(h), 1};
      vkCmdBlitImage(m.cmd, src, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, dst, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &blit,
                     VK_FILTER_NEAREST);
    }
  }
  m.canvas_drawn = true;
}

void Swapchain::end_frame(ImDrawData* ui, Image* capture) {
  Impl& m = *impl_;
  if (!m.in_frame) throw Error("Swapchain::end_frame: call begin_frame first");
  m.in_frame = false;
  VkCommandBuffer cmd = m.cmd;
  VkImage image = m.images[m.index];
  if (!m.canvas_drawn) {
    const VkClearColorValue black{{0.f, 0.f, 0.f, 1.f}};
    const VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    vkCmdClearColorImage(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &black, 1, &range);
  }
  image_barrier(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
                VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT);
  VkRenderPassBeginInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
  rp.renderPass = m.ui_pass;
  rp.framebuffer = m.framebuffers[m.index];
  rp.renderArea = {{0, 0}, m.extent};
  vkCmdBeginRenderPass(cmd, &rp, VK_SUBPASS_CONTENTS_INLINE);
  if (ui && m.imgui && ui->CmdListsCount > 0) ImGui_ImplVulkan_RenderDrawData(ui, cmd);
  vkCmdEndRenderPass(cmd);

  const bool capturing = capture && (m.usage & VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
  const std::uint32_t w = m.extent.width, h = m.extent.height;
  if (capturing) {
    const VkDeviceSize bytes = VkDeviceSize(w) * h * 4;
    if (m.capture.size() < bytes) m.capture = GpuBuffer(m.dev, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true, true);
    image_barrier(cmd, image, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                  VK_PIPELINE_STAGE_TRANSFER_BIT, 0, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
    VkBufferImageCopy copy{};
    copy.bufferRowLength = w;
    copy.bufferImageHeight = h;
    copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    copy.imageExtent = {w, h, 1};
    vkCmdCopyImageToBuffer(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, m.capture.buffer(), 1, &copy);
    image_barrier(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
                  VK_PIPELINE_STAGE_TRANSFER_BIT, 0, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, 0);
    VkBufferMemoryBarrier b{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER};
    b.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    b.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.buffer = m.capture.buffer();
    b.size = VK_WHOLE_SIZE;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 0, nullptr, 1, &b, 0, nullptr);
  }
  check_vk(vkEndCommandBuffer(cmd), "vkEndCommandBuffer");

  const VkPipelineStageFlags wait_stage = VK_PIPELINE_STAGE_TRANSFER_BIT;
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.waitSemaphoreCount = 1;
  submit.pWaitSemaphores = &m.acquired;
  submit.pWaitDstStageMask = &wait_stage;
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &cmd;
  submit.signalSemaphoreCount = 1;
  submit.pSignalSemaphores = &m.rendered[m.index];
  check_vk(vkQueueSubmit(m.dev.queue, 1, &submit, m.fence), "vkQueueSubmit (window)");
  m.fence_pending = true;

  m.present(m.index);
  if (!m.options.present_thread) m.join_present();

  if (capture) {
    if (!capturing) throw Error("this window's swapchain images cannot be read back (no TRANSFER_SRC usage)");
    m.wait_previous();
    m.capture.invalidate();
    capture->width = w;
    capture->height = h;
    capture->rgba.resize(std::size_t(w) * h * 4);
    const auto* s = static_cast<const std::uint8_t*>(m.capture.mapped());
    std::uint8_t* d = capture->rgba.data();
    const bool bgra = m.surface_format.format == VK_FORMAT_B8G8R8A8_UNORM;
    for (std::size_t i = 0, n = std::size_t(w) * h; i < n; ++i, s += 4, d += 4) {
      d[0] = bgra ? s[2] : s[0];
      d[1] = s[1];
      d[2] = bgra ? s[0] : s[2];
      d[3] = 255;  // presented opaque
    }
  }
}

void Swapchain::wait_idle() {
  impl_->join_present();
  impl_->wait_previous();
}

bool Swapchain::blue_first() const { return impl_->surface_format.format == VK_FORMAT_B8G8R8A8_UNORM; }
std::uint32_t Swapchain::width() const { return impl_->extent.width; }
std::uint32_t Swapchain::height() const { return impl_->extent.height; }
std::uint32_t Swapchain::image_count() const { return std::uint32_t(impl_->images.size()); }
std::string Swapchain::present_mode() const { return present_mode_name(impl_->present_mode); }
std::uint32_t Swapchain::recreations() const { return impl_->made; }

}  // namespace toonamp::render
