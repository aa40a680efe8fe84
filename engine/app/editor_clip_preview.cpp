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
  scene::AmplifiedClip& clip = *v.clip;
  const Clip& original = clip.source().clip;
  const double duration = std::max(original.duration(), clip.duration());
  // The frames `toonamp clip` draws (at most 25 a second), sampled once per framing.
  const double fps = std::min(25.0, 1.0 / std::max(original.frame_time, 1e-6));
  const int count = std::clamp(static_cast<int>(std::lround(duration * fps)) + 1, 2, 1500);
  const double step = duration / (count - 1);
  std::vector<ClipSample> samples = sample_clip(*characters_, clip, count, step, step);
  const auto add = [](render::Bounds& into, const render::Bounds& b) {
    if (b.empty()) return;
    into.add(b.min);
    into.add(b.max);
  };
  render::Bounds original_all, both;
  for (const ClipSample& s : samples) add(original_all, s.original), add(both, s.original), add(both, s.amplified);
  const glm::vec3 up = up_of(clip.source());
  const glm::vec3 travel = travel_of(clip.source(), characters_->motion_root, both, up);
  // Left to right along the way the character travels (else the box's longer side).
  glm::vec3 across = glm::length(travel) > 0.f ? glm::normalize(travel) : glm::vec3(1.f, 0.f, 0.f);
  if (glm::length(travel) == 0.f && std::abs(up.z) < 0.5f && original_all.size().z > original_all.size().x)
    across = {0.f, 0.f, 1.f};
  // Side by side, the amplified character stands beside the original, a figure's width and a
  // third of its height on (the figure's own size over the clip, not its path's).
  glm::vec3 shift(0.f);
  if (v.show == editor::ClipShow::side_by_side) {
    float width = 0.f, height = 0.f;
    for (const ClipSample& s : samples) {
      if (s.original.empty()) continue;
      const glm::vec3 d = s.original.size();
      width = std::max(width, glm::dot(glm::abs(across), d));
      height = std::max(height, glm::dot(glm::abs(up), d));
    }
    shift = across * (width + 0.35f * std::max(height, 1e-3f));
  }
  for (ClipSample& s : samples) {
    if (v.show == editor::ClipShow::side_by_side && !s.amplified.empty()) {
      s.amplified.min += shift;
      s.amplified.max += shift;
    } else if (v.show == editor::ClipShow::original) {
      s.amplified = s.original;
    } else if (v.show == editor::ClipShow::amplified) {
      s.original = s.amplified;
    }
  }
  // Only the settings changed: the camera stays while every frame's characters are still on
  // screen under it, so the original does not jump while the animator moves a handle.
  if (keep_if_it_fits && framed_ && shift == shift_ && step == step_) {
    bool fits = true;
    for (std::size_t i = 0; i < samples.size() && fits; ++i) {
      const render::Camera c = framing_.at_time(static_cast<double>(i) * step, step_);
      for (const render::Bounds* b : {&samples[i].original, &samples[i].amplified}) {
        if (b->empty()) continue;
        for (int k = 0; k < 8 && fits; ++k) {
          const glm::vec3 p = c.project(glm::vec3((k & 1) ? b->max.x : b->min.x, (k & 2) ? b->max.y : b->min.y,
                                                  (k & 4) ? b->max.z : b->min.z));
          fits = p.x >= 0.f && p.y >= 0.f && p.x <= size.x && p.y <= size.y;
        }
      }
    }
    if (fits) return;
  }
  framing_ = frame_clip(samples, up, across, step, std::uint32_t(std::max(size.x, 2.f)), std::uint32_t(std::max(size.y, 2.f)));
  framed_ = true;
  step_ = step;
  shift_ = shift;
  origin_ = origin;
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
  // The framing's camera at this time (it follows a character that travels), in the viewport.
  camera_ = framing_.at_time(t, step_);
  camera_.world_to_pixels = glm::translate(glm::mat4(1.f), glm::vec3(origin_, 0.f)) * camera_.world_to_pixels;
  const glm::vec3 ground = framing_.ground;
  const bool original = v.show != editor::ClipShow::amplified, amplified = v.show != editor::ClipShow::original;
  draws_.clear();
  std::size_t strokes = 0;  // strokes_ keeps its strokes (and their points) from frame to frame
  if (original) {
    v.clip->original_at(t, pose_);
    c.original.set_pose(pose_);
    draws_.insert(draws_.end(), c.original.draws().begin(), c.original.draws().end());
    strokes = clip_strokes(c, c.original, camera_, ground, float(fb_width), fb_scale, strokes_, strokes);
  }
  if (amplified) {
    // Played as a game steps it, so the springs and bone squash swing (a scrub back replays).
    v.clip->play_to(t, 1.0 / 60.0, pose_);
    shift_roots(v.source->skeleton, pose_, shift_);
    c.amplified.set_pose(pose_);
    draws_.insert(draws_.end(), c.amplified.draws().begin(), c.amplified.draws().end());
    strokes = clip_strokes(c, c.amplified, camera_, ground, float(fb_width), fb_scale, strokes_, strokes);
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
