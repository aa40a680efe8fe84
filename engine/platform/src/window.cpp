#include "toonamp/platform/window.h"

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <imgui.h>
#define GLFW_EXPOSE_NATIVE_X11
#include <GLFW/glfw3native.h>
#include <sys/socket.h>

#include <cstdlib>
#include <stdexcept>

namespace toonamp::platform {

struct Window::Impl {
  GLFWwindow* window = nullptr;
  std::vector<InputEvent> queue;
  std::uint64_t received = 0;
  bool close_requested = false;
  bool redraw_requested = true;  // the window must be drawn again (shown, resized, uncovered, focus)
  bool imgui = false;
  glm::vec2 cursor{0.f};
  int send_buffer = 0;  // bytes the X socket may hold unread (0: not X11)

  void push(InputEvent e) {
    e.time = glfwGetTime();
    queue.push_back(e);
    ++received;
  }
};

namespace {

Window::Impl& impl_of(GLFWwindow* w) { return *static_cast<Window::Impl*>(glfwGetWindowUserPointer(w)); }

// A software Vulkan device (lavapipe) presents on an X server without DRI3 (Xvfb, VNC, ssh -X)
// by writing each frame into the X socket with xcb_put_image: 3.7 MB at 1280x720. With the
// default ~200 KB send buffer our present waits while the server reads every piece; a buffer
// that holds a whole frame lets the server take it on another core while we draw the next.
// The kernel caps the size at net.core.wmem_max (no privileges needed); returns what it gave.
int widen_x11_send_buffer() {
  Display* display = glfwGetX11Display();
  if (!display) return 0;
  const int fd = ConnectionNumber(display);
  int want = 16 << 20;
  setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &want, sizeof want);
  int got = 0;
  socklen_t size = sizeof got;
  if (getsockopt(fd, SOL_SOCKET, SO_SNDBUF, &got, &size) != 0) return 0;
  return got;
}

void on_glfw_error(int code, const char* message) {
  // GLFW errors that matter also surface as a failed call, which throws with context.
  (void)code;
  (void)message;
}

void on_cursor(GLFWwindow* w, double x, double y) {
  auto& m = impl_of(w);
  m.cursor = {float(x), float(y)};
  InputEvent e;
  e.kind = InputEvent::Kind::move;
  e.position = m.cursor;
  m.push(e);
}

void on_button(GLFWwindow* w, int button, int action, int mods) {
  auto& m = impl_of(w);
  double x = 0, y = 0;
  glfwGetCursorPos(w, &x, &y);
  InputEvent e;
  e.kind = action == GLFW_PRESS ? InputEvent::Kind::button_down : InputEvent::Kind::button_up;
  e.position = {float(x), float(y)};
  e.button = button == GLFW_MOUSE_BUTTON_LEFT ? 0 : button == GLFW_MOUSE_BUTTON_RIGHT ? 1 : button == GLFW_MOUSE_BUTTON_MIDDLE ? 2 : button;
  e.mods = mods;
  m.push(e);
}

void on_scroll(GLFWwindow* w, double, double dy) {
  auto& m = impl_of(w);
  double x = 0, y = 0;
  glfwGetCursorPos(w, &x, &y);
  InputEvent e;
  e.kind = InputEvent::Kind::scroll;
  e.position = {float(x), float(y)};
  e.scroll = float(dy);
  m.push(e);
}

void on_key(GLFWwindow* w, int key, int, int action, int mods) {
  if (action == GLFW_REPEAT) return;
  auto& m = impl_of(w);
  InputEvent e;
  e.kind = action == GLFW_PRESS ? InputEvent::Kind::key_down : InputEvent::Kind::key_up;
  e.position = m.cursor;
  e.key = key;
  e.mods = mods;
  m.push(e);
}

void on_refresh(GLFWwindow* w) { impl_of(w).redraw_requested = true; }
void on_size(GLFWwindow* w, int, int) { impl_of(w).redraw_requested = true; }
void on_focus(GLFWwindow* w, int) { impl_of(w).redraw_requested = true; }
void on_enter(GLFWwindow* w, int) { impl_of(w).redraw_requested = true; }

void on_close(GLFWwindow* w) {
  impl_of(w).close_requested = true;
  glfwSetWindowShouldClose(w, GLFW_FALSE);
}

}  // namespace

bool display_available() {
  const char* x = std::getenv("DISPLAY");
  const char* wl = std::getenv("WAYLAND_DISPLAY");
  return (x && *x) || (wl && *wl);
}

