#pragma once
// A character ready to draw: a skeleton, its models (glTF meshes or a cartoon body) and, per
// frame, the pose's world matrices, palettes and draws. The CLI's `clip` command and the
// skeleton golden tests use it.

#include <span>
#include <vector>

#include "toonamp/render/camera.h"
#include "toonamp/render/skinned.h"
#include "toonamp/render/skinned_bones.h"
#include "toonamp/render/skinned_model.h"
#include "toonamp/skeleton/pose.h"

namespace toonamp::render {

class SkinnedCharacter {
 public:
  SkinnedCharacter(Skeleton skeleton, std::vector<SkinnedModel> models);
  // The draws point into the character's own buffers: no copies (a move keeps them valid).
  SkinnedCharacter(const SkinnedCharacter&) = delete;
  SkinnedCharacter& operator=(const SkinnedCharacter&) = delete;
  SkinnedCharacter(SkinnedCharacter&&) = default;
  SkinnedCharacter& operator=(SkinnedCharacter&&) = default;

  // Takes a local pose of the skeleton; computes world matrices and every model's palette.
  // No allocation after the first call.
  void set_pose(const Pose& local);

  // The draws for the current pose (valid until the next set_pose or the character's end).
  std::span<const SkinnedDraw> draws() const { return draws_; }
  std::span<const glm::mat4> world() const { return world_; }
  const Skeleton& skeleton() const { return skeleton_; }
  std::span<const SkinnedModel> models() const { return models_; }

  // Adds the current pose's skinned vertices (the CPU reference, toonamp::skin; the joint
  // positions when there are no models) to `bounds`: for a camera that frames the character over a whole clip.
  void add_to(Bounds& bounds);

 private:
  Skeleton skeleton_;
  std::vector<SkinnedModel> models_;
  std::vector<glm::mat4> world_;
  std::vector<std::vector<glm::mat4>> palettes_;
  std::vector<SkinnedDraw> draws_;
  std::vector<glm::vec3> scratch_;
};

}  // namespace toonamp::render
