// Drawing a clip as original | amplified (clip_render.h).

#include "clip_render.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "toonamp/render/skinned_bones.h"

namespace toonamp::app {

namespace {

std::vector<render::SkinnedModel> models_of(const scene::ClipSource& source, std::vector<std::string>* notes) {
  if (source.gltf) return render::read_gltf_models(source.path, *source.gltf, notes);
  return {};
}

// Box filter: each k x k block of an opaque image becomes one pixel.
render::Image downsample(const render::Image& big, std::uint32_t k) {
  render::Image out{big.width / k, big.height / k, {}};
  out.rgba.resize(std::size_t(out.width) * out.height * 4);
  for (std::uint32_t y = 0; y < out.height; ++y)
    for (std::uint32_t x = 0; x < out.width; ++x)
      for (int c = 0; c < 4; ++c) {
        unsigned sum = 0;
        for (std::uint32_t dy = 0; dy < k; ++dy)
          for (std::uint32_t dx = 0; dx < k; ++dx)
            sum += big.rgba[((std::size_t(y) * k + dy) * big.width + x * k + dx) * 4 + c];
        out.rgba[(std::size_t(y) * out.width + x) * 4 + c] = std::uint8_t((sum + k * k / 2) / (k * k));
      }
  return out;
}

}  // namespace

ClipCharacters make_clip_characters(const scene::ClipSource& source, std::vector<std::string>* notes) {
  std::vector<render::SkinnedModel> models = models_of(source, notes);
  const int root = moving_root(source.skeleton, source.clip);
  bool generated = false;
  if (models.empty()) {
    models.push_back(render::cartoon_body(source.skeleton, root));
    generated = true;
  }
  std::vector<render::SkinnedModel> second = models;
  if (generated) second.front().base_color = {0.42f, 0.66f, 0.96f, 1.f};
  // Both follow the clip's morph weights (a glTF's expressions), laid out as its morph tracks.
  return ClipCharacters{render::SkinnedCharacter(source.skeleton, std::move(models), source.clip.morph_tracks),
                        render::SkinnedCharacter(source.skeleton, std::move(second), source.clip.morph_tracks),
                        generated, root};
}

ClipExtent measure_clip(ClipCharacters& c, scene::AmplifiedClip& clip) {
  ClipExtent e;
  const Skeleton& skeleton = clip.source().skeleton;
  const Clip& original = clip.source().clip;
  const double duration = std::max(original.duration(), clip.duration());
  Pose pose = rest_pose(skeleton);
  size_weights(original, pose);  // the morph weights too (the amplified clip keeps their layout)
  // With springs the amplified character is played (stepped), at most 1/30 s a step, as drawn.
  clip.rewind();
  const double frame = std::min(1.0 / 30.0, duration / 63.0);
  for (int i = 0; i < 64; ++i) {
    const double t = duration * i / 63.0;
    clip.original_at(t, pose);
    c.original.set_pose(pose);
    c.original.add_to(e.original);
    clip.play_to(t, frame, pose);
    c.amplified.set_pose(pose);
    c.amplified.add_to(e.amplified);
  }
  clip.rewind();
  // Look across the way the character travels (its root from the first frame to the last),
  // when it travels at all.
  const int root = std::max(0, c.motion_root);
  std::vector<glm::mat4> world(static_cast<std::size_t>(skeleton.size()));
  sample(original, 0.0, pose);
  forward_kinematics(skeleton, pose, world);
  const glm::vec3 start = position_of(world[root]);
  sample(original, original.duration(), pose);
  forward_kinematics(skeleton, pose, world);
  glm::vec3 travel = position_of(world[root]) - start;
  travel.y = 0.f;
  render::Bounds both = e.original;
  both.add(e.amplified.min);
  both.add(e.amplified.max);
  if (glm::length(travel) > 0.25f * std::max(both.size().y, 1e-6f)) e.travel = travel;
  return e;
}

glm::vec3 ground_point(const ClipExtent& extent, const render::Bounds& framed) {
  return {framed.min.x, extent.original.min.y, framed.min.z};
}

std::size_t clip_strokes(const ClipCharacters& characters, const render::SkinnedCharacter& which,
                         const render::Camera& camera, glm::vec3 ground, float frame_width, float pixel_scale,
                         std::vector<Stroke>& out, std::size_t first) {
  if (first == out.size()) out.emplace_back();
  render::ground_line(camera, ground, frame_width, 3.f * pixel_scale, render::kGroundColor, out[first]);
  std::size_t next = first + 1;
  if (characters.generated_body)
    next = render::bone_strokes(which.skeleton(), which.world(), camera,
                                {.min_width = 2.f * pixel_scale, .max_width = 26.f * pixel_scale, .motion_root = characters.motion_root},
                                out, next);
  return next;
}

ClipFrames render_clip_frames(render::StrokeRenderer& renderer, scene::AmplifiedClip& clip, ClipCharacters& characters,
                              std::uint32_t width, std::uint32_t height, double only_phase,
                              const std::function<void(int, int)>& progress) {
  const Clip& original = clip.source().clip;
  const double fps = std::min(25.0, 1.0 / original.frame_time);
  const double duration = std::max(original.duration(), clip.duration());
  ClipFrames out;
  out.frame_count = std::clamp(static_cast<int>(std::lround(duration * fps)) + 1, 2, 1500);
  const double step = duration / (out.frame_count - 1);
  out.frame_seconds = step;

  // One camera for both halves, framing both over the whole clip.
  const ClipExtent extent = measure_clip(characters, clip);
  render::Bounds bounds = extent.original;
  bounds.add(extent.amplified.min);
  bounds.add(extent.amplified.max);
  render::SideViewSettings view;
  view.travel = extent.travel;
  constexpr std::uint32_t kSupersample = 2;
  const std::uint32_t half = width / 2;
  const std::uint32_t big_w = half * kSupersample, big_h = height * kSupersample;
  render::MeshScene scene;
  scene.camera = render::side_view(bounds, big_w, big_h, view);

  render::Frame frame;
  frame.width = big_w;
  frame.height = big_h;
  frame.background = {0.97f, 0.95f, 0.9f, 1.f};
  std::vector<Stroke> strokes;
  auto draw = [&](render::SkinnedCharacter& c) {
    scene.meshes = c.draws();
    strokes.resize(clip_strokes(characters, c, scene.camera, ground_point(extent, bounds), float(big_w), float(kSupersample), strokes, 0));
    return downsample(renderer.render(frame, {}, scene, strokes), kSupersample);
  };
  const int first = only_phase >= 0.0 ? static_cast<int>(std::lround(only_phase * (out.frame_count - 1))) : 0;
  const int last = only_phase >= 0.0 ? first + 1 : out.frame_count;
  out.images.reserve(static_cast<std::size_t>(last - first));
  Pose pose = rest_pose(clip.source().skeleton);
  size_weights(original, pose);
  // The amplified character is stepped frame by frame as a game steps it (Character::step), so
  // its springs and bone squash swing; one frame alone (`only`) is played up to its time the
  // same way, so it is the loop's frame.
  clip.rewind();
  for (int i = first; i < last; ++i) {
    const double t = i * step;
    clip.original_at(t, pose);
    characters.original.set_pose(pose);
    clip.play_to(t, step, pose);
    characters.amplified.set_pose(pose);
    const render::Image left = draw(characters.original), right = draw(characters.amplified);
    render::Image both{half * 2, height, std::vector<std::uint8_t>(std::size_t(half) * 2 * height * 4)};
    for (std::uint32_t y = 0; y < height; ++y) {
      std::copy_n(&left.rgba[std::size_t(y) * half * 4], half * 4, &both.rgba[std::size_t(y) * half * 8]);
      std::copy_n(&right.rgba[std::size_t(y) * half * 4], half * 4, &both.rgba[std::size_t(y) * half * 8 + half * 4]);
      // A thin divider between the halves.
      for (int c = 0; c < 3; ++c) both.rgba[std::size_t(y) * half * 8 + half * 4 + c] = 150;
    }
    out.images.push_back(std::move(both));
    if (progress) progress(i - first + 1, last - first);
  }
  return out;
}

}  // namespace toonamp::app
