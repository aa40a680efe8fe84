#pragma once
// A character ready to draw: a skeleton, its models (glTF meshes or a cartoon body) and, per
// frame, the pose's world matrices, palettes, morphed bind poses and draws. The CLI's `clip`
// command, the editor's clip preview and the skeleton golden tests use it.

#include <span>
#include <vector>

#include "toonamp/render/camera.h"
#include "toonamp/render/skinned.h"
#include "toonamp/render/skinned_bones.h"
#include "toonamp/render/skinned_model.h"
#include "toonamp/skeleton/clip.h"
#include "toonamp/skeleton/pose.h"

namespace toonamp::render {

class SkinnedCharacter {
 public:
  // `morph_tracks` says how the poses given to set_pose lay out their morph weights (the clip's
  // Clip::morph_tracks, Pose::weights sized by size_weights); empty: every mesh keeps its default
  // weights (SkinnedMesh::target_weights).
  SkinnedCharacter(Skeleton skeleton, std::vector<SkinnedModel> models, std::vector<MorphTrack> morph_tracks = {});
  // The draws point into the character's own buffers: no copies (a move keeps them valid).
  SkinnedCharacter(const SkinnedCharacter&) = delete;
  SkinnedCharacter& operator=(const SkinnedCharacter&) = delete;
  SkinnedCharacter(SkinnedCharacter&&) = default;
  SkinnedCharacter& operator=(SkinnedCharacter&&) = default;

  // Takes a local pose of the skeleton; computes world matrices and every model's palette. A
  // model with morph targets whose weights (the pose's for its node, else the mesh's defaults)
  // are not all 0 is morphed on the CPU (apply_morph_targets) into the character's own bind pose,
  // which its draw then carries instead of the mesh's: the GPU skins the morphed vertices.
  // Costs O(vertices * targets on) for such a model when its weights change, nothing for the
  // others. No allocation (the morph buffers are made with the character).
  void set_pose(const Pose& local);

  // The draws for the current pose (valid until the next set_pose or the character's end).
  std::span<const SkinnedDraw> draws() const { return draws_; }
  std::span<const glm::mat4> world() const { return world_; }
  const Skeleton& skeleton() const { return skeleton_; }
  std::span<const SkinnedModel> models() const { return models_; }

  // The bind pose model `model` is skinned from in the current pose: the morphed one while its
  // morph weights are on, else the mesh's positions.
  std::span<const glm::vec3> bind_positions(std::size_t model) const;

  // Adds the current pose's skinned vertices (the CPU reference, toonamp::skin of the morphed
  // bind pose; the joint positions when there are no models) to `bounds`: for a camera that
  // frames the character over a whole clip.
  void add_to(Bounds& bounds);

 private:
  // A model's morphed bind pose (empty for a model without targets).
  struct Morph {
    std::vector<glm::vec3> positions, normals;
    std::vector<float> weights;  // what they are morphed by, one per target
    bool on = false;             // some weight is not 0: the draw uses these
  };
  std::span<const float> morph_weights(std::size_t model, const Pose& local) const;
  void morph(std::size_t model, const Pose& local);

  Skeleton skeleton_;
  std::vector<SkinnedModel> models_;
  std::vector<glm::mat4> world_;
  std::vector<std::vector<glm::mat4>> palettes_;
  std::vector<SkinnedDraw> draws_;
  std::vector<glm::vec3> scratch_;
  std::vector<MorphTrack> morph_tracks_;
  std::vector<Morph> morphs_;
};

}  // namespace toonamp::render
