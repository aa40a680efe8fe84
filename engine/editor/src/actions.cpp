// The document actions: each builds the next version of the scene and commits it as one undo step.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>

#include "editor_state.h"

namespace toonamp::editor {

using detail::commit;

namespace {

bool valid_object(Editor::State& s, std::size_t object, const char* what) {
  if (object < s.doc.objects.size()) return true;
  s.status = std::string(what) + ": no object " + std::to_string(object + 1);
  return false;
}

// PNG: 8-byte signature, then the IHDR chunk: length (4), "IHDR" (4), width (4), height (4),
// big-endian.
bool read_png_size(const std::string& path, int& width, int& height, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = path + ": cannot open";
    return false;
  }
  unsigned char h[24] = {};
  in.read(reinterpret_cast<char*>(h), sizeof h);
  static constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (in.gcount() < 24 || !std::equal(kSignature, kSignature + 8, h) || h[12] != 'I' ||
      h[13] != 'H' || h[14] != 'D' || h[15] != 'R') {
    error = path + ": not a PNG file";
    return false;
  }
  auto be = [&](int at) {
    return (std::uint32_t(h[at]) << 24) | (std::uint32_t(h[at + 1]) << 16) |
           (std::uint32_t(h[at + 2]) << 8) | std::uint32_t(h[at + 3]);
  };
  const std::uint32_t w = be(16), ht = be(20);
  if (w == 0 || ht == 0 || w > 1u << 16 || ht > 1u << 16) {
    error = path + ": bad image size " + std::to_string(w) + "x" + std::to_string(ht);
    return false;
  }
  width = int(w);
  height = int(ht);
  return true;
}

}  // namespace

bool Editor::add_stroke(const Stroke& stroke) {
  State& s = *state_;
  if (stroke.points.empty()) return false;
  for (const StrokePoint& p : stroke.points)
    if (!std::isfinite(p.position.x) || !std::isfinite(p.position.y) || !std::isfinite(p.width)) {
      s.status = "stroke refused: a point is not finite";
      return false;
    }
  io::Scene next = s.doc;
  next.strokes.push_back(stroke);
  return commit(s, std::move(next), "stroke drawn");
}

bool Editor::erase(std::span<const glm::vec2> polyline, float radius) {
  State& s = *state_;
  io::Scene next = s.doc;
  std::size_t removed = 0;
  std::erase_if(next.strokes, [&](const Stroke& st) {
    const bool hit = touches(polyline, st, radius);
    removed += hit ? 1 : 0;
    return hit;
  });
  std::vector<std::string> gone;
  for (io::SceneObject& o : next.objects)
    std::erase_if(o.desc.strokes, [&](const Stroke& st) {
      const bool hit = touches(polyline, st, radius);
      removed += hit ? 1 : 0;
      return hit;
    });
  std::erase_if(next.objects, [&](const io::SceneObject& o) {
    const bool empty = o.desc.strokes.empty() && !o.desc.sprite;
    if (empty) gone.push_back(o.name);
    return empty;
  });
  for (io::SceneObject& o : next.objects)
    if (std::find(gone.begin(), gone.end(), o.parent) != gone.end()) o.parent.clear();
  if (removed == 0) {
    s.status = "nothing to erase there";
    return false;
  }
  if (!gone.empty()) s.selected.reset();
  return commit(s, std::move(next), "erased " + std::to_string(removed) + " stroke(s)");
}

bool Editor::make_object(std::span<const glm::vec2> polygon) {
  State& s = *state_;
  if (polygon.size() < 3) {
    s.status = "lasso: draw a loop around the strokes";
    return false;
  }
  io::Scene next = s.doc;
  io::SceneObject object;
  object.name = detail::unique_name(next, "object");
  std::erase_if(next.strokes, [&](const Stroke& st) {
    const bool in = fraction_inside(polygon, st) >= 0.6f;
    if (in) object.desc.strokes.push_back(st);
    return in;
  });
  if (object.desc.strokes.empty()) {
    s.status = "lasso: no still strokes inside";
    return false;
  }
  const std::size_t n = object.desc.strokes.size();
  const std::string name = object.name;
  next.objects.push_back(std::move(object));
  if (!commit(s, std::move(next), "made '" + name + "' from " + std::to_string(n) + " stroke(s)"))
    return false;
  s.selected = s.doc.objects.size() - 1;
  return true;
}

