#pragma once
// Exaggerate: push every peak and trough of the joint curves away from the curve's median
// (paper eq. 1):   x' = x ± C·(x − m)/(M − m)   at each extreme, cubic in between.
//
// In rotation vectors (the default) eq. 1 is applied to each joint as a whole: its motion about
// its median rotation, r, is pushed along itself, r + C·r/max|r| at the extremes, so C is the
// extra turn of the joint's farthest pose and no frame turns by more. A joint whose motion stays
// within 2° of one axis (a hinge: knee, elbow, found from the data, not from names) is turned
// about that axis alone. A joint that turns less than C over the clip takes its own largest turn
// as C (it is at most doubled). In Euler channels eq. 1 is the paper's, on each channel, and
// each frame's move is scaled down where the channels' moves together would turn the joint by
// more than C (hinges are not singled out there: a turn about a tilted axis would move extremes
// of its channels towards their median).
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
  // As the paper: the curve is rebuilt by cubic interpolation through its extremes (and as few
  // more knots as keep the rebuild within ExaggerateSettings::rebuild_tolerance of the curve, so
  // C = 0 gives "almost no change"), then the extremes move by eq. 1.
  paper,
  // The interpolated offset is added to the original curve: extremes move exactly as in the
  // paper, everything in between keeps its detail. At C = 0 the clip is unchanged.
  detail_preserving,
};

enum class RotationSpace {
  // The joint's Euler channels (degrees), in its own channel order, unwrapped (no ±360° exporter
  // jumps), eq. 1 on each channel as the paper did in Maya.
  euler_channels,
  // Rotation vectors (degrees) about the joint's median rotation over the clip: the result
  // does not depend on the Euler order and has no gimbal lock.
  rotation_vectors,
};

struct ExaggerateSettings {
  ExaggerateMode mode = ExaggerateMode::detail_preserving;
  RotationSpace space = RotationSpace::rotation_vectors;
  ExtremaSettings extrema{};
  // Paper mode: the rebuilt curve stays within this many degrees of the original at every frame
  // (root_translation: within this many hundredths of the curve's range).
  float rebuild_tolerance = 0.15f;
  // Rotation vectors: a joint whose motion about its median stays within this many degrees of
  // one axis, and turns about it by more than 5 times as much, is a hinge.
  float hinge_tolerance = 2.f;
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

// Takes one curve; writes `base` (the original for detail_preserving; for paper the monotone
// cubic through the extremes, the end frames and as few more frames as keep it within
// `rebuild_tolerance` of the curve, see rebuild_curve) and `offset`, the cubic through the
// per-knot offsets ±(x − m)/(M − m) at the extremes and at each end frame (unless an extreme
// lies within 0.25 s of that end, which then holds the extreme's offset), so that
// x'(f) = base[f] + C·offset[f] for any C. At every extreme e, base[e] = x[e] and offset[e] is
// exactly eq. (1)'s factor, and |offset| <= 1 everywhere. Spans must all have the curve's
// length. Costs O(n log n) (the median) plus the rebuild's.
ChannelExaggeration exaggerate_curve(std::span<const float> curve, ExaggerateMode mode,
                                     const ExtremaSettings& extrema, std::span<float> base,
                                     std::span<float> offset, double frame_time = 1.0 / 30.0,
                                     float rebuild_tolerance = 0.15f);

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
  // Per joint: the unit axis a hinge turns about (relative to its median), zero for a joint that
  // is not a hinge (and for every joint in euler_channels).
  std::vector<glm::vec3> hinge_axis;
  // Per joint: the largest |C| its offset is sampled with (degrees; empty = no limit). A
  // rotation-vector joint's is its own largest turn from the median (a hinge's: its larger
  // side's), so a joint that barely moves is at most doubled however large C is: eq. (1)'s
  // scale 1/(M − m) would blow a 1-degree sway up by C and make it pop.
  std::vector<float> limit;
  // Key k, component c (0..2), joint j at [(k * 3 + c) * joint_count + j], radians; the offset
  // is per degree of C.
  std::vector<float> base;
  std::vector<float> offset;
  std::vector<glm::vec3> translation_base;    // [k * joint_count + j]
  std::vector<glm::vec3> translation_offset;  // same; empty when no translation is exaggerated
  // 3 per joint (+3 per exaggerated root position). Rotation vectors: the first of a joint's
  // three summarises its turn from the median |r| (median 0, maximum max|r|, the extremes of
  // every component and of |r|); the other two are empty.
  std::vector<ChannelExaggeration> channels;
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
// sized to joint_count). Each joint takes C clamped to its limit. Keys are lerped in the
// exaggerated parameter space. Costs one
// rotation-vector (or Euler) to quaternion conversion per joint; no allocation.
void sample(const ExaggeratedClip& clip, float coefficient, double time, Pose& out,
            Wrap wrap = Wrap::clamp);

// Takes the prepared clip and C; returns a plain clip with one key per original frame (for
// baking to BVH or for code that wants a Clip). Allocates.
Clip bake(const ExaggeratedClip& clip, float coefficient);

}  // namespace toonamp
