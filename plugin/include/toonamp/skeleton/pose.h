#pragma once
// Pose: a local transform per joint, what sampling a clip produces and forward kinematics
// consumes.

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <span>
#include <vector>

#include "toonamp/export.h"
#include "toonamp/skeleton/skeleton.h"

namespace toonamp TOONAMP_VISIBLE {

// Local (parent-relative) transforms, one entry per skeleton joint. Scale is 1 unless a pose
// amplifier (bone squash & stretch) writes it.
struct Pose {
  std::vector<glm::quat> rotations;
  std::vector<glm::vec3> translations;
  std::vector<glm::vec3> scales;
  // Morph-target weights, laid out as the sampled clip's (Clip::morph_tracks); empty when the
  // clip has none or the caller does not want them (size_weights).
  std::vector<float> weights;

  int size() const { return static_cast<int>(rotations.size()); }
};

// Takes a skeleton; returns its rest pose (rest rotations and offsets, unit scale). Allocates.
Pose rest_pose(const Skeleton& skeleton);

// Takes a skeleton and a local pose of the same size; writes each joint's world matrix
// (parent world * T * R * S) into world (size >= joints). Promises world[j] for every j.
// Costs one 4x4 multiply per joint; no allocation.
void forward_kinematics(const Skeleton& skeleton, const Pose& local, std::span<glm::mat4> world);

// Takes a local pose and a joint; returns its local matrix T * R * S. Costs a quaternion to
// matrix conversion.
glm::mat4 local_matrix(const Pose& local, int joint);

// The world position of a joint: the translation column of its world matrix.
inline glm::vec3 position_of(const glm::mat4& world) { return glm::vec3(world[3]); }

}  // namespace toonamp
