// Drawing a clip as original | amplified (clip_render.h).

#include "clip_render.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "toonamp/render/gif.h"
#include "toonamp/render/skinned_bones.h"
#include "toonamp/character.h"
#include "toonamp/skeleton/foot_lock.h"

namespace toonamp::app {

namespace {

constexpr std::uint32_t kSupersample = 2;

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

void merge(render::Bounds& into, const render::Bounds& b) {
  if (b.empty()) return;
  into.add(b.min);
  into.add(b.max);
}

}  // namespace

// The root's way from the first frame to the last, across `up`; zero when that is under a quarter
// of the height of `both` (the characters over the clip): a clip that stays put.
glm::vec3 travel_of(const scene::ClipSource& source, int motion_root, const render::Bounds& both, glm::vec3 up) {
  const int root = std::max(0, motion_root);
  Pose pose = rest_pose(source.skeleton);
  std::vector<glm::mat4> world(static_cast<std::size_t>(source.skeleton.size()));
  sample(source.clip, 0.0, pose);
  forward_kinematics(source.skeleton, pose, world);
  const glm::vec3 start = position_of(world[root]);
  sample(source.clip, source.clip.duration(), pose);
  forward_kinematics(source.skeleton, pose, world);
  glm::vec3 travel = position_of(world[root]) - start;
  travel -= up * glm::dot(travel, up);
  const float height = std::fabs(glm::dot(both.size(), glm::abs(up)));
  return glm::length(travel) > 0.25f * std::max(height, 1e-6f) ? travel : glm::vec3(0.f);
}

// The world's up for a clip: the world axis nearest to the way its legs hang, from the ankles up
// to the hips, in the first frame (the legs as the foot lock finds them: by shape, else by
// name). Most files are +Y up; some captures are +Z up, and their figure would lie on its back.
glm::vec3 up_of(const scene::ClipSource& source) {
  std::vector<Limb> legs = find_legs_from_topology(source.skeleton, &source.clip);
  if (legs.empty()) legs = find_legs(source.skeleton);
  Pose pose = rest_pose(source.skeleton);
  std::vector<glm::mat4> world(static_cast<std::size_t>(source.skeleton.size()));
  sample(source.clip, 0.0, pose);
  forward_kinematics(source.skeleton, pose, world);
  glm::vec3 hang(0.f);
  for (const Limb& leg : legs)
    if (leg.upper >= 0 && leg.end >= 0) hang += position_of(world[leg.upper]) - position_of(world[leg.end]);
  int axis = 1;
  for (int a = 0; a < 3; ++a)
    if (std::fabs(hang[a]) > std::fabs(hang[axis])) axis = a;
  glm::vec3 up(0.f);
  up[axis] = hang[axis] < 0.f ? -1.f : 1.f;
  return up;
}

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

std::vector<ClipSample> sample_clip(ClipCharacters& c, scene::AmplifiedClip& clip, int count, double spacing,
                                    double play_step) {
  const Skeleton& skeleton = clip.source().skeleton;
  const int root = std::max(0, c.motion_root);
  std::vector<ClipSample> samples(static_cast<std::size_t>(std::max(count, 0)));
  Pose pose = rest_pose(skeleton);
  size_weights(clip.source().clip, pose);  // the morph weights too (the amplified clip keeps their layout)
  clip.rewind();
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const double t = spacing * double(i);
    clip.original_at(t, pose);
    c.original.set_pose(pose);
    c.original.add_to(samples[i].original);
    samples[i].root = position_of(c.original.world()[root]);
    clip.play_to(t, play_step, pose);
    c.amplified.set_pose(pose);
    c.amplified.add_to(samples[i].amplified);
  }
  clip.rewind();
  return samples;
}

