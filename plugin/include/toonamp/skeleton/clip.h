#pragma once
// Clip: a local pose per key, keys at a fixed frame rate (docs/ARCHITECTURE.md, Skeleton and clip).
// Runtime data built from a BVH's channel curves or a glTF animation; sampled at any time with
// quaternion interpolation.

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <span>
#include <string>
#include <vector>

#include "toonamp/export.h"
#include "toonamp/skeleton/pose.h"
#include "toonamp/status.h"

namespace toonamp TOONAMP_VISIBLE {

// A run of morph-target weights in each key of a clip: weights [first, first + count) drive the
// morph targets of the mesh carried by `joint` (glTF: the node with the mesh).
struct MorphTrack {
  int joint = -1;
  int first = 0;
  int count = 0;
};

// Keys are frame-major: key k of joint j is at [k * joint_count + j]. Joints without animated
// translation carry their rest offset in every key. Scales and morph-target weights are
// optional (empty when the source animates neither).
struct Clip {
  double frame_time = 1.0 / 30.0;  // seconds between keys (kept exactly as the file said)
  int frame_count = 0;
  int joint_count = 0;
  std::vector<glm::quat> rotations;
  std::vector<glm::vec3> translations;
  // Empty, or one per key and joint like translations (rest scale where not animated).
  std::vector<glm::vec3> scales;
  // Morph-target weights: weight_count per key, key k's weights at [k * weight_count, ...).
  int weight_count = 0;
  std::vector<float> weights;
  std::vector<MorphTrack> morph_tracks;

  // Seconds from the first key to the last: (frame_count - 1) * frame_time.
  double duration() const { return frame_count > 1 ? (frame_count - 1) * frame_time : 0.0; }
  const glm::quat& rotation(int frame, int joint) const {
    return rotations[static_cast<size_t>(frame) * joint_count + joint];
  }
  const glm::vec3& translation(int frame, int joint) const {
    return translations[static_cast<size_t>(frame) * joint_count + joint];
  }
  const glm::vec3& scale(int frame, int joint) const {
    return scales[static_cast<size_t>(frame) * joint_count + joint];
  }
  glm::quat& rotation(int frame, int joint) {
    return rotations[static_cast<size_t>(frame) * joint_count + joint];
  }
  glm::vec3& translation(int frame, int joint) {
    return translations[static_cast<size_t>(frame) * joint_count + joint];
  }
};

// What happens to a time outside [0, duration].
enum class Wrap { clamp, loop };

// Takes a clip of `joint_count` joints and a time in seconds; writes the interpolated local
// pose into `out` (rotations and translations; `out` must already have joint_count entries;
// scales when the clip has them and out.scales is sized, else untouched; morph weights into
// out.weights when it has weight_count entries, see size_weights). Rotations are
// normalised-lerped along the shorter arc, translations, scales and weights lerped. Promises
// unit quaternions and finite values for finite input. Costs O(joints), no allocation.
void sample(const Clip& clip, double time, Pose& out, Wrap wrap = Wrap::clamp);

// Takes a clip, a pose sampled from it and a joint; returns the morph weights of the mesh that
// joint carries (empty when the clip animates none for it). Costs O(morph tracks).
std::span<const float> weights_for(const Clip& clip, const Pose& pose, int joint);
// The same for a pose laid out by `tracks` (a clip's morph_tracks, kept without the clip).
std::span<const float> weights_for(std::span<const MorphTrack> tracks, const Pose& pose, int joint);

// Takes a clip and a pose; sizes pose.weights for the clip's morph weights (zeros). Allocates
// once; call it before the per-frame sampling.
void size_weights(const Clip& clip, Pose& pose);

// Takes a clip and a time; returns the fractional key position for that time after wrapping
// (key index plus fraction in [0,1)), so callers that sample many curves do it once.
struct KeyPosition {
  int key = 0;       // first key
  int next = 0;      // second key (== key at the end of a clamped clip)
  float alpha = 0.f; // weight of the second key
};
KeyPosition key_position(double frame_time, int frame_count, double time, Wrap wrap);

// Takes optional key arrays laid out as in Clip (scales per key and joint, weights per key)
// and a key position; lerps them into out.scales / out.weights where both sides have them.
// For clip types that carry a clip's scales and weights alongside their own curves.
void sample_scales_and_weights(std::span<const glm::vec3> scales, int joint_count,
                               std::span<const float> weights, int weight_count,
                               const KeyPosition& k, Pose& out);

// Takes a skeleton and clip; returns the joint whose local translation moves the most over the
// clip (the hips of a BVH whose ROOT is a fixed reference joint, as in the Bandai Namco set),
// or -1 when nothing moves. Costs O(keys).
int moving_root(const Skeleton& skeleton, const Clip& clip);

// Takes a skeleton and a clip for it; returns ok when the sizes agree, every value is finite and
// no rotation is zero, otherwise kInvalidArgument with a sentence naming the first bad frame and
// joint. Costs O(keys); allocates only the message.
Status validate(const Skeleton& skeleton, const Clip& clip);

}  // namespace toonamp
