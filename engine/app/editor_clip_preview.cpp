// The editor's live clip preview (editor_clip_preview.h).

#include "editor_clip_preview.h"

#ifdef TOONAMP_EDITOR_CORE

#include <algorithm>
#include <cstdio>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace toonamp::app {

namespace {

// Moves every root of the skeleton (and so the whole character) by `by`, in world units.
void shift_roots(const Skeleton& skeleton, Pose& pose, glm::vec3 by) {
  for (int j = 0; j < skeleton.size(); ++j)
    if (skeleton.joints[j].parent < 0) pose.translations[j] += by;
}

}  // namespace

void ClipPreview::ensure_characters(const editor::Editor::ClipView& v) {
  if (characters_ && source_version_ == v.source_version) return;
  std::vector<std::string> notes;
  characters_.emplace(make_clip_characters(*v.source, &notes));
  for (const std::string& n : notes) std::fprintf(stderr, "toonamp-editor: note: %s\n", n.c_str());
  source_version_ = v.source_version;
  settings_version_ = 0;
  pose_ = rest_pose(v.source->skeleton);
  size_weights(v.source->clip, pose_);  // the clip's morph weights reach the characters
}

void ClipPreview::frame_camera(const editor::Editor::ClipView& v, glm::vec2 origin, glm::vec2 size,
                               bool keep_if_it_fits) {
  const ClipExtent e = measure_clip(*characters_, *v.clip);
  // Left to right along the way the character travels (else the box's longer side, +X).
  glm::vec3 across = glm::length(e.travel) > 0.f ? glm::normalize(e.travel) : glm::vec3(1.f, 0.f, 0.f);
  if (glm::length(e.travel) == 0.f && e.original.size().z > e.original.size().x) across = {0.f, 0.f, 1.f};
  glm::vec3 shift(0.f);
  render::Bounds bounds;
  auto add = [&](const render::Bounds& b, glm::vec3 by) {
    bounds.add(b.min + by);
    bounds.add(b.max + by);
  };
  if (v.show == editor::ClipShow::side_by_side) {
    const glm::vec3 s = e.original.size();
    const float along = std::abs(across.x) * s.x + std::abs(across.z) * s.z;
    shift = across * (along + 0.35f * std::max(s.y, 1e-3f));
    add(e.original, {});
    add(e.amplified, shift);
  } else {
    add(v.show == editor::ClipShow::original ? e.original : e.amplified, {});
  }
  // (Fits: every corner of the new box is on screen, inside the viewport, under the old camera.)
  bool fits = !bounds_.empty() && !bounds.empty();
  for (int k = 0; k < 8 && fits; ++k) {
    const glm::vec3 corner((k & 1) ? bounds.max.x : bounds.min.x, (k & 2) ? bounds.max.y : bounds.min.y,
                           (k & 4) ? bounds.max.z : bounds.min.z);
    const glm::vec3 p = camera_.project(corner);
    fits = p.x >= origin.x && p.y >= origin.y && p.x <= origin.x + size.x && p.y <= origin.y + size.y;
  }
  if (keep_if_it_fits && fits && across == across_ && shift == shift_) return;
  bounds_ = bounds;
  shift_ = shift;
  across_ = across;
  render::SideViewSettings view;
  view.travel = across;
  ground_ = ground_point(e, bounds_);
  camera_ = render::side_view(bounds_, std::uint32_t(std::max(size.x, 2.f)), std::uint32_t(std::max(size.y, 2.f)), view);
  camera_.world_to_pixels = glm::translate(glm::mat4(1.f), glm::vec3(origin, 0.f)) * camera_.world_to_pixels;
}

const ShellContent::CanvasMeshes* ClipPreview::update(const editor::Editor::ClipView& v, std::uint32_t fb_width,
                                                      std::uint32_t fb_height, float fb_scale) {
  ensure_characters(v);
  // The viewport in framebuffer pixels, inside the frame.
  const glm::vec2 lo = glm::clamp(v.viewport.min * fb_scale, glm::vec2(0.f), glm::vec2(float(fb_width), float(fb_height)));
  const glm::vec2 hi = glm::clamp(v.viewport.max * fb_scale, lo + 2.f, glm::vec2(float(fb_width), float(fb_height)));
  const glm::vec4 port(lo, hi);
  // Re-framed when the clip, the committed settings, what is shown or the viewport change (not
  // while a handle moves: the camera holds still under the user's drag).
  if (settings_version_ != v.settings_version || show_ != v.show || port != framed_for_) {
    frame_camera(v, lo, hi - lo, show_ == v.show && port == framed_for_ && settings_version_ != 0);
    settings_version_ = v.settings_version;
    show_ = v.show;
    framed_for_ = port;
  }
  ClipCharacters& c = *characters_;
  const double t = v.time;
  const bool original = v.show != editor::ClipShow::amplified, amplified = v.show != editor::ClipShow::original;
  draws_.clear();
  std::size_t strokes = 0;  // strokes_ keeps its strokes (and their points) from frame to frame
  if (original) {
    v.clip->original_at(t, pose_);
    c.original.set_pose(pose_);
    draws_.insert(draws_.end(), c.original.draws().begin(), c.original.draws().end());
    strokes = clip_strokes(c, c.original, camera_, ground_, float(fb_width), fb_scale, strokes_, strokes);
  }
  if (amplified) {
    // Played as a game steps it, so the springs and bone squash swing (a scrub back replays).
    v.clip->play_to(t, 1.0 / 60.0, pose_);
    shift_roots(v.source->skeleton, pose_, shift_);
    c.amplified.set_pose(pose_);
    draws_.insert(draws_.end(), c.amplified.draws().begin(), c.amplified.draws().end());
    strokes = clip_strokes(c, c.amplified, camera_, ground_, float(fb_width), fb_scale, strokes_, strokes);
  }
  out_.scene.camera = camera_;
  out_.scene.meshes = draws_;
  out_.strokes = std::span<const Stroke>(strokes_.data(), strokes);
  return &out_;
}

void ClipPreview::export_gif(render::StrokeRenderer& renderer, const editor::Editor::ClipView& v, const std::string& path) {
  ensure_characters(v);
  ClipReel reel(renderer, *v.clip, *characters_, 800, 360);
  write_clip_gif(reel, path);
  settings_version_ = 0;  // the characters were posed for the export: frame again
}

}  // namespace toonamp::app

#endif
