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
    io::Bvh bvh;
    check_read(io::read_bvh(path, bvh));
    if (bvh.curves.frame_count < 2) throw ClipError(path + ": the clip has fewer than 2 frames");
    s.skeleton = std::move(bvh.skeleton);
    s.clip = to_clip(s.skeleton, bvh.curves);
    s.curves = std::move(bvh.curves);
    s.warnings = std::move(bvh.warnings);
  } else if (ext == ".gltf" || ext == ".glb") {
    io::Gltf gltf;
    check_read(io::read_gltf(path, gltf));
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
  if (const Status st = validate(s.skeleton, s.clip); !st) throw ClipError(path + ": " + st.message());
  return s;
}

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

// Edits (insertions, deletions, substitutions) from a to b.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// A spring entry "NAME" or "NAME:TIP" split in two (tip "" for none).
std::pair<std::string, std::string> base_and_tip(const std::string& entry) {
  const std::size_t colon = entry.find(':');
  if (colon == std::string::npos) return {entry, ""};
  return {entry.substr(0, colon), entry.substr(colon + 1)};
}

int first_child(const Skeleton& s, int j) {
  for (int k = j + 1; k < s.size(); ++k)
    if (s.joints[k].parent == j) return k;
  return -1;
}

// "no joint named X (close: A, B)", or the first joints when none is close.
std::string no_such_joint(const Skeleton& skeleton, const std::string& name) {
  std::string out = "no joint named '" + name + "'";
  const std::vector<std::string> close = close_joint_names(skeleton, name);
  std::string list;
  for (const std::string& c : close) list += (list.empty() ? "" : ", ") + c;
  if (!list.empty()) return out + " (close names: " + list + ")";
  for (int j = 0; j < skeleton.size() && j < 8; ++j) list += (list.empty() ? "" : ", ") + skeleton.joints[j].name;
  return out + " (none is close; the joints are " + list + (skeleton.size() > 8 ? ", ..." : "") + ")";
}

// The Clip panel's settings (and their loaded style) in the Character's terms. Reuses `out`'s
// storage: the same joints and style again allocate nothing.
void to_character(const ClipSettings& in, const CharacterStyle& style, CharacterSettings& out) {
  out.exaggerate = in.exaggerate;
  out.mode = in.mode;
  out.foot_lock = in.foot_lock;
  out.feet_together = in.feet_together;
  out.time_shift = std::clamp(in.time_shift, -kMaxTimeShift, kMaxTimeShift);
  out.cartoon_filter = in.cartoon_filter;
  out.jump = in.jump;
  out.springs.resize(in.springs.size());
  for (std::size_t c = 0; c < in.springs.size(); ++c) {
    const std::string& entry = in.springs[c];
    const std::size_t colon = entry.find(':');
    SpringChain& chain = out.springs[c];
    chain.base.name.assign(entry, 0, colon);
    chain.base.index = -1;
    if (colon == std::string::npos) chain.tip.name.clear();
    else chain.tip.name.assign(entry, colon + 1);
    chain.tip.index = -1;
    chain.spring.frequency = in.spring_stiffness;
    chain.spring.damping = in.spring_damping;
  }
  out.bone_squash.resize(in.bone_squash.size());
  for (std::size_t b = 0; b < in.bone_squash.size(); ++b) {
    out.bone_squash[b].name = in.bone_squash[b];
    out.bone_squash[b].index = -1;
  }
  out.squash.strength = in.squash_strength;
  out.style.coefficients = style.coefficients;
  out.style.layout = style.layout;
  out.style.amount = in.style_amount;
}

bool same_style_source(const ClipSettings& a, const ClipSettings& b) {
  return a.style_reference == b.style_reference && a.style_neutral == b.style_neutral && a.style_table == b.style_table;
}

bool same_joints(const ClipSettings& a, const ClipSettings& b) {
  return a.springs == b.springs && a.bone_squash == b.bone_squash;
}

