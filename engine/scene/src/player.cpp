#include "toonamp/scene/player.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include <glm/geometric.hpp>

namespace toonamp::scene {

namespace {

// Overlay look: thin, light and out of the way of the drawing.
constexpr Color kLatticeColor{0.35f, 0.45f, 0.6f, 0.55f};
constexpr Color kRigidColor{0.85f, 0.2f, 0.2f, 0.9f};
constexpr Color kStationaryColor{0.15f, 0.35f, 0.9f, 0.9f};
constexpr Color kPathColor{0.2f, 0.55f, 0.95f, 0.8f};
constexpr Color kLineOfActionColor{0.95f, 0.45f, 0.1f, 0.9f};
constexpr Color kControlPointColor{1.f, 0.82f, 0.f, 1.f};

Stroke polyline(std::span<const glm::vec2> points, float width, Color color) {
  Stroke s;
  s.color = color;
  s.points.reserve(points.size());
  for (const glm::vec2 p : points) s.points.push_back({p, width});
  return s;
}

// The colour trails take: the object's first stroke colour, lighter.
Color trail_color(const io::SceneObject& o) {
  Color c = o.desc.strokes.empty() ? Color{0.3f, 0.3f, 0.3f, 1.f} : o.desc.strokes.front().color;
  c.a *= 0.55f;
  return c;
}

void add_lattice(std::vector<Stroke>& out, const LatticeView& v) {
  const LatticeGrid& g = v.grid;
  if (g.nx < 2 || g.ny < 2 || v.x.size() < std::size_t(g.node_count())) return;
  std::vector<glm::vec2> line;
  for (int j = 0; j < g.ny; ++j) {
    line.clear();
    for (int i = 0; i < g.nx; ++i) line.push_back({v.x[g.index(i, j)], v.y[g.index(i, j)]});
    out.push_back(polyline(line, 1.f, kLatticeColor));
  }
  for (int i = 0; i < g.nx; ++i) {
    line.clear();
    for (int j = 0; j < g.ny; ++j) line.push_back({v.x[g.index(i, j)], v.y[g.index(i, j)]});
    out.push_back(polyline(line, 1.f, kLatticeColor));
  }
  for (int n = 0; n < g.node_count() && std::size_t(n) < v.roles.size(); ++n) {
    if (v.roles[n] == NodeRole::kPassive) continue;
    const glm::vec2 p{v.x[n], v.y[n]};
    out.push_back(polyline({&p, 1}, 4.f, v.roles[n] == NodeRole::kRigid ? kRigidColor : kStationaryColor));
  }
}

}  // namespace

Overlays parse_overlays(const std::string& list) {
  Overlays o;
  std::stringstream ss(list);
  std::string word;
  while (std::getline(ss, word, ',')) {
    if (word == "lattice") o.lattice = true;
    else if (word == "path") o.path = true;
    else if (word == "line_of_action" || word == "line-of-action") o.line_of_action = true;
    else if (word == "control_point" || word == "control-point") o.control_point = true;
    else if (word == "all") o = {true, true, true, true};
    else if (!word.empty())
      throw std::invalid_argument("unknown overlay '" + word +
                                  "' (overlays: lattice, path, line_of_action, control_point, all)");
  }
  return o;
}

int loop_frame_count(float seconds, float fps) {
  return std::max(1, static_cast<int>(std::lround(static_cast<double>(seconds) * fps)));
}

Player::Player(const io::Scene& scene, const std::string& scene_dir)
    : scene_(scene), scene_dir_(scene_dir) {
  // A parsed scene builds (parse_scene refuses what the runtime would); a refusal is a bug here.
  if (const Status st = io::build_world(scene_, world_, ids_); !st) throw std::runtime_error(st.message());
  for (std::size_t i = 0; i < scene_.objects.size(); ++i) {
    const io::SceneObject& o = scene_.objects[i];
    if (!o.desc.sprite) continue;
    SpriteDraw d;
    d.object = i;
    const std::filesystem::path p(o.sprite_image);
    d.image = p.is_absolute() ? p.string() : (std::filesystem::path(scene_dir_) / p).string();
    d.columns = o.desc.sprite->columns;
    d.rows = o.desc.sprite->rows;
    sprites_.push_back(d);
  }
  // A bouncing object starts on its floor, landing.
  for (std::size_t i = 0; i < scene_.objects.size(); ++i)
    if (const auto& b = scene_.objects[i].bounce)
      if (const Status s = world_.impact(ids_[i], b->normal, b->speed()); !s) throw std::runtime_error(s.message());
}

void Player::step(float dt) {
  // The scene's "game": each bouncing object placed where its flight has it at the frame's end,
  // and an impact on each landing the frame passes (World::impact, as a game's physics would).
  const double before = time_, after = time_ + double(dt);
  for (std::size_t i = 0; i < scene_.objects.size(); ++i) {
    const auto& b = scene_.objects[i].bounce;
    if (!b) continue;
    world_.set_transform(ids_[i], Rigid2{0.f, b->lift(after) * b->normal});
    const double T = double(b->period());
    if (std::floor(after / T) > std::floor(before / T)) world_.impact(ids_[i], b->normal, b->speed());
  }
  world_.step(dt);
  time_ = after;
}

void Player::preroll(float seconds, float fps) {
  const int n = loop_frame_count(seconds, fps);
  for (int i = 0; i < n; ++i) step(seconds / static_cast<float>(n));
}

std::vector<glm::vec2> Player::points() {
  std::vector<glm::vec2> out;
  for (const ObjectId id : ids_) {
    for (std::size_t k = 0; k < world_.stroke_count(id); ++k) {
      const auto p = world_.deformed_stroke(id, k);
      out.insert(out.end(), p.begin(), p.end());
    }
    const auto v = world_.sprite_vertices(id);
    out.insert(out.end(), v.begin(), v.end());
  }
  return out;
}

float Player::settle(float seconds, float fps, float tolerance, int max_loops) {
  std::vector<glm::vec2> before = points();
  float moved = 0.f;
  for (int loop = 0; loop < std::max(max_loops, 1); ++loop) {
    preroll(seconds, fps);
    std::vector<glm::vec2> after = points();
    moved = 0.f;
    for (std::size_t i = 0; i < after.size() && i < before.size(); ++i)
      moved = std::max(moved, glm::length(after[i] - before[i]));
    if (!(moved > tolerance)) break;  // (and on a NaN, which no more loops would settle)
    before = std::move(after);
  }
  return moved;
}

std::span<const Stroke> Player::strokes(const Overlays& overlays) {
  draw_.clear();
  draw_.insert(draw_.end(), scene_.strokes.begin(), scene_.strokes.end());
  for (std::size_t i = 0; i < ids_.size(); ++i) {
    const ObjectId id = ids_[i];
    const io::SceneObject& o = scene_.objects[i];
    // Trails sit behind the object, tapering from the object back to nothing.
    for (const Trail& t : world_.trails(id)) {
      if (t.points.size() < 2) continue;
      Stroke s;
      s.color = trail_color(o);
      const float n = static_cast<float>(t.points.size() - 1);
      for (std::size_t k = 0; k < t.points.size(); ++k)
        s.points.push_back({t.points[k], t.width * (1.f - static_cast<float>(k) / n)});
      draw_.push_back(std::move(s));
    }
    const auto source = world_.strokes(id);
    for (std::size_t k = 0; k < source.size(); ++k) {
      Stroke s = source[k];
      const auto deformed = world_.deformed_stroke(id, k);
      for (std::size_t p = 0; p < s.points.size() && p < deformed.size(); ++p)
        s.points[p].position = deformed[p];
      draw_.push_back(std::move(s));
    }
  }
  for (std::size_t i = 0; i < ids_.size(); ++i) {
    const ObjectId id = ids_[i];
    if (overlays.lattice) add_lattice(draw_, world_.lattice(id));
    if (overlays.path) {
      const auto path = world_.path(id);
      if (path.size() > 1) draw_.push_back(polyline(path, 1.5f, kPathColor));
    }
    if (overlays.line_of_action) {
      const auto row = world_.line_of_action(id);
      if (!row.empty()) draw_.push_back(polyline(row, 2.5f, kLineOfActionColor));
    }
    if (overlays.control_point && !world_.path(id).empty()) {
      const glm::vec2 p = world_.control_point(id).position;
      draw_.push_back(polyline({&p, 1}, 9.f, kControlPointColor));
    }
  }
  return draw_;
}

std::span<const SpriteDraw> Player::sprites() {
  for (SpriteDraw& d : sprites_) {
    d.vertices = world_.sprite_vertices(ids_[d.object]);
    d.uvs = world_.sprite_uvs(ids_[d.object]);
  }
  return sprites_;
}

}  // namespace toonamp::scene
