#pragma once
// Bones as tapered shapes (docs/ARCHITECTURE.md): each bone, parent joint to child joint, is a
// stroke seen through the camera -- wide near the parent, swelling a little, thin at the child,
// like the bones of an animation package -- plus the ground line the character stands on.

#include <span>
#include <vector>

#include <glm/mat4x4.hpp>

#include "toonamp/render/camera.h"
#include "toonamp/skeleton/skeleton.h"
#include "toonamp/stroke.h"

namespace toonamp::render {

struct BoneStyle {
  Color color{0.16f, 0.18f, 0.26f, 0.6f};  // translucent: reads over a body and alone
  float width = 0.12f;      // widest part, as a fraction of the bone's length on screen
  float min_width = 2.f;    // pixels
  float max_width = 26.f;   // pixels
  float tip = 0.25f;        // the child end's width, as a fraction of the widest
  bool end_sites = true;    // draw bones to End Sites (fingertips, head top, toes)
  int motion_root = -1;     // the joint that carries the motion: bones into it or above it
                            // (from a fixed reference root) are not drawn; -1: draw every bone
};

// Takes a skeleton, its joints' world matrices (forward_kinematics) and a camera; appends one
// tapered stroke (in frame pixels, for a Frame with the default View) per bone to `out`: every
// joint with a parent, except zero-length bones and, unless style.end_sites, End Sites.
// Costs O(joints).
void bone_strokes(const Skeleton& skeleton, std::span<const glm::mat4> world, const Camera& camera,
                  const BoneStyle& style, std::vector<Stroke>& out);
// The same, reusing strokes (a live preview, every frame): writes over out[first], out[first+1]...
// keeping their points' storage, appends only past the end, and returns the index after the last
// one written; out[returned...] are left as they were. A caller that keeps `out` from frame to
// frame and draws out[0, returned) allocates nothing once the strokes fit.
std::size_t bone_strokes(const Skeleton& skeleton, std::span<const glm::mat4> world, const Camera& camera,
                         const BoneStyle& style, std::vector<Stroke>& out, std::size_t first);

// A ground line across the frame through the projection of `ground` (a world point on the
// floor), e.g. the lowest point of the character over its clip. Width in pixels.
inline constexpr Color kGroundColor{0.36f, 0.27f, 0.2f, 1.f};
Stroke ground_line(const Camera& camera, glm::vec3 ground, float frame_width, float width = 3.f,
                   Color color = kGroundColor);
// The same written into `into`, keeping its points' storage (nothing allocated once it has two).
void ground_line(const Camera& camera, glm::vec3 ground, float frame_width, float width, Color color, Stroke& into);

}  // namespace toonamp::render
