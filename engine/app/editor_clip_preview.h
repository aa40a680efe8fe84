#pragma once
// The editor's live clip preview: the original and the amplified character
// side by side (or one of them) in the canvas, posed every frame from the editor's prepared clip,
// so every handle change shows on the next frame; and the clip's GIF export.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "clip_render.h"
#include "editor_shell.h"

#ifdef TOONAMP_EDITOR_CORE

namespace toonamp::app {

class ClipPreview {
 public:
  // Poses and frames the clip for this frame (framebuffer pixels). The result is valid until the
  // next call. No allocation once the clip and the window size stay.
  const ShellContent::CanvasMeshes* update(const editor::Editor::ClipView& view, std::uint32_t fb_width,
                                           std::uint32_t fb_height, float fb_scale);
  // Renders the clip as original | amplified (the CLI's `toonamp clip --gif`) and writes it.
  // Throws render::Error / std::runtime_error.
  void export_gif(render::StrokeRenderer& renderer, const editor::Editor::ClipView& view, const std::string& path);

 private:
  // Frames the clip as `view` shows it, over every frame (a character that travels is followed,
  // as `toonamp clip` follows it). With `keep_if_it_fits` (only the settings changed), the
  // framing stays while the characters of every frame are still on screen under it: the
  // original does not jump while the animator changes the amplified one. O(frames * vertices).
  void frame_camera(const editor::Editor::ClipView& view, glm::vec2 origin, glm::vec2 size, bool keep_if_it_fits);
  void ensure_characters(const editor::Editor::ClipView& view);

  std::optional<ClipCharacters> characters_;
  std::uint64_t source_version_ = 0, settings_version_ = 0;
  editor::ClipShow show_ = editor::ClipShow::side_by_side;
  glm::vec4 framed_for_{-1.f};  // viewport (fb pixels) the camera was framed for
  // The framing over the whole clip, as `toonamp clip` frames it (clip_framing.h), for samples
  // step_ seconds apart, in a viewport at origin_ (fb pixels); and this frame's camera.
  ClipFraming framing_;
  bool framed_ = false;
  double step_ = 0.0;
  glm::vec2 origin_{0.f};
  render::Camera camera_;
  glm::vec3 shift_{0.f};  // where the amplified character stands beside the original (world)
  Pose pose_;
  std::vector<render::SkinnedDraw> draws_;
  std::vector<Stroke> strokes_;
  ShellContent::CanvasMeshes out_;
};

}  // namespace toonamp::app

#endif
