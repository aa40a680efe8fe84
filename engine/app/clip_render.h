#pragma once
// Drawing a clip as original | amplified (docs/ARCHITECTURE.md, Skinning), shared by the CLI's
// `toonamp clip` and the editor (its live viewport and its GIF export): the models (the glTF's
// meshes, or a cartoon body generated for a BVH), a side-view camera that frames both
// characters over the whole clip, and the strokes drawn over them (ground line, bones).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "toonamp/render/camera.h"
#include "toonamp/render/image.h"
#include "toonamp/render/skinned_character.h"
#include "toonamp/render/stroke_renderer.h"
#include "toonamp/scene/clip.h"

namespace toonamp::app {

// The two characters (the same models; a generated body is tinted blue on the amplified one).
struct ClipCharacters {
  render::SkinnedCharacter original, amplified;
  bool generated_body = false;
  int motion_root = -1;
};
// Takes a loaded clip; returns its characters. glTF texture problems go to `notes`.
ClipCharacters make_clip_characters(const scene::ClipSource& source, std::vector<std::string>* notes);

// Where both characters go over the whole clip (posed at 64 times), and which way the
// character travels (horizontal; zero when it stays put).
struct ClipExtent {
  render::Bounds original, amplified;
  glm::vec3 travel{0.f};
};
ClipExtent measure_clip(ClipCharacters& characters, scene::AmplifiedClip& clip);

// A point of the floor the ground line shows: the original's lowest point over the clip (its
// soles: the capture's floor), below the framed box. A character the exaggeration pushes lower
// then sinks through the line -- what the foot lock is for -- instead of the line dropping and
// leaving the original floating above it.
glm::vec3 ground_point(const ClipExtent& extent, const render::Bounds& framed);

// The strokes over a character: the ground line through `ground` and, for a generated body, its
// bones. Written over out[first...] (reusing their storage, appending past the end); returns the
// index after the last one, so a preview that keeps `out` allocates nothing per frame.
std::size_t clip_strokes(const ClipCharacters& characters, const render::SkinnedCharacter& which,
                         const render::Camera& camera, glm::vec3 ground, float frame_width, float pixel_scale,
                         std::vector<Stroke>& out, std::size_t first);

// Renders original | amplified side by side, each half `width / 2` x `height`, drawn at twice the
// size and box-filtered down (meshes have no anti-aliasing of their own), with a thin divider.
// Frames: one loop at min(25, clip fps) per second; only frame `only` when >= 0 (a phase).
// `progress` hears (frames done, frames). Returns the images and the seconds between them.
struct ClipFrames {
  std::vector<render::Image> images;
  double frame_seconds = 0.04;
  int frame_count = 0;  // of the whole loop (images has one when `only` >= 0)
};
ClipFrames render_clip_frames(render::StrokeRenderer& renderer, scene::AmplifiedClip& clip,
                              ClipCharacters& characters, std::uint32_t width, std::uint32_t height,
                              double only_phase = -1.0, const std::function<void(int, int)>& progress = {});

}  // namespace toonamp::app
