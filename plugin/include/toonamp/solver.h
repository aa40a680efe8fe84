#pragma once
// The shape-matching solver behind every deformation (docs/ARCHITECTURE.md, Solver): lattice shape
// matching (Müller et al. 2005) in the fast lattice form of Rivers & James (FastLSM, 2007).
// One region per node over its (2w+1)² neighbours; each region's best rotation comes from the
// closed-form 2×2 polar decomposition; a node's goal is the average of its regions' predictions.

#include <cstdint>
#include <memory_resource>
#include <span>
#include <vector>

#include <glm/vec2.hpp>

#include "toonamp/export.h"

namespace toonamp TOONAMP_VISIBLE {

inline constexpr int kMaxRegionHalfWidth = 3;

namespace detail {
struct ShapeMatcherAccess;  // the runtime's fused kernels (internal)
}

// Settings of the solver an object's follow-through runs on. Change them at any moment.
struct SolverSettings {
  int region_half_width = 1;    // w: regions of (2w+1)² nodes, clamped into [1, 3]; larger = stiffer
  float damping = 0.1f;         // fraction of a passive node's velocity relative to the motion
                                // removed per internal step
  float inversion_guard = 0.3f; // a cell whose area falls below this fraction of its rest area
                                // stiffens its nodes, reaching full stiffness as the area nears 0
  float max_speed = 60.f;       // passive node speed limit, in object sizes per second
  friend bool operator==(const SolverSettings&, const SolverSettings&) = default;
};

// The rotation R = [[c, -s], [s, c]] of the polar decomposition A = R·S of the 2×2 matrix
// A = [[a00, a01], [a10, a11]] (closed form: (c, s) ∝ (a00 + a11, a10 − a01)). Returns (c, s),
// unit length; identity (1, 0) when A has no defined rotation (zero or a pure reflection
// bordering on it). Never NaN for finite input. O(1).
glm::vec2 polar_rotation(float a00, float a01, float a10, float a11);

// Region sums and goals for one lattice, with its scratch sized once (the hot loop of the step).
// Buffers are structure-of-arrays floats with zero guard bands so every pass is a plain
// vectorised loop. The scratch comes from `memory` (a world keeps its matchers in its own
// memory); a copy takes the default resource, a copy assignment keeps its own.
class ShapeMatcher {
 public:
  explicit ShapeMatcher(std::pmr::memory_resource* memory = std::pmr::get_default_resource()) : storage_(memory) {}

  // Sizes the scratch for an nx × ny lattice. Allocates (from its memory); call at object creation.
  void resize(int nx, int ny);

  // Goals (gx, gy) for current positions (x, y) against the reference shape (qx, qy), with
  // regions of half-width w (clamped into [1, kMaxRegionHalfWidth]). All spans hold nx·ny values.
  // Promises: a rigid motion of the reference is reproduced exactly up to rounding; the goals are
  // finite whenever the inputs are. O(nodes · w), no allocation.
  void goals(int w, std::span<const float> x, std::span<const float> y, std::span<const float> qx,
             std::span<const float> qy, std::span<float> gx, std::span<float> gy);

  int nx() const { return nx_; }
  int ny() const { return ny_; }

 private:
  friend struct detail::ShapeMatcherAccess;
  int nx_ = 0, ny_ = 0, n_ = 0, pad_ = 0, stride_ = 0, cached_w_ = 0;
  std::pmr::vector<float> storage_;
  float* buf(int k) { return storage_.data() + std::size_t(k) * std::size_t(stride_) + pad_; }
};

}  // namespace toonamp
