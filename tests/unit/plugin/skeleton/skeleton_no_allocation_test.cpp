// No heap allocation in the skeleton's per-frame calls once their data exist (DESIGN.md §1).

#include <gtest/gtest.h>

#include "../support/counting_allocator.h"
#include "toonamp/skeleton/cartoon_filter.h"
#include "toonamp/skeleton/exaggerate.h"
#include "toonamp/skeleton/follow_through.h"
#include "toonamp/skeleton/foot_lock.h"
#include "toonamp/skeleton/jump.h"
#include "toonamp/skeleton/skinning.h"
#include "toonamp/skeleton/time_shift.h"

namespace toonamp {
namespace {

TEST(SkeletonNoAllocation, PerFrameCallsDoNotAllocate) {
  Skeleton s;
  s.joints.push_back({"Hips", -1, glm::vec3(0, 1, 0), glm::quat(1, 0, 0, 0), false});
  s.joints.push_back({"LeftUpLeg", 0, glm::vec3(0.1f, 0, 0), glm::quat(1, 0, 0, 0), false});
  s.joints.push_back({"LeftLeg", 1, glm::vec3(0, -0.45f, 0.02f), glm::quat(1, 0, 0, 0), false});
  s.joints.push_back({"LeftFoot", 2, glm::vec3(0, -0.42f, 0), glm::quat(1, 0, 0, 0), false});
  s.joints.push_back({"Tail", 0, glm::vec3(0, 0, -0.2f), glm::quat(1, 0, 0, 0), false});
  s.joints.push_back({"Tail1", 4, glm::vec3(0, 0, -0.2f), glm::quat(1, 0, 0, 0), false});
  s.joints.push_back({"Tail2", 5, glm::vec3(0, 0, -0.2f), glm::quat(1, 0, 0, 0), false});
  Clip clip;
  clip.frame_count = 90;
  clip.joint_count = s.size();
  for (int f = 0; f < 90; ++f)
    for (int j = 0; j < s.size(); ++j) {
      clip.rotations.push_back(glm::angleAxis(0.4f * std::sin(0.2f * f + j), glm::vec3(1, 0, 0)));
      clip.translations.push_back(j == 0 ? glm::vec3(0.f, 1.f + 0.1f * std::sin(0.3f * f), 0.01f * f)
                                         : s.joints[j].rest_offset);
    }
  // Scales and two morph weights on the "Tail" joint's mesh ride along.
  clip.scales.assign(clip.rotations.size(), glm::vec3(1.f));
  clip.weight_count = 2;
  clip.morph_tracks = {{4, 0, 2}};
  for (int f = 0; f < 90; ++f) clip.weights.insert(clip.weights.end(), {0.5f + 0.5f * std::sin(0.1f * f), 0.25f});
  const ExaggeratedClip e = prepare_exaggeration(s, clip, nullptr);
  const ExaggeratedClip cartoon = prepare_cartoon_filter(s, clip);
  const JumpExaggeration jump = prepare_jump(s, clip);
  const TimeShift shift = prepare_time_shift(s, clip);
  const std::vector<Limb> legs = find_legs(s);
  const FootLock lock = prepare_foot_lock(s, clip, legs);
  FootLockState lock_state = make_foot_lock_state(s);
  FollowThrough tail = make_follow_through(s, {chain_between(s, 4, 6)});
  const int squash_joints[] = {1, 2};
  BoneSquash squash = make_bone_squash(s, squash_joints);
  SkinnedMesh mesh;
  mesh.positions.assign(10, glm::vec3(0.f, 0.5f, 0.f));
  mesh.normals.assign(10, glm::vec3(0.f, 0.f, 1.f));
  mesh.joints.assign(10, {0, 1, 2, 3});
  mesh.weights.assign(10, glm::vec4(0.25f));
  mesh.targets.resize(2);
  mesh.targets[0].positions.assign(10, glm::vec3(0.f, 0.f, 0.1f));
  mesh.targets[1].positions.assign(10, glm::vec3(0.1f, 0.f, 0.f));
  mesh.targets[1].normals.assign(10, glm::vec3(0.1f, 0.f, 0.f));
  SkinBinding binding;
  binding.joints = {0, 1, 2, 3};
  binding.inverse_bind.assign(4, glm::mat4(1.f));
  std::vector<glm::mat4> world(s.joints.size()), palette(4);
  std::vector<glm::vec3> p(10), n(10), morphed_p(10), morphed_n(10);
  Pose pose = rest_pose(s);
  size_weights(clip, pose);
  FootLock together = lock;
  together.settings.feet_together = 0.5f;

  test::AllocationWindow window;
  for (int f = 0; f < 120; ++f) {
    const double t = f / 60.0;
    sample(clip, t, pose, Wrap::loop);
    sample(e, 5.f + 0.1f * f, t, pose, Wrap::loop);
    sample(cartoon, 1.f, t, pose);
    apply_jump(jump, 10.f, t, pose);
    sample(clip, source_time(shift, t), pose);
    apply_foot_lock(s, lock, t, pose, lock_state);
    together.settings.feet_together = 0.5f + 0.002f * f;  // live
    apply_foot_lock(s, together, t, pose, lock_state);
    apply_follow_through(s, tail, 1.f / 60.f, pose);
    apply_bone_squash(s, squash, 1.f / 60.f, pose);
    forward_kinematics(s, pose, world);
    skin_matrices(world, binding, palette);
    skin(mesh, palette, p, n);
    apply_morph_targets(mesh, weights_for(clip, pose, 4), morphed_p, morphed_n);
    skin(mesh, morphed_p, morphed_n, palette, p, n);
  }
  EXPECT_EQ(window.allocations(), 0u);
}

}  // namespace
}  // namespace toonamp
