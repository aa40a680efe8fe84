// The canvas: view (pan, zoom), the tools as state machines over pointer events, recording by
// direct manipulation, and what the canvas draws.

#include <algorithm>
#include <cmath>
#include <span>

#include <glm/geometric.hpp>

#include "editor_state.h"

namespace toonamp::editor {

namespace {

constexpr float kHandleDistance = 34.f;  // window px from the object's box to its handles
constexpr float kHandleRadius = 14.f;    // window px: where a handle can be grabbed
constexpr float kToolbarWidth = 320.f;   // the toolbar on the right (the canvas fits beside it)

// Gesture preview colours.
constexpr Color kLassoColor{0.3f, 0.3f, 0.35f, 0.8f};
constexpr Color kEraserColor{0.6f, 0.6f, 0.6f, 0.35f};
constexpr Color kRigidBrushColor{0.85f, 0.2f, 0.2f, 0.35f};
constexpr Color kStationaryBrushColor{0.15f, 0.35f, 0.9f, 0.35f};
constexpr Color kLinkColor{0.1f, 0.65f, 0.3f, 0.9f};
constexpr Color kPoseColor{0.55f, 0.2f, 0.85f, 0.9f};

float wrap_angle(float a) {
  constexpr float kPi = 3.14159265358979f;
  while (a > kPi) a -= 2.f * kPi;
  while (a < -kPi) a += 2.f * kPi;
  return a;
}

std::vector<glm::vec2> positions(std::span<const StrokePoint> pts) {
  std::vector<glm::vec2> out;
  out.reserve(pts.size());
  for (const StrokePoint& p : pts) out.push_back(p.position);
  return out;
}

}  // namespace

// --- view ---------------------------------------------------------------------------------------

CanvasView Editor::view() const { return state_->view; }
Color Editor::background() const {
  const State& s = *state_;
  // The clip preview's paper, as `toonamp clip` draws it.
  if (s.clip_loaded && s.clip_show != ClipShow::scene) return {0.97f, 0.95f, 0.9f, 1.f};
  return s.doc.canvas.background;
}

glm::vec2 Editor::to_canvas(glm::vec2 window) const {
  return window / state_->view.scale + state_->view.origin;
}
glm::vec2 Editor::to_window(glm::vec2 canvas) const {
  return (canvas - state_->view.origin) * state_->view.scale;
}

void Editor::resize(glm::vec2 window_size, float content_scale) {
  State& s = *state_;
  s.window_size = glm::max(window_size, glm::vec2(1.f));
  s.content_scale = content_scale > 0.f ? content_scale : 1.f;
  if (s.view_set_by_user) return;
  // Fit the canvas into the window left of the toolbar, centred, never enlarged.
  const glm::vec2 area{std::max(s.window_size.x - kToolbarWidth, 64.f),
                       std::max(s.window_size.y - detail::kStatusBarHeight, 64.f)};
  const glm::vec2 canvas{float(s.doc.canvas.width), float(s.doc.canvas.height)};
  s.view.scale = std::min({1.f, 0.92f * area.x / canvas.x, 0.92f * area.y / canvas.y});
  s.view.origin = 0.5f * canvas - 0.5f * area / s.view.scale;
}

void Editor::scroll(glm::vec2 position, float delta) {
  State& s = *state_;
  if (!std::isfinite(delta) || delta == 0.f) return;
  const glm::vec2 c = to_canvas(position);
  s.view.scale = std::clamp(s.view.scale * std::pow(1.15f, delta), 0.05f, 40.f);
  s.view.origin = c - position / s.view.scale;  // the point under the cursor stays put
  s.view_set_by_user = true;
}

// --- tools ---------------------------------------------------------------------------------------

const char* tool_name(Tool tool) {
  switch (tool) {
    case Tool::pen: return "Pen";
    case Tool::eraser: return "Eraser";
    case Tool::lasso: return "Lasso";
    case Tool::select: return "Select";
    case Tool::rigid_brush: return "Rigid brush";
    case Tool::stationary_brush: return "Stationary brush";
    case Tool::parent_link: return "Parent link";
    case Tool::anticipation_pose: return "Anticipation pose";
    case Tool::break_point: return "Break-point";
  }
  return "?";
}

void Editor::set_tool(Tool tool) {
  state_->tool = tool;
  state_->gesture = Gesture::none;
  state_->sketch.clear();
}
Tool Editor::tool() const { return state_->tool; }

void Editor::set_pen(float width, Color color) {
  if (std::isfinite(width) && width > 0.f) state_->pen_width = std::min(width, 200.f);
  state_->pen_color = color;
}
void Editor::set_brush_radius(float radius_px) {
  if (std::isfinite(radius_px) && radius_px > 0.f) state_->brush_radius = std::min(radius_px, 500.f);
}
void Editor::set_overlays(const scene::Overlays& overlays) { state_->overlays = overlays; }
const scene::Overlays& Editor::overlays() const { return state_->overlays; }

void Editor::select(std::optional<std::size_t> object) {
  if (object && *object >= state_->doc.objects.size()) object.reset();
  state_->selected = object;
}
std::optional<std::size_t> Editor::selected() const { return state_->selected; }
bool Editor::recording() const {
  return state_->gesture == Gesture::translate || state_->gesture == Gesture::rotate;
}

std::optional<glm::vec2> Editor::radial_handle(RadialHandle handle) const {
  const State& s = *state_;
  if (!s.selected) return std::nullopt;
  const Box b = detail::rest_box(s.doc.objects[*s.selected]);
  if (b.empty) return std::nullopt;
  const glm::vec2 lo = to_window(b.min), hi = to_window(b.max);
  const glm::vec2 c = 0.5f * (lo + hi);
  switch (handle) {
    case RadialHandle::translate: return glm::vec2(hi.x + kHandleDistance, c.y);
    case RadialHandle::rotate: return glm::vec2(c.x, lo.y - kHandleDistance);
    case RadialHandle::pivot: return to_window(*pivot());
    case RadialHandle::rigid_brush:
    case RadialHandle::stationary_brush:
      // Follow-through adds the two brush icons below the object (paper Fig. 10g).
      if (!s.doc.objects[*s.selected].desc.amplifiers.follow_through.enabled) return std::nullopt;
      return glm::vec2(c.x + (handle == RadialHandle::rigid_brush ? -kHandleDistance : kHandleDistance),
                       hi.y + kHandleDistance);
  }
  return std::nullopt;
}

void Editor::pointer(const PointerEvent& e) {
  State& s = *state_;
  // The clip preview covers the canvas: its tools would draw where nothing shows.
  if (s.clip_loaded && s.clip_show != ClipShow::scene && s.gesture == Gesture::none) {
    if (e.kind == PointerEvent::Kind::down)
      s.status = "the clip covers the canvas: pick \"scene\" in the Clip tab to draw";
    return;
  }
  const glm::vec2 c = to_canvas(e.position);
  using Kind = PointerEvent::Kind;

  if (e.kind == Kind::down) {
    if (s.gesture != Gesture::none) return;  // one gesture at a time
    s.gesture_button = e.button;
    s.last_window = e.position;
    s.last_time = e.time;
    if (e.button != 0 || s.space_held) {
      s.gesture = Gesture::pan;
      return;
    }
    s.sketch.clear();
    switch (s.tool) {
      case Tool::select: {
        auto near = [&](RadialHandle h) {
          const auto p = radial_handle(h);
          return p && glm::length(*p - e.position) <= kHandleRadius;
        };
        if (s.selected && near(RadialHandle::rigid_brush)) {
          set_tool(Tool::rigid_brush);
        } else if (s.selected && near(RadialHandle::stationary_brush)) {
          set_tool(Tool::stationary_brush);
        } else if (s.selected && near(RadialHandle::pivot)) {
          s.gesture = Gesture::pivot;
        } else if (s.selected && near(RadialHandle::translate)) {
          s.gesture = Gesture::translate;
          s.rec_t0 = e.time;
          s.rec_start = c;
          s.rec_translation = {{0.f, c}};
        } else if (s.selected && near(RadialHandle::rotate)) {
          s.gesture = Gesture::rotate;
          s.rec_t0 = e.time;
          const glm::vec2 d = c - *pivot();
          s.rec_last_raw_angle = std::atan2(d.y, d.x);
          s.rec_angle = 0.f;
          s.rec_rotation = {{0.f, 0.f}};
        } else {
          select(detail::object_at(s, c));
          s.status = s.selected ? "selected '" + s.doc.objects[*s.selected].name + "'" : "";
        }
        return;
      }
      case Tool::break_point: {
        if (!s.selected) {
          s.status = "break-point: select an object with a recorded path first";
          return;
        }
        const float tolerance = 10.f / s.view.scale;
        if (const auto u = path_parameter_at(*s.selected, c, tolerance))
          add_break_point(*s.selected, *u, s.break_point_kind);
        else s.status = "break-point: click on the motion path";
        return;
      }
      default: {
        s.gesture = Gesture::sketch;
        float w = s.pen_width;
        if (s.tool == Tool::pen && e.pressure >= 0.f) w = s.pen_width * (0.15f + 0.85f * std::clamp(e.pressure, 0.f, 1.f));
        s.smoothed_width = w;
        s.sketch.push_back({c, w});
        return;
      }
    }
  }

  if (s.gesture == Gesture::none) return;
  if (e.button != s.gesture_button && e.kind == Kind::up) return;
  const bool needs_object = s.gesture == Gesture::translate || s.gesture == Gesture::rotate ||
                            s.gesture == Gesture::pivot;
  if (needs_object && (!s.selected || *s.selected >= s.doc.objects.size())) {
    s.gesture = Gesture::none;  // the object went away mid-drag (undo): drop the gesture
    return;
  }

  switch (s.gesture) {
    case Gesture::none: return;
    case Gesture::pan: {
      s.view.origin -= (e.position - s.last_window) / s.view.scale;
      s.view_set_by_user = true;
      break;
    }
    case Gesture::sketch: {
      const glm::vec2 last = s.sketch.back().position;
      const float dist = glm::length(c - last);
      if (dist > 0.25f / s.view.scale) {
        float w = s.pen_width;
        if (s.tool == Tool::pen) {
          if (e.pressure >= 0.f) {
            w = s.pen_width * (0.15f + 0.85f * std::clamp(e.pressure, 0.f, 1.f));
          } else {
            // Faster = thinner, smoothed so the ribbon does not flicker with the event rate.
            const double dt = e.time - s.last_time;
            const float speed = dt > 1e-4 ? dist / float(dt) : 0.f;
            const float target = s.pen_width * std::clamp(1.2f - speed / 1500.f, 0.35f, 1.f);
            s.smoothed_width += 0.3f * (target - s.smoothed_width);
            w = s.smoothed_width;
          }
        }
        s.sketch.push_back({c, w});
      }
      break;
    }
    case Gesture::translate: {
      const float t = float(e.time - s.rec_t0);
      if (t >= s.rec_translation.back().t) s.rec_translation.push_back({t, c});
      if (s.player && *s.selected < s.player->ids().size())
        (void)s.player->world().set_transform(s.player->ids()[*s.selected], {0.f, c - s.rec_start});
      break;
    }
    case Gesture::rotate: {
      const glm::vec2 p = *pivot();
      const glm::vec2 d = c - p;
      if (glm::length(d) > 1e-3f) {
        const float raw = std::atan2(d.y, d.x);
        s.rec_angle += wrap_angle(raw - s.rec_last_raw_angle);  // unwrapped: whole turns add up
        s.rec_last_raw_angle = raw;
      }
      const float t = float(e.time - s.rec_t0);
      if (t >= s.rec_rotation.back().t) s.rec_rotation.push_back({t, s.rec_angle});
      if (s.player && *s.selected < s.player->ids().size()) {
        // set_transform rotates about the rest centre; shift so the turn is about the pivot.
        World& world = s.player->world();
        const ObjectId id = s.player->ids()[*s.selected];
        const glm::vec2 centre = world.lattice(id).grid.centre();
        const Rigid2 r{s.rec_angle, {0.f, 0.f}};
        (void)world.set_transform(id, {s.rec_angle, (p - centre) - rotate(r, p - centre)});
      }
      break;
    }
    case Gesture::pivot: {
      if (e.kind == Kind::up) set_pivot(*s.selected, c);
      else s.pivots[s.doc.objects[*s.selected].name] = c;
      break;
    }
  }
  s.last_window = e.position;
  s.last_time = e.time;
  if (e.kind != Kind::up) return;

  // --- release: the gesture becomes a document action -------------------------------------------
  const Gesture g = s.gesture;
  s.gesture = Gesture::none;
  if (g == Gesture::translate || g == Gesture::rotate) {
    Motion m;
    bool long_enough = false;
    if (g == Gesture::translate) {
      m.kind = MotionKind::kTranslation;
      m.translation = std::move(s.rec_translation);
      long_enough = m.translation.size() >= 2 && m.translation.back().t > 0.f;
    } else {
      m.kind = MotionKind::kRotation;
      m.rotation = std::move(s.rec_rotation);
      m.pivot = *pivot();
      long_enough = m.rotation.size() >= 2 && m.rotation.back().t > 0.f;
    }
    if (!long_enough || !set_motion(*s.selected, m)) {
      if (!long_enough) s.status = "recording: drag the handle for a while to record a motion";
      // The preview made the object driven: give the world back the motion it had.
      if (s.player && *s.selected < s.player->ids().size())
        (void)s.player->world().set_motion(s.player->ids()[*s.selected], s.doc.objects[*s.selected].desc.motion);
    }
    return;
  }
  if (g != Gesture::sketch) return;
  const std::vector<glm::vec2> pts = positions(s.sketch);
  switch (s.tool) {
    case Tool::pen: {
      Stroke st;
      st.color = s.pen_color;
      st.points = s.sketch;
      add_stroke(st);
      break;
    }
    case Tool::eraser: erase(pts, 8.f / s.view.scale); break;
    case Tool::lasso: make_object(pts); break;
    case Tool::rigid_brush:
    case Tool::stationary_brush:
      if (!s.selected) s.status = "brush: select an object first";
      else paint_brush(*s.selected, s.tool == Tool::rigid_brush ? NodeRole::kRigid : NodeRole::kStationary, pts, s.brush_radius);
      break;
    case Tool::parent_link: {
      const auto child = detail::object_at(s, pts.front());
      const auto parent = detail::object_at(s, pts.back());
      if (!child || !parent) s.status = "parent link: start the stroke on the child and end it on the parent";
      else link_parent(*child, *parent);
      break;
    }
    case Tool::anticipation_pose:
      if (!s.selected) s.status = "anticipation pose: select an object first";
      else set_anticipation_pose(*s.selected, pts);
      break;
    default: break;
  }
  s.sketch.clear();
}

// --- what the canvas shows --------------------------------------------------------------------

std::span<const Stroke> Editor::canvas_strokes() {
  State& s = *state_;
  // The still strokes change only with a new document version: copy them once per version.
  // (A live edit never touches them.)
  const std::uint64_t version = s.history[s.cursor].serial;
  if (s.draw_still_serial != version || s.draw.size() < s.draw_still_count) {
    s.draw.assign(s.doc.strokes.begin(), s.doc.strokes.end());
    s.draw_still_count = s.doc.strokes.size();
    s.draw_still_serial = version;
  } else {
    s.draw.resize(s.draw_still_count);
  }
  if (s.player) {
    scene::Overlays o = s.overlays;
    // Slow-in/out shows its path and yellow control point (paper Fig. 8-9); the break-point
    // tool needs the path.
    if (s.selected && (s.doc.objects[*s.selected].desc.amplifiers.slow_in_out.enabled ||
                       s.tool == Tool::break_point)) {
      o.path = true;
      o.control_point = true;
    }
    const auto objects = s.player->strokes(o);
    s.draw.insert(s.draw.end(), objects.begin(), objects.end());
  }
  if (s.gesture == Gesture::sketch && !s.sketch.empty()) {
    Stroke st;
    st.points = s.sketch;
    const float thin = 1.5f / s.view.scale;
    switch (s.tool) {
      case Tool::pen: st.color = s.pen_color; break;
      case Tool::eraser: st.color = kEraserColor; for (auto& p : st.points) p.width = 16.f / s.view.scale; break;
      case Tool::lasso: st.color = kLassoColor; for (auto& p : st.points) p.width = thin; break;
      case Tool::rigid_brush: st.color = kRigidBrushColor; for (auto& p : st.points) p.width = 2.f * s.brush_radius; break;
      case Tool::stationary_brush: st.color = kStationaryBrushColor; for (auto& p : st.points) p.width = 2.f * s.brush_radius; break;
      case Tool::parent_link: st.color = kLinkColor; for (auto& p : st.points) p.width = 2.f * thin; break;
      case Tool::anticipation_pose: st.color = kPoseColor; for (auto& p : st.points) p.width = 2.f * thin; break;
      default: break;
    }
    s.draw.push_back(std::move(st));
  }
  return s.draw;
}

std::span<const scene::SpriteDraw> Editor::canvas_sprites() {
  if (!state_->player) return {};
  return state_->player->sprites();
}

scene::Player* Editor::player() { return state_->player.get(); }

}  // namespace toonamp::editor
