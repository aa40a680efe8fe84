// The skeletal C structs to the C++ ones and back, field for field (no arithmetic: the C and C++
// paths give the same bits), and the defaults, read from the C++ structs' own initialisers.
#include <cstdio>

#include "skeletal_c.h"

namespace toonamp::capi {
namespace {

JointRef joint(int32_t index) { return index < 0 ? JointRef{} : JointRef{int(index)}; }

// A joint reference as an index (a name set through the C++ API is looked up; none: -1).
int32_t index_of(const JointRef& ref, const Skeleton& skeleton) {
  if (!ref.name.empty()) return skeleton.find(ref.name);
  return ref.index;
}

toonamp_bone_squash_settings to_c(const BoneSquashSettings& b) {
  return {b.strength, b.max_stretch, b.frequency, b.damping, b.teleport_speed};
}

// The settings that are plain numbers and flags (all but the style, legs, springs and bone squash list).
void scalars_to_c(const CharacterSettings& s, toonamp_character_settings& out) {
  out.exaggerate = s.exaggerate;
  out.mode = s.mode == ExaggerateMode::paper ? TOONAMP_EXAGGERATE_PAPER : TOONAMP_EXAGGERATE_DETAIL_PRESERVING;
  out.jump = s.jump;
  out.time_shift = s.time_shift;
  out.style_amount = s.style.amount;
  out.cartoon_filter = s.cartoon_filter;
  out.foot_lock = s.foot_lock;
  out.feet_together = s.feet_together;
  out.squash = to_c(s.squash);
  out.wrap = s.wrap == Wrap::clamp ? TOONAMP_WRAP_CLAMP : TOONAMP_WRAP_LOOP;
  out.speed = s.speed;
  out.step = s.step;
  out.max_substeps = s.max_substeps;
}

toonamp_spring_chain to_c(const SpringChain& chain, const Skeleton& skeleton) {
  const ChainFollowThroughSettings& s = chain.spring;
  return {index_of(chain.base, skeleton), index_of(chain.tip, skeleton), s.frequency, s.damping, s.strength,
          s.teleport_distance};
}

}  // namespace

Skeleton to_cpp(const toonamp_joint_desc* joints, std::size_t count) {
  Skeleton s;
  s.joints.resize(count);
  for (std::size_t j = 0; j < count; ++j) {
    const toonamp_joint_desc& d = joints[j];
    Joint& out = s.joints[j];
    out.name = d.name ? d.name : "";
    out.parent = d.parent;
    out.rest_offset = to_cpp(d.rest_offset);
    out.rest_rotation = to_cpp(d.rest_rotation);
    out.rest_scale = to_cpp(d.rest_scale);
    out.end_site = d.end_site;
  }
  return s;
}

Clip to_cpp(const toonamp_clip_desc& d, const Skeleton& skeleton) {
  Clip c;
  c.frame_time = d.frame_time;
  c.frame_count = d.frame_count;
  c.joint_count = d.joint_count;
  const std::size_t keys = std::size_t(d.frame_count) * std::size_t(d.joint_count);
  c.rotations.resize(keys);
  c.translations.resize(keys);
  for (std::size_t k = 0; k < keys; ++k) c.rotations[k] = to_cpp(d.rotations[k]);
  for (int f = 0; f < d.frame_count; ++f)
    for (int j = 0; j < d.joint_count; ++j) {
      const std::size_t k = std::size_t(f) * std::size_t(d.joint_count) + std::size_t(j);
      if (d.translations) c.translations[k] = to_cpp(d.translations[k]);
      else if (d.root_translations && j == 0) c.translations[k] = to_cpp(d.root_translations[f]);
      else c.translations[k] = skeleton.joints[j].rest_offset;
    }
  if (d.scales) {
    c.scales.resize(keys);
    for (std::size_t k = 0; k < keys; ++k) c.scales[k] = to_cpp(d.scales[k]);
  }
  return c;
}

void to_cpp(const toonamp_character_settings& s, CharacterSettings& out) {
  out.exaggerate = s.exaggerate;
  out.mode = s.mode == TOONAMP_EXAGGERATE_PAPER ? ExaggerateMode::paper : ExaggerateMode::detail_preserving;
  out.jump = s.jump;
  out.time_shift = s.time_shift;
  if (s.style) {
    // Assigned, not replaced: the same style again reuses the vectors (no allocation).
    const CharacterStyle& learned = s.style->learned->style;
    out.style.coefficients.maximum_shift = learned.coefficients.maximum_shift;
    out.style.coefficients.minimum_shift = learned.coefficients.minimum_shift;
    out.style.coefficients.learned = learned.coefficients.learned;
    out.style.layout = learned.layout;
  } else {
    out.style.coefficients.maximum_shift.clear();
    out.style.coefficients.minimum_shift.clear();
    out.style.coefficients.learned.clear();
    out.style.layout.clear();
  }
  out.style.amount = s.style_amount;
  out.cartoon_filter = s.cartoon_filter;
  out.foot_lock = s.foot_lock;
  out.feet_together = s.feet_together;
  out.legs.resize(s.leg_count);
  for (std::size_t l = 0; l < s.leg_count; ++l)
    out.legs[l] = {joint(s.legs[l].hip), joint(s.legs[l].knee), joint(s.legs[l].ankle)};
  out.springs.resize(s.spring_count);
  for (std::size_t k = 0; k < s.spring_count; ++k) {
    const toonamp_spring_chain& in = s.springs[k];
    SpringChain& chain = out.springs[k];
    chain.base = joint(in.base);
    chain.tip = joint(in.tip);
    chain.spring = ChainFollowThroughSettings{};
    chain.spring.frequency = in.frequency;
    chain.spring.damping = in.damping;
    chain.spring.strength = in.strength;
    chain.spring.teleport_distance = in.teleport_distance;
  }
  out.bone_squash.resize(s.bone_squash_count);
  for (std::size_t b = 0; b < s.bone_squash_count; ++b) out.bone_squash[b] = joint(s.bone_squash[b]);
  out.squash = BoneSquashSettings{};
  out.squash.strength = s.squash.strength;
  out.squash.max_stretch = s.squash.max_stretch;
  out.squash.frequency = s.squash.frequency;
  out.squash.damping = s.squash.damping;
  out.squash.teleport_speed = s.squash.teleport_speed;
  out.wrap = s.wrap == TOONAMP_WRAP_CLAMP ? Wrap::clamp : Wrap::loop;
  out.speed = s.speed;
  out.step = s.step;
  out.max_substeps = s.max_substeps;
}

void to_c(const CharacterSettings& s, const Skeleton& skeleton, toonamp_character& storage,
          toonamp_character_settings& out) {
  storage.legs.resize(s.legs.size());
  for (std::size_t l = 0; l < s.legs.size(); ++l)
    storage.legs[l] = {index_of(s.legs[l].hip, skeleton), index_of(s.legs[l].knee, skeleton),
                       index_of(s.legs[l].ankle, skeleton)};
  storage.springs.resize(s.springs.size());
  for (std::size_t k = 0; k < s.springs.size(); ++k) storage.springs[k] = to_c(s.springs[k], skeleton);
  storage.squash.resize(s.bone_squash.size());
  for (std::size_t b = 0; b < s.bone_squash.size(); ++b) storage.squash[b] = index_of(s.bone_squash[b], skeleton);

  scalars_to_c(s, out);
  out.style = storage.style.learned ? &storage.style : nullptr;
  out.legs = storage.legs.empty() ? nullptr : storage.legs.data();
  out.leg_count = storage.legs.size();
  out.springs = storage.springs.empty() ? nullptr : storage.springs.data();
  out.spring_count = storage.springs.size();
  out.bone_squash = storage.squash.empty() ? nullptr : storage.squash.data();
  out.bone_squash_count = storage.squash.size();
}

JointChannels style_channels(const Joint& joint) {
  if (joint.end_site) return {};
  return joint.parent < 0 ? root_channels() : joint_channels();
}

std::vector<JointChannels> style_layout(const Skeleton& skeleton) {
  std::vector<JointChannels> layout;
  layout.reserve(skeleton.joints.size());
  for (const Joint& j : skeleton.joints) layout.push_back(style_channels(j));
  return layout;
}

CharacterPlacement to_cpp(const toonamp_placement& p) { return {to_cpp(p.position), to_cpp(p.rotation)}; }
toonamp_placement to_c(const CharacterPlacement& p) { return {to_c(p.position), to_c(p.rotation)}; }

}  // namespace toonamp::capi

