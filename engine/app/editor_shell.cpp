// The editor's per-frame loop, top to bottom (the order editor.h asks for):
//   poll GLFW (every event queued with its time) -> ImGui's GLFW backend -> ImGui::NewFrame ->
//   canvas input (the events not aimed at a panel) -> update(dt) -> draw_ui() -> ImGui::Render ->
//   strokes into the stroke renderer's target -> copy into the swapchain image -> ImGui on top
//   (a second pass, LOAD) -> present.
// A minimised window waits for events; a resize or an out-of-date swapchain recreates it.

#include "editor_shell.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_internal.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <vector>

#include "toonamp/platform/window.h"
#include "toonamp/render/device.h"
#include "toonamp/render/error.h"
#include "toonamp/render/gif.h"
#include "toonamp/render/image.h"
#include "toonamp/render/stroke_renderer.h"
#include "toonamp/render/swapchain.h"

namespace toonamp::app {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// CPU time of the whole process (every thread: lavapipe rasterises on its own), in ms.
double process_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) * 1e-6;
}

std::string load_average() {
  std::FILE* f = std::fopen("/proc/loadavg", "r");
  if (!f) return "unknown";
  char buf[64] = {};
  const std::size_t n = std::fread(buf, 1, sizeof buf - 1, f);
  std::fclose(f);
  std::string s(buf, n);
  const auto third = s.find(' ', s.find(' ', s.find(' ') + 1) + 1);
  return s.substr(0, third);
}

// Whether a pointer at p (window coordinates) is over one of last frame's ImGui windows, or
// ImGui holds the mouse (an open popup, a widget being dragged). Decided per event, not once
// per frame, so a press and a move that arrive in the same frame each go to the right place.
bool over_ui(glm::vec2 p) {
  ImGuiContext& g = *ImGui::GetCurrentContext();
  if (g.OpenPopupStack.Size > 0 || g.ActiveId != 0) return true;
  const ImVec2 q(p.x, p.y);
  for (ImGuiWindow* w : g.Windows) {
    if (!w->WasActive || w->Hidden || (w->Flags & ImGuiWindowFlags_NoMouseInputs)) continue;
    if (w->OuterRectClipped.Contains(q)) return true;
  }
  return false;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t rank = std::size_t(std::ceil(p / 100.0 * double(v.size())));
  return v[std::min(v.size() - 1, rank == 0 ? 0 : rank - 1)];
}

struct BenchTimes {
  std::vector<double> frame, cpu, ui, acquire, canvas, present;
  std::string load_before;
};

void print_bench(const BenchTimes& t, const render::Swapchain& swapchain, const render::Device& device,
                 const render::FrameStats& stats, int send_buffer) {
  auto line = [](const char* what, const std::vector<double>& v) {
    std::printf("  %-8s p50 %6.2f ms  p95 %6.2f ms  p99 %6.2f ms  max %6.2f ms\n", what, percentile(v, 50),
                percentile(v, 95), percentile(v, 99), v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()));
  };
  std::printf("bench: %zu frames at %ux%u, present %s, device %s, %u strokes, %u segments\n", t.frame.size(),
              swapchain.width(), swapchain.height(), swapchain.present_mode().c_str(), device.name().c_str(),
              stats.strokes, stats.segments);
  std::printf("  load average before: %s (the machine's other work shares its cores)\n", t.load_before.c_str());
  if (send_buffer > 0) std::printf("  X11 socket send buffer: %d KiB\n", send_buffer / 1024);
  line("frame", t.frame);
  line("cpu", t.cpu);
  line("ui", t.ui);
  line("acquire", t.acquire);
  line("canvas", t.canvas);
  line("present", t.present);
  std::fflush(stdout);
}

