#pragma once
// A camera for 3D content drawn with the strokes (skinned meshes, bones): it maps
// world points straight to frame pixels, so projected bones are ordinary strokes in pixels.

#include <cstdint>
#include <span>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace toonamp::render {

struct Camera {
  // Homogeneous world -> pixels: after the divide by w, x and y are frame pixels (y down) and
  // z is depth in [0, 1], 0 nearest. Orthographic cameras have w = 1.
  glm::mat4 world_to_pixels{1.f};
  // Unit direction the light comes from (world), for the meshes' shading.
  glm::vec3 light{0.f, 1.f, 0.f};
  // Unit direction the camera looks along (world); for orthographic cameras, every ray's.
  glm::vec3 forward{0.f, 0.f, -1.f};

  // Takes a world point; returns its pixel position and depth (x, y, z as above).
  glm::vec3 project(glm::vec3 world) const;
  // World units per pixel at a world point (for widths that should scale with the picture).
  float pixels_per_unit(glm::vec3 world) const;
};

// An axis-aligned box; empty until a point is added.
struct Bounds {
  glm::vec3 min{1e30f}, max{-1e30f};
  void add(glm::vec3 p);
  bool empty() const { return min.x > max.x; }
  glm::vec3 centre() const { return (min + max) * 0.5f; }
  glm::vec3 size() const { return empty() ? glm::vec3(0.f) : max - min; }
};

struct SideViewSettings {
  glm::vec3 up{0.f, 1.f, 0.f};  // world up (glTF and most BVH files: +Y)
  // The direction the character travels (world, horizontal); the camera looks across it, so the
  // travel goes left to right. Zero: the bounds' longer horizontal side, as a positive world
  // axis (for Y up: +X, or +Z when the box is longer along Z).
  glm::vec3 travel{0.f};
  float margin = 0.08f;    // fraction of the frame left free on each side
  float elevation = 0.f;   // degrees the camera looks down from the horizontal
  float ground_room = 0.12f;  // fraction of the frame's height kept below the ground (min along up)
};

// An orthographic side view that frames `bounds` (e.g. every vertex over the whole clip) in a
// width x height frame, centred, with the same scale on both axes; the ground (bounds' lowest
// point along up) sits ground_room above the bottom edge when the box allows. Promises a
// finite camera for any box (an empty or flat box gets a 1-unit one).
Camera side_view(const Bounds& bounds, std::uint32_t width, std::uint32_t height, const SideViewSettings& settings = {});

}  // namespace toonamp::render
