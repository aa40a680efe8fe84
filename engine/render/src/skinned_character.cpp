#include "toonamp/render/skinned_character.h"

#include <algorithm>

namespace toonamp::render {

SkinnedCharacter::SkinnedCharacter(Skeleton skeleton, std::vector<SkinnedModel> models,
                                   std::vector<MorphTrack> morph_tracks)
    : skeleton_(std::move(skeleton)), models_(std::move(models)), morph_tracks_(std::move(morph_tracks)) {
  world_.resize(static_cast<std::size_t>(skeleton_.size()), glm::mat4(1.f));
  palettes_.resize(models_.size());
  draws_.resize(models_.size());
  // The morphed bind pose's room, once, for the models that have targets (the others keep none).
  morphs_.resize(models_.size());
  for (std::size_t i = 0; i < models_.size(); ++i) {
    const SkinnedMesh& mesh = models_[i].mesh;
    if (mesh.targets.empty()) continue;
    morphs_[i].positions.resize(mesh.positions.size());
    morphs_[i].normals.resize(mesh.normals.size());
    morphs_[i].weights.resize(mesh.targets.size());
  }
  set_pose(rest_pose(skeleton_));
}

std::span<const float> SkinnedCharacter::morph_weights(std::size_t model, const Pose& local) const {
  // The pose's weights for the model's node, else the mesh's defaults (no track animates it).
  const SkinnedModel& m = models_[model];
  const std::span<const float> animated = weights_for(morph_tracks_, local, m.node);
  return animated.empty() ? std::span<const float>(m.mesh.target_weights) : animated;
}

void SkinnedCharacter::morph(std::size_t i, const Pose& local) {
  const SkinnedMesh& mesh = models_[i].mesh;
  Morph& m = morphs_[i];
  const std::span<const float> w = morph_weights(i, local);
  // The weights as apply_morph_targets reads them: one per target, missing ones 0.
  auto weight = [&](std::size_t t) { return t < w.size() ? w[t] : 0.f; };
  bool any = false, same = m.on;
  for (std::size_t t = 0; t < m.weights.size(); ++t) {
    any = any || weight(t) != 0.f;
    same = same && weight(t) == m.weights[t];
  }
  m.on = any;
  if (!any || same) return;  // the bind pose itself, or last frame's morph again (a paused clip)
  for (std::size_t t = 0; t < m.weights.size(); ++t) m.weights[t] = weight(t);
  apply_morph_targets(mesh, m.weights, m.positions, m.normals);
}

void SkinnedCharacter::set_pose(const Pose& local) {
  forward_kinematics(skeleton_, local, world_);
  for (std::size_t i = 0; i < models_.size(); ++i) {
    model_palette(models_[i], world_, palettes_[i]);
    draws_[i] = draw_of(models_[i], palettes_[i]);
    if (models_[i].mesh.targets.empty()) continue;
    morph(i, local);
    if (morphs_[i].on) {
      draws_[i].positions = morphs_[i].positions;
      draws_[i].normals = morphs_[i].normals;
    }
  }
}

std::span<const glm::vec3> SkinnedCharacter::bind_positions(std::size_t model) const {
  return morphs_[model].on ? std::span<const glm::vec3>(morphs_[model].positions)
                           : std::span<const glm::vec3>(models_[model].mesh.positions);
}

void SkinnedCharacter::add_to(Bounds& bounds) {
  // The joints only when there is no mesh: a glTF file's nodes include helpers far off.
  if (models_.empty())
    for (const glm::mat4& m : world_) bounds.add(position_of(m));
  for (std::size_t i = 0; i < models_.size(); ++i) {
    const SkinnedMesh& mesh = models_[i].mesh;
    scratch_.resize(mesh.positions.size());
    skin(mesh, bind_positions(i), {}, palettes_[i], scratch_, {});
    for (const glm::vec3& p : scratch_) bounds.add(p);
  }
}

}  // namespace toonamp::render
