// The skeletal C API adds nothing and loses nothing: the same creature through toonamp_c.h and
// through the C++ Character gives bit-identical skinning palettes (rest-pose and bound), model
// matrices and local poses on every frame, with every stage on, placements, a teleport, a hitch
// and live setting changes; the defaults are the C++ defaults field for field; the settings read
// back are the ones set.
#include <gtest/gtest.h>

#include <cstring>
#include <glm/gtc/matrix_transform.hpp>

#include "character_scenes.h"

namespace toonamp::c_test {
namespace {

constexpr int kFrames = 240;

std::vector<glm::mat4> cpp_palette(const Character& c) {
  std::vector<glm::mat4> out(c.model_matrices().size());
  EXPECT_TRUE(c.skinning_palette(out).ok());
  return out;
}

// A binding as a glTF skin has it: some joints, in another order, with inverse bind matrices.
struct Binding {
  std::vector<int32_t> joints{kTail3, kHips, kLeftAnkle, kHead, kTail1};
  std::vector<toonamp_mat4> inverse_bind;
  SkinBinding cpp;
  explicit Binding(const Character& c) {
    std::vector<glm::mat4> rest(c.model_matrices().size());
    forward_kinematics(c.skeleton(), rest_pose(c.skeleton()), rest);
    for (int32_t j : joints) {
      // A bind pose slightly off the rest pose, so the palette is not the rest palette.
      const glm::mat4 bind = glm::translate(rest[std::size_t(j)], glm::vec3(0.01f * float(j), 0.f, 0.02f));
      const glm::mat4 inverse = glm::inverse(bind);
      toonamp_mat4 m;
      std::memcpy(m.m, &inverse[0][0], sizeof m.m);
      inverse_bind.push_back(m);
      cpp.joints.push_back(j);
      cpp.inverse_bind.push_back(inverse);
    }
  }
};

// The creature twice from the same data: through C (c) and through the C++ Character (cpp).
void build_twins(const CreatureData& d, CCreature& c, Character& cpp) {
  ASSERT_NO_FATAL_FAILURE(build(d, c));
  const Skeleton skeleton = cpp_skeleton(d);
  ASSERT_TRUE(Character::create(skeleton, cpp_clip(d, skeleton), cpp_settings(d, d.settings), cpp).ok());
}

void expect_same_frame(const CCreature& c, const Character& cpp, const Binding& binding, int f) {
  std::vector<toonamp_mat4> palette(kCreatureJoints), bound(binding.joints.size()), model(kCreatureJoints);
  std::vector<toonamp_joint_transform> pose(kCreatureJoints);
  std::size_t n = 0;
  ASSERT_EQ(toonamp_character_read_skinning_palette(c.character, palette.data(), palette.size(), &n), TOONAMP_OK);
  const std::vector<glm::mat4> want = cpp_palette(cpp);
  ASSERT_EQ(n, want.size());
  ASSERT_EQ(std::memcmp(palette.data(), want.data(), n * sizeof(glm::mat4)), 0) << "rest palette, frame " << f;

  ASSERT_EQ(toonamp_character_read_bound_palette(c.character, binding.joints.data(), binding.inverse_bind.data(),
                                                 binding.joints.size(), bound.data(), bound.size(), &n),
            TOONAMP_OK)
      << toonamp_last_error();
  std::vector<glm::mat4> want_bound(binding.joints.size());
  ASSERT_TRUE(cpp.skinning_palette(binding.cpp, want_bound).ok());
  ASSERT_EQ(n, want_bound.size());
  ASSERT_EQ(std::memcmp(bound.data(), want_bound.data(), n * sizeof(glm::mat4)), 0) << "bound palette, frame " << f;

  ASSERT_EQ(toonamp_character_read_model_matrices(c.character, model.data(), model.size(), &n), TOONAMP_OK);
  ASSERT_EQ(std::memcmp(model.data(), cpp.model_matrices().data(), n * sizeof(glm::mat4)), 0) << "model, frame " << f;
  ASSERT_EQ(toonamp_character_read_local_pose(c.character, pose.data(), pose.size(), &n), TOONAMP_OK);
  const Pose& p = cpp.local_pose();
  for (std::size_t j = 0; j < n; ++j) {
    ASSERT_EQ(pose[j].rotation.x, p.rotations[j].x) << f << " " << j;
    ASSERT_EQ(pose[j].rotation.y, p.rotations[j].y) << f << " " << j;
    ASSERT_EQ(pose[j].rotation.z, p.rotations[j].z) << f << " " << j;
    ASSERT_EQ(pose[j].rotation.w, p.rotations[j].w) << f << " " << j;
    ASSERT_EQ(pose[j].translation.x, p.translations[j].x) << f << " " << j;
    ASSERT_EQ(pose[j].translation.y, p.translations[j].y) << f << " " << j;
    ASSERT_EQ(pose[j].translation.z, p.translations[j].z) << f << " " << j;
    ASSERT_EQ(pose[j].scale.x, p.scales[j].x) << f << " " << j;
    ASSERT_EQ(pose[j].scale.y, p.scales[j].y) << f << " " << j;
    ASSERT_EQ(pose[j].scale.z, p.scales[j].z) << f << " " << j;
  }
  double t = -1.0;
  ASSERT_EQ(toonamp_character_time(c.character, &t), TOONAMP_OK);
  ASSERT_EQ(t, cpp.time()) << f;
}

TEST(CApiCharacterIdentity, CAndCppGiveTheSamePalettesEveryFrame) {
  CreatureData d;
  CCreature c;
  Character cpp;
  ASSERT_NO_FATAL_FAILURE(build_twins(d, c, cpp));
  const Binding binding(cpp);
  ASSERT_NO_FATAL_FAILURE(expect_same_frame(c, cpp, binding, -1));
  float tail_swing = 0.f, squash_seen = 0.f;
  for (int f = 0; f < kFrames; ++f) {
    ASSERT_NO_FATAL_FAILURE(frame(c, f));
    ASSERT_NO_FATAL_FAILURE(frame(cpp, f));
    ASSERT_NO_FATAL_FAILURE(expect_same_frame(c, cpp, binding, f));
    // The stages ran: the tail's spring moved it off the clip, the squash scaled the knee's bone.
    Pose original = rest_pose(cpp.skeleton());
    cpp.amplified_pose_at(cpp.time(), original);
    tail_swing = std::max(tail_swing, 1.f - std::abs(glm::dot(cpp.local_pose().rotations[kTail2], original.rotations[kTail2])));
    squash_seen = std::max(squash_seen, std::abs(cpp.local_pose().scales[kLeftKnee].y - 1.f));
  }
  EXPECT_GT(tail_swing, 1e-5f) << "the spring tail did act";
  EXPECT_GT(squash_seen, 1e-4f) << "the bone squash did act";
  EXPECT_EQ(cpp.legs().size(), 2u);
  destroy(c);
}

// Changing settings mid-run through C and through C++ keeps the two runs identical: numbers only
// (C, A, speed, the springs' frequency), then a new time shift and new chains (rebuilt).
TEST(CApiCharacterIdentity, LiveSettingChangesMatchToo) {
  CreatureData d;
  CCreature c;
  Character cpp;
  ASSERT_NO_FATAL_FAILURE(build_twins(d, c, cpp));
  const Binding binding(cpp);
  for (int f = 0; f < 180; ++f) {
    if (f == 40 || f == 100) {
      toonamp_character_settings s{};
      ASSERT_EQ(toonamp_character_get_settings(c.character, &s), TOONAMP_OK) << toonamp_last_error();
      std::vector<toonamp_spring_chain> springs(s.springs, s.springs + s.spring_count);
      std::vector<int32_t> squash(s.bone_squash, s.bone_squash + s.bone_squash_count);
      if (f == 40) {
        s.exaggerate = -10.f;
        s.mode = TOONAMP_EXAGGERATE_PAPER;
        s.cartoon_filter = 1.5f;
        s.speed = 1.3f;
        springs[0].frequency = 1.7f;
      } else {
        s.time_shift = -0.4f;
        springs[0].tip = kTail2;
        squash = {kRightKnee};
        s.wrap = TOONAMP_WRAP_CLAMP;
      }
      s.springs = springs.data();
      s.bone_squash = squash.data();
      s.bone_squash_count = squash.size();
      ASSERT_EQ(toonamp_character_set_settings(c.character, &s), TOONAMP_OK) << toonamp_last_error();
      ASSERT_TRUE(cpp.set_settings(cpp_settings(d, s)).ok());
    }
    ASSERT_NO_FATAL_FAILURE(frame(c, f));
    ASSERT_NO_FATAL_FAILURE(frame(cpp, f));
    ASSERT_NO_FATAL_FAILURE(expect_same_frame(c, cpp, binding, f));
  }
  toonamp_character_settings s{};
  ASSERT_EQ(toonamp_character_get_settings(c.character, &s), TOONAMP_OK);
  EXPECT_EQ(s.mode, TOONAMP_EXAGGERATE_PAPER);
  EXPECT_EQ(s.wrap, TOONAMP_WRAP_CLAMP);
  EXPECT_EQ(s.time_shift, -0.4f);
  ASSERT_EQ(s.spring_count, 1u);
  EXPECT_EQ(s.springs[0].tip, kTail2);
  EXPECT_EQ(s.springs[0].frequency, 1.7f);
  ASSERT_EQ(s.bone_squash_count, 1u);
  EXPECT_EQ(s.bone_squash[0], kRightKnee);
  ASSERT_EQ(s.leg_count, 2u);
  EXPECT_EQ(s.legs[1].ankle, kRightAnkle);
  destroy(c);
}

// Reset and a re-made character through C match the C++ ones.
TEST(CApiCharacterIdentity, ResetMatches) {
  CreatureData d;
  CCreature c;
  Character cpp;
  ASSERT_NO_FATAL_FAILURE(build_twins(d, c, cpp));
  const Binding binding(cpp);
  for (int f = 0; f < 50; ++f) {
    ASSERT_NO_FATAL_FAILURE(frame(c, f));
    ASSERT_NO_FATAL_FAILURE(frame(cpp, f));
  }
  ASSERT_EQ(toonamp_character_reset(c.character), TOONAMP_OK);
  cpp.reset();
  ASSERT_NO_FATAL_FAILURE(expect_same_frame(c, cpp, binding, 50));
  double t = -1.0;
  ASSERT_EQ(toonamp_character_time(c.character, &t), TOONAMP_OK);
  EXPECT_EQ(t, 0.0);
  for (int f = 50; f < 90; ++f) {
    ASSERT_NO_FATAL_FAILURE(frame(c, f));
    ASSERT_NO_FATAL_FAILURE(frame(cpp, f));
    ASSERT_NO_FATAL_FAILURE(expect_same_frame(c, cpp, binding, f));
  }
  destroy(c);
}

TEST(CApiCharacterDefaults, AreTheCppDefaultsFieldForField) {
  const CharacterSettings cpp;
  const toonamp_character_settings c = toonamp_default_character_settings();
  EXPECT_EQ(c.exaggerate, cpp.exaggerate);
  EXPECT_EQ(c.mode, TOONAMP_EXAGGERATE_DETAIL_PRESERVING);
  EXPECT_EQ(cpp.mode, ExaggerateMode::detail_preserving);
  EXPECT_EQ(c.jump, cpp.jump);
  EXPECT_EQ(c.time_shift, cpp.time_shift);
  EXPECT_EQ(c.cartoon_filter, cpp.cartoon_filter);
  EXPECT_EQ(c.foot_lock, cpp.foot_lock);
  EXPECT_EQ(c.feet_together, cpp.feet_together);
  EXPECT_EQ(c.legs, nullptr);
  EXPECT_EQ(c.leg_count, 0u);
  EXPECT_EQ(c.springs, nullptr);
  EXPECT_EQ(c.spring_count, 0u);
  EXPECT_EQ(c.bone_squash, nullptr);
  EXPECT_EQ(c.bone_squash_count, 0u);
  EXPECT_EQ(c.squash.strength, cpp.squash.strength);
  EXPECT_EQ(c.squash.max_stretch, cpp.squash.max_stretch);
  EXPECT_EQ(c.squash.frequency, cpp.squash.frequency);
  EXPECT_EQ(c.squash.damping, cpp.squash.damping);
  EXPECT_EQ(c.squash.teleport_speed, cpp.squash.teleport_speed);
  EXPECT_EQ(c.wrap, TOONAMP_WRAP_LOOP);
  EXPECT_EQ(c.speed, cpp.speed);
  EXPECT_EQ(c.step, cpp.step);
  EXPECT_EQ(c.max_substeps, cpp.max_substeps);
  EXPECT_EQ(c.exaggerate, 15.f);
  EXPECT_EQ(c.step, 1.f / 120.f);

  const SpringChain chain;
  const toonamp_spring_chain spring = toonamp_default_spring_chain();
  EXPECT_EQ(spring.base, -1);
  EXPECT_EQ(spring.tip, -1);
  EXPECT_EQ(spring.frequency, chain.spring.frequency);
  EXPECT_EQ(spring.damping, chain.spring.damping);
  EXPECT_EQ(spring.strength, chain.spring.strength);
  EXPECT_EQ(spring.teleport_distance, chain.spring.teleport_distance);
  EXPECT_EQ(spring.frequency, 2.5f);

  const Joint joint;
  const toonamp_joint_desc j = toonamp_default_joint_desc();
  EXPECT_EQ(j.name, nullptr);
  EXPECT_EQ(j.parent, -1);
  EXPECT_EQ(j.rest_offset.x, 0.f);
  EXPECT_EQ(j.rest_rotation.w, 1.f);
  EXPECT_EQ(j.rest_rotation.x, 0.f);
  EXPECT_EQ(j.rest_scale.y, 1.f);
  EXPECT_EQ(j.end_site, joint.end_site);

  const toonamp_clip_desc clip = toonamp_default_clip_desc();
  EXPECT_EQ(clip.frame_time, Clip{}.frame_time);
  EXPECT_EQ(clip.frame_count, 0);
  EXPECT_EQ(clip.rotations, nullptr);
  EXPECT_EQ(clip.translations, nullptr);
  EXPECT_EQ(clip.root_translations, nullptr);
  EXPECT_EQ(clip.scales, nullptr);

  const toonamp_placement p = toonamp_default_placement();
  EXPECT_EQ(p.position.x, 0.f);
  EXPECT_EQ(p.rotation.w, 1.f);
  EXPECT_EQ(p.rotation.y, 0.f);
}

// The skeleton and clip handles read back what they were made from.
TEST(CApiCharacterIdentity, SkeletonAndClipReadBack) {
  CreatureData d;
  CCreature c;
  ASSERT_NO_FATAL_FAILURE(build(d, c));
  std::size_t n = 0;
  ASSERT_EQ(toonamp_skeleton_joint_count(c.skeleton, &n), TOONAMP_OK);
  EXPECT_EQ(n, std::size_t(kCreatureJoints));
  toonamp_joint_desc j{};
  ASSERT_EQ(toonamp_skeleton_get_joint(c.skeleton, kLeftToe, &j), TOONAMP_OK);
  EXPECT_STREQ(j.name, "l_toe");
  EXPECT_EQ(j.parent, kLeftAnkle);
  EXPECT_EQ(j.rest_offset.z, 0.15f);
  ASSERT_EQ(toonamp_skeleton_get_joint(c.skeleton, kTailEnd, &j), TOONAMP_OK);
  EXPECT_TRUE(j.end_site);
  int32_t index = -1;
  ASSERT_EQ(toonamp_skeleton_find_joint(c.skeleton, "r_knee", &index), TOONAMP_OK);
  EXPECT_EQ(index, kRightKnee);
  EXPECT_EQ(toonamp_skeleton_find_joint(c.skeleton, "wing", &index), TOONAMP_ERROR_NOT_FOUND);
  EXPECT_STREQ(toonamp_last_error(), "toonamp_skeleton_find_joint: no joint is named 'wing'");
  EXPECT_EQ(index, kRightKnee) << "nothing written";
  toonamp_clip_info info{};
  ASSERT_EQ(toonamp_clip_get_info(c.clip, &info), TOONAMP_OK);
  EXPECT_EQ(info.frame_count, CreatureData::kKeys);
  EXPECT_EQ(info.joint_count, kCreatureJoints);
  EXPECT_EQ(info.frame_time, CreatureData::kFrameTime);
  EXPECT_EQ(info.duration, (CreatureData::kKeys - 1) * CreatureData::kFrameTime);
  destroy(c);
}

}  // namespace
}  // namespace toonamp::c_test
