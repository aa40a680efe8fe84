#pragma once
// Models to draw with render/skinned.h, owned: the meshes of a glTF file with their base colour
// and texture, or a cartoon body generated for a skeleton that has no mesh (a BVH).

#include <string>
#include <vector>

#include "toonamp/io/gltf.h"
#include "toonamp/render/image.h"
#include "toonamp/render/skinned.h"
#include "toonamp/skeleton/skeleton.h"
#include "toonamp/skeleton/skinning.h"

namespace toonamp::render {

struct SkinnedModel {
  std::string name;
  SkinnedMesh mesh;             // bind positions, normals (always filled), joints, weights, indices
  std::vector<glm::vec2> uvs;   // empty without a texture
  SkinBinding binding;          // palette -> skeleton joints, inverse bind matrices
  int node = -1;                // skeleton joint of the glTF node with the mesh (its morph weights'
                                // MorphTrack::joint); -1 for a generated body
  Color base_color{0.85f, 0.85f, 0.85f, 1.f};
  Image texture;                // width 0: none
};

// Takes a model and the skeleton's world matrices (forward_kinematics); writes the model's
// palette (skin_matrices: world[joint] * inverse_bind) into `palette`, resized. No allocation
// once sized.
void model_palette(const SkinnedModel& model, std::span<const glm::mat4> world, std::vector<glm::mat4>& palette);

// Takes a model and its palette; returns the draw that shows it. Both must outlive the draw.
SkinnedDraw draw_of(const SkinnedModel& model, std::span<const glm::mat4> palette);

// Takes a parsed glTF (io::read_gltf) and the file it came from; returns one model per mesh in
// gltf.meshes, in that order: skinned ones bound to their skin, the others rigidly to their
// node. Adds what io::Gltf leaves out: TEXCOORD_0, the material's baseColorFactor and its
// baseColorTexture (PNG or JPEG, embedded or beside the file), decoded. Normals are computed
// where the file has none. A texture that cannot be read leaves its model untextured, with a
// sentence in `notes` (when given). Throws render::Error (the file's Status message) only if the
// file cannot be read or its JSON is malformed.
std::vector<SkinnedModel> read_gltf_models(const std::string& path, const io::Gltf& gltf,
                                           std::vector<std::string>* notes = nullptr);

struct CartoonBodySettings {
  Color color{0.96f, 0.64f, 0.32f, 1.f};
  float radius = 0.2f;         // capsule radius as a fraction of its bone's length...
  float min_radius = 0.035f;   // ...at least this fraction of the skeleton's height...
  float max_radius = 0.06f;    // ...and at most this one
  float trunk_radius = 0.085f; // bones into a joint that branches (chest) or out of the motion
                               // joint (pelvis): the trunk
  float head_radius = 0.07f;   // the bone from a joint named "head" to its end
  int segments = 12;           // around each capsule
};

// Takes a skeleton (e.g. a BVH's) and the joint that carries its motion (moving_root(); -1: the
// first root); returns a body made of one capsule per bone, in the rest pose (forward
// kinematics of rest_pose), skinned to it: each capsule follows the joint that moves its bone
// and blends into its neighbours near the joints, so elbows and knees bend smoothly. Bones
// above the motion joint (a fixed reference root) and zero-length bones get no capsule. The
// trunk (chest, pelvis) and the head are rounder, a cartoon's.
// Costs O(joints * segments^2).
SkinnedModel cartoon_body(const Skeleton& skeleton, int motion_root = -1, const CartoonBodySettings& settings = {});

}  // namespace toonamp::render
