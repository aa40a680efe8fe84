// The shell's content when the editor core (toonamp::editor) is built in: every call goes
// straight to editor::Editor (engine/editor/include/toonamp/editor/editor.h).

#include <cstdio>
#include <filesystem>
#include <functional>

#include "editor_clip_preview.h"
#include "editor_shell.h"

namespace toonamp::app {

#ifdef TOONAMP_EDITOR_CORE

namespace {

class EditorContent final : public ShellContent {
 public:
  explicit EditorContent(const ShellOptions& options) {
    if (options.scene.empty()) return;
    std::string error;
    if (scene::is_clip_path(options.scene)) {  // a clip on the command line: opened beside an empty scene
      if (!editor_.open_clip(options.scene, error)) throw OpenError(error);
      return;
    }
    if (!std::filesystem::exists(options.scene)) {
      // A new scene there: written empty at once, so Ctrl+S saves to it without asking.
      if (!editor_.save(options.scene, error)) throw OpenError(options.scene + ": cannot create it: " + error);
      return;
    }
    if (!editor_.open(options.scene, error)) throw OpenError(error);
  }
  void pointer(const editor::PointerEvent& e) override { editor_.pointer(e); }
  void scroll(glm::vec2 p, float d) override { editor_.scroll(p, d); }
  void resize(glm::vec2 w, float s) override { editor_.resize(w, s); }
  void update(double dt) override { editor_.update(dt); }
  void draw_ui() override { editor_.draw_ui(); }
  std::span<const Stroke> strokes() override { return editor_.canvas_strokes(); }
  std::span<const scene::SpriteDraw> sprites() override { return editor_.canvas_sprites(); }
  editor::CanvasView view() const override { return editor_.view(); }
  Color background() const override { return editor_.background(); }
  bool wants_quit() const override { return editor_.wants_quit(); }
  bool animating() const override { return editor_.animating(); }
  std::uint64_t revision() const override {
    return std::hash<std::string>{}(editor_.status_message()) ^ (std::uint64_t(editor_.dirty()) << 63) ^
           (std::uint64_t(editor_.undo_steps()) << 32);
  }
  void request_quit() override { editor_.request_quit(); }
  void set_overlays(const scene::Overlays& o) override { editor_.set_overlays(o); }
  std::string title() const override {
    const std::string& p = editor_.path();
    return std::string(editor_.dirty() ? "* " : "") + "toonamp - " + (p.empty() ? std::string("untitled") : p);
  }
  std::optional<std::string> take_export_request() override { return editor_.take_export_request(); }
  void export_finished(bool ok, const std::string& message) override { editor_.export_finished(ok, message); }
  const CanvasMeshes* canvas_meshes(std::uint32_t fb_width, std::uint32_t fb_height, float fb_scale) override {
    const auto v = editor_.clip_view();
    if (!v || v->show == editor::ClipShow::scene) return nullptr;
    try {
      return preview_.update(*v, fb_width, fb_height, fb_scale);
    } catch (const std::exception& e) {
      // Meshes the renderer cannot build: say so and show the scene, never lose the document.
      editor_.set_clip_show(editor::ClipShow::scene);
      editor_.set_status_message("the clip cannot be drawn: " + std::string(e.what()));
      std::fprintf(stderr, "toonamp-editor: the clip cannot be drawn: %s\n", e.what());
      return nullptr;
    }
  }
  bool clip_export_pending() const override { return editor_.clip_export_requested(); }
  void export_clip(render::StrokeRenderer& renderer) override {
    const auto request = editor_.take_clip_export_request();
    const auto v = editor_.clip_view();
    if (!request) return;
    if (!v) {
      editor_.export_finished(false, "no clip open");
      return;
    }
    try {
      preview_.export_gif(renderer, *v, *request);
      editor_.export_finished(true, *request);
    } catch (const std::exception& e) {
      editor_.export_finished(false, e.what());
    }
  }
  const io::Scene* document() const override { return &editor_.scene(); }
  std::string document_dir() const override { return editor_.scene_dir(); }
  bool is_editor() const override { return true; }
  std::string layout_json() const override {
    std::string j = "{\"tool\": \"" + std::string(editor::tool_name(editor_.tool())) + "\"";
    j += ", \"objects\": " + std::to_string(editor_.scene().objects.size());
    j += ", \"selected\": " + (editor_.selected() ? std::to_string(*editor_.selected()) : std::string("null"));
    auto point = [&](const char* name, std::optional<glm::vec2> p) {
      if (p) j += ", \"" + std::string(name) + "\": [" + std::to_string(p->x) + ", " + std::to_string(p->y) + "]";
    };
    point("translate", editor_.radial_handle(editor::RadialHandle::translate));
    point("rotate", editor_.radial_handle(editor::RadialHandle::rotate));
    point("pivot", editor_.radial_handle(editor::RadialHandle::pivot));
    j += ", \"icons\": {";
    static constexpr const char* kKeys[editor::kAmplifierCount] = {
        "squash_stretch", "arcs", "anticipation", "follow_through", "secondary_motion", "slow_in_out", "staging"};
    for (int i = 0; i < editor::kAmplifierCount; ++i) {
      const auto a = static_cast<editor::Amplifier>(i);
      const auto r = editor_.amplifier_icon_rect(a);
      if (i) j += ", ";
      // Appended piece by piece: GCC 12 warns falsely on "literal" + string (-Wrestrict).
      j += '"';
      j += kKeys[i];
      j += "\": ";
      if (!r) {
        j += "null";
        continue;
      }
      const float corners[4] = {r->min.x, r->min.y, r->max.x, r->max.y};
      for (int k = 0; k < 4; ++k) {
        j += k ? ", " : "[";
        j += std::to_string(corners[k]);
      }
      j += "]";
    }
    j += "}, \"on\": [";
    bool first = true;
    for (int i = 0; i < editor::kAmplifierCount; ++i)
      if (editor_.selected() && editor_.amplifier_enabled(static_cast<editor::Amplifier>(i))) {
        j += std::string(first ? "" : ", ") + "\"" + kKeys[i] + "\"";
        first = false;
      }
    j += "], \"undo\": " + std::to_string(editor_.undo_steps()) + ", \"redo\": " + std::to_string(editor_.redo_steps());
    j += ", \"dirty\": " + std::string(editor_.dirty() ? "true" : "false");
    // The clip: its settings and where the curve panel's handles are.
    if (!editor_.clip().path.empty()) {
      const scene::ClipSettings& c = editor_.clip().settings;
      j += ", \"clip\": {\"exaggerate\": " + std::to_string(c.exaggerate) + ", \"time_shift\": " + std::to_string(c.time_shift) +
           ", \"cartoon_filter\": " + std::to_string(c.cartoon_filter) + ", \"foot_lock\": " + (c.foot_lock ? "true" : "false");
      for (editor::ClipHandle h : {editor::ClipHandle::amplitude, editor::ClipHandle::time, editor::ClipHandle::filter})
        point(editor::clip_handle_name(h), editor_.clip_handle_position(h));
      j += "}";
    }
    j += "}";
    return j;
  }

 private:
  editor::Editor editor_;
  ClipPreview preview_;
};

}  // namespace

bool editor_core_built() { return true; }
std::unique_ptr<ShellContent> make_editor_content(const ShellOptions& options) {
  return std::make_unique<EditorContent>(options);
}

#else

bool editor_core_built() { return false; }
std::unique_ptr<ShellContent> make_editor_content(const ShellOptions&) { return nullptr; }

#endif

}  // namespace toonamp::app
