// The document (an io::Scene), its undo history of snapshots, and the playback that follows it.

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "editor_state.h"
#include "toonamp/io/file.h"
#include "toonamp/scene/file_error.h"

namespace toonamp::editor::detail {

namespace {

constexpr std::size_t kMaxUndo = 500;

// What the world cannot change in place: everything an object is built from.
bool same_build(const io::SceneObject& a, const io::SceneObject& b) {
  return a.name == b.name && a.desc.strokes == b.desc.strokes && a.desc.sprite == b.desc.sprite &&
         a.desc.lattice == b.desc.lattice && a.sprite_image == b.sprite_image &&
         a.parent == b.parent;
}

// Whether `later` is `earlier` with paint added at the end (painted live, no rebuild).
bool paint_added(const std::vector<io::RolePaint>& earlier, const std::vector<io::RolePaint>& later) {
  if (later.size() < earlier.size()) return false;
  for (std::size_t i = 0; i < earlier.size(); ++i)
    if (!(earlier[i] == later[i])) return false;
  return true;
}

std::string current_dir(const State& s) {
  if (!s.path.empty()) {
    const auto parent = std::filesystem::path(s.path).parent_path();
    return parent.empty() ? std::string(".") : parent.string();
  }
  std::error_code ec;
  const auto cwd = std::filesystem::current_path(ec);
  return ec ? std::string(".") : cwd.string();
}

}  // namespace

std::string scene_dir_of(const State& s) { return current_dir(s); }

bool sync_player(State& s, const io::Scene& target, std::string& error) {
  const std::string dir = current_dir(s);
  bool rebuild = !s.player || s.played.size() != target.objects.size() || dir != s.played_dir;
  for (std::size_t i = 0; !rebuild && i < target.objects.size(); ++i)
    rebuild = !same_build(s.played[i], target.objects[i]) ||
              !paint_added(s.played[i].roles, target.objects[i].roles);
  if (!rebuild) {
    World& world = s.player->world();
    const auto ids = s.player->ids();
    for (std::size_t i = 0; i < target.objects.size(); ++i) {
      io::SceneObject& was = s.played[i];
      const io::SceneObject& now = target.objects[i];
      Status st;
      // Motion first: set_amplifiers may depend on the motion's kind (rotation profiles).
      if (!(was.desc.motion == now.desc.motion) && (st = world.set_motion(ids[i], now.desc.motion), !st)) {
        rebuild = true;
        break;
      }
      if (!(was.desc.amplifiers == now.desc.amplifiers) &&
          (st = world.set_amplifiers(ids[i], now.desc.amplifiers), !st)) {
        rebuild = true;
        break;
      }
      if (!(was.desc.solver == now.desc.solver) && (st = world.set_solver(ids[i], now.desc.solver), !st)) {
        rebuild = true;
        break;
      }
      for (std::size_t k = was.roles.size(); k < now.roles.size(); ++k)
        if (st = world.paint_roles(ids[i], now.roles[k].polygon, now.roles[k].role); !st) {
          rebuild = true;
          break;
        }
      if (rebuild) break;
      was = now;
    }
  }
  if (!rebuild) return true;
  // The still strokes are drawn from the document itself, so the player does without them and a
  // pen stroke never restarts the animation.
  io::Scene played = target;
  played.strokes.clear();
  try {
    auto player = std::make_unique<scene::Player>(played, dir);
    s.player = std::move(player);
    s.played = played.objects;
    s.played_dir = dir;
    return true;
  } catch (const std::exception& e) {
    error = e.what();
    // The old player may have been partly updated above: rebuild it from the document it showed.
    if (s.player) {
      io::Scene old = s.doc;
      old.strokes.clear();
      try {
        s.player = std::make_unique<scene::Player>(old, s.played_dir);
        s.played = old.objects;
      } catch (const std::exception&) {
        s.player.reset();
        s.played.clear();
      }
    }
    return false;
  }
}

void apply_live(State& s, std::size_t object) {
  std::string error;
  if (!sync_player(s, s.doc, error)) s.status = "refused: " + error;
  (void)object;
}

namespace {
// The serial of a new version (s.doc and s.clip): the saved one's when it has the saved
// content again, so an edit undone by hand leaves the document clean.
std::uint64_t serial_for(State& s) {
  return s.doc == s.saved_doc && s.clip == s.saved_clip ? s.saved_serial : s.next_serial++;
}
}  // namespace

bool commit(State& s, io::Scene candidate, const std::string& what) {
  if (s.live_edit) commit_live(s);
  std::string error;
  if (!sync_player(s, candidate, error)) {
    s.status = what + " refused: " + error;
    return false;
  }
  s.doc = std::move(candidate);
  s.history.resize(s.cursor + 1);
  s.history.push_back({s.doc, s.clip, serial_for(s)});
  if (s.history.size() > kMaxUndo) s.history.erase(s.history.begin());
  s.cursor = s.history.size() - 1;
  if (s.selected && *s.selected >= s.doc.objects.size()) s.selected.reset();
  s.status = what;
  return true;
}

void commit_live(State& s) {
  if (!s.live_edit) return;
  s.live_edit = false;
  s.history.resize(s.cursor + 1);
  s.history.push_back({s.doc, s.clip, serial_for(s)});
  if (!(s.history[s.history.size() - 2].clip.settings == s.clip.settings)) ++s.clip_settings_version;
  if (s.history.size() > kMaxUndo) s.history.erase(s.history.begin());
  s.cursor = s.history.size() - 1;
}

void reset_history(State& s) {
  s.history.clear();
  s.history.push_back({s.doc, s.clip, s.next_serial++});
  s.cursor = 0;
  s.saved_serial = s.history[0].serial;
  s.saved_doc = s.doc;
  s.saved_clip = s.clip;
  s.live_edit = false;
  s.dirty_time = 0.0;
}

Box rest_box(const io::SceneObject& object) {
  Box b;
  for (const Stroke& st : object.desc.strokes)
    for (const StrokePoint& p : st.points) b.add(p.position);
  if (object.desc.sprite) {
    b.add(object.desc.sprite->min);
    b.add(object.desc.sprite->max);
  }
  return b;
}

Box current_box(const State& s, std::size_t object) {
  if (s.player && object < s.player->ids().size()) {
    const LatticeView v = s.player->world().lattice(s.player->ids()[object]);
    Box b;
    for (std::size_t n = 0; n < v.x.size() && n < v.y.size(); ++n) b.add({v.x[n], v.y[n]});
    if (!b.empty) return b;
  }
  return object < s.doc.objects.size() ? rest_box(s.doc.objects[object]) : Box{};
}

std::optional<std::size_t> object_at(const State& s, glm::vec2 canvas) {
  for (std::size_t i = s.doc.objects.size(); i-- > 0;) {
    if (rest_box(s.doc.objects[i]).contains(canvas, 4.f)) return i;
    if (current_box(s, i).contains(canvas)) return i;
  }
  return std::nullopt;
}

std::string unique_name(const io::Scene& scene, const std::string& stem) {
  for (int n = 1;; ++n) {
    const std::string name = stem + " " + std::to_string(n);
    bool used = false;
    for (const io::SceneObject& o : scene.objects) used = used || o.name == name;
    if (!used) return name;
  }
}

}  // namespace toonamp::editor::detail