bool Editor::delete_object(std::size_t object) {
  State& s = *state_;
  if (!valid_object(s, object, "delete")) return false;
  io::Scene next = s.doc;
  const std::string name = next.objects[object].name;
  next.objects.erase(next.objects.begin() + std::ptrdiff_t(object));
  for (io::SceneObject& o : next.objects)
    if (o.parent == name) o.parent.clear();
  s.selected.reset();
  return commit(s, std::move(next), "deleted '" + name + "'");
}

bool Editor::set_motion(std::size_t object, const Motion& motion) {
  State& s = *state_;
  if (!valid_object(s, object, "recording")) return false;
  io::Scene next = s.doc;
  next.objects[object].desc.motion = motion;
  const char* kind = motion.kind == MotionKind::kRotation      ? "rotation"
                     : motion.kind == MotionKind::kTranslation ? "translation"
                                                               : "motion";
  return commit(s, std::move(next), std::string(kind) + " recorded");
}

namespace {

// The amplifier's `enabled` flag (const or not, as `a` is).
template <class Settings>
auto& enabled_flag(Settings& a, Amplifier amplifier) {
  switch (amplifier) {
    case Amplifier::squash_stretch: return a.squash_stretch.enabled;
    case Amplifier::arcs: return a.arcs.enabled;
    case Amplifier::anticipation: return a.anticipation.enabled;
    case Amplifier::follow_through: return a.follow_through.enabled;
    case Amplifier::secondary_motion: return a.secondary_motion.enabled;
    case Amplifier::slow_in_out: return a.slow_in_out.enabled;
    case Amplifier::staging: return a.staging.enabled;
  }
  return a.squash_stretch.enabled;
}

}  // namespace

bool Editor::toggle_amplifier(Amplifier amplifier) {
  State& s = *state_;
  if (!s.selected) {
    s.status = std::string(amplifier_name(amplifier)) + ": select an object first";
    return false;
  }
  io::Scene next = s.doc;
  io::SceneObject& o = next.objects[*s.selected];
  bool& flag = enabled_flag(o.desc.amplifiers, amplifier);
  flag = !flag;
  std::string what = std::string(amplifier_name(amplifier)) + (flag ? " on" : " off");
  if (flag && amplifier == Amplifier::secondary_motion && o.parent.empty())
    what += ": draw a parent-link stroke from this object to its parent";
  if (flag && amplifier == Amplifier::follow_through)
    what += ": paint the rigid and stationary regions with the brushes";
  if (flag && amplifier == Amplifier::anticipation && o.desc.amplifiers.anticipation.pose.empty())
    what += ": sketch an anticipation pose to shape it";
  return commit(s, std::move(next), what);
}

bool Editor::amplifier_enabled(Amplifier amplifier) const {
  const State& s = *state_;
  if (!s.selected) return false;
  return enabled_flag(s.doc.objects[*s.selected].desc.amplifiers, amplifier);
}

bool Editor::set_amplifiers(std::size_t object, const AmplifierSettings& settings) {
  State& s = *state_;
  if (!valid_object(s, object, "settings")) return false;
  io::Scene next = s.doc;
  next.objects[object].desc.amplifiers = settings;
  return commit(s, std::move(next), "settings changed");
}

bool Editor::set_solver(std::size_t object, const SolverSettings& settings) {
  State& s = *state_;
  if (!valid_object(s, object, "solver")) return false;
  io::Scene next = s.doc;
  next.objects[object].desc.solver = settings;
  return commit(s, std::move(next), "solver changed");
}

