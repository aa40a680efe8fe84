#pragma once
// The character the skeletal C API tests share: a small creature (hips, spine, head, a tail of
// three bones, two legs with toes) walking forward with a bob, built either through toonamp_c.h
// or through the C++ API from the very same numbers, with settings that switch on every stage
// (exaggeration, jump, time shift, cartoon filter, foot lock with named legs, a spring tail, bone
// squash), the per-frame inputs that drive it, and hashes over every output.

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "scenes.h"  // Hash
#include "toonamp/toonamp.h"
#include "toonamp/toonamp_c.h"

namespace toonamp::c_test {

enum CreatureJoint : int32_t {
  kHips, kSpine, kHead, kTail1, kTail2, kTail3, kTailEnd,
  kLeftHip, kLeftKnee, kLeftAnkle, kLeftToe, kRightHip, kRightKnee, kRightAnkle, kRightToe, kCreatureJoints
};

inline toonamp_quat axis_angle(float x, float y, float z, float angle) {
  const float s = std::sin(0.5f * angle);
  return {x * s, y * s, z * s, std::cos(0.5f * angle)};
}
// a · b (b first).
inline toonamp_quat operator*(const toonamp_quat& a, const toonamp_quat& b) {
  return {a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y, a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
          a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w, a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z};
}

// The creature's skeleton, clip and settings as C data (the arrays they point to live here).
struct CreatureData {
  static constexpr int kKeys = 61;
  static constexpr double kFrameTime = 1.0 / 30.0;
  std::vector<toonamp_joint_desc> joints;
  std::vector<toonamp_quat> rotations;
  std::vector<toonamp_vec3> hips;
  std::vector<toonamp_leg> legs;
  std::vector<toonamp_spring_chain> springs;
  std::vector<int32_t> squash;
  toonamp_clip_desc clip{};
  toonamp_character_settings settings{};

