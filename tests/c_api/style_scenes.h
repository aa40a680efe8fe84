#pragma once
// The stylised walk the skeletal C API's style tests share: the creature of character_scenes.h
// walking with a swagger (the spine's swing kSpineGain times as big, the head raised by
// kHeadRaise radians), a C clip of it, the style learned through toonamp_c.h from the neutral walk
// and the swagger, and the same style learned through the C++ API from the same numbers.

#include <vector>

#include "character_scenes.h"

namespace toonamp::c_test {

constexpr float kSpineGain = 1.6f;   // the spine's swing in the swagger, times the neutral one's
constexpr float kHeadRaise = 0.21f;  // radians the swagger's head turns up about X, every frame
// The creature walks two strides in its 61 keys: a cycle starts every 30 frames.
inline std::vector<int32_t> creature_cycles() { return {0, 30, 60}; }

// The creature's keys with the swagger, built from the same phases as CreatureData's.
inline std::vector<toonamp_quat> swagger_rotations(const CreatureData& d) {
  std::vector<toonamp_quat> r = d.rotations;
  for (int k = 0; k < CreatureData::kKeys; ++k) {
    const float phase = 2.f * 3.14159265f * float(k) / float(CreatureData::kKeys - 1) * 2.f;
    toonamp_quat* key = r.data() + std::size_t(k) * kCreatureJoints;
    key[kSpine] = axis_angle(1.f, 0.f, 0.f, kSpineGain * 0.12f * std::cos(phase));
    key[kHead] = axis_angle(1.f, 0.f, 0.f, kHeadRaise) * key[kHead];
  }
  return r;
}

// The swagger as a C clip of the creature's skeleton, and its keys (which the desc points to).
struct Swagger {
  std::vector<toonamp_quat> rotations;
  toonamp_clip_desc desc{};
  toonamp_clip* clip = nullptr;

  Swagger(const CreatureData& d, const toonamp_skeleton* skeleton) : rotations(swagger_rotations(d)), desc(d.clip) {
    desc.rotations = rotations.data();
    EXPECT_EQ(toonamp_clip_create(skeleton, &desc, &clip), TOONAMP_OK) << toonamp_last_error();
  }
  ~Swagger() { toonamp_clip_destroy(clip); }
  Swagger(const Swagger&) = delete;
  Swagger& operator=(const Swagger&) = delete;
};

// The style from the creature's walk to the swagger through C, cycles given (creature_cycles).
inline toonamp_style* learn_c_style(const CCreature& c, const Swagger& swagger) {
  const std::vector<int32_t> cycles = creature_cycles();
  toonamp_style_learn_settings s = toonamp_default_style_learn_settings();
  s.neutral_cycles = s.stylised_cycles = cycles.data();
  s.neutral_cycle_count = s.stylised_cycle_count = cycles.size();
  toonamp_style* style = nullptr;
  EXPECT_EQ(toonamp_style_learn(c.skeleton, c.clip, swagger.clip, &s, &style), TOONAMP_OK) << toonamp_last_error();
  return style;
}

// The same style through the C++ API: the BVH layout (root: XYZ position, ZXY rotation; ZXY
// rotations elsewhere; nothing on an End Site), the clips' channel curves, learn_style.
inline CharacterStyle learn_cpp_style(const Skeleton& skeleton, const Clip& neutral, const Clip& stylised,
                                      const std::vector<int>& neutral_cycles, const std::vector<int>& stylised_cycles,
                                      float amount) {
  CharacterStyle style;
  for (const Joint& j : skeleton.joints)
    style.layout.push_back(j.end_site ? JointChannels{} : j.parent < 0 ? root_channels() : joint_channels());
  EXPECT_TRUE(learn_style(to_channel_curves(skeleton, neutral, style.layout), neutral_cycles,
                          to_channel_curves(skeleton, stylised, style.layout), stylised_cycles, style.coefficients)
                  .ok());
  style.amount = amount;
  return style;
}

// The swagger as a C++ clip.
inline Clip cpp_swagger(const CreatureData& d, const Skeleton& skeleton) {
  CreatureData swagger = d;
  swagger.rotations = swagger_rotations(d);
  return cpp_clip(swagger, skeleton);
}

}  // namespace toonamp::c_test
