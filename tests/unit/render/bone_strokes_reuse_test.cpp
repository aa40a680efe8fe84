// Bones and the ground line written over kept strokes (the editor's live clip preview, every
// frame): the same strokes as appending, and nothing allocated once they fit.

#include <gtest/gtest.h>

#include <vector>

#include "../plugin/support/counting_allocator.cpp"  // counting operator new, in this binary too
#include "../plugin/support/counting_allocator.h"
#include "toonamp/render/skinned_bones.h"
#include "toonamp/skeleton/pose.h"

namespace toonamp::render {
namespace {

// A reference root, the hips that carry the motion, and a leg of three bones.
Skeleton leg() {
  Skeleton s;
  s.joints = {{"Reference", -1, {0.f, 0.f, 0.f}},
              {"Hips", 0, {0.f, 1.f, 0.f}},
              {"Knee", 1, {0.f, -0.5f, 0.f}},
              {"Ankle", 2, {0.f, -0.45f, 0.f}},
              {"Toe", 3, {0.2f, -0.05f, 0.f}}};
  return s;
}

TEST(BoneStrokesReuse, WritesTheSameStrokesAsAppendingAndAllocatesNothingOnceTheyFit) {
  const Skeleton s = leg();
  std::vector<glm::mat4> world(s.joints.size());
  Pose pose = rest_pose(s);
  forward_kinematics(s, pose, world);
  Bounds b;
  for (const glm::mat4& m : world) b.add(position_of(m));
  const Camera c = side_view(b, 200, 200);
  const BoneStyle style{.motion_root = 1};

  std::vector<Stroke> appended;
  appended.push_back(ground_line(c, b.min, 200.f));
  bone_strokes(s, world, c, style, appended);
  ASSERT_EQ(appended.size(), 4u);  // the ground, three bones (none into the hips or above)

  // Kept strokes holding something else (longer, other colours) are written over.
  std::vector<Stroke> kept(6, Stroke{{{{1.f, 2.f}, 3.f}, {{4.f, 5.f}, 6.f}, {{7.f, 8.f}, 9.f}, {{1.f, 1.f}, 1.f}}, {0.f, 1.f, 0.f, 1.f}});
  ground_line(c, b.min, 200.f, 3.f, kGroundColor, kept[0]);
  std::size_t n = bone_strokes(s, world, c, style, kept, 1);
  ASSERT_EQ(n, 4u);
  for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(kept[i], appended[i]) << "stroke " << i;
  EXPECT_EQ(kept.size(), 6u);  // past the returned count: untouched

  // Frame after frame, the pose moving: nothing allocated.
  {
    test::AllocationWindow window;
    for (int f = 0; f < 50; ++f) {
      pose.rotations[2] = glm::angleAxis(0.02f * float(f), glm::vec3(0.f, 0.f, 1.f));
      forward_kinematics(s, pose, world);
      ground_line(c, b.min, 200.f, 3.f, kGroundColor, kept[0]);
      n = bone_strokes(s, world, c, style, kept, 1);
    }
    EXPECT_EQ(window.allocations(), 0u);
  }
  EXPECT_EQ(n, 4u);
  // Appending past the end still works (a bigger skeleton next).
  std::vector<Stroke> none;
  EXPECT_EQ(bone_strokes(s, world, c, style, none, 0), 3u);
  EXPECT_EQ(none.size(), 3u);
}

}  // namespace
}  // namespace toonamp::render
