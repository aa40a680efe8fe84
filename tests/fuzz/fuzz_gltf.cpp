// Fuzz entry point of the glTF reader (.gltf text and .glb binary; see fuzz_bvh.cpp). Relative
// URIs resolve against a folder that does not exist, so a mutated file name is a clear error
// too. What parses must keep the reader's promises: a valid skeleton, indices inside their
// meshes, joints inside their skins, clips that validate, and every clip samples and skins.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "broken_promise.h"
#include "toonamp/io/gltf.h"
#include "toonamp/skeleton/pose.h"

namespace {
[[noreturn]] void broken(const char* what, const std::string& detail) { toonamp::fuzz::broken("glTF", what, detail); }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace toonamp;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  io::Gltf g;
  io::GltfOptions options;
  options.frame_rate = 30.0;
  options.max_bytes = std::size_t{1} << 24;
  if (const Status st = io::parse_gltf(bytes, "fuzz.gltf", "/nonexistent/toonamp-fuzz", g, options); !st) {
    if (st.code() != StatusCode::kParse) broken("error", "not a parse error: " + st.message());
    return 0;
  }
  if (const Status st = validate(g.skeleton); !st) broken("skeleton", st.message());
  for (const io::GltfMesh& m : g.meshes) {
    for (std::uint32_t i : m.mesh.indices)
      if (i >= m.mesh.positions.size()) broken("mesh", "an index past the vertices");
    if (m.joint < 0 || m.joint >= g.skeleton.size()) broken("mesh", "placed at no joint");
    if (m.skin >= 0) {
      const std::size_t palette = g.skins.at(static_cast<std::size_t>(m.skin)).binding.joints.size();
      for (const auto& k : m.mesh.joints)
        for (std::uint16_t j : k)
          if (j >= palette) broken("mesh", "a joint past its skin's palette");
    }
  }
  for (const io::GltfSkin& s : g.skins)
    for (int j : s.binding.joints)
      if (j < 0 || j >= g.skeleton.size()) broken("skin", "a joint outside the skeleton");
  std::vector<glm::mat4> world(g.skeleton.joints.size());
  for (const io::GltfAnimation& a : g.animations) {
    if (const Status st = validate(g.skeleton, a.clip); !st) broken("clip", st.message());
    Pose pose = rest_pose(g.skeleton);
    size_weights(a.clip, pose);
    sample(a.clip, 0.5 * a.clip.duration(), pose);
    forward_kinematics(g.skeleton, pose, world);
    for (const io::GltfMesh& m : g.meshes) {
      std::vector<glm::vec3> p(m.mesh.positions.size()), n(m.mesh.normals.size());
      apply_morph_targets(m.mesh, weights_for(a.clip, pose, m.joint), p, n);
      if (m.skin < 0) continue;
      const SkinBinding& binding = g.skins[static_cast<std::size_t>(m.skin)].binding;
      std::vector<glm::mat4> palette(binding.joints.size());
      skin_matrices(world, binding, palette);
      std::vector<glm::vec3> sp(p.size()), sn(n.size());
      skin(m.mesh, p, n, palette, sp, sn);
    }
  }
  return 0;
}
