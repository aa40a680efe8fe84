#include "toonamp/skeleton/clip.h"

#include <gtest/gtest.h>

#include <span>

#include "toonamp/skeleton/channels.h"
#include "toonamp/skeleton/exaggerate.h"
#include "toonamp/skeleton/skinning.h"
#include "toonamp/skeleton/time_shift.h"
#include "toonamp/skeleton/rotation.h"

namespace toonamp {
namespace {

// A two-joint arm: root at origin, child 1 unit up; the root turns about Z over 3 keys.
Skeleton arm() {
  Skeleton s;
  s.joints.push_back({"shoulder", -1, glm::vec3(0.f), glm::quat(1, 0, 0, 0), false});
  s.joints.push_back({"elbow", 0, glm::vec3(0.f, 1.f, 0.f), glm::quat(1, 0, 0, 0), false});
  s.joints.push_back({"elbow_End", 1, glm::vec3(0.f, 1.f, 0.f), glm::quat(1, 0, 0, 0), true});
  return s;
}

ChannelCurves arm_curves() {
  ChannelCurves c;
  c.frame_time = 0.5;
  set_layout(c, {root_channels(), joint_channels(), JointChannels{}}, 3);
  for (int f = 0; f < 3; ++f) {
    c.value(f, 0) = float(f);        // Xposition
    c.value(f, 3) = 45.f * f;        // Zrotation of the root
    c.value(f, 6) = 10.f;            // Zrotation of the elbow
  }
  return c;
}

TEST(Clip, ToClipBuildsQuaternionsFromEulerChannels) {
  const Skeleton s = arm();
  const Clip clip = to_clip(s, arm_curves());
  ASSERT_EQ(clip.frame_count, 3);
  ASSERT_EQ(clip.joint_count, 3);
  EXPECT_TRUE(validate(s, clip).ok());
  const glm::quat expected = glm::angleAxis(glm::radians(90.f), glm::vec3(0, 0, 1));
  EXPECT_GT(std::fabs(glm::dot(clip.rotation(2, 0), expected)), 1.f - 1e-6f);
  EXPECT_FLOAT_EQ(clip.translation(2, 0).x, 2.f);
  EXPECT_FLOAT_EQ(clip.translation(2, 1).y, 1.f);  // rest offset kept: no position channels
}

TEST(Clip, SampleInterpolatesBetweenKeys) {
  const Skeleton s = arm();
  const Clip clip = to_clip(s, arm_curves());
  Pose pose = rest_pose(s);
  sample(clip, 0.25, pose);  // half way between key 0 and key 1
  const glm::quat expected = glm::angleAxis(glm::radians(22.5f), glm::vec3(0, 0, 1));
  EXPECT_GT(std::fabs(glm::dot(pose.rotations[0], expected)), 1.f - 1e-6f);
  EXPECT_NEAR(pose.translations[0].x, 0.5f, 1e-6f);
  sample(clip, 99.0, pose);  // clamped at the end
  EXPECT_NEAR(pose.translations[0].x, 2.f, 1e-6f);
  sample(clip, 1.25, pose, Wrap::loop);  // 1.25 s into a 1 s loop = 0.25 s
  EXPECT_NEAR(pose.translations[0].x, 0.5f, 1e-6f);
}

TEST(Clip, KeyPositionHandlesDegenerateInput) {
  EXPECT_EQ(key_position(0.1, 0, 1.0, Wrap::loop).key, 0);
  EXPECT_EQ(key_position(0.1, 1, 1.0, Wrap::loop).key, 0);
  EXPECT_EQ(key_position(0.1, 5, std::nan(""), Wrap::clamp).key, 0);
  const KeyPosition k = key_position(0.1, 5, -1.0, Wrap::clamp);
  EXPECT_EQ(k.key, 0);
  EXPECT_EQ(k.alpha, 0.f);
}

TEST(Clip, ChannelCurvesRoundTripThroughTheClip) {
  const Skeleton s = arm();
  const ChannelCurves c = arm_curves();
  const Clip clip = to_clip(s, c);
  const ChannelCurves back = to_channel_curves(s, clip, c.layout);
  ASSERT_EQ(back.values.size(), c.values.size());
  for (size_t i = 0; i < c.values.size(); ++i) EXPECT_NEAR(back.values[i], c.values[i], 1e-3f) << i;
}

// Scales and morph weights ride along: sampled, kept by exaggeration, bake and time shift,
// and a scale acts in forward kinematics and skinning.
TEST(Clip, ScalesAndMorphWeightsAreSampledCarriedAndAct) {
  const Skeleton s = arm();
  Clip clip = to_clip(s, arm_curves());  // 3 keys, 0.5 s apart
  clip.scales.assign(clip.rotations.size(), glm::vec3(1.f));
  for (int f = 0; f < 3; ++f) clip.scales[static_cast<size_t>(f) * 3 + 0] = glm::vec3(1.f + f);  // shoulder 1, 2, 3
  clip.weight_count = 2;
  clip.morph_tracks = {{1, 0, 2}};
  clip.weights = {0.f, 1.f, 0.5f, 0.5f, 1.f, 0.f};
  ASSERT_TRUE(validate(s, clip).ok()) << validate(s, clip).message();

  Pose pose = rest_pose(s);
  size_weights(clip, pose);
  sample(clip, 0.25, pose);
  EXPECT_NEAR(pose.scales[0].x, 1.5f, 1e-6f);
  EXPECT_NEAR(pose.weights[0], 0.25f, 1e-6f);
  EXPECT_NEAR(pose.weights[1], 0.75f, 1e-6f);
  EXPECT_EQ(weights_for(clip, pose, 1).size(), 2u);
  EXPECT_TRUE(weights_for(clip, pose, 0).empty());

  // Forward kinematics and skinning: the shoulder at scale 2 (t = 0.5) puts the elbow twice as
  // far out, and a vertex bound to the shoulder twice as far from it.
  sample(clip, 0.5, pose);
  std::vector<glm::mat4> world(3);
  forward_kinematics(s, pose, world);
  EXPECT_NEAR(glm::length(position_of(world[1]) - position_of(world[0])), 2.f, 1e-5f);
  SkinnedMesh mesh;
  mesh.positions = {glm::vec3(0.f, 0.5f, 0.f)};
  mesh.joints = {{0, 0, 0, 0}};
  mesh.weights = {glm::vec4(1, 0, 0, 0)};
  std::vector<glm::vec3> p(1), n;
  skin(mesh, std::span<const glm::mat4>(world.data(), 1), p, n);
  EXPECT_NEAR(glm::length(p[0] - position_of(world[0])), 1.f, 1e-5f);

  // Exaggeration (live and baked) and time shift keep them.
  const ExaggeratedClip e = prepare_exaggeration(s, clip, nullptr);
  Pose q = rest_pose(s);
  size_weights(clip, q);
  sample(e, 5.f, 0.25, q);
  EXPECT_NEAR(q.scales[0].x, 1.5f, 1e-6f);
  EXPECT_NEAR(q.weights[1], 0.75f, 1e-6f);
  const Clip baked = bake(e, 5.f);
  EXPECT_EQ(baked.scales, clip.scales);
  EXPECT_EQ(baked.weights, clip.weights);
  EXPECT_EQ(baked.weight_count, 2);
  ASSERT_EQ(baked.morph_tracks.size(), 1u);
  TimeShift identity;
  identity.frame_time = 0.25;
  identity.source_time = {0.0, 0.25, 0.5, 0.75, 1.0};
  const Clip shifted = apply_time_shift(clip, identity);
  ASSERT_TRUE(validate(s, shifted).ok()) << validate(s, shifted).message();
  EXPECT_NEAR(shifted.scale(1, 0).x, 1.5f, 1e-6f);
  EXPECT_NEAR(shifted.weights[3 * 2 + 0], 0.75f, 1e-6f);  // key 3 (t = 0.75), weight 0
}

TEST(ForwardKinematics, ChainsParentTransforms) {
  const Skeleton s = arm();
  Pose pose = rest_pose(s);
  pose.rotations[0] = glm::angleAxis(glm::radians(90.f), glm::vec3(0, 0, 1));
  std::vector<glm::mat4> world(3);
  forward_kinematics(s, pose, world);
  // Shoulder turned 90 degrees about Z: the arm points along -X.
  EXPECT_NEAR(position_of(world[1]).x, -1.f, 1e-6f);
  EXPECT_NEAR(position_of(world[2]).x, -2.f, 1e-6f);
  EXPECT_NEAR(position_of(world[2]).y, 0.f, 1e-6f);
  // Scale on the elbow stretches the forearm.
  pose.scales[1] = glm::vec3(1.f, 2.f, 1.f);
  forward_kinematics(s, pose, world);
  EXPECT_NEAR(position_of(world[2]).x, -3.f, 1e-6f);
}

TEST(Skeleton, ValidateFindsBadParents) {
  Skeleton s = arm();
  EXPECT_TRUE(validate(s).ok());
  EXPECT_EQ(s.find("elbow"), 1);
  EXPECT_EQ(s.find("nope"), -1);
  s.joints[1].parent = 2;
  const Status st = validate(s);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("joint 1 ('elbow') has parent 2"), std::string::npos) << st.message();
}

}  // namespace
}  // namespace toonamp