using namespace toonamp;
using namespace toonamp::capi;

extern "C" {

toonamp_joint_desc toonamp_default_joint_desc(void) {
  const Joint j;
  return {nullptr, int32_t(j.parent), to_c(j.rest_offset), to_c(j.rest_rotation), to_c(j.rest_scale), j.end_site};
}

toonamp_clip_desc toonamp_default_clip_desc(void) {
  const Clip c;
  return {c.frame_time, 0, 0, nullptr, nullptr, nullptr, nullptr};
}

toonamp_spring_chain toonamp_default_spring_chain(void) {
  const SpringChain chain;
  const ChainFollowThroughSettings& s = chain.spring;
  return {-1, -1, s.frequency, s.damping, s.strength, s.teleport_distance};
}

toonamp_bone_squash_settings toonamp_default_bone_squash_settings(void) { return to_c(BoneSquashSettings{}); }

toonamp_character_settings toonamp_default_character_settings(void) {
  static const CharacterSettings defaults;
  toonamp_character_settings out{};  // no style, legs, springs or bone squash
  scalars_to_c(defaults, out);
  return out;
}

toonamp_placement toonamp_default_placement(void) { return to_c(CharacterPlacement{}); }

toonamp_style_learn_settings toonamp_default_style_learn_settings(void) {
  const Limb found;  // no joints: the leg is found
  return {{found.upper, found.middle, found.end}, nullptr, 0, nullptr, 0};
}

}  // extern "C"
