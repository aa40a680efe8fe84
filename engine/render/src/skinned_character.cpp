#include "toonamp/render/skinned_character.h"

namespace toonamp::render {

SkinnedCharacter::SkinnedCharacter(Skeleton skeleton, std::vector<SkinnedModel> models)
    : skeleton_(std::move(skeleton)), models_(std::move(models)) {
  world_.resize(static_cast<std::size_t>(skeleton_.size()), glm::mat4(1.f));
  palettes_.resize(models_.size());
  draws_.resize(models_.size());
  set_pose(rest_pose(skeleton_));
}

void SkinnedCharacter::set_pose(const Pose& local) {
  forward_kinematics(skeleton_, local, world_);
  for (std::size_t i = 0; i < models_.size(); ++i) {
    model_palette(models_[i], world_, palettes_[i]);
    draws_[i] = draw_of(models_[i], palettes_[i]);
  }
}

void SkinnedCharacter::add_to(Bounds& bounds) {
  // The joints only when there is no mesh: a glTF file's nodes include helpers far off.
  if (models_.empty())
    for (const glm::mat4& m : world_) bounds.add(position_of(m));
  for (std::size_t i = 0; i < models_.size(); ++i) {
    const SkinnedMesh& mesh = models_[i].mesh;
    scratch_.resize(mesh.positions.size());
    skin(mesh, palettes_[i], scratch_, {});
    for (const glm::vec3& p : scratch_) bounds.add(p);
  }
}

}  // namespace toonamp::render
