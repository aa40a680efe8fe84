// Editor: construction, the per-frame update (playback and the autosave clock), small accessors.

#include "toonamp/editor/editor.h"

#include <algorithm>
#include <cmath>

#include "editor_state.h"

namespace toonamp::editor {

Editor::Editor() : state_(std::make_unique<State>()) {
  std::string ignored;
  (void)detail::sync_player(*state_, state_->doc, ignored);
  detail::reset_history(*state_);
  resize(state_->window_size, 1.f);
}

Editor::~Editor() = default;

void Editor::update(double dt) {
  State& s = *state_;
  if (!(dt > 0.0)) return;
  if (s.player) s.player->step(static_cast<float>(dt));
  if (s.clip_loaded) {
    // The clip loops over the longer of the original and the amplified.
    const scene::AmplifiedClip& c = *s.clip_loaded->amplified;
    const double loop = std::max(c.source().clip.duration(), c.duration());
    s.clip_time = loop > 0.0 ? std::fmod(s.clip_time + dt, loop) : 0.0;
  }
  // Autosave counts dirty time only: a document left untouched is not rewritten.
  if (!dirty()) {
    s.dirty_time = 0.0;
    return;
  }
  s.dirty_time += dt;
  if (s.dirty_time >= s.autosave_interval) {
    std::string error;
    if (!autosave_now(error)) s.dirty_time = 0.0;  // try again after another interval
  }
}

bool Editor::animating() const {
  const State& s = *state_;
  return !s.doc.objects.empty() || s.clip_loaded != nullptr || s.gesture != Gesture::none || s.clip_dragging.has_value() ||
         s.live_edit;
}

const char* amplifier_name(Amplifier amplifier) {
  switch (amplifier) {
    case Amplifier::squash_stretch: return "Squash & stretch";
    case Amplifier::arcs: return "Arcs";
    case Amplifier::anticipation: return "Anticipation";
    case Amplifier::follow_through: return "Follow-through";
    case Amplifier::secondary_motion: return "Secondary motion";
    case Amplifier::slow_in_out: return "Slow-in / slow-out";
    case Amplifier::staging: return "Staging";
  }
  return "?";
}

const std::string& Editor::status_message() const { return state_->status; }
void Editor::set_status_message(const std::string& message) { state_->status = message; }

void Editor::show_help(bool show) { state_->help = show; }
bool Editor::help_shown() const { return state_->help; }

std::optional<Editor::Rect> Editor::amplifier_icon_rect(Amplifier amplifier) const {
  return state_->icon_rects[static_cast<int>(amplifier)];
}

std::optional<Editor::Rect> Editor::profile_widget_rect(ProfileKind kind) const {
  return state_->profile_rects[static_cast<int>(kind)];
}

std::optional<Editor::Rect> Editor::control_rect(const std::string& label) const {
  const auto it = state_->control_rects.find(label);
  if (it == state_->control_rects.end()) return std::nullopt;
  return it->second;
}

void Editor::show_tab(Tab tab) { state_->show_tab = tab; }

void Editor::set_break_point_kind(ProfileKind kind) { state_->break_point_kind = kind; }

}  // namespace toonamp::editor
