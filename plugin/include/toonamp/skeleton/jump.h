#pragma once
// Jump: the exaggeration of eq. (1) on the root's vertical translation (paper §3.3.2).
// Apexes rise, landings dip, more than the extremes are kept as knots so the arc keeps its
// shape, and each landing gets a small rebound (the bounce). C stays live: offset curve.

#include <vector>

#include "toonamp/export.h"
#include "toonamp/skeleton/clip.h"
#include "toonamp/skeleton/exaggerate.h"
#include "toonamp/skeleton/pose.h"

namespace toonamp TOONAMP_VISIBLE {

struct JumpSettings {
  ExaggerateMode mode = ExaggerateMode::detail_preserving;
  glm::vec3 up{0.f, 1.f, 0.f};  // in the root's parent frame
  ExtremaSettings extrema{0.15f, 0.f, 1.f / 40.f};
  // Extra knots between the extremes, this many seconds apart (the paper keeps "more than
  // simply the maximum/minimum keyframes"). Their offsets follow eq. (1) too.
  float knot_spacing = 0.1f;
  // After each landing (a trough after an apex) the root rebounds by this fraction of the
  // apex's lift, `bounce_time` seconds later, then settles.
  float bounce = 0.25f;
  float bounce_time = 0.15f;
};

// The prepared jump of one clip.
struct JumpExaggeration {
  int root = -1;  // the joint whose translation carries the motion (first one that moves)
  glm::vec3 up{0.f, 1.f, 0.f};
  double frame_time = 1.0 / 30.0;
  std::vector<float> base;    // height per frame (original, or paper-mode rebuild)
  std::vector<float> offset;  // height change per unit of C per frame
  ChannelExaggeration height; // median, max, min, extremes of the height curve
};

// Takes a skeleton, its clip and settings; returns the prepared jump. Costs O(frames).
JumpExaggeration prepare_jump(const Skeleton& skeleton, const Clip& clip,
                              const JumpSettings& settings = {});

// Takes the prepared jump, the live C (file units: the highest apex rises by exactly C) and a
// time; sets the root's height in `pose` to base + C·offset at that time. Costs O(1).
void apply_jump(const JumpExaggeration& jump, float coefficient, double time, Pose& pose,
                Wrap wrap = Wrap::clamp);

}  // namespace toonamp
