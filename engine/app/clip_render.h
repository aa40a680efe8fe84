#pragma once
// Drawing a clip as original | amplified (docs/ARCHITECTURE.md, Skinning), shared by the CLI's
// `toonamp clip` and the editor (its live viewport and its GIF export): the models (the glTF's
// meshes, or a cartoon body generated for a BVH), a side-view camera that frames both
// characters over the whole clip (clip_framing.h), and the strokes drawn over them (ground line,
// bones).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "toonamp/render/camera.h"
#include "toonamp/render/image.h"
#include "toonamp/render/skinned_character.h"
#include "toonamp/render/stroke_renderer.h"
#include "toonamp/scene/clip.h"

#include "clip_framing.h"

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

// Takes the characters and the clip; poses both at `count` times `spacing` seconds apart from 0
// (the amplified one played as a game steps it, `play_step` seconds a frame, from a rewind) and
// returns where each goes (ClipSample). Rewinds the clip after. O(count * vertices).
std::vector<ClipSample> sample_clip(ClipCharacters& characters, scene::AmplifiedClip& clip, int count, double spacing,
                                    double play_step);

// The root's way from the first frame to the last, across `up`; zero when that is under a
// quarter of the height of `both` (the characters over the clip): a clip that stays put.
glm::vec3 travel_of(const scene::ClipSource& source, int motion_root, const render::Bounds& both, glm::vec3 up);

// The world's up for a clip: the world axis nearest to the way its legs hang in the first frame.
glm::vec3 up_of(const scene::ClipSource& source);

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

// The frames of a clip drawn as original | amplified side by side, each panel `width / 2` x
// `height` -- or original above amplified, each `width` x `height / 2`, when that draws the
// figure at least 90 % as large (a quadruped) -- drawn at twice the size and box-filtered down (meshes
// have no anti-aliasing of their own), with a thin divider, framed by frame_clip over every
// frame. One loop at min(25, clip fps) frames per second (2 to 1500 frames). Frames are drawn one
// at a time on request: memory grows with the frame size, not the clip's length.
class ClipReel {
 public:
  // Samples every frame for the framing (sample_clip: O(frames * vertices)). Keeps references
  // to all three: they must outlive the reel.
  ClipReel(render::StrokeRenderer& renderer, scene::AmplifiedClip& clip, ClipCharacters& characters,
           std::uint32_t width, std::uint32_t height);
  int frame_count() const { return frame_count_; }
  double frame_seconds() const { return step_; }
  const ClipFraming& framing() const { return framing_; }
  bool stacked() const { return stacked_; }  // original above amplified (else side by side)
  std::uint32_t width() const { return both_.width; }  // of every frame
  std::uint32_t height() const { return both_.height; }
  // Draws frame `i` (0 to frame_count - 1) and returns it, valid until the next call. The
  // amplified character is played up to the frame as a game steps it (springs, bone squash), so
  // frames in increasing order cost one frame's step each; an earlier frame costs a replay.
  const render::Image& frame(int i);

 private:
  // Draws one character into the panel whose top-left corner is (x0, y0) of the frame.
  void draw_panel(render::SkinnedCharacter& character, const render::Camera& camera, std::uint32_t x0, std::uint32_t y0);

  render::StrokeRenderer& renderer_;
  scene::AmplifiedClip& clip_;
  ClipCharacters& characters_;
  bool stacked_ = false;
  std::uint32_t panel_w_ = 1, panel_h_ = 1;
  int frame_count_ = 2;
  double step_ = 0.04;
  ClipFraming framing_;
  Pose pose_;
  render::MeshScene scene_;
  render::Frame frame_;
  std::vector<Stroke> strokes_;
  render::Image both_;
};

// Draws every frame of `reel` into a looping GIF at `path`, one frame at a time: the palette from
// up to 16 frames spread over the clip, then each frame encoded as it is drawn (render::GifStream;
// `path` appears, atomically, only when all are). `progress` hears (frames done, frames). Throws
// render::Error.
void write_clip_gif(ClipReel& reel, const std::string& path, const std::function<void(int, int)>& progress = {});

}  // namespace toonamp::app
