// The shared clip pipeline (scene/clip.h): load, prepare once, pose live, bake.

#include "toonamp/scene/clip.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>

#include "toonamp/io/bvh.h"
#include "toonamp/skeleton/cartoon_filter.h"

namespace toonamp::scene {

namespace {

std::string lower_extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return e;
}

int mode_index(ExaggerateMode mode) { return mode == ExaggerateMode::paper ? 0 : 1; }

}  // namespace

bool is_clip_path(const std::string& path) {
  const std::string e = lower_extension(path);
  return e == ".bvh" || e == ".gltf" || e == ".glb";
}

ClipSource load_clip(const std::string& path, const std::string& animation) {
  ClipSource s;
  s.path = path;
  const std::string ext = lower_extension(path);
  if (ext == ".bvh") {
    if (!animation.empty()) throw ClipError(path + ": a BVH has one clip (no animation " + animation + ")");
    io::Bvh bvh = io::read_bvh(path);
    if (bvh.curves.frame_count < 2) throw ClipError(path + ": the clip has fewer than 2 frames");
    s.skeleton = std::move(bvh.skeleton);
    s.clip = to_clip(s.skeleton, bvh.curves);
    s.curves = std::move(bvh.curves);
  } else if (ext == ".gltf" || ext == ".glb") {
    io::Gltf gltf = io::read_gltf(path);
    if (gltf.animations.empty()) throw ClipError(path + ": the file has no animation");
    const io::GltfAnimation* chosen = animation.empty() ? &gltf.animations.front() : nullptr;
    std::string names;
    for (const io::GltfAnimation& a : gltf.animations) {
      s.animation_names.push_back(a.name);
      if (!animation.empty() && a.name == animation && !chosen) chosen = &a;
      names += (names.empty() ? "" : ", ") + (a.name.empty() ? std::string("(unnamed)") : a.name);
    }
    if (!chosen) throw ClipError(path + " has no such animation (it has: " + names + ")", ClipError::Kind::no_such_animation);
    if (chosen->clip.frame_count < 2) throw ClipError(path + ": the animation has fewer than 2 keys");
    s.skeleton = gltf.skeleton;
    s.clip = chosen->clip;
    s.animation = chosen->name;
    s.gltf = std::move(gltf);
  } else {
    throw ClipError(path + ": expected a .bvh, .gltf or .glb file");
  }
  if (const std::string bad = validate(s.skeleton, s.clip); !bad.empty()) throw ClipError(path + ": " + bad);
  return s;
}

AmplifiedClip::AmplifiedClip(const ClipSource& source, const ClipSettings& settings) : source_(source) {
  const ChannelCurves* curves = source.curves ? &*source.curves : nullptr;
  for (ExaggerateMode mode : {ExaggerateMode::paper, ExaggerateMode::detail_preserving}) {
    ExaggerateSettings es;
    es.mode = mode;
    exaggerated_[mode_index(mode)] = prepare_exaggeration(source.skeleton, source.clip, curves, es);
  }
  cartoon_ = prepare_cartoon_filter(source.skeleton, source.clip);
  for (ExaggerateMode mode : {ExaggerateMode::paper, ExaggerateMode::detail_preserving}) {
    JumpSettings js;
    js.mode = mode;
    jump_[mode_index(mode)] = prepare_jump(source.skeleton, source.clip, js);
  }
  // C in degrees to apex lift in file units: C = 90 lifts the highest apex by the root's height.
  jump_units_per_degree_ = std::max(std::abs(jump_[1].height.median), 1e-3f) / 90.f;
  legs_ = find_legs(source.skeleton);
  lock_ = prepare_foot_lock(source.skeleton, source.clip, legs_);
  lock_state_ = make_foot_lock_state(source.skeleton);
  original_ = rest_pose(source.skeleton);
  filtered_ = original_;
  // The extremes the time shift centres on: from a table at any amount (they do not depend on it).
  extremes_ = prepare_time_shift(source.skeleton, source.clip, {}).extremes;
  set(settings);
}

void AmplifiedClip::set(const ClipSettings& settings) {
  if (settings.time_shift != settings_.time_shift || (settings.time_shift != 0.f && !shift_)) {
    shift_.reset();
    if (settings.time_shift != 0.f) {
      TimeShiftSettings ts;
      ts.amount = std::clamp(settings.time_shift, -kMaxTimeShift, kMaxTimeShift);
      shift_ = prepare_time_shift(source_.skeleton, source_.clip, ts);
    }
  }
  settings_ = settings;
  lock_.settings.feet_together = std::clamp(settings.feet_together, 0.f, 1.f);  // read at apply time
}

double AmplifiedClip::duration() const { return shift_ ? shift_->duration : source_.clip.duration(); }

void AmplifiedClip::pose_at(double t, Pose& pose) {
  const double s = shift_ ? source_time(*shift_, t) : t;
  sample(exaggerated_[mode_index(settings_.mode)], settings_.exaggerate, s, pose);
  const JumpExaggeration& jump = jump_[mode_index(settings_.mode)];
  if (settings_.jump && jump.root >= 0) apply_jump(jump, settings_.exaggerate * jump_units_per_degree_, s, pose);
  if (settings_.cartoon_filter != 0.f) {
    // The filter's anticipation and follow-through of the original motion, layered on the
    // exaggerated pose as a change per joint: each handle keeps doing one thing.
    sample(cartoon_, 0.f, s, original_);
    sample(cartoon_, settings_.cartoon_filter, s, filtered_);
    for (int j = 0; j < pose.size(); ++j) {
      pose.rotations[j] = glm::normalize(pose.rotations[j] * (glm::inverse(original_.rotations[j]) * filtered_.rotations[j]));
      pose.translations[j] += filtered_.translations[j] - original_.translations[j];
    }
  }
  if (settings_.foot_lock && !legs_.empty()) apply_foot_lock(source_.skeleton, lock_, s, pose, lock_state_);
}

void AmplifiedClip::original_at(double t, Pose& pose) const {
  sample(source_.clip, std::clamp(t, 0.0, source_.clip.duration()), pose);
}

Clip AmplifiedClip::bake(const Progress& progress) {
  Clip out;
  out.frame_time = source_.clip.frame_time;
  out.joint_count = source_.clip.joint_count;
  out.frame_count = std::max(2, static_cast<int>(std::lround(duration() / out.frame_time)) + 1);
  out.rotations.resize(static_cast<std::size_t>(out.frame_count) * out.joint_count);
  out.translations.resize(out.rotations.size());
  Pose pose = rest_pose(source_.skeleton);
  for (int f = 0; f < out.frame_count; ++f) {
    pose_at(std::min(f * out.frame_time, duration()), pose);
    for (int j = 0; j < out.joint_count; ++j) {
      out.rotation(f, j) = pose.rotations[j];
      out.translation(f, j) = pose.translations[j];
    }
    if (progress) progress(f + 1, out.frame_count);
  }
  return out;
}

void bake_to_bvh(AmplifiedClip& clip, const std::string& out_path, const AmplifiedClip::Progress& progress) {
  const ClipSource& s = clip.source();
  if (!s.curves) throw ClipError(s.path + ": bake reads a .bvh file");
  const Clip baked = clip.bake(progress);
  io::write_bvh(out_path, s.skeleton, to_channel_curves(s.skeleton, baked, s.curves->layout));
}

}  // namespace toonamp::scene