Window::Window(const WindowOptions& options) : impl_(std::make_unique<Impl>()) {
  if (!display_available())
    throw std::runtime_error(
        "no display: DISPLAY is not set. The editor needs a window system; without a screen run it under "
        "Xvfb: `Xvfb :99 -screen 0 1600x1000x24 & DISPLAY=:99 toonamp-editor ...`");
  glfwSetErrorCallback(on_glfw_error);
  if (!glfwInit()) {
    const char* why = nullptr;
    glfwGetError(&why);
    throw std::runtime_error(std::string("could not start GLFW (the window system): ") + (why ? why : "unknown error") +
                             "; is DISPLAY=" + (std::getenv("DISPLAY") ? std::getenv("DISPLAY") : "") + " a running X server?");
  }
  if (!glfwVulkanSupported()) {
    glfwTerminate();
    throw std::runtime_error(
        "GLFW found no Vulkan loader: install the Debian packages 'libvulkan1' and 'mesa-vulkan-drivers'");
  }
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  glfwWindowHint(GLFW_RESIZABLE, options.resizable ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_SCALE_TO_MONITOR, GLFW_TRUE);
  impl_->window = glfwCreateWindow(options.width, options.height, options.title.c_str(), nullptr, nullptr);
  if (!impl_->window) {
    const char* why = nullptr;
    glfwGetError(&why);
    glfwTerminate();
    throw std::runtime_error(std::string("could not open a window: ") + (why ? why : "unknown error"));
  }
  GLFWwindow* w = impl_->window;
  glfwSetWindowUserPointer(w, impl_.get());
  glfwSetCursorPosCallback(w, on_cursor);
  glfwSetMouseButtonCallback(w, on_button);
  glfwSetScrollCallback(w, on_scroll);
  glfwSetKeyCallback(w, on_key);
  glfwSetWindowCloseCallback(w, on_close);
  glfwSetWindowRefreshCallback(w, on_refresh);
  glfwSetFramebufferSizeCallback(w, on_size);
  glfwSetWindowFocusCallback(w, on_focus);
  glfwSetCursorEnterCallback(w, on_enter);
  double x = 0, y = 0;
  glfwGetCursorPos(w, &x, &y);
  impl_->cursor = {float(x), float(y)};
  impl_->send_buffer = widen_x11_send_buffer();
}

Window::~Window() {
  shutdown_imgui();
  if (impl_->window) glfwDestroyWindow(impl_->window);
  glfwTerminate();
}

std::vector<std::string> Window::vulkan_instance_extensions() const {
  std::uint32_t n = 0;
  const char** names = glfwGetRequiredInstanceExtensions(&n);
  if (!names) throw std::runtime_error("GLFW cannot make Vulkan surfaces on this window system");
  return std::vector<std::string>(names, names + n);
}

std::uint64_t Window::create_surface(void* vk_instance) const {
  VkSurfaceKHR surface = VK_NULL_HANDLE;
  if (glfwCreateWindowSurface(static_cast<VkInstance>(vk_instance), impl_->window, nullptr, &surface) != VK_SUCCESS)
    return 0;
  return reinterpret_cast<std::uint64_t>(surface);
}

void Window::poll() { glfwPollEvents(); }
void Window::wait(double seconds) { glfwWaitEventsTimeout(seconds); }

void Window::take_events(std::vector<InputEvent>& out) {
  out.clear();
  out.swap(impl_->queue);
}

std::uint64_t Window::events_received() const { return impl_->received; }

bool Window::take_redraw_request() {
  const bool r = impl_->redraw_requested;
  impl_->redraw_requested = false;
  return r;
}
int Window::x11_send_buffer() const { return impl_->send_buffer; }

glm::ivec2 Window::framebuffer_size() const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(impl_->window, &w, &h);
  return {w, h};
}

glm::vec2 Window::window_size() const {
  int w = 0, h = 0;
  glfwGetWindowSize(impl_->window, &w, &h);
  return {float(w), float(h)};
}

float Window::content_scale() const {
  float x = 1.f, y = 1.f;
  glfwGetWindowContentScale(impl_->window, &x, &y);
  return x > 0.f ? x : 1.f;
}

bool Window::minimised() const {
  const glm::ivec2 s = framebuffer_size();
  return glfwGetWindowAttrib(impl_->window, GLFW_ICONIFIED) || s.x == 0 || s.y == 0;
}

bool Window::take_close_request() {
  const bool r = impl_->close_requested;
  impl_->close_requested = false;
  return r;
}

void Window::set_title(const std::string& title) { glfwSetWindowTitle(impl_->window, title.c_str()); }

void Window::init_imgui() {
  if (impl_->imgui) return;
  // install_callbacks = true: ImGui's callbacks replace ours and call them after their own.
  if (!ImGui_ImplGlfw_InitForVulkan(impl_->window, true))
    throw std::runtime_error("Dear ImGui's GLFW backend failed to start");
  impl_->imgui = true;
}

void Window::imgui_new_frame() { ImGui_ImplGlfw_NewFrame(); }

void Window::shutdown_imgui() {
  if (!impl_->imgui) return;
  ImGui_ImplGlfw_Shutdown();
  impl_->imgui = false;
}

GLFWwindow* Window::glfw() const { return impl_->window; }
double Window::time() const { return glfwGetTime(); }

}  // namespace toonamp::platform