bool Editor::sketch_profile(std::size_t object, ProfileKind kind, std::span<const glm::vec2> sketch) {
  State& s = *state_;
  if (!valid_object(s, object, "profile")) return false;
  // Velocity is a speed (0..1); squash & stretch is signed around the grey neutral line.
  const float lo = kind == ProfileKind::velocity ? 0.f : -1.f;
  std::vector<glm::vec2> pts(sketch.begin(), sketch.end());
  for (glm::vec2& p : pts) p.y = std::clamp(p.y, lo, 1.f);
  Profile profile;
  if (const Status st = fit_profile(pts, profile); !st) {
    s.status = "profile refused: " + st.message();
    return false;
  }
  io::Scene next = s.doc;
  AmplifierSettings& a = next.objects[object].desc.amplifiers;
  (kind == ProfileKind::velocity ? a.slow_in_out.profile : a.squash_stretch.profile) = profile;
  return commit(s, std::move(next),
                kind == ProfileKind::velocity ? "velocity profile sketched"
                                              : "squash & stretch profile sketched");
}

bool Editor::set_control_point(std::size_t object, float u) {
  State& s = *state_;
  if (!valid_object(s, object, "control point") || !std::isfinite(u)) return false;
  io::Scene next = s.doc;
  next.objects[object].desc.amplifiers.slow_in_out.control_point = std::clamp(u, 0.f, 1.f);
  return commit(s, std::move(next), "control point moved");
}

bool Editor::add_break_point(std::size_t object, float u, ProfileKind kind) {
  State& s = *state_;
  if (!valid_object(s, object, "break-point") || !std::isfinite(u)) return false;
  u = std::clamp(u, 0.f, 1.f);
  io::Scene next = s.doc;
  AmplifierSettings& a = next.objects[object].desc.amplifiers;
  if (kind == ProfileKind::velocity) {
    SlowPoint p;
    p.u = u;
    a.slow_in_out.slow_points.push_back(p);
    // Tapping the path injects slow-in/out there (paper Fig. 8): the amplifier comes on with it.
    a.slow_in_out.enabled = true;
    return commit(s, std::move(next), "slow-in/out break-point added");
  }
  // Squash & stretch: the profile dips to a squash at u and returns to its curve either side.
  constexpr float kHalfWidth = 0.06f, kSquash = -0.6f;
  Profile& profile = a.squash_stretch.profile;
  const float lo = std::max(0.f, u - kHalfWidth), hi = std::min(1.f, u + kHalfWidth);
  const float at_lo = profile.evaluate(lo), at_hi = profile.evaluate(hi);
  std::erase_if(profile.knots, [&](const ProfileKnot& k) { return k.u >= lo && k.u <= hi; });
  // The squash knot goes in first so that, at the ends (u = 0 or 1), it wins over its neighbour.
  profile.knots.push_back({u, kSquash});
  profile.knots.push_back({lo, at_lo});
  profile.knots.push_back({hi, at_hi});
  std::stable_sort(profile.knots.begin(), profile.knots.end(),
                   [](const ProfileKnot& x, const ProfileKnot& y) { return x.u < y.u; });
  profile.knots.erase(std::unique(profile.knots.begin(), profile.knots.end(),
                                  [](const ProfileKnot& x, const ProfileKnot& y) { return x.u == y.u; }),
                      profile.knots.end());
  a.squash_stretch.enabled = true;
  return commit(s, std::move(next), "squash & stretch break-point added");
}

bool Editor::paint_role(std::size_t object, NodeRole role, std::span<const glm::vec2> polygon) {
  State& s = *state_;
  if (!valid_object(s, object, "brush")) return false;
  if (polygon.size() < 3) {
    s.status = "brush: paint a larger area";
    return false;
  }
  io::Scene next = s.doc;
  io::RolePaint paint;
  paint.role = role;
  paint.polygon.assign(polygon.begin(), polygon.end());
  next.objects[object].roles.push_back(std::move(paint));
  return commit(s, std::move(next),
                role == NodeRole::kRigid        ? "rigid region painted"
                : role == NodeRole::kStationary ? "stationary region painted"
                                                : "passive region painted");
}

bool Editor::paint_brush(std::size_t object, NodeRole role, std::span<const glm::vec2> polyline,
                         float radius) {
  const std::vector<glm::vec2> outline = brush_outline(polyline, std::max(radius, 0.5f));
  return paint_role(object, role, outline);
}

