#pragma once
// glTF 2.0 reader for skins, meshes and animations (.gltf with .bin files, embedded base64
// data: URIs, and .glb). Built on toonamp::io's position-tracking JSON so that every problem is
// reported as "file:line:column: what is wrong" (for the binary parts of a .glb: "file: byte N:
// ..."). Every index, count and byte range is checked before it is used: no input crashes.
// Images and materials are validated, not loaded (the plugin has no use for textures).

#include <string>
#include <string_view>
#include <vector>

#include "toonamp/export.h"
#include "toonamp/status.h"
#include "toonamp/skeleton/clip.h"
#include "toonamp/skeleton/skeleton.h"
#include "toonamp/skeleton/skinning.h"

namespace toonamp TOONAMP_VISIBLE {
namespace io {

// One triangle primitive of a mesh, placed at a node.
struct GltfMesh {
  std::string name;
  int joint = -1;  // skeleton joint of the node that carries the mesh
  int skin = -1;   // index into Gltf::skins, -1 when not skinned
  SkinnedMesh mesh;  // joints / weights empty when not skinned; weights normalised
};

struct GltfSkin {
  std::string name;
  SkinBinding binding;  // palette -> skeleton joints, inverse bind matrices
};

// An animation resampled to a Clip over every node of the skeleton (nodes it does not animate
// hold their rest transform). Scale channels become Clip::scales (rest scale elsewhere);
// morph-weight channels become Clip::weights, one MorphTrack per animated mesh node (its
// mesh's default weights where not animated), to feed apply_morph_targets before skinning.
struct GltfAnimation {
  std::string name;
  Clip clip;
  double duration = 0.0;  // seconds, the last key time
  int channels = 0;       // channels in the file
};

struct Gltf {
  Skeleton skeleton;               // every node, parents before children
  std::vector<int> joint_of_node;  // glTF node index -> skeleton joint
  std::vector<GltfSkin> skins;
  std::vector<GltfMesh> meshes;
  std::vector<GltfAnimation> animations;
};

struct GltfOptions {
  double frame_rate = 60.0;                   // keys per second of the resampled clips
  std::size_t max_bytes = std::size_t{1} << 30;  // per file (the .gltf / .glb and each .bin)
};

// Takes the bytes of a .gltf or .glb, the name to report and the folder relative URIs are
// resolved against; writes the scene to `out`. Fails with kParse naming where ("file:line:column:
// what" in the JSON, "file: byte N: what" in a .glb's binary parts, a buffer that cannot be read
// at its URI); `out` is then unchanged. Costs O(bytes + keys * nodes).
Status parse_gltf(std::string_view bytes, const std::string& file_name, const std::string& base_dir, Gltf& out,
                  const GltfOptions& options = {});

// Takes a path; reads the file (and the buffers it names) and parses it into `out`. Fails with
// kIo naming the path when it cannot be read, or as parse_gltf.
Status read_gltf(const std::string& path, Gltf& out, const GltfOptions& options = {});

}  // namespace io
}  // namespace toonamp
