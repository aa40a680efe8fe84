#pragma once
// Linear blend skinning, the CPU reference (the GPU path in engine/ must match it): each vertex
// is moved by the weighted sum of up to four joint matrices (docs/ARCHITECTURE.md, Skinning).

#include <array>
#include <cstdint>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <span>
#include <vector>

#include "toonamp/export.h"

namespace toonamp TOONAMP_VISIBLE {

// One morph target (blend shape) of a mesh: per-vertex offsets, added times the target's weight.
struct MorphTarget {
  std::vector<glm::vec3> positions;  // one per vertex, or empty
  std::vector<glm::vec3> normals;    // one per vertex, or empty
};

// A mesh bound to a skin. Joint indices index the skin's palette (SkinBinding::joints), as in
// glTF; weights sum to 1 (normalise_weights makes them so).
struct SkinnedMesh {
  std::vector<glm::vec3> positions;  // bind pose, mesh space
  std::vector<glm::vec3> normals;    // may be empty
  std::vector<std::array<std::uint16_t, 4>> joints;
  std::vector<glm::vec4> weights;
  std::vector<std::uint32_t> indices;  // triangles
  std::vector<MorphTarget> targets;    // may be empty
  std::vector<float> target_weights;   // the weights when nothing animates them (one per target)
};

// Which skeleton joints a skin uses and the inverse bind matrix of each.
struct SkinBinding {
  std::vector<int> joints;
  std::vector<glm::mat4> inverse_bind;
};

// Takes world matrices of the skeleton (forward_kinematics) and a binding; writes one skinning
// matrix per palette entry: world[joint] * inverse_bind. Costs one 4x4 product per entry.
void skin_matrices(std::span<const glm::mat4> world, const SkinBinding& binding,
                   std::span<glm::mat4> out);

// Takes a mesh and its skinning matrices; writes skinned positions and (if the mesh has them)
// unit normals. Normals use the blended matrix's 3x3 part, exact for rotations and uniform
// scale. Costs four matrix reads, a blend and two transforms per vertex; no allocation.
void skin(const SkinnedMesh& mesh, std::span<const glm::mat4> matrices,
          std::span<glm::vec3> positions, std::span<glm::vec3> normals);

// The same with the bind pose given separately (e.g. after apply_morph_targets); the spans
// must have one entry per vertex of the mesh (bind_normals may be empty).
void skin(const SkinnedMesh& mesh, std::span<const glm::vec3> bind_positions,
          std::span<const glm::vec3> bind_normals, std::span<const glm::mat4> matrices,
          std::span<glm::vec3> positions, std::span<glm::vec3> normals);

// Takes a mesh and one weight per morph target (e.g. the clip's, weights_for; missing ones count
// as 0); writes the morphed bind pose: positions + sum of weight * offset, and normals the same,
// renormalised (when the mesh has normals and `normals` has room). Feed the result to skin().
// Costs O(vertices) per target whose weight is not 0; no allocation.
void apply_morph_targets(const SkinnedMesh& mesh, std::span<const float> weights,
                         std::span<glm::vec3> positions, std::span<glm::vec3> normals);

// Takes a mesh; scales each vertex's weights to sum to 1 (all-zero weights become joint 0 with
// weight 1) and returns how many vertices needed more than a rounding fix.
int normalise_weights(SkinnedMesh& mesh);

}  // namespace toonamp