  CreatureData() {
    const struct {
      const char* name;
      int32_t parent;
      toonamp_vec3 offset;
    } rig[kCreatureJoints] = {
        {"hips", -1, {0.f, 1.f, 0.f}},          {"spine", kHips, {0.f, 0.3f, 0.f}},
        {"head", kSpine, {0.f, 0.4f, 0.1f}},    {"tail1", kHips, {0.f, 0.f, -0.3f}},
        {"tail2", kTail1, {0.f, 0.f, -0.3f}},   {"tail3", kTail2, {0.f, 0.f, -0.3f}},
        {"tail_end", kTail3, {0.f, 0.f, -0.2f}}, {"l_hip", kHips, {0.2f, -0.1f, 0.f}},
        {"l_knee", kLeftHip, {0.f, -0.45f, 0.f}}, {"l_ankle", kLeftKnee, {0.f, -0.45f, 0.f}},
        {"l_toe", kLeftAnkle, {0.f, -0.05f, 0.15f}}, {"r_hip", kHips, {-0.2f, -0.1f, 0.f}},
        {"r_knee", kRightHip, {0.f, -0.45f, 0.f}}, {"r_ankle", kRightKnee, {0.f, -0.45f, 0.f}},
        {"r_toe", kRightAnkle, {0.f, -0.05f, 0.15f}},
    };
    for (const auto& j : rig) {
      toonamp_joint_desc d = toonamp_default_joint_desc();
      d.name = j.name;
      d.parent = j.parent;
      d.rest_offset = j.offset;
      d.end_site = j.parent == kTail3;
      joints.push_back(d);
    }
    // Two strides in the clip's two seconds; everything moves about more than one axis.
    for (int k = 0; k < kKeys; ++k) {
      const float phase = 2.f * 3.14159265f * float(k) / float(kKeys - 1) * 2.f;
      const float s = std::sin(phase), c = std::cos(phase);
      toonamp_quat key[kCreatureJoints];
      for (toonamp_quat& q : key) q = {0.f, 0.f, 0.f, 1.f};
      key[kHips] = axis_angle(0.f, 1.f, 0.f, 0.1f * s) * axis_angle(0.f, 0.f, 1.f, 0.05f * c);
      key[kSpine] = axis_angle(1.f, 0.f, 0.f, 0.12f * c);
      key[kHead] = axis_angle(1.f, 0.f, 0.f, -0.2f * s) * axis_angle(0.f, 1.f, 0.f, 0.1f * c);
      key[kTail1] = axis_angle(0.f, 1.f, 0.f, 0.4f * s);
      key[kTail2] = axis_angle(0.f, 1.f, 0.f, 0.3f * std::sin(phase - 0.6f)) * axis_angle(1.f, 0.f, 0.f, 0.1f * c);
      key[kTail3] = axis_angle(0.f, 1.f, 0.f, 0.3f * std::sin(phase - 1.2f));
      key[kLeftHip] = axis_angle(1.f, 0.f, 0.f, 0.5f * s);
      key[kLeftKnee] = axis_angle(1.f, 0.f, 0.f, 0.4f * (1.f - c));
      key[kLeftAnkle] = axis_angle(1.f, 0.f, 0.f, -0.2f * s);
      key[kRightHip] = axis_angle(1.f, 0.f, 0.f, -0.5f * s);
      key[kRightKnee] = axis_angle(1.f, 0.f, 0.f, 0.4f * (1.f + c));
      key[kRightAnkle] = axis_angle(1.f, 0.f, 0.f, 0.2f * s);
      rotations.insert(rotations.end(), key, key + kCreatureJoints);
      hips.push_back({0.f, 1.f + 0.05f * std::cos(2.f * phase), 0.8f * float(k) * float(kFrameTime)});
    }
    clip = toonamp_default_clip_desc();
    clip.frame_time = kFrameTime;
    clip.frame_count = kKeys;
    clip.joint_count = kCreatureJoints;
    clip.rotations = rotations.data();
    clip.root_translations = hips.data();

    legs = {{kLeftHip, kLeftKnee, kLeftAnkle}, {kRightHip, kRightKnee, kRightAnkle}};
    toonamp_spring_chain tail = toonamp_default_spring_chain();
    tail.base = kTail1;
    tail.frequency = 3.f;
    tail.damping = 0.25f;
    springs = {tail};
    squash = {kSpine, kLeftKnee};
    settings = toonamp_default_character_settings();
    settings.exaggerate = 25.f;
    settings.jump = true;
    settings.time_shift = 0.3f;
    settings.cartoon_filter = 0.5f;
    settings.foot_lock = true;
    settings.feet_together = 0.3f;
    settings.legs = legs.data();
    settings.leg_count = legs.size();
    settings.springs = springs.data();
    settings.spring_count = springs.size();
    settings.bone_squash = squash.data();
    settings.bone_squash_count = squash.size();
    settings.squash.strength = 0.08f;
  }
};

// The same creature through the C++ API, from the C data's numbers.
inline Skeleton cpp_skeleton(const CreatureData& d) {
  Skeleton s;
  for (const toonamp_joint_desc& j : d.joints) {
    Joint out;
    out.name = j.name;
    out.parent = j.parent;
    out.rest_offset = {j.rest_offset.x, j.rest_offset.y, j.rest_offset.z};
    out.end_site = j.end_site;
    s.joints.push_back(out);
  }
  return s;
}

inline Clip cpp_clip(const CreatureData& d, const Skeleton& skeleton) {
  Clip c;
  c.frame_time = d.clip.frame_time;
  c.frame_count = d.clip.frame_count;
  c.joint_count = d.clip.joint_count;
  for (int k = 0; k < c.frame_count; ++k)
    for (int j = 0; j < c.joint_count; ++j) {
      const toonamp_quat& q = d.rotations[std::size_t(k * c.joint_count + j)];
      glm::quat r;
      r.x = q.x, r.y = q.y, r.z = q.z, r.w = q.w;
      c.rotations.push_back(r);
      const toonamp_vec3& h = d.hips[std::size_t(k)];
      c.translations.push_back(j == 0 ? glm::vec3(h.x, h.y, h.z) : skeleton.joints[std::size_t(j)].rest_offset);
    }
  return c;
}

// The C settings' values as C++ settings, joints named by name (the C side names them by index).
inline CharacterSettings cpp_settings(const CreatureData& d, const toonamp_character_settings& s) {
  const auto name = [&](int32_t j) { return JointRef(d.joints[std::size_t(j)].name); };
  CharacterSettings out;
  out.exaggerate = s.exaggerate;
  out.mode = s.mode == TOONAMP_EXAGGERATE_PAPER ? ExaggerateMode::paper : ExaggerateMode::detail_preserving;
  out.jump = s.jump;
  out.time_shift = s.time_shift;
  out.cartoon_filter = s.cartoon_filter;
  out.foot_lock = s.foot_lock;
  out.feet_together = s.feet_together;
  for (std::size_t l = 0; l < s.leg_count; ++l)
    out.legs.push_back({name(s.legs[l].hip), name(s.legs[l].knee), name(s.legs[l].ankle)});
  for (std::size_t k = 0; k < s.spring_count; ++k) {
    SpringChain chain;
    chain.base = name(s.springs[k].base);
    if (s.springs[k].tip >= 0) chain.tip = name(s.springs[k].tip);
    chain.spring.frequency = s.springs[k].frequency;
    chain.spring.damping = s.springs[k].damping;
    chain.spring.strength = s.springs[k].strength;
    chain.spring.teleport_distance = s.springs[k].teleport_distance;
    out.springs.push_back(chain);
  }
  for (std::size_t b = 0; b < s.bone_squash_count; ++b) out.bone_squash.push_back(name(s.bone_squash[b]));
  out.squash.strength = s.squash.strength;
  out.squash.max_stretch = s.squash.max_stretch;
  out.squash.frequency = s.squash.frequency;
  out.squash.damping = s.squash.damping;
  out.squash.teleport_speed = s.squash.teleport_speed;
  out.wrap = s.wrap == TOONAMP_WRAP_CLAMP ? Wrap::clamp : Wrap::loop;
  out.speed = s.speed;
  out.step = s.step;
  out.max_substeps = s.max_substeps;
  return out;
}

struct CCreature {
  toonamp_skeleton* skeleton = nullptr;
  toonamp_clip* clip = nullptr;
  toonamp_character* character = nullptr;
};

inline void build(const CreatureData& d, CCreature& c) {
  ASSERT_EQ(toonamp_skeleton_create(d.joints.data(), d.joints.size(), &c.skeleton), TOONAMP_OK) << toonamp_last_error();
  ASSERT_EQ(toonamp_clip_create(c.skeleton, &d.clip, &c.clip), TOONAMP_OK) << toonamp_last_error();
  ASSERT_EQ(toonamp_character_create(c.skeleton, c.clip, &d.settings, &c.character), TOONAMP_OK) << toonamp_last_error();
}

inline void destroy(CCreature& c) {
  toonamp_character_destroy(c.character);
  toonamp_clip_destroy(c.clip);
  toonamp_skeleton_destroy(c.skeleton);
  c = {};
}

// The placement at frame f (walking round a circle, turning with it), the dt of frame f (uneven,
// with a hitch), and a teleport at frame 70.
inline toonamp_placement creature_placement(int f) {
  const float a = 0.01f * float(f);
  return {{3.f * std::sin(a), 0.f, 3.f * std::cos(a)}, axis_angle(0.f, 1.f, 0.f, a)};
}
inline float creature_dt(int f) { return f % 29 == 28 ? 0.25f : (f % 3 ? 1.f / 60.f : 1.f / 144.f); }
constexpr int kTeleportFrame = 70;
inline toonamp_placement teleport_target() { return {{40.f, 0.f, -12.f}, axis_angle(0.f, 1.f, 0.f, 1.f)}; }

inline void frame(CCreature& c, int f) {
  if (f == kTeleportFrame) ASSERT_EQ(toonamp_character_teleport(c.character, teleport_target()), TOONAMP_OK);
  else ASSERT_EQ(toonamp_character_set_placement(c.character, creature_placement(f)), TOONAMP_OK) << toonamp_last_error();
  ASSERT_EQ(toonamp_character_step(c.character, creature_dt(f)), TOONAMP_OK) << toonamp_last_error();
}

inline CharacterPlacement to_cpp_placement(const toonamp_placement& p) {
  CharacterPlacement out;
  out.position = {p.position.x, p.position.y, p.position.z};
  out.rotation.x = p.rotation.x, out.rotation.y = p.rotation.y, out.rotation.z = p.rotation.z;
  out.rotation.w = p.rotation.w;
  return out;
}

inline void frame(Character& c, int f) {
  if (f == kTeleportFrame) ASSERT_TRUE(c.teleport(to_cpp_placement(teleport_target())).ok());
  else ASSERT_TRUE(c.set_placement(to_cpp_placement(creature_placement(f))).ok());
  c.step(creature_dt(f));
}

// Every output of a C character: local pose, model matrices, rest palette, time, duration.
inline std::uint64_t hash_outputs(const toonamp_character* c) {
  Hash h;
  std::vector<toonamp_joint_transform> pose(kCreatureJoints);
  std::vector<toonamp_mat4> m(kCreatureJoints);
  std::size_t n = 0;
  EXPECT_EQ(toonamp_character_read_local_pose(c, pose.data(), pose.size(), &n), TOONAMP_OK);
  h.bytes(pose.data(), n * sizeof pose[0]);
  EXPECT_EQ(toonamp_character_read_model_matrices(c, m.data(), m.size(), &n), TOONAMP_OK);
  h.bytes(m.data(), n * sizeof m[0]);
  EXPECT_EQ(toonamp_character_read_skinning_palette(c, m.data(), m.size(), &n), TOONAMP_OK);
  h.bytes(m.data(), n * sizeof m[0]);
  double t = 0.0, duration = 0.0;
  EXPECT_EQ(toonamp_character_time(c, &t), TOONAMP_OK);
  EXPECT_EQ(toonamp_character_duration(c, &duration), TOONAMP_OK);
  h.bytes(&t, sizeof t);
  h.bytes(&duration, sizeof duration);
  return h.h;
}

}  // namespace toonamp::c_test