// One loop of the document, rendered offscreen as the CLI's `render --gif` does.
void export_gif(render::StrokeRenderer& renderer, const io::Scene& doc, const std::string& dir, const std::string& path) {
  scene::Player player(doc, dir);
  const float seconds = io::loop_seconds(doc);
  const int frames = scene::loop_frame_count(seconds, doc.playback.fps);
  const float dt = seconds / float(frames);
  player.settle(seconds, float(frames) / seconds);
  render::Frame frame;
  frame.width = doc.canvas.width;
  frame.height = doc.canvas.height;
  frame.background = doc.canvas.background;
  std::vector<render::Image> images;
  images.reserve(std::size_t(frames));
  std::map<std::string, render::Image> textures;
  std::vector<render::SpriteMesh> meshes;
  for (int i = 0; i < frames; ++i) {
    meshes.clear();
    for (const scene::SpriteDraw& d : player.sprites()) {
      auto it = textures.find(d.image);
      if (it == textures.end()) it = textures.emplace(d.image, render::read_png(d.image)).first;
      meshes.push_back({d.vertices, d.uvs, d.columns, d.rows, &it->second});
    }
    images.push_back(renderer.render(frame, meshes, player.strokes()));
    player.step(dt);
  }
  render::write_gif(path, images, {.frame_seconds = dt});
}

}  // namespace

