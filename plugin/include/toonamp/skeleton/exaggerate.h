#pragma once
// Exaggerate: push every peak and trough of the joint curves away from the curve's median
// (paper eq. 1):   x' = x ± C·(x − m)/(M − m)   at each extreme, cubic in between.
//
// Built once into offset curves, so the coefficient C stays live: sampling at any C costs the
// same as sampling the original clip, with no re-bake (x'(t) = base(t) + C·offset(t)).

#include <array>
#include <span>
#include <vector>

#include "toonamp/export.h"
#include "toonamp/skeleton/channels.h"
#include "toonamp/skeleton/clip.h"
#include "toonamp/skeleton/extrema.h"
#include "toonamp/skeleton/pose.h"

namespace toonamp TOONAMP_VISIBLE {

enum class ExaggerateMode {
  // As the paper: the curve is rebuilt by cubic interpolation through the moved extremes, so
  // in-between detail (small wiggles, mocap texture) is smoothed away.
  paper,
  // The interpolated offset is added to the original curve: extremes move exactly as in the
  // paper, everything in between keeps its detail. At C = 0 the clip is unchanged.
  detail_preserving,
};

enum class RotationSpace {
  // The joint's Euler channels (degrees), in its own channel order, as the paper did in Maya.
  euler_channels,
  // Rotation vectors (degrees) about the joint's median rotation over the clip: the result
  // does not depend on the Euler order and has no gimbal lock.
  rotation_vectors,
};

struct ExaggerateSettings {
  ExaggerateMode mode = ExaggerateMode::detail_preserving;
  RotationSpace space = RotationSpace::rotation_vectors;
  ExtremaSettings extrema{};
  // Also exaggerate the translation of the joint that carries the motion (moving_root(); file
  // units, so C then means file units there).
  bool root_translation = false;
  // Per-joint multiplier of C (empty = 1 for every joint); 0 leaves a joint alone.
  std::vector<float> joint_weights;
};

// The result of exaggerating one curve (a channel): what it is and how it moves.
struct ChannelExaggeration {
  float median = 0.f;   // m
  float maximum = 0.f;  // M above the median
  float minimum = 0.f;  // M below the median
  std::vector<int> extrema;
};

// Takes one curve; writes `base` (the original for detail_preserving; the monotone cubic
// through the extremes and end frames for paper) and `offset`, the cubic through the per-knot
// offsets ±(x − m)/(M − m), so that x'(f) = base[f] + C·offset[f] for any C. At every extreme e,
// base[e] = x[e] and offset[e] is exactly eq. (1)'s factor. The end frames are knots too (with
// the same formula). Spans must all have the curve's length. Costs O(n log n) (the median).
ChannelExaggeration exaggerate_curve(std::span<const float> curve, ExaggerateMode mode,
                                     const ExtremaSettings& extrema, std::span<float> base,
                                     std::span<float> offset, double frame_time = 1.0 / 30.0);

// A clip prepared for live exaggeration: per key and joint, a base rotation parameter and its
// offset direction (rotation vectors about the median, or Euler angles), plus translations.
struct ExaggeratedClip {
  RotationSpace space = RotationSpace::rotation_vectors;
  double frame_time = 1.0 / 30.0;
  int frame_count = 0;
  int joint_count = 0;
  std::vector<glm::quat> median;             // per joint (rotation_vectors)
  std::vector<float> median_soa;             // the same as x[J], y[J], z[J], w[J] (for sampling)
  std::vector<std::array<int, 3>> axes;      // per joint Euler order (euler_channels)
  // Key k, component c (0..2), joint j at [(k * 3 + c) * joint_count + j], radians; the offset
  // is per degree of C.
  std::vector<float> base;
  std::vector<float> offset;
  std::vector<glm::vec3> translation_base;    // [k * joint_count + j]
  std::vector<glm::vec3> translation_offset;  // same; empty when no translation is exaggerated
  std::vector<ChannelExaggeration> channels;  // 3 per joint (+3 per exaggerated root position)
  // The clip's scales and morph weights, carried through unexaggerated (sampled and baked).
  std::vector<glm::vec3> scales;
  int weight_count = 0;
  std::vector<float> weights;
  std::vector<MorphTrack> morph_tracks;

  double duration() const { return frame_count > 1 ? (frame_count - 1) * frame_time : 0.0; }
};

// Takes a skeleton, its clip, the clip's channel curves (needed for euler_channels and for
// root_translation; may be null for rotation_vectors) and settings; returns the prepared clip.
// Costs O(keys * joints) plus a median per channel; allocates.
ExaggeratedClip prepare_exaggeration(const Skeleton& skeleton, const Clip& clip,
                                     const ChannelCurves* curves,
                                     const ExaggerateSettings& settings = {});

// Takes the prepared clip, the live coefficient C (degrees; 0 = paper's rebuilt / the
// original curve), and a time; writes local rotations and translations into `out` (already
// sized to joint_count). Keys are lerped in the exaggerated parameter space. Costs one
// rotation-vector (or Euler) to quaternion conversion per joint; no allocation.
void sample(const ExaggeratedClip& clip, float coefficient, double time, Pose& out,
            Wrap wrap = Wrap::clamp);

// Takes the prepared clip and C; returns a plain clip with one key per original frame (for
// baking to BVH or for code that wants a Clip). Allocates.
Clip bake(const ExaggeratedClip& clip, float coefficient);

}  // namespace toonamp
