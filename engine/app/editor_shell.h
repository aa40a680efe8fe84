#pragma once
// The editor's shell: the window, the swapchain, Dear ImGui and the per-frame loop around
// whatever the canvas shows (editor_shell.cpp). ShellContent is what the loop drives: the
// editor core (editor_content.cpp, toonamp::editor) or, while that is not built, a viewer that
// plays a scene (editor_viewer.cpp).

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>

#include <glm/vec2.hpp>

#include "toonamp/editor/editor.h"
#include "toonamp/io/scene.h"
#include "toonamp/render/skinned.h"
#include "toonamp/render/stroke_renderer.h"
#include "toonamp/scene/player.h"
#include "toonamp/stroke.h"

namespace toonamp::app {

// What the canvas and panels are: the shell calls these in the order the editor core's
// contract gives (engine/editor/include/toonamp/editor/editor.h).
class ShellContent {
 public:
  virtual ~ShellContent() = default;
  virtual void pointer(const editor::PointerEvent& event) = 0;
  virtual void scroll(glm::vec2 position, float delta) = 0;
  virtual void resize(glm::vec2 window_size, float content_scale) = 0;
  virtual void update(double dt) = 0;
  virtual void draw_ui() = 0;  // between ImGui::NewFrame and ImGui::Render
  virtual std::span<const Stroke> strokes() = 0;
  virtual std::span<const scene::SpriteDraw> sprites() { return {}; }  // drawn under the strokes
  virtual editor::CanvasView view() const = 0;
  virtual Color background() const = 0;
  virtual bool wants_quit() const = 0;
  // Something moves on the canvas (a scene playing, a clip, an export under way): the shell
  // draws every frame. When false and no input comes, it waits for events instead.
  virtual bool animating() const { return true; }
  // Changes whenever what the UI shows may have changed without input (a status line after an
  // autosave): an idle shell that sees it change draws again.
  virtual std::uint64_t revision() const { return 0; }
  virtual void request_quit() = 0;
  virtual void set_overlays(const scene::Overlays& overlays) = 0;
  virtual std::string title() const = 0;  // the window title now
  // A GIF the user asked to export (the shell renders it after the frame), and the answer.
  virtual std::optional<std::string> take_export_request() { return std::nullopt; }
  virtual void export_finished(bool ok, const std::string& message) {
    (void)ok;
    (void)message;
  }
  // 3D content that covers the canvas this frame (the editor's clip preview): skinned meshes and
  // strokes in framebuffer pixels, drawn with the canvas view not applied. Null: the strokes.
  struct CanvasMeshes {
    render::MeshScene scene;
    std::span<const Stroke> strokes;
  };
  virtual const CanvasMeshes* canvas_meshes(std::uint32_t fb_width, std::uint32_t fb_height, float fb_scale) {
    (void)fb_width;
    (void)fb_height;
    (void)fb_scale;
    return nullptr;
  }
  // A clip GIF the user asked for (original | amplified): the content renders it with the
  // shell's renderer after the frame and reports back itself.
  virtual bool clip_export_pending() const { return false; }
  virtual void export_clip(render::StrokeRenderer& renderer) { (void)renderer; }
  virtual const io::Scene* document() const { return nullptr; }  // what an export renders
  virtual std::string document_dir() const { return "."; }
  virtual bool is_editor() const = 0;  // false: the scene viewer (no editor core built)
  // Where the scripted e2e tests find things (F11 prints it): one line of JSON, window pixels.
  virtual std::string layout_json() const { return "{}"; }
};

struct ShellOptions {
  std::string scene;                  // open at start; "" = an empty canvas
  int width = 1280, height = 720;     // window size (screen coordinates)
  bool vsync = true;                  // FIFO present; off by default for --bench-frames
  std::string present_mode;           // "" (from vsync), or fifo, mailbox, immediate
  bool present_thread = true;         // present on a worker thread (render::SwapchainOptions)
  int bench_frames = 0;               // > 0: run this many frames, print frame-time percentiles, exit
  int frames = 0;                     // > 0: quit after this many frames
  double fixed_dt = -1.0;             // >= 0: every update gets this dt (deterministic captures)
  std::string overlays;               // scene::parse_overlays list
  std::string screenshot;             // F12 (and the last frame of --frames) writes this PNG
  std::string gif;                    // record --gif-frames frames of the window into this GIF
  int gif_frames = 0;
  bool gif_on_key = false;            // start recording the GIF when F10 is pressed
  bool log_input = false;             // print input event counts at exit
  bool blit_canvas = false;           // convert the canvas with a blit, not the red/blue-swap copy
};

// Runs the editor until it wants to quit (or the frame count is reached). Returns the exit
// code: 0, or 1 when validation (TOONAMP_VALIDATION=1) reported messages or a frame failed.
// Throws std::runtime_error / render::Error for a failure to start (no display, no device).
int run_shell(const ShellOptions& options, ShellContent& content);

// A scene given on the command line that does not open (file:line:column and why).
struct OpenError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The two contents; each throws OpenError for options.scene that does not open.
bool editor_core_built();  // false: make_editor_content returns null
std::unique_ptr<ShellContent> make_editor_content(const ShellOptions& options);
std::unique_ptr<ShellContent> make_viewer_content(const ShellOptions& options);

}  // namespace toonamp::app
