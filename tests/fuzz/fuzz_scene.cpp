// Fuzz entry point of the scene reader (see fuzz_bvh.cpp; seeded with the sample scenes). Any
// bytes must give a scene or a kParse Status with a line, never a crash, a hang or an
// exception, and what parses must keep the reader's promises: it writes and reads back equal,
// it builds into a world (parse_scene refuses what the runtime would), and the world steps with
// every node and stroke point finite. Tighter limits than the defaults keep each input fast.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "broken_promise.h"
#include "toonamp/io/scene.h"
#include "toonamp/toonamp.h"

namespace {
[[noreturn]] void broken(const char* what, const std::string& detail) { toonamp::fuzz::broken("scene", what, detail); }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace toonamp;
  const std::string text(reinterpret_cast<const char*>(data), size);
  io::SceneLimits limits;
  limits.max_objects = 32;
  limits.max_points_total = 100'000;
  io::Scene scene;
  if (const Status st = io::parse_scene(text, "fuzz.json", scene, limits); !st) {
    // "fuzz.json:line:column: what": a parse error always says where (a line from 1).
    const std::string& m = st.message();
    const std::size_t after = std::string("fuzz.json:").size();
    const bool located = m.rfind("fuzz.json:", 0) == 0 && m.size() > after && m[after] >= '1' && m[after] <= '9';
    if (st.code() != StatusCode::kParse || !located) broken("error", "no line: " + m);
    return 0;  // a clear error is the right answer to bad input
  }
  io::Scene again;
  if (const Status st = io::parse_scene(io::to_scene_json(scene), "again.json", again, limits); !st)
    broken("round trip", st.message());
  if (!(again == scene)) broken("round trip", "the written scene reads back different");
  World world;
  std::vector<ObjectId> ids;
  if (const Status st = io::build_world(scene, world, ids); !st) broken("build", st.message());
  std::vector<glm::vec2> points;
  for (int frame = 0; frame < 6; ++frame) {
    world.step(frame == 3 ? 0.5f : 1.f / 30.f);  // and one long frame
    for (const ObjectId id : ids) {
      const LatticeView v = world.lattice(id);
      for (std::size_t i = 0; i < v.x.size(); ++i)
        if (!std::isfinite(v.x[i]) || !std::isfinite(v.y[i])) broken("step", "a lattice node is not finite");
      for (std::size_t k = 0; k < world.stroke_count(id); ++k)
        for (const glm::vec2 p : world.deformed_stroke(id, k))
          if (!std::isfinite(p.x) || !std::isfinite(p.y)) broken("step", "a stroke point is not finite");
    }
  }
  return 0;
}
