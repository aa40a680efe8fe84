#pragma once
// Scene files: versioned JSON ("toonamp": 1) holding what an illustration is made of.
//
//   {
//     "toonamp": 1,
//     "canvas": { "width": 640, "height": 480, "background": "#ffffff" },
//     "playback": { "fps": 25, "seconds": 2 },
//     "strokes": [ { "color": "#1a1a1a", "points": [[x, y, width], ...] } ],   // still drawing
//     "objects": [ {
//       "name": "ball",
//       "strokes": [ ... ],
//       "sprite": { "image": "ball.png", "min": [x, y], "max": [x, y] },     // path relative to the scene
//       "lattice": { "resolution": 12 },  "solver": { "damping": 0.06 },
//       "roles": [ { "role": "rigid", "polygon": [[x, y], ...] } ],
//       "motion": { "kind": "translation", "period": 2, "samples": [[t, x, y], ...] },
//       "amplifiers": { "squash_stretch": { "enabled": true, "strength": 0.4 }, ... },
//       "parent": "cart"
//     } ]
//   }
//
// Points are [x, y] (taking the stroke's "width") or [x, y, width]; coordinates are canvas
// pixels with y down. Colours are "#rrggbb", "#rrggbbaa" or [r, g, b(, a)] in 0..1. Rotation
// samples are [t, angle in radians]. Profiles are "bell", "flat", "ramp", {"knots": [[u, v]]}
// or {"sketch": [[u, v], ...]} (fitted on load). Every settings struct of the runtime is written
// field by field with the runtime's names; fields left out keep the runtime's defaults.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "toonamp/export.h"
#include "toonamp/status.h"
#include "toonamp/stroke.h"
#include "toonamp/world.h"

namespace toonamp TOONAMP_VISIBLE {
namespace io {

constexpr int kSceneVersion = 1;

struct Canvas {
  std::uint32_t width = 640, height = 480;
  Color background{1.f, 1.f, 1.f, 1.f};
  friend bool operator==(const Canvas&, const Canvas&) = default;
};

// How the scene plays when exported (GIF): frames per second and the loop's length.
struct Playback {
  float fps = 25.f;
  float seconds = 0.f;  // 0: the longest motion period among the objects (1 s if none)
  friend bool operator==(const Playback&, const Playback&) = default;
};

// Roles painted onto an object's lattice at rest, in order (later paint wins).
struct RolePaint {
  NodeRole role = NodeRole::kRigid;
  std::vector<glm::vec2> polygon;
  friend bool operator==(const RolePaint&, const RolePaint&) = default;
};

// A game's physics in a sample scene, played by the scene's player (motion kind "bounce"): the
// object, drawn standing on a floor, stays on it for `contact` s, is thrown up to `height` px
// above it under `gravity` (px/s²) and lands again, for ever (no energy lost, so it loops); the
// player sets its transform each frame and calls World::impact on each landing with the landing
// speed, as a game would.
struct Bounce {
  float height = 200.f;          // px, [1, 1e5]
  float gravity = 2400.f;        // px/s², [1, 1e7]
  float contact = 0.f;           // s on the floor at each landing, [0, 10]
  glm::vec2 normal{0.f, -1.f};   // the floor's, away from it (up on a y-down canvas); unit
  // One bounce, landing to landing (s): contact + 2·√(2·height/gravity). O(1).
  float period() const;
  // The landing speed (px/s): √(2·gravity·height). O(1).
  float speed() const;
  // How far above the floor the object is `t` s after a landing. O(1).
  float lift(double t) const;
  friend bool operator==(const Bounce&, const Bounce&) = default;
};

// An animated object as the file holds it: the runtime's ObjectDesc plus what only a file
// needs (a name for parent links, the sprite's image path, painted roles).
struct SceneObject {
  std::string name;
  ObjectDesc desc;
  std::string sprite_image;  // as written in the file (relative to the scene file's folder)
  std::vector<RolePaint> roles;
  std::string parent;  // name of the parent object, empty for none
  std::optional<Bounce> bounce;  // motion kind "bounce" (desc.motion is then kDriven)
};
bool operator==(const SceneObject& a, const SceneObject& b);

struct Scene {
  Canvas canvas;
  Playback playback;
  std::vector<Stroke> strokes;       // drawn still, behind the objects
  std::vector<SceneObject> objects;  // parents may come after children in the file
  friend bool operator==(const Scene&, const Scene&) = default;
};

// The loop length export uses: playback.seconds, else the longest motion period (a bounce: one
// flight), else 1 s.
float loop_seconds(const Scene& scene);

// Builds the scene's objects into `world` (in file order; ids[i] is objects[i]), paints their
// roles and links parents. Fails with the runtime's Status, its message prefixed by the object
// ("object 'ball': ..."), if the runtime refuses one; the objects this call built are then
// destroyed again and `ids` is unchanged (parse_scene already refuses unknown parents and
// cycles, so a parsed scene builds). O(objects' strokes and cells).
Status build_world(const Scene& scene, World& world, std::vector<ObjectId>& ids);

// Bounds a scene may not exceed, so a small file cannot ask for a huge allocation.
struct SceneLimits {
  std::size_t max_file_bytes = 256u << 20;
  std::size_t max_strokes = 100'000;
  std::size_t max_objects = 10'000;
  std::size_t max_samples = 100'000;  // per motion, per polygon, per profile
  std::size_t max_points_per_stroke = 100'000;
  std::size_t max_points_total = 4'000'000;
  std::uint32_t max_canvas_side = 16384;
  double max_coordinate = 1e6;
  double max_width = 1e4;
};

// Parses scene text into `out`. `file` only names the source in errors. Fails with kParse naming
// the line and column of the offending value: syntax, a missing or unknown version, unknown
// fields, wrong types, values out of range, sizes over the limits; `out` is then unchanged.
// O(size of text).
Status parse_scene(const std::string& text, const std::string& file, Scene& out, const SceneLimits& = {});

// Reads a scene file into `out`: kIo naming the path when it cannot be opened or read (or is over
// max_file_bytes), else as parse_scene.
Status load_scene(const std::string& path, Scene& out, const SceneLimits& = {});

// Scene -> JSON text. parse_scene(to_scene_json(s)) == s exactly (floats written shortest
// round-trip; colours as hex when they are exact 8-bit values).
std::string to_scene_json(const Scene& scene);

// Writes the scene atomically (temp file, fsync, rename): a failed save (kIo naming the path)
// never loses the old file.
Status save_scene(const std::string& path, const Scene& scene);

}  // namespace io
}  // namespace toonamp