// How long play_to plays before its first pose, at least (whole loops).
constexpr double kWarmUpSeconds = 4.0;

// A shared pointer that does not own: the source outlives the clip that poses it.
template <class T>
std::shared_ptr<const T> borrowed(const T& object) {
  return std::shared_ptr<const T>(std::shared_ptr<const T>(), &object);
}

}  // namespace

std::vector<std::string> close_joint_names(const Skeleton& skeleton, const std::string& name, int most) {
  const std::string wanted = lower(name);
  std::vector<std::pair<std::size_t, std::string>> scored;
  for (const Joint& j : skeleton.joints) {
    if (j.name.empty()) continue;
    const std::string n = lower(j.name);
    const std::size_t d = edit_distance(wanted, n);
    // A few letters off (a third of the name, at least two), or one name inside the other.
    const bool near = d <= std::max<std::size_t>(2, wanted.size() / 3);
    const bool inside = wanted.size() >= 3 && (n.find(wanted) != std::string::npos || wanted.find(n) != std::string::npos);
    if (near || inside) scored.emplace_back(near ? d : d + 100, j.name);
  }
  std::stable_sort(scored.begin(), scored.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::string> out;
  for (const auto& [d, n] : scored)
    if (static_cast<int>(out.size()) < most) out.push_back(n);
  return out;
}

std::string check_clip_joints(const Skeleton& skeleton, const ClipSettings& settings) {
  std::vector<char> turned(static_cast<std::size_t>(skeleton.size()), 0);
  for (const std::string& entry : settings.springs) {
    const auto [name, tip_name] = base_and_tip(entry);
    const int base = skeleton.find(name);
    if (base < 0) return "springs: " + no_such_joint(skeleton, name);
    if (skeleton.joints[base].parent < 0)
      return "springs: '" + name + "' is the root; a spring chain starts below it (the root follows the clip)";
    int tip = -1;
    if (!tip_name.empty()) {
      tip = skeleton.find(tip_name);
      if (tip < 0) return "springs: " + entry + ": " + no_such_joint(skeleton, tip_name);
      if (chain_between(skeleton, base, tip).size() < 2)
        return "springs: " + entry + ": '" + tip_name + "' is not below '" + name + "'";
    } else if (first_child(skeleton, base) < 0) {
      return "springs: '" + name + "' has no child: a spring chain needs a bone below it";
    }
    // The joints the chain turns: every one but its tip (as the Character builds it).
    std::vector<int> chain;
    if (tip >= 0) chain = chain_between(skeleton, base, tip);
    else for (int k = base; k >= 0; k = first_child(skeleton, k)) chain.push_back(k);
    for (std::size_t k = 0; k + 1 < chain.size(); ++k) {
      if (turned[chain[k]])
        return "springs: the chain from '" + name + "' overlaps another chain at '" + skeleton.joints[chain[k]].name + "'";
      turned[chain[k]] = 1;
    }
  }
  for (const std::string& name : settings.bone_squash) {
    const int j = skeleton.find(name);
    if (j < 0) return "bone_squash: " + no_such_joint(skeleton, name);
    const int child = first_child(skeleton, j);
    if (child < 0 || !(glm::length(skeleton.joints[child].rest_offset) > 1e-9f))
      return "bone_squash: '" + name + "' has no bone to squash (no child at a distance)";
  }
  return {};
}

AmplifiedClip::AmplifiedClip(const ClipSource& source, const ClipSettings& settings)
    : source_(source), settings_(settings) {
  if (const std::string bad = check_clip_joints(source.skeleton, settings); !bad.empty())
    throw ClipError(source.path + ": " + bad);
  style_ = load_clip_style(source, settings);
  to_character(settings, style_, character_settings_);
  // The file's own channels (a BVH's), which paper mode exaggerates.
  const Status st = Character::create(borrowed(source.skeleton), borrowed(source.clip),
                                      source.curves ? borrowed(*source.curves) : nullptr, character_settings_, character_);
  if (!st) throw ClipError(source.path + ": " + st.message());
}

bool AmplifiedClip::set(const ClipSettings& settings, std::string* error) {
  const bool new_joints = !same_joints(settings, settings_);
  if (new_joints)
    if (const std::string bad = check_clip_joints(source_.skeleton, settings); !bad.empty()) {
      if (error) *error = bad;
      return false;
    }
  CharacterStyle style;
  const bool new_style = !same_style_source(settings, settings_);
  if (new_style) try {
      style = load_clip_style(source_, settings);
    } catch (const std::runtime_error& e) {
      if (error) *error = e.what();
      return false;
    }
  const CharacterSettings before = character_settings_;
  to_character(settings, new_style ? style : style_, character_settings_);
  if (const Status st = character_.set_settings(character_settings_); !st) {
    character_settings_ = before;
    if (error) *error = st.message();
    return false;
  }
  settings_ = settings;
  if (new_style) style_ = std::move(style);
  if (new_joints || new_style) played_ = false;
  return true;
}

void AmplifiedClip::play_to(double t, double frame_seconds, Pose& pose) {
  const double duration = this->duration();
  t = std::clamp(t, 0.0, duration);
  if (!has_springs()) {
    pose_at(t, pose);
    return;
  }
  const double frame = std::isfinite(frame_seconds) && frame_seconds > 1e-4 ? std::min(frame_seconds, 0.1) : 1.0 / 60.0;
  // The clip's end is played a hair before the seam, where the loop would start again.
  const double target = std::min(t, duration * (1.0 - 1e-6));
  const double eps = 1e-9 * std::max(1.0, duration);
  // How far to play: on from the last pose, through the seam when that is a few frames ahead.
  double ahead = target - played_time_;
  if (played_ && ahead < -eps && ahead + duration <= std::max(4.0 * frame, 0.1 * duration)) ahead += duration;
  if (!played_ || ahead < -eps || frame != played_frame_) {
    character_.reset();  // clip time 0, the springs at rest
    played_ = true;
    played_frame_ = frame;
    // Whole loops to warm up, at least a few seconds (a soft spring on a short loop takes more
    // than one to settle into its swing), then on to the time.
    const double loops = std::clamp(std::ceil(kWarmUpSeconds / std::max(duration, 1e-3)), 1.0, 100.0);
    ahead = loops * duration + target;
  }
  // Whole frames, then the rest: the same calls step the same dt sequence (deterministic).
  while (ahead > eps) {
    const double dt = std::min(frame, ahead);
    character_.step(static_cast<float>(dt));
    ahead -= dt;
  }
  played_time_ = target;
  const Pose& now = character_.local_pose();
  std::copy(now.rotations.begin(), now.rotations.end(), pose.rotations.begin());
  std::copy(now.translations.begin(), now.translations.end(), pose.translations.begin());
  if (pose.scales.size() == now.scales.size()) std::copy(now.scales.begin(), now.scales.end(), pose.scales.begin());
  if (pose.weights.size() == now.weights.size()) std::copy(now.weights.begin(), now.weights.end(), pose.weights.begin());
}

Clip AmplifiedClip::bake(const Progress& progress) {
  Clip out;
  out.frame_time = source_.clip.frame_time;
  out.joint_count = source_.clip.joint_count;
  out.frame_count = std::max(2, static_cast<int>(std::lround(duration() / out.frame_time)) + 1);
  out.rotations.resize(static_cast<std::size_t>(out.frame_count) * out.joint_count);
  out.translations.resize(out.rotations.size());
  Pose pose = rest_pose(source_.skeleton);
  rewind();
  for (int f = 0; f < out.frame_count; ++f) {
    play_to(std::min(f * out.frame_time, duration()), out.frame_time, pose);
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
  check_written(io::write_bvh(out_path, s.skeleton, to_channel_curves(s.skeleton, baked, *s.curves)));
}

}  // namespace toonamp::scene
