// Clips in the editor (editor.h "clips"): open, settings as undo steps, the live preview's clock,
// bake and the sidecar saved beside the scene.

#include <cmath>
#include <filesystem>

#include "clip_curve.h"
#include "editor_state.h"
#include "toonamp/io/file.h"
#include "toonamp/io/json.h"
#include "toonamp/scene/file_error.h"

namespace toonamp::editor::detail {

namespace {

std::string cache_key(const ClipDocument& c) { return c.path + '\n' + c.animation; }

}  // namespace

bool sync_clip(State& s, const ClipDocument& target, std::string& error) {
  if (target.path.empty()) {
    s.clip_loaded.reset();
    return true;
  }
  // The clip playing already (a handle moving: no lookup, nothing allocated).
  const bool playing = s.clip_loaded && s.clip_loaded->source->path == target.path &&
                       s.clip_loaded->source->animation == target.animation;
  std::shared_ptr<LoadedClip> cached = playing ? s.clip_loaded : nullptr;
  if (!cached) {
    const auto it = s.clip_cache.find(cache_key(target));
    if (it != s.clip_cache.end()) cached = it->second;
  }
  if (!cached) {
    try {
      auto loaded = std::make_shared<LoadedClip>();
      loaded->source = std::make_unique<scene::ClipSource>(scene::load_clip(target.path, target.animation));
      loaded->amplified = std::make_unique<scene::AmplifiedClip>(*loaded->source, target.settings);
      loaded->version = s.next_clip_version++;
      cached = std::move(loaded);
    } catch (const std::exception& e) {  // scene::InputError: file:line:column: message
      error = e.what();
      return false;
    }
    // Known by the name asked for and by the animation it resolved to ("" = the first).
    s.clip_cache[cache_key(target)] = cached;
    s.clip_cache[cache_key({target.path, cached->source->animation, {}})] = cached;
  }
  const std::shared_ptr<LoadedClip> before = s.clip_loaded;
  if (s.clip_loaded != cached) {
    s.clip_loaded = cached;
    s.clip_time = 0.0;
    ++s.clip_settings_version;
  }
  if (!(s.clip_loaded->amplified->settings() == target.settings)) {
    // Refused (springs that overlap, a joint with no bone): the clip keeps its settings and the
    // clip that played plays on.
    if (!s.clip_loaded->amplified->set(target.settings, &error)) {
      if (s.clip_loaded != before) {
        s.clip_loaded = before;
        ++s.clip_settings_version;
      }
      return false;
    }
    if (!s.live_edit) ++s.clip_settings_version;
  }
  return true;
}

bool commit_clip(State& s, ClipDocument candidate, const std::string& what) {
  if (s.live_edit) commit_live(s);
  std::string error;
  if (!sync_clip(s, candidate, error)) {
    s.status = what + " refused: " + error;
    return false;
  }
  s.clip = std::move(candidate);
  s.live_edit = true;  // pushed as one step with the scene as it is
  commit_live(s);
  s.status = what;
  return true;
}

std::string warnings_note(const scene::ClipSource& source) {
  if (source.warnings.empty()) return "";
  std::string note = "; " + source.warnings.front();
  if (source.warnings.size() > 1) note += " (and " + std::to_string(source.warnings.size() - 1) + " more)";
  return note;
}

std::string export_gif_path(const std::string& scene_path) {
  if (scene_path.empty()) return "scene.gif";
  return std::filesystem::path(scene_path).replace_extension(".gif").string();
}

std::string clip_sidecar_path(const std::string& scene_path) { return scene_path + ".clip.json"; }

void write_clip_sidecar(const std::string& scene_path, const ClipDocument& clip) {
  if (clip.path.empty()) {  // no clip: no stale sidecar either
    std::error_code ec;
    std::filesystem::remove(clip_sidecar_path(scene_path), ec);
    return;
  }
  io::Json j = io::Json::make_object();
  j.add("toonamp_clip", io::Json::make_number(1));
  j.add("path", io::Json::make_string(clip.path));
  if (!clip.animation.empty()) j.add("animation", io::Json::make_string(clip.animation));
  const scene::ClipSettings& st = clip.settings;
  j.add("exaggerate", io::Json::make_float(st.exaggerate));
  j.add("mode", io::Json::make_string(st.mode == ExaggerateMode::paper ? "paper" : "detail"));
  j.add("foot_lock", io::Json::make_bool(st.foot_lock));
  j.add("feet_together", io::Json::make_float(st.feet_together));
  j.add("jump", io::Json::make_bool(st.jump));
  j.add("time_shift", io::Json::make_float(st.time_shift));
  j.add("cartoon_filter", io::Json::make_float(st.cartoon_filter));
  const auto names = [](const std::vector<std::string>& list) {
    std::vector<io::Json> items;
    for (const std::string& n : list) items.push_back(io::Json::make_string(n));
    return io::Json::make_array(std::move(items));
  };
  j.add("springs", names(st.springs));
  j.add("spring_stiffness", io::Json::make_float(st.spring_stiffness));
  j.add("spring_damping", io::Json::make_float(st.spring_damping));
  j.add("bone_squash", names(st.bone_squash));
  j.add("squash_strength", io::Json::make_float(st.squash_strength));
  // The stylised walk: the files it comes from (as picked: absolute) and its amount.
  if (!st.style_reference.empty()) j.add("style", io::Json::make_string(st.style_reference));
  if (!st.style_neutral.empty()) j.add("style_neutral", io::Json::make_string(st.style_neutral));
  if (!st.style_table.empty()) j.add("style_table", io::Json::make_string(st.style_table));
  j.add("style_amount", io::Json::make_float(st.style_amount));
  scene::check_written(io::write_file_atomic(clip_sidecar_path(scene_path), io::write_json(j)));
}

Status read_clip_sidecar(const std::string& scene_path, std::optional<ClipDocument>& out) {
  const std::string file = clip_sidecar_path(scene_path);
  if (!std::filesystem::exists(file)) {
    out.reset();
    return {};
  }
  std::string text;
  if (Status st = io::read_file(file, 1u << 20, text); !st) return st;
  io::Json j;
  if (Status st = io::parse_json(text, file, j); !st) return st;
  io::JsonObjectReader r(file, j, "the clip file");
  if (Status st = r.check(); !st) return st;
  const io::Json* version = nullptr;
  std::int64_t number = 0;
  if (Status st = r.required("toonamp_clip", version); !st) return st;
  if (Status st = io::read_integer(file, *version, "toonamp_clip", 1, 1000, number); !st) return st;
  if (number != 1) return io::error_at(file, *version, "unknown clip file version; this build reads version 1");
  ClipDocument c;
  const io::Json* path = nullptr;
  if (Status st = r.required("path", path); !st) return st;
  if (Status st = io::read_string(file, *path, "path", c.path); !st) return st;
  // Written as opened (absolute); a relative one is the scene folder's.
  if (const std::filesystem::path p(c.path); p.is_relative())
    c.path = (std::filesystem::path(scene_path).parent_path() / p).lexically_normal().string();
  if (const io::Json* a = r.optional("animation"))
    if (Status st = io::read_string(file, *a, "animation", c.animation); !st) return st;
  scene::ClipSettings& st = c.settings;
  // The optional numbers: each read into its float when present.
  const auto number_field = [&](const char* name, double lo, double hi, float& into) -> Status {
    const io::Json* v = r.optional(name);
    if (!v) return {};
    double x = 0.0;
    if (Status s = io::read_number(file, *v, name, lo, hi, x); !s) return s;
    into = float(x);
    return {};
  };
  const auto bool_field = [&](const char* name, bool& into) -> Status {
    const io::Json* v = r.optional(name);
    return v ? io::read_bool(file, *v, name, into) : Status{};
  };
  // Springs and bone squash came later: a sidecar without them has none.
  const auto names_field = [&](const char* name, std::vector<std::string>& into) -> Status {
    const io::Json* v = r.optional(name);
    if (!v) return {};
    const std::vector<io::Json>* items = nullptr;
    if (Status s = io::read_array(file, *v, name, 0, 10000, items); !s) return s;
    std::vector<std::string> names(items->size());
    for (size_t k = 0; k < items->size(); ++k) {
      if (Status s = io::read_string(file, (*items)[k], name, names[k]); !s) return s;
      if (names[k].empty()) return io::error_at(file, (*items)[k], std::string(name) + ": an empty joint name");
    }
    into = std::move(names);
    return {};
  };
  // The style's files came later too: a sidecar without them has no style. A relative path is the
  // scene folder's, as the clip's is.
  const auto path_field = [&](const char* name, std::string& into) -> Status {
    const io::Json* v = r.optional(name);
    if (!v) return {};
    if (Status s = io::read_string(file, *v, name, into); !s) return s;
    if (into.empty()) return io::error_at(file, *v, std::string(name) + ": an empty path");
    if (const std::filesystem::path p(into); p.is_relative())
      into = (std::filesystem::path(scene_path).parent_path() / p).lexically_normal().string();
    return {};
  };
  if (Status s = number_field("exaggerate", -scene::kMaxExaggerate, scene::kMaxExaggerate, st.exaggerate); !s) return s;
  if (const io::Json* v = r.optional("mode")) {
    std::string m;
    if (Status s = io::read_string(file, *v, "mode", m); !s) return s;
    if (m == "paper") st.mode = ExaggerateMode::paper;
    else if (m == "detail") st.mode = ExaggerateMode::detail_preserving;
    else return io::error_at(file, *v, "mode '" + m + "': expected paper or detail");
  }
  // Each read in the file format's order; the first failure is the answer.
  for (const Status& s :
       {bool_field("foot_lock", st.foot_lock), number_field("feet_together", 0.0, 1.0, st.feet_together),
        bool_field("jump", st.jump),
        number_field("time_shift", -scene::kMaxTimeShift, scene::kMaxTimeShift, st.time_shift),
        number_field("cartoon_filter", -scene::kMaxCartoonFilter, scene::kMaxCartoonFilter, st.cartoon_filter),
        names_field("springs", st.springs),
        number_field("spring_stiffness", scene::kMinSpringStiffness, scene::kMaxSpringStiffness, st.spring_stiffness),
        number_field("spring_damping", 0.0, scene::kMaxSpringDamping, st.spring_damping),
        names_field("bone_squash", st.bone_squash),
        number_field("squash_strength", 0.0, scene::kMaxSquashStrength, st.squash_strength),
        path_field("style", st.style_reference), path_field("style_neutral", st.style_neutral),
        path_field("style_table", st.style_table),
        number_field("style_amount", -scene::kMaxStyleAmount, scene::kMaxStyleAmount, st.style_amount), r.finish()})
    if (!s) return s;
  out = std::move(c);
  return {};
}

}  // namespace toonamp::editor::detail