int run_shell(const ShellOptions& options, ShellContent& content_ref) {
  platform::WindowOptions wo;
  wo.title = "toonamp";
  wo.width = options.width;
  wo.height = options.height;
  platform::Window window(wo);

  render::DeviceOptions dopt = render::DeviceOptions::from_environment();
  dopt.instance_extensions = window.vulkan_instance_extensions();
  dopt.swapchain = true;
  std::unique_ptr<render::Device> device = render::Device::create(dopt);
  // One tile for any window the device can hold, so the canvas copies in one blit.
  auto renderer = std::make_unique<render::StrokeRenderer>(*device, render::RendererOptions{.max_tile_size = render::kMaxTargetSize});
  glm::ivec2 fb = window.framebuffer_size();
  auto swapchain = std::make_unique<render::Swapchain>(
      *device, [&](void* instance) { return window.create_surface(instance); }, std::uint32_t(std::max(fb.x, 0)),
      std::uint32_t(std::max(fb.y, 0)), render::SwapchainOptions{.vsync = options.vsync, .present_mode = options.present_mode, .present_thread = options.present_thread});

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // the same layout every start (the e2e tests click fixed places)
  io.LogFilename = nullptr;
  ImGui::StyleColorsDark();
  // ProggyClean (ImGui's built-in bitmap font) at a whole multiple of its 13 px for HiDPI.
  float font_scale = std::max(1.f, std::round(window.content_scale()));
  ImFontConfig font;
  font.SizePixels = 13.f * font_scale;
  io.Fonts->AddFontDefault(&font);
  ImGui::GetStyle().ScaleAllSizes(font_scale);
  window.init_imgui();
  swapchain->init_imgui();

  ShellContent* content = &content_ref;
  if (!options.overlays.empty()) content->set_overlays(scene::parse_overlays(options.overlays));

  std::vector<platform::InputEvent> pending, batch;
  std::vector<int> tapped;  // keys pressed and released since the last frame
  std::vector<Stroke> swapped;  // this frame's strokes, red and blue exchanged (see below)
  std::vector<render::SpriteMesh> meshes;
  std::map<std::string, std::optional<render::Image>> textures;
  auto collect = [&] {
    window.poll();
    window.take_events(batch);
    pending.insert(pending.end(), batch.begin(), batch.end());
  };
  unsigned canvas_buttons = 0;  // buttons pressed on the canvas and not yet released
  std::uint64_t delivered = 0;
  std::string title;
  BenchTimes bench;
  bench.load_before = load_average();
  std::vector<render::Image> gif_frames;
  int frame_index = 0;
  int failures = 0;
  double last = window.time();
  bool screenshot_now = false, print_layout = false;
  bool gif_armed = !options.gif_on_key;  // --gif-on-key: recording starts at F10
  // Idle: when nothing animates, no input comes and the window asks for nothing, the shell waits
  // for events (a quarter second at most: the autosave clock runs on) instead of drawing the same
  // frame again. After any input or change it draws for kSettleSeconds more (ImGui's hover
  // delays and tooltips need frames with no input). A run of a set number of frames never idles.
  constexpr double kSettleSeconds = 1.0, kIdleWait = 0.25;
  const bool may_idle = options.frames <= 0 && options.bench_frames <= 0 && options.gif.empty();
  double draw_until = 0.0;
  std::uint64_t revision = content->revision();

  while (true) {
    const Clock::time_point t0 = Clock::now();
    const double cpu0 = process_cpu_ms();
    collect();
    if (window.take_close_request()) content->request_quit();
    if (content->wants_quit()) break;

    fb = window.framebuffer_size();
    if (fb.x <= 0 || fb.y <= 0 || window.minimised()) {
      window.wait(0.1);  // minimised: nothing to draw until it comes back
      last = window.time();
      continue;
    }
    if (may_idle) {
      if (!pending.empty() || window.take_redraw_request() || content->animating() || content->revision() != revision ||
          content->clip_export_pending() || screenshot_now)
        draw_until = window.time() + kSettleSeconds;
      if (window.time() >= draw_until) {
        window.wait(kIdleWait);
        const double now = window.time();
        content->update(std::min(now - last, 0.25));
        last = now;
        continue;  // the top of the loop takes what the wait brought
      }
    }
    const glm::vec2 wsize = window.window_size();
    const float scale = window.content_scale();
    io.FontGlobalScale = std::max(scale, 0.25f) / font_scale;  // a new monitor's scale without a font rebuild
    content->resize(wsize, scale);

    // Taps: a key pressed and released since the last frame (a tap shorter than a frame) is
    // held down for this one frame, so ImGui 1.86, which samples keys once a frame, sees it.
    tapped.clear();
    for (std::size_t i = 0; i < pending.size(); ++i) {
      if (pending[i].kind != platform::InputEvent::Kind::key_down) continue;
      const int key = pending[i].key;
      bool up_last = false;
      for (std::size_t k = i + 1; k < pending.size(); ++k) {
        if (pending[k].key != key) continue;
        if (pending[k].kind == platform::InputEvent::Kind::key_up) up_last = true;
        if (pending[k].kind == platform::InputEvent::Kind::key_down) up_last = false;
      }
      if (up_last && key >= 0 && key < IM_ARRAYSIZE(io.KeysDown) &&
          std::find(tapped.begin(), tapped.end(), key) == tapped.end())
        tapped.push_back(key);
    }
    const auto sync_modifiers = [&] {  // as the GLFW backend derives them
      io.KeyCtrl = io.KeysDown[GLFW_KEY_LEFT_CONTROL] || io.KeysDown[GLFW_KEY_RIGHT_CONTROL];
      io.KeyShift = io.KeysDown[GLFW_KEY_LEFT_SHIFT] || io.KeysDown[GLFW_KEY_RIGHT_SHIFT];
      io.KeyAlt = io.KeysDown[GLFW_KEY_LEFT_ALT] || io.KeysDown[GLFW_KEY_RIGHT_ALT];
      io.KeySuper = io.KeysDown[GLFW_KEY_LEFT_SUPER] || io.KeysDown[GLFW_KEY_RIGHT_SUPER];
    };
    for (int key : tapped) io.KeysDown[key] = true;
    if (!tapped.empty()) sync_modifiers();

    window.imgui_new_frame();
    ImGui::NewFrame();

    for (const platform::InputEvent& e : pending) {
      using K = platform::InputEvent::Kind;
      if (e.kind == K::key_down) {
        if (e.key == GLFW_KEY_F12) screenshot_now = true;
        if (e.key == GLFW_KEY_F11) print_layout = true;
        if (e.key == GLFW_KEY_F10) gif_armed = true;
        continue;
      }
      if (e.kind == K::key_up) continue;
      if (e.kind == K::scroll) {
        if (!over_ui(e.position)) content->scroll(e.position, e.scroll);
        continue;
      }
      editor::PointerEvent p;
      p.position = e.position;
      p.time = e.time;
      p.button = e.button;
      if (e.kind == K::button_down) {
        if (canvas_buttons == 0 && over_ui(e.position)) continue;
        canvas_buttons |= 1u << std::min(e.button, 31);
        p.kind = editor::PointerEvent::Kind::down;
      } else if (e.kind == K::button_up) {
        const unsigned bit = 1u << std::min(e.button, 31);
        if (!(canvas_buttons & bit)) continue;
        canvas_buttons &= ~bit;
        p.kind = editor::PointerEvent::Kind::up;
      } else {
        if (canvas_buttons == 0 && over_ui(e.position)) continue;
        p.kind = editor::PointerEvent::Kind::move;
      }
      content->pointer(p);
      ++delivered;
    }
    pending.clear();

    const double now = window.time();
    const double dt = options.fixed_dt >= 0.0 ? options.fixed_dt : std::min(now - last, 0.25);
    last = now;
    content->update(dt);
    content->draw_ui();
    ImGui::Render();
    for (int key : tapped) io.KeysDown[key] = false;  // released, as the tap was
    if (!tapped.empty()) sync_modifiers();
    if (print_layout) {
      std::printf("layout: %s\n", content->layout_json().c_str());
      std::fflush(stdout);
      print_layout = false;
    }
    const double ui_ms = ms_since(t0);

    if (const std::string t = content->title(); t != title) {
      title = t;
      window.set_title(title);
    }

    const bool last_frame = options.frames > 0 && frame_index + 1 >= options.frames;
    const bool want_gif = !options.gif.empty() && gif_armed && int(gif_frames.size()) < options.gif_frames;
    const bool capture = want_gif || (!options.screenshot.empty() && (screenshot_now || last_frame));
    double canvas_ms = 0, present_ms = 0, acquire_ms = 0;
    try {
      const Clock::time_point ta = Clock::now();
      const bool began = swapchain->begin_frame(std::uint32_t(fb.x), std::uint32_t(fb.y));
      acquire_ms = ms_since(ta);
      if (began) {
        const Clock::time_point tc = Clock::now();
        const editor::CanvasView v = content->view();
        const float fb_scale = float(swapchain->width()) / std::max(wsize.x, 1.f);
        render::Frame frame;
        frame.width = swapchain->width();
        frame.height = swapchain->height();
        frame.background = content->background();
        frame.view.origin = v.origin;
        frame.view.scale = v.scale * fb_scale;
        // Blending treats the channels alike, so a canvas drawn with red and blue exchanged is
        // the window's blue-first bytes: copied, not blitted (a full-screen pass on lavapipe).
        // Sprites: PNGs read once per path (a missing one is reported once and not drawn).
        meshes.clear();
        for (const scene::SpriteDraw& d : content->sprites()) {
          auto it = textures.find(d.image);
          if (it == textures.end()) {
            std::optional<render::Image> image;
            try {
              image = render::read_png(d.image);
            } catch (const render::Error& e) {
              std::fprintf(stderr, "toonamp-editor: sprite not drawn: %s\n", e.what());
            }
            it = textures.emplace(d.image, std::move(image)).first;
          }
          if (it->second) meshes.push_back({d.vertices, d.uvs, d.columns, d.rows, &*it->second});
        }
        // (Sprite textures are not swapped: with sprites the canvas is blitted.)
        const ShellContent::CanvasMeshes* clip = content->canvas_meshes(frame.width, frame.height, fb_scale);
        const bool swap = swapchain->blue_first() && !options.blit_canvas && meshes.empty() && !clip;
        std::span<const Stroke> strokes = clip ? clip->strokes : content->strokes();
        if (swap) {
          swapped.assign(strokes.begin(), strokes.end());
          for (Stroke& st : swapped) std::swap(st.color.r, st.color.b);
          std::swap(frame.background.r, frame.background.b);
          strokes = swapped;
        }
        if (clip) {
          frame.view = {};  // the clip's camera maps straight to framebuffer pixels
          renderer->draw(frame, meshes, clip->scene, strokes);
        } else {
          renderer->draw(frame, meshes, strokes);
        }
        collect();  // finer input timestamps: the canvas pass is most of a frame
        swapchain->copy_canvas(*renderer, frame, swap);
        canvas_ms = ms_since(tc);
        const Clock::time_point tp = Clock::now();
        render::Image shot;
        swapchain->end_frame(ImGui::GetDrawData(), capture ? &shot : nullptr);
        present_ms = ms_since(tp);
        if (capture) {
          if (want_gif) gif_frames.push_back(shot);
          if (!options.screenshot.empty() && (screenshot_now || last_frame)) {
            render::write_png(options.screenshot, shot);
            std::printf("screenshot: %s (%ux%u)\n", options.screenshot.c_str(), shot.width, shot.height);
            std::fflush(stdout);
            screenshot_now = false;
          }
        }
      }
    } catch (const render::Error& e) {
      std::fprintf(stderr, "toonamp-editor: frame %d: %s\n", frame_index, e.what());
      if (++failures > 3) throw;
    }

    if (auto request = content->take_export_request()) {
      try {
        swapchain->wait_idle();  // the last frame still copies from the renderer's target
        export_gif(*renderer, *content->document(), content->document_dir(), *request);
        content->export_finished(true, "exported " + *request);
      } catch (const std::exception& e) {
        content->export_finished(false, e.what());
      }
    }
    if (content->clip_export_pending()) {
      swapchain->wait_idle();  // the last frame still copies from the renderer's target
      content->export_clip(*renderer);
    }
    if (!options.gif.empty() && int(gif_frames.size()) == options.gif_frames) {
      render::write_gif(options.gif, gif_frames, {.frame_seconds = options.fixed_dt > 0 ? options.fixed_dt : 1.0 / 25.0});
      std::printf("gif: %s (%zu frames)\n", options.gif.c_str(), gif_frames.size());
      gif_frames.push_back({});  // written once
    }

    ++frame_index;
    revision = content->revision();
    if (options.bench_frames > 0) {
      // The first frames build pipelines and upload fonts: not counted.
      if (frame_index > 5) {
        bench.frame.push_back(ms_since(t0));
        bench.cpu.push_back(process_cpu_ms() - cpu0);
        bench.ui.push_back(ui_ms);
        bench.acquire.push_back(acquire_ms);
        bench.canvas.push_back(canvas_ms);
        bench.present.push_back(present_ms);
      }
      if (int(bench.frame.size()) >= options.bench_frames) break;
    }
    if (options.frames > 0 && frame_index >= options.frames) break;
  }

  if (options.bench_frames > 0) print_bench(bench, *swapchain, *device, renderer->last_stats(), window.x11_send_buffer());
  if (options.log_input)
    std::printf("input: %llu events received, %llu pointer events to the canvas\n",
                static_cast<unsigned long long>(window.events_received()), static_cast<unsigned long long>(delivered));

  swapchain.reset();  // shuts ImGui's Vulkan backend down
  window.shutdown_imgui();
  ImGui::DestroyContext();
  renderer.reset();
  const bool validation = device->validation_enabled();
  device.reset();
  const std::uint32_t messages = render::validation_messages_in_process();
  if (validation) {
    std::fprintf(stderr, "toonamp-editor: %u Vulkan validation message%s\n", messages, messages == 1 ? "" : "s");
    if (messages > 0) return 1;
  }
  return failures > 0 ? 1 : 0;
}

}  // namespace toonamp::app
