#pragma once
// Clip: a local pose per key, keys at a fixed frame rate (DESIGN.md §4). Runtime data built
// from a BVH's channel curves or a glTF animation; sampled at any time with quaternion
// interpolation.

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <vector>

#include "toonamp/skeleton/pose.h"

namespace toonamp {

// Keys are frame-major: key k of joint j is at [k * joint_count + j]. Joints without animated
// translation carry their rest offset in every key.
struct Clip {
  double frame_time = 1.0 / 30.0;  // seconds between keys (kept exactly as the file said)
  int frame_count = 0;
  int joint_count = 0;
  std::vector<glm::quat> rotations;
  std::vector<glm::vec3> translations;

  // Seconds from the first key to the last: (frame_count - 1) * frame_time.
  double duration() const { return frame_count > 1 ? (frame_count - 1) * frame_time : 0.0; }
  const glm::quat& rotation(int frame, int joint) const {
    return rotations[static_cast<size_t>(frame) * joint_count + joint];
  }
  const glm::vec3& translation(int frame, int joint) const {
    return translations[static_cast<size_t>(frame) * joint_count + joint];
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
// pose into `out` (rotations and translations; scales untouched; `out` must already have
// joint_count entries). Rotations are normalised-lerped along the shorter arc, translations
// lerped. Promises unit quaternions and finite values for finite input. Costs O(joints), no
// allocation.
void sample(const Clip& clip, double time, Pose& out, Wrap wrap = Wrap::clamp);

// Takes a clip and a time; returns the fractional key position for that time after wrapping
// (key index plus fraction in [0,1)), so callers that sample many curves do it once.
struct KeyPosition {
  int key = 0;       // first key
  int next = 0;      // second key (== key at the end of a clamped clip)
  float alpha = 0.f; // weight of the second key
};
KeyPosition key_position(double frame_time, int frame_count, double time, Wrap wrap);

// Takes a skeleton and clip; returns the joint whose local translation moves the most over the
// clip (the hips of a BVH whose ROOT is a fixed reference joint, as in the Bandai Namco set),
// or -1 when nothing moves. Costs O(keys).
int moving_root(const Skeleton& skeleton, const Clip& clip);

// Takes a skeleton and a clip for it; returns an empty string when the sizes agree and every
// value is finite, otherwise a sentence naming the first bad frame and joint. Costs O(keys).
std::string validate(const Skeleton& skeleton, const Clip& clip);

}  // namespace toonamp