namespace toonamp::editor {

const char* clip_handle_name(ClipHandle handle) {
  switch (handle) {
    case ClipHandle::amplitude: return "amplitude";
    case ClipHandle::time: return "time";
    case ClipHandle::filter: return "filter";
  }
  return "?";
}

bool Editor::open_clip(const std::string& path, std::string& error, const std::string& animation) {
  State& s = *state_;
  if (!scene::is_clip_path(path)) {
    error = path + ": expected a .bvh, .gltf or .glb file";
    s.status = error;
    return false;
  }
  std::error_code ec;
  const std::filesystem::path absolute = std::filesystem::absolute(path, ec);
  ClipDocument next;
  next.path = ec ? path : absolute.lexically_normal().string();
  next.animation = animation;
  next.settings = s.clip.path.empty() ? scene::ClipSettings{} : s.clip.settings;  // keep the handles
  if (next.path != s.clip.path) {  // but not the joints: they belong to the other skeleton
    next.settings.springs.clear();
    next.settings.bone_squash.clear();
    next.settings.style_reference.clear();  // the style was picked for that clip's skeleton
    next.settings.style_neutral.clear();
    next.settings.style_table.clear();
  }
  // A glTF's first animation is named in the document, so the picker shows it.
  std::string load_error;
  if (!detail::sync_clip(s, next, load_error)) {
    error = load_error;
    s.status = error;
    std::string ignored;
    (void)detail::sync_clip(s, s.clip, ignored);
    return false;
  }
  next.animation = s.clip_loaded->source->animation;
  if (!detail::commit_clip(s, next, "opened clip " + std::filesystem::path(path).filename().string() +
                                        detail::warnings_note(*s.clip_loaded->source))) {
    error = s.status;
    return false;
  }
  s.clip_show = ClipShow::side_by_side;
  s.show_tab = Tab::clip;
  return true;
}

bool Editor::close_clip() {
  State& s = *state_;
  if (s.clip.path.empty()) return false;
  return detail::commit_clip(s, ClipDocument{}, "closed the clip");
}

bool Editor::set_clip_animation(const std::string& animation) {
  State& s = *state_;
  if (s.clip.path.empty()) {
    s.status = "no clip open";
    return false;
  }
  if (animation == s.clip.animation) return false;
  ClipDocument next = s.clip;
  next.animation = animation;
  return detail::commit_clip(s, next, "animation " + (animation.empty() ? std::string("(unnamed)") : animation));
}

bool Editor::set_clip_settings(const scene::ClipSettings& settings) {
  State& s = *state_;
  if (s.clip.path.empty()) {
    s.status = "no clip open";
    return false;
  }
  if (s.live_edit) detail::commit_live(s);
  if (settings == s.clip.settings) return false;
  ClipDocument next = s.clip;
  next.settings = settings;
  return detail::commit_clip(s, next, "clip settings changed");
}

void Editor::edit_clip_settings(const scene::ClipSettings& settings) {
  State& s = *state_;
  if (s.clip.path.empty() || settings == s.clip.settings) return;
  s.clip.settings = settings;
  s.live_edit = true;
  std::string ignored;
  (void)detail::sync_clip(s, s.clip, ignored);  // cached: only the settings change
}

void Editor::end_clip_edit() {
  State& s = *state_;
  if (!s.live_edit) return;
  detail::commit_live(s);
  s.status = "clip settings changed";
}

bool Editor::toggle_foot_lock() {
  State& s = *state_;
  if (s.clip.path.empty()) {
    s.status = "no clip open";
    return false;
  }
  scene::ClipSettings next = s.clip.settings;
  next.foot_lock = !next.foot_lock;
  if (!set_clip_settings(next)) return false;
  if (next.foot_lock && s.clip_loaded && !s.clip_loaded->amplified->has_legs())
    s.status = "foot lock on, but no legs were found (by joint name or by the skeleton's shape): it does nothing";
  else
    s.status = next.foot_lock ? "foot lock on" : "foot lock off";
  return true;
}

const ClipDocument& Editor::clip() const { return state_->clip; }

std::vector<std::string> Editor::clip_animations() const {
  const State& s = *state_;
  if (!s.clip_loaded) return {};
  return s.clip_loaded->source->animation_names;
}

bool Editor::bake_clip(const std::string& bvh_path, std::string& error) {
  State& s = *state_;
  if (s.live_edit) detail::commit_live(s);
  if (!s.clip_loaded) error = "no clip open: open a .bvh first";
  else if (std::filesystem::path(bvh_path).extension() != ".bvh") error = bvh_path + ": the baked file must end in .bvh";
  if (error.empty()) {
    try {
      scene::bake_to_bvh(*s.clip_loaded->amplified, bvh_path);
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  s.status = error.empty() ? "baked " + bvh_path : "bake failed: " + error;
  return error.empty();
}

void Editor::request_clip_export(const std::string& gif_path) {
  state_->clip_export_request = gif_path;
  state_->status = "exporting " + gif_path + " ...";
}

std::optional<std::string> Editor::take_clip_export_request() {
  std::optional<std::string> r = std::move(state_->clip_export_request);
  state_->clip_export_request.reset();
  return r;
}

bool Editor::clip_export_requested() const { return state_->clip_export_request.has_value(); }

void Editor::handle_drag(ClipHandle handle, glm::vec2 delta) {
  State& s = *state_;
  if (s.clip.path.empty()) return;
  const glm::vec2 at = detail::handle_position(s.curve, handle, s.clip.settings) + delta;
  edit_clip_settings(detail::settings_from_handle(s.curve, handle, at, s.clip.settings));
}

std::optional<glm::vec2> Editor::clip_handle_position(ClipHandle handle) const {
  const State& s = *state_;
  if (s.clip.path.empty() || !s.curve_drawn) return std::nullopt;
  return detail::handle_position(s.curve, handle, s.clip.settings);
}

std::optional<Editor::Rect> Editor::clip_curve_rect() const {
  const State& s = *state_;
  if (s.clip.path.empty() || !s.curve_drawn) return std::nullopt;
  return Rect{s.curve.lo, s.curve.hi};
}

void Editor::set_clip_show(ClipShow show) { state_->clip_show = show; }
ClipShow Editor::clip_show() const { return state_->clip_show; }
double Editor::clip_time() const { return state_->clip_time; }

std::optional<Editor::ClipView> Editor::clip_view() {
  State& s = *state_;
  if (!s.clip_loaded) return std::nullopt;
  ClipView v;
  v.source = s.clip_loaded->source.get();
  v.clip = s.clip_loaded->amplified.get();
  v.time = s.clip_time;
  v.show = s.clip_show;
  v.source_version = s.clip_loaded->version;
  v.settings_version = s.clip_settings_version;
  v.viewport = s.clip_viewport;
  return v;
}

}  // namespace toonamp::editor