namespace toonamp::editor {

using detail::commit;

// --- file ---------------------------------------------------------------------------------------

bool Editor::open(const std::string& file, std::string& error) {
  State& s = *state_;
  io::Scene loaded;
  if (const Status st = io::load_scene(file, loaded); !st) {  // file:line:column: message
    error = st.message();
    s.status = error;
    return false;
  }
  // Build it before adopting it: a scene the runtime refuses leaves the document as it was.
  const std::string old_path = s.path;
  s.path = file;
  if (!detail::sync_player(s, loaded, error)) {
    s.path = old_path;
    std::string ignored;
    (void)detail::sync_player(s, s.doc, ignored);
    error = file + ": " + error;
    s.status = error;
    return false;
  }
  s.doc = std::move(loaded);
  s.selected.reset();
  s.pivots.clear();
  // The clip saved beside the scene, if any; one that cannot come back leaves the scene open.
  std::string clip_note;
  ClipDocument clip;
  std::optional<ClipDocument> saved;
  if (const Status st = detail::read_clip_sidecar(file, saved); !st) clip_note = "; clip not restored: " + st.message();
  else if (saved) clip = std::move(*saved);
  std::string clip_error;
  if (!detail::sync_clip(s, clip, clip_error)) {
    clip_note = "; clip not restored: " + clip_error;
    clip = {};
    (void)detail::sync_clip(s, clip, clip_error);
  }
  s.clip = clip;
  if (!clip.path.empty()) s.show_tab = Tab::clip;
  if (!clip.path.empty() && s.clip_loaded) clip_note += detail::warnings_note(*s.clip_loaded->source);
  detail::reset_history(s);
  s.view_set_by_user = false;
  resize(s.window_size, s.content_scale);
  s.status = "opened " + file + clip_note;
  return true;
}

namespace {

// Sprite paths are written relative to the scene's folder; saving elsewhere makes them absolute
// so they still resolve.
void absolutize_sprites(io::Scene& scene, const std::string& from_dir) {
  for (io::SceneObject& o : scene.objects) {
    if (o.sprite_image.empty()) continue;
    const std::filesystem::path p(o.sprite_image);
    if (!p.is_absolute()) o.sprite_image = (std::filesystem::absolute(from_dir) / p).lexically_normal().string();
  }
}

}  // namespace

bool Editor::save(const std::string& file, std::string& error) {
  State& s = *state_;
  detail::commit_live(s);
  if (file.empty()) {
    error = "no file name to save to";
    s.status = error;
    return false;
  }
  const std::string old_dir = detail::scene_dir_of(s);
  const auto new_parent = std::filesystem::path(file).parent_path();
  const std::string new_dir = std::filesystem::absolute(new_parent.empty() ? "." : new_parent).string();
  io::Scene out = s.doc;
  const bool moved = std::filesystem::absolute(old_dir).lexically_normal() !=
                     std::filesystem::path(new_dir).lexically_normal();
  if (moved) absolutize_sprites(out, old_dir);
  try {
    scene::check_written(io::save_scene(file, out));
    // The clip rides beside the scene (io::Scene has no place for it); none: no stale sidecar.
    detail::write_clip_sidecar(file, s.clip);
  } catch (const std::exception& e) {
    error = e.what();
    s.status = "save failed: " + error;
    return false;
  }
  if (moved) {
    // Every version in the history gets the same absolute paths, so undo stays exact.
    absolutize_sprites(s.doc, old_dir);
    for (Snapshot& snap : s.history) absolutize_sprites(snap.scene, old_dir);
  }
  s.path = file;
  std::string ignored;
  (void)detail::sync_player(s, s.doc, ignored);
  s.saved_serial = s.history[s.cursor].serial;
  s.saved_doc = s.history[s.cursor].scene;
  s.saved_clip = s.history[s.cursor].clip;
  s.dirty_time = 0.0;
  s.status = "saved " + file;
  return true;
}

const std::string& Editor::path() const { return state_->path; }

bool Editor::dirty() const {
  return state_->live_edit || state_->history[state_->cursor].serial != state_->saved_serial;
}

void Editor::new_document() {
  State& s = *state_;
  s.doc = io::Scene{};
  s.clip = {};
  s.path.clear();
  s.selected.reset();
  s.pivots.clear();
  std::string ignored;
  (void)detail::sync_player(s, s.doc, ignored);
  (void)detail::sync_clip(s, s.clip, ignored);
  detail::reset_history(s);
  s.status = "new document";
}

std::string Editor::scene_dir() const { return detail::scene_dir_of(*state_); }

std::string Editor::autosave_path() const {
  const State& s = *state_;
  if (!s.path.empty()) return s.path + ".autosave";
  std::filesystem::path base;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) base = xdg;
  else if (const char* home = std::getenv("HOME"); home && *home) base = std::filesystem::path(home) / ".cache";
  else base = std::filesystem::temp_directory_path();
  return (base / "toonamp" / "autosave.json").string();
}

