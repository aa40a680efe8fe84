#pragma once
// A window's swapchain: the editor's frames (a swapchain under GLFW for the
// editor). Each frame is the stroke canvas (drawn by a StrokeRenderer into its own target and
// blitted here) with Dear ImGui's draw data on top (its Vulkan backend, unmodified), presented
// with FIFO (vsync) or, for benchmarks, without waiting for vsync.
//
// No window-system header here: the caller creates the surface through SurfaceFactory (e.g.
// glfwCreateWindowSurface) and passes the framebuffer size each frame. The Device must have
// been created with the window's instance extensions and DeviceOptions::swapchain = true.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "toonamp/render/device.h"
#include "toonamp/render/image.h"
#include "toonamp/render/stroke_renderer.h"

struct ImDrawData;

namespace toonamp::render {

// Creates a VkSurfaceKHR for `instance` (a VkInstance) and returns it (a VkSurfaceKHR handle),
// or 0 on failure. The Swapchain destroys the surface.
using SurfaceFactory = std::function<std::uint64_t(void* instance)>;

struct SwapchainOptions {
  bool vsync = true;  // FIFO; false: IMMEDIATE, else MAILBOX, else FIFO (what the surface has)
  // Overrides vsync: "fifo", "mailbox" or "immediate" (FIFO when the surface lacks it).
  std::string present_mode;
  // Present on a worker thread, so end_frame returns while the frame goes to the window and
  // the next frame's CPU work overlaps it. false: end_frame returns after the present.
  bool present_thread = true;
};

class Swapchain {
 public:
  // Creates the surface and the swapchain for a framebuffer of width x height (0 x 0 is fine:
  // the swapchain is made on the first frame with a size). Throws Error when the device cannot
  // present to the surface or the surface has no 8-bit UNORM format.
  Swapchain(Device& device, const SurfaceFactory& make_surface, std::uint32_t width, std::uint32_t height,
            SwapchainOptions options = {});
  ~Swapchain();
  Swapchain(const Swapchain&) = delete;
  Swapchain& operator=(const Swapchain&) = delete;

  // Sets up Dear ImGui's Vulkan backend for this swapchain and uploads the font atlas: call after
  // ImGui::CreateContext and after fonts are added. Shut down by the destructor (before the
  // ImGui context is destroyed).
  void init_imgui();

  // Starts a frame for a framebuffer of width x height. Returns false when there is nothing
  // to draw into this time: a zero size (a minimised window: the caller waits for events) or
  // a swapchain out of date (it has been recreated; call again). Waits for the previous frame.
  bool begin_frame(std::uint32_t width, std::uint32_t height);
  // Copies what `renderer`'s last draw() left in its target (StrokeRenderer::target(),
  // finished) into the frame. Call renderer.draw(frame, ...) first, with frame.width/height the
  // swapchain's size; a frame larger than the renderer's largest tile shows its last tile at
  // the top left, and the rest of the window is frame.background.
  // red_blue_swapped: the canvas was drawn with every colour's red and blue exchanged (the
  // shell does it when blue_first()), so its bytes are already in the window's order and are
  // copied as they are -- on lavapipe a copy is a memcpy, the converting blit a full-screen
  // shader pass. Throws Error when the window's format is not blue-first.
  void copy_canvas(const StrokeRenderer& renderer, const Frame& frame, bool red_blue_swapped = false);
  // The window's images are B8G8R8A8 (a canvas drawn red/blue-swapped copies without a blit).
  bool blue_first() const;
  // Draws `ui` (may be null) over the frame, submits and presents. With `capture`, waits for
  // the frame and reads it back (straight RGBA8, the pixels as presented).
  // With SwapchainOptions::present_thread the present itself runs on a worker thread after
  // end_frame returns: until the next begin_frame or wait_idle, do not use the device's queue
  // (no StrokeRenderer::render or draw outside a frame without wait_idle first).
  void end_frame(ImDrawData* ui, Image* capture = nullptr);

  // Waits until the last frame has been presented and has finished on the GPU: call before
  // anything else that uses the device's queue or may free what the frame reads, e.g. drawing
  // a frame of another size with the same StrokeRenderer outside begin_frame/end_frame
  // (begin_frame waits by itself).
  void wait_idle();

  std::uint32_t width() const;
  std::uint32_t height() const;
  std::uint32_t image_count() const;
  std::string present_mode() const;  // "FIFO", "MAILBOX", "IMMEDIATE", ...
  std::uint32_t recreations() const;  // swapchains made so far (1 + resizes)

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace toonamp::render