ClipExtent measure_clip(ClipCharacters& c, scene::AmplifiedClip& clip) {
  ClipExtent e;
  const Clip& original = clip.source().clip;
  const double duration = std::max(original.duration(), clip.duration());
  // With springs the amplified character is played (stepped), at most 1/30 s a step, as drawn.
  for (const ClipSample& s : sample_clip(c, clip, 64, duration / 63.0, std::min(1.0 / 30.0, duration / 63.0))) {
    merge(e.original, s.original);
    merge(e.amplified, s.amplified);
  }
  // Look across the way the character travels, when it travels at all.
  render::Bounds both = e.original;
  merge(both, e.amplified);
  e.travel = travel_of(clip.source(), c.motion_root, both, {0.f, 1.f, 0.f});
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

ClipReel::ClipReel(render::StrokeRenderer& renderer, scene::AmplifiedClip& clip, ClipCharacters& characters,
                   std::uint32_t width, std::uint32_t height)
    : renderer_(renderer), clip_(clip), characters_(characters) {
  const Clip& original = clip.source().clip;
  const double fps = std::min(25.0, 1.0 / original.frame_time);
  const double duration = std::max(original.duration(), clip.duration());
  frame_count_ = std::clamp(static_cast<int>(std::lround(duration * fps)) + 1, 2, 1500);
  step_ = duration / (frame_count_ - 1);
  // One camera for both panels, framing both characters over every frame drawn.
  const std::vector<ClipSample> samples = sample_clip(characters, clip, frame_count_, step_, step_);
  render::Bounds both;
  for (const ClipSample& s : samples) merge(both, s.original), merge(both, s.amplified);
  const glm::vec3 up = up_of(clip.source());
  const glm::vec3 travel = travel_of(clip.source(), characters.motion_root, both, up);
  // Side by side, or one above the other when that draws the figure 90 % as large or more: a
  // fox or a horse is longer than it is tall, and a wide panel holds it with no empty sky, at
  // twice the share of the panel's height.
  const ClipFraming beside = frame_clip(samples, up, travel, step_, (width / 2) * kSupersample, height * kSupersample);
  const ClipFraming above = frame_clip(samples, up, travel, step_, width * kSupersample, (height / 2) * kSupersample);
  stacked_ = height >= 2 && above.scale >= 0.9f * beside.scale;
  framing_ = stacked_ ? above : beside;
  panel_w_ = stacked_ ? width : width / 2;
  panel_h_ = stacked_ ? height / 2 : height;
  frame_.width = panel_w_ * kSupersample;
  frame_.height = panel_h_ * kSupersample;
  frame_.background = {0.97f, 0.95f, 0.9f, 1.f};
  pose_ = rest_pose(clip.source().skeleton);
  size_weights(original, pose_);
  const std::uint32_t w = stacked_ ? panel_w_ : panel_w_ * 2, h = stacked_ ? panel_h_ * 2 : panel_h_;
  both_ = render::Image{w, h, std::vector<std::uint8_t>(std::size_t(w) * h * 4)};
}

void ClipReel::draw_panel(render::SkinnedCharacter& c, const render::Camera& camera, std::uint32_t x0, std::uint32_t y0) {
  scene_.camera = camera;
  scene_.meshes = c.draws();
  strokes_.resize(
      clip_strokes(characters_, c, camera, framing_.ground, float(frame_.width), float(kSupersample), strokes_, 0));
  const render::Image panel = downsample(renderer_.render(frame_, {}, scene_, strokes_), kSupersample);
  for (std::uint32_t y = 0; y < panel.height; ++y)
    std::copy_n(&panel.rgba[std::size_t(y) * panel.width * 4], std::size_t(panel.width) * 4,
                &both_.rgba[(std::size_t(y0 + y) * both_.width + x0) * 4]);
}

const render::Image& ClipReel::frame(int i) {
  i = std::clamp(i, 0, frame_count_ - 1);
  const double t = i * step_;
  const render::Camera camera = framing_.at(static_cast<std::size_t>(i));
  // The amplified character is stepped frame by frame as a game steps it (Character::step), so
  // its springs and bone squash swing; one frame alone is played up to its time the same way,
  // so it is the loop's frame.
  clip_.original_at(t, pose_);
  characters_.original.set_pose(pose_);
  draw_panel(characters_.original, camera, 0, 0);
  clip_.play_to(t, step_, pose_);
  characters_.amplified.set_pose(pose_);
  draw_panel(characters_.amplified, camera, stacked_ ? 0 : panel_w_, stacked_ ? panel_h_ : 0);
  // A thin divider: the second panel's first column (or row).
  const auto grey = [&](std::uint32_t x, std::uint32_t y) {
    for (int c = 0; c < 3; ++c) both_.rgba[(std::size_t(y) * both_.width + x) * 4 + c] = 150;
  };
  if (stacked_)
    for (std::uint32_t x = 0; x < both_.width; ++x) grey(x, panel_h_);
  else
    for (std::uint32_t y = 0; y < both_.height; ++y) grey(panel_w_, y);
  return both_;
}

void write_clip_gif(ClipReel& reel, const std::string& path, const std::function<void(int, int)>& progress) {
  const int n = reel.frame_count();
  // The colours barely change over a clip (background, ground, the two bodies): a sample of
  // frames gives the palette without holding or drawing every frame twice.
  constexpr int kPaletteFrames = 16;
  render::GifPalette palette;
  const int sampled = std::min(n, kPaletteFrames);
  for (int k = 0; k < sampled; ++k) palette.count(reel.frame(sampled > 1 ? k * (n - 1) / (sampled - 1) : 0));
  render::GifStream gif(path, reel.width(), reel.height(), palette.choose(255), {.frame_seconds = reel.frame_seconds()});
  for (int i = 0; i < n; ++i) {
    gif.add(reel.frame(i));
    if (progress) progress(i + 1, n);
  }
  gif.finish();
}

}  // namespace toonamp::app