bool Editor::link_parent(std::size_t child, std::size_t parent) {
  State& s = *state_;
  if (!valid_object(s, child, "parent link") || !valid_object(s, parent, "parent link")) return false;
  const auto& objects = s.doc.objects;
  if (child == parent) {
    s.status = "parent link refused: an object cannot be its own parent";
    return false;
  }
  // Walk up from the parent: meeting the child would make a cycle.
  std::string up = objects[parent].name;
  for (std::size_t guard = 0; !up.empty() && guard <= objects.size(); ++guard) {
    if (up == objects[child].name) {
      s.status = "parent link refused: '" + objects[child].name + "' is already an ancestor of '" +
                 objects[parent].name + "' (that would make a cycle)";
      return false;
    }
    const auto it = std::find_if(objects.begin(), objects.end(),
                                 [&](const io::SceneObject& o) { return o.name == up; });
    up = it == objects.end() ? std::string() : it->parent;
  }
  io::Scene next = s.doc;
  next.objects[child].parent = next.objects[parent].name;
  next.objects[child].desc.amplifiers.secondary_motion.enabled = true;
  return commit(s, std::move(next),
                "'" + objects[child].name + "' follows '" + objects[parent].name + "'");
}

bool Editor::set_anticipation_pose(std::size_t object, std::span<const glm::vec2> pose) {
  State& s = *state_;
  if (!valid_object(s, object, "anticipation pose")) return false;
  if (pose.size() < 2) {
    s.status = "anticipation pose: sketch a line";
    return false;
  }
  io::Scene next = s.doc;
  next.objects[object].desc.amplifiers.anticipation.pose.assign(pose.begin(), pose.end());
  return commit(s, std::move(next), "anticipation pose sketched");
}

bool Editor::set_pivot(std::size_t object, glm::vec2 p) {
  State& s = *state_;
  if (!valid_object(s, object, "pivot") || !std::isfinite(p.x) || !std::isfinite(p.y)) return false;
  s.pivots[s.doc.objects[object].name] = p;
  if (s.doc.objects[object].desc.motion.kind != MotionKind::kRotation) {
    s.status = "pivot moved";
    return true;
  }
  io::Scene next = s.doc;
  next.objects[object].desc.motion.pivot = p;
  return commit(s, std::move(next), "pivot moved");
}

std::optional<glm::vec2> Editor::pivot() const {
  const State& s = *state_;
  if (!s.selected) return std::nullopt;
  const io::SceneObject& o = s.doc.objects[*s.selected];
  if (o.desc.motion.kind == MotionKind::kRotation) return o.desc.motion.pivot;
  if (const auto it = s.pivots.find(o.name); it != s.pivots.end()) return it->second;
  return detail::rest_box(o).centre();
}

bool Editor::import_png(const std::string& png_path, glm::vec2 centre) {
  State& s = *state_;
  int w = 0, h = 0;
  std::string error;
  if (image_size) {
    if (!image_size(png_path, w, h) || w <= 0 || h <= 0) {
      s.status = "import: " + png_path + ": cannot read the image";
      return false;
    }
  } else if (!read_png_size(png_path, w, h, error)) {
    s.status = "import: " + error;
    return false;
  }
  io::Scene next = s.doc;
  // At its pixel size, scaled down to fit the canvas.
  const float fit = std::min({1.f, float(next.canvas.width) / float(w), float(next.canvas.height) / float(h)});
  const glm::vec2 half = 0.5f * fit * glm::vec2(float(w), float(h));
  io::SceneObject o;
  const std::filesystem::path p(png_path);
  o.name = detail::unique_name(next, p.stem().string().empty() ? "sprite" : p.stem().string());
  o.sprite_image = std::filesystem::absolute(p).lexically_normal().string();
  SpriteDesc sprite;
  sprite.min = centre - half;
  sprite.max = centre + half;
  o.desc.sprite = sprite;
  const std::string name = o.name;
  next.objects.push_back(std::move(o));
  if (!commit(s, std::move(next), "imported '" + name + "'")) return false;
  s.selected = s.doc.objects.size() - 1;
  return true;
}

std::optional<float> Editor::path_parameter_at(std::size_t object, glm::vec2 canvas,
                                               float tolerance) const {
  const State& s = *state_;
  if (!s.player || object >= s.player->ids().size()) return std::nullopt;
  return nearest_path_parameter(s.player->world().path(s.player->ids()[object]), canvas, tolerance);
}

}  // namespace toonamp::editor
