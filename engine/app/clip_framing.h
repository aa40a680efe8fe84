#pragma once
// The camera of a rendered clip (`toonamp clip`, the editor's GIF export): a side view whose
// scale is set once from every frame of the clip, both characters, after amplification, so the
// picture never zooms or jumps. A character that walks, runs or hops away is followed: the
// camera slides with its root, smoothed over a second (the hips' sway and the steps do not shake
// it), so the figure stays large instead of shrinking to fit its whole path into the frame.

#include <cstdint>
#include <span>
#include <vector>

#include "toonamp/render/camera.h"

namespace toonamp::app {

// Where the characters are at one drawn frame: every vertex of each (world), and the root of
// the motion (the original's).
struct ClipSample {
  render::Bounds original, amplified;
  glm::vec3 root{0.f};
};

struct ClipFraming {
  render::Camera still;          // the camera at a track offset of zero
  std::vector<glm::vec3> track;  // per frame, the world offset the camera has slid by (empty: still)
  glm::vec3 ground{0.f};         // a point of the ground line: the original's lowest point, along up
  float scale = 0.f;             // pixels per world unit, the same in every frame
  // The camera for frame `i` (the still one when the camera does not track).
  render::Camera at(std::size_t frame) const;
  // The camera at a time between the frames (`frame_seconds` apart), the track between them
  // interpolated: a live preview's camera glides where the frames' would step.
  render::Camera at_time(double seconds, double frame_seconds) const;
};

// Takes one sample per drawn frame (`frame_seconds` apart), the world's up (a unit axis), the way
// the character travels (zero: none), and the frame's size in pixels; returns the framing that
// shows every vertex of every sample inside the side_view margins. It tracks only when that makes
// the figure at least 15 % larger than one still camera over the whole path. O(samples).
ClipFraming frame_clip(std::span<const ClipSample> samples, glm::vec3 up, glm::vec3 travel, double frame_seconds,
                       std::uint32_t width, std::uint32_t height);

}  // namespace toonamp::app
