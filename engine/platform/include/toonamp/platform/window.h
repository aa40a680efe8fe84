#pragma once
// The editor's window (GLFW window and input; headless mode): a GLFW
// window with no client API (Vulkan draws into it through render::Swapchain), its input as a
// queue of timestamped events, and Dear ImGui's GLFW backend chained onto the same callbacks.
//
// Input is queued, not sampled: every button, cursor and scroll callback GLFW makes is kept,
// stamped with glfwGetTime() when GLFW delivers it, so a fast drag recorded at a low frame rate
// loses no points. Call poll() more than once a frame for finer timestamps: GLFW hands over all
// pending events at each poll, so the stamp is the poll's time, not the X server's.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

struct GLFWwindow;

namespace toonamp::platform {

struct InputEvent {
  enum class Kind { button_down, button_up, move, scroll, key_down, key_up } kind = Kind::move;
  glm::vec2 position{0.f};  // window coordinates (GLFW screen coordinates, y down)
  double time = 0.0;        // glfwGetTime() when GLFW delivered it
  int button = 0;           // 0 left, 1 right, 2 middle (button_*)
  float scroll = 0.f;       // vertical wheel steps, up positive (scroll)
  int key = 0, mods = 0;    // GLFW key code and modifier bits (key_*; mods also for buttons)
};

struct WindowOptions {
  std::string title = "toonamp";
  int width = 1280, height = 720;  // window size in screen coordinates
  bool resizable = true;
};

// Whether a window system is there to open a window on (DISPLAY or WAYLAND_DISPLAY set).
bool display_available();

class Window {
 public:
  // Opens the window. Throws std::runtime_error with a message a user can act on: no display
  // (run under Xvfb: `Xvfb :99 & DISPLAY=:99 ...`), GLFW failing to start, no Vulkan loader.
  explicit Window(const WindowOptions& options = {});
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  // Vulkan: the instance extensions a surface for this window needs, and the surface itself
  // for a VkInstance (returns a VkSurfaceKHR handle, 0 on failure) -- render::SurfaceFactory.
  std::vector<std::string> vulkan_instance_extensions() const;
  std::uint64_t create_surface(void* vk_instance) const;

  // Takes the pending window-system events into the queue without waiting.
  void poll();
  // Waits up to `seconds` for an event (a minimised window waits here), then polls.
  void wait(double seconds);
  // Hands over the queued events, oldest first, and empties the queue.
  void take_events(std::vector<InputEvent>& out);
  // Input events received since the window opened (all kinds), for "nothing dropped" checks.
  std::uint64_t events_received() const;
  // The window asked to be drawn again since the last call (shown, resized, uncovered, focused,
  // the pointer entering or leaving): what an idle loop must not sleep through.
  bool take_redraw_request();
  // Bytes the X11 connection's socket may hold unread (widened so a software present does not
  // wait on the server); 0 when the window system is not X11.
  int x11_send_buffer() const;

  glm::ivec2 framebuffer_size() const;  // pixels; 0 x 0 while minimised
  glm::vec2 window_size() const;        // screen coordinates
  float content_scale() const;          // HiDPI scale (glfwGetWindowContentScale, x)
  bool minimised() const;

  // The close button was pressed since the last call (the window stays open: the caller
  // decides, e.g. after asking to save).
  bool take_close_request();
  void set_title(const std::string& title);

  // Dear ImGui's GLFW backend (1.86), installed after our callbacks so it chains to them. Call
  // after ImGui::CreateContext; shutdown_imgui before ImGui::DestroyContext.
  void init_imgui();
  void imgui_new_frame();
  void shutdown_imgui();

  GLFWwindow* glfw() const;
  double time() const;  // glfwGetTime()

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace toonamp::platform
