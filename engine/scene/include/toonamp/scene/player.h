#pragma once
// Player: runs a scene file on the runtime (a toonamp::World) and lists what to draw each
// frame, back to front. The CLI's GIF export, the golden tests and the editor all use it.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "toonamp/io/scene.h"
#include "toonamp/stroke.h"
#include "toonamp/world.h"

namespace toonamp::scene {

// Debug overlays drawn over the animation (docs/ARCHITECTURE.md, Renderer).
struct Overlays {
  bool lattice = false;         // the deformed lattice, rigid nodes red, stationary blue
  bool path = false;            // the centre's recorded path
  bool line_of_action = false;  // the centred row of the lattice
  bool control_point = false;   // the yellow control point on the path
  friend bool operator==(const Overlays&, const Overlays&) = default;
};

// Parses "lattice,path,line_of_action,control_point" (or "all"). Throws std::invalid_argument
// naming the unknown word.
Overlays parse_overlays(const std::string& list);

// A sprite's deformed mesh this frame: (columns+1)·(rows+1) vertices, row-major.
struct SpriteDraw {
  std::size_t object = 0;  // index into the scene's objects
  std::string image;       // resolved path of the PNG
  int columns = 0, rows = 0;
  std::span<const glm::vec2> vertices, uvs;
};

class Player {
 public:
  // Builds the scene's objects into a world. `scene_dir` resolves sprite image paths.
  // Throws std::runtime_error if the runtime refuses an object.
  Player(const io::Scene& scene, const std::string& scene_dir);

  // Advances the animation by dt seconds (the world's fixed internal step does the rest).
  void step(float dt);
  // Runs `seconds` of animation in steps of 1/fps, e.g. to let follow-through settle into its
  // steady loop before recording one.
  void preroll(float seconds, float fps);
  // Plays whole loops of `seconds` (loop_frame_count(seconds, fps) frames each, as an export
  // records them) until the animation comes back to itself: until no stroke point or sprite
  // vertex ends a loop more than `tolerance` px from where it started it, or `max_loops` loops
  // have played (at least one). What a looping export plays before its first frame, so that its
  // last frame leads back into its first: a soft follow-through can take dozens of loops to
  // settle (the flower pot's 0.08 loses a fifth of its swing a loop). Returns the last loop's
  // largest move, px. Allocates (a copy of the points); O(loops · frames · points).
  float settle(float seconds, float fps, float tolerance = kSeamTolerance, int max_loops = 200);

  // How far a settled loop may still be from closing, px: a fifth of the 0.05 px an export's seam
  // is held to.
  static constexpr float kSeamTolerance = 0.01f;

  // Every stroke point and sprite vertex now, object by object (what a loop's seam is measured
  // on). Allocates.
  std::vector<glm::vec2> points();

  // What to draw now, back to front: the scene's still strokes, then per object its staging
  // trails (behind it, as tapered strokes) and its deformed strokes, then the overlays.
  // Sprites (see sprites()) are drawn before all of these, under them.
  std::span<const Stroke> strokes(const Overlays& overlays = {});
  // Sprite meshes now, in object order.
  std::span<const SpriteDraw> sprites();

  World& world() { return world_; }
  const io::Scene& scene() const { return scene_; }
  std::span<const ObjectId> ids() const { return ids_; }
  double time() const { return time_; }

 private:
  io::Scene scene_;
  std::string scene_dir_;
  World world_;
  std::vector<ObjectId> ids_;
  std::vector<Stroke> draw_;
  std::vector<SpriteDraw> sprites_;
  double time_ = 0.0;
};

// Frame times for a seamless loop: n frames at i·seconds/n, i = 0..n−1 (frame n would be frame
// 0 again), where n = round(seconds · fps), at least 1.
int loop_frame_count(float seconds, float fps);

}  // namespace toonamp::scene
