// The shared clip pipeline (scene/clip.h): load, prepare once, pose live, bake.

#include "toonamp/scene/clip.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <memory>

#include "toonamp/io/bvh.h"

namespace toonamp::scene {

namespace {

std::string lower_extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return e;
}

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

namespace {

// The Clip panel's settings in the Character's terms (only the clip's amplifiers: the panel has
// no springs or placement).
void to_character(const ClipSettings& in, CharacterSettings& out) {
  out.exaggerate = in.exaggerate;
  out.mode = in.mode;
  out.foot_lock = in.foot_lock;
  out.feet_together = in.feet_together;
  out.time_shift = std::clamp(in.time_shift, -kMaxTimeShift, kMaxTimeShift);
  out.cartoon_filter = in.cartoon_filter;
  out.jump = in.jump;
}

// A shared pointer that does not own: the source outlives the clip that poses it.
template <class T>
std::shared_ptr<const T> borrowed(const T& object) {
  return std::shared_ptr<const T>(std::shared_ptr<const T>(), &object);
}

}  // namespace

AmplifiedClip::AmplifiedClip(const ClipSource& source, const ClipSettings& settings)
    : source_(source), settings_(settings) {
  to_character(settings, character_settings_);
  const Status st = Character::create(borrowed(source.skeleton), borrowed(source.clip), character_settings_, character_);
  if (!st) throw ClipError(source.path + ": " + st.message());
}

bool AmplifiedClip::set(const ClipSettings& settings) {
  const CharacterSettings before = character_settings_;
  to_character(settings, character_settings_);
  if (!character_.set_settings(character_settings_)) {
    character_settings_ = before;
    return false;
  }
  settings_ = settings;
  return true;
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