void Editor::set_autosave_interval(double interval_s) { state_->autosave_interval = interval_s; }

bool Editor::autosave_now(std::string& error) {
  State& s = *state_;
  const std::string file = autosave_path();
  try {
    const auto parent = std::filesystem::path(file).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
    io::Scene out = s.doc;
    if (s.path.empty()) absolutize_sprites(out, detail::scene_dir_of(s));
    scene::check_written(io::write_file_atomic(file, io::to_scene_json(out)));
    // The clip's settings beside it, as save() does (opening the autosave brings them back).
    detail::write_clip_sidecar(file, s.clip);
  } catch (const std::exception& e) {
    error = e.what();
    s.status = "autosave failed: " + error;
    return false;
  }
  s.dirty_time = 0.0;
  s.status = "autosaved to " + file;
  return true;
}

// --- quit ---------------------------------------------------------------------------------------

bool Editor::wants_quit() const { return state_->quit; }

void Editor::request_quit() {
  if (dirty()) state_->quit_prompt = true;
  else state_->quit = true;
}

bool Editor::quit_prompt_open() const { return state_->quit_prompt; }

bool Editor::answer_quit_prompt(QuitAnswer answer, std::string& error) {
  State& s = *state_;
  switch (answer) {
    case QuitAnswer::cancel:
      s.quit_prompt = false;
      return true;
    case QuitAnswer::discard:
      s.quit_prompt = false;
      s.quit = true;
      return true;
    case QuitAnswer::save:
      if (s.path.empty()) {
        error = "the document has no file yet: use Save As";
        s.status = error;
        return false;
      }
      if (!save(s.path, error)) return false;  // the prompt stays: nothing is lost
      s.quit_prompt = false;
      s.quit = true;
      return true;
  }
  return false;
}

// --- export -------------------------------------------------------------------------------------

void Editor::request_export(const std::string& gif_path) {
  state_->export_request = gif_path;
  state_->status = "exporting " + gif_path + " ...";
}

std::optional<std::string> Editor::take_export_request() {
  std::optional<std::string> r = std::move(state_->export_request);
  state_->export_request.reset();
  return r;
}

void Editor::export_finished(bool ok, const std::string& message) {
  state_->status = (ok ? "exported " : "export failed: ") + message;
}

// --- undo ---------------------------------------------------------------------------------------

bool Editor::undo() {
  State& s = *state_;
  detail::commit_live(s);
  if (s.cursor == 0) return false;
  std::string error;
  if (!detail::sync_player(s, s.history[s.cursor - 1].scene, error) ||
      !detail::sync_clip(s, s.history[s.cursor - 1].clip, error)) {
    (void)detail::sync_player(s, s.doc, error);
    s.status = "undo refused: " + error;
    return false;
  }
  --s.cursor;
  s.doc = s.history[s.cursor].scene;
  s.clip = s.history[s.cursor].clip;
  if (s.selected && *s.selected >= s.doc.objects.size()) s.selected.reset();
  s.status = "undo";
  return true;
}

bool Editor::redo() {
  State& s = *state_;
  detail::commit_live(s);
  if (s.cursor + 1 >= s.history.size()) return false;
  std::string error;
  if (!detail::sync_player(s, s.history[s.cursor + 1].scene, error) ||
      !detail::sync_clip(s, s.history[s.cursor + 1].clip, error)) {
    (void)detail::sync_player(s, s.doc, error);
    s.status = "redo refused: " + error;
    return false;
  }
  ++s.cursor;
  s.doc = s.history[s.cursor].scene;
  s.clip = s.history[s.cursor].clip;
  if (s.selected && *s.selected >= s.doc.objects.size()) s.selected.reset();
  s.status = "redo";
  return true;
}

std::size_t Editor::undo_steps() const { return state_->cursor; }
std::size_t Editor::redo_steps() const { return state_->history.size() - 1 - state_->cursor; }

const io::Scene& Editor::scene() const { return state_->doc; }

}  // namespace toonamp::editor
