// No heap allocation in the per-frame calls once objects exist (docs/ARCHITECTURE.md, No allocation
// per step): step, the driven inputs, and reading the outputs, with every amplifier on.
#include <gtest/gtest.h>

#include <vector>

#include "scene_helpers.h"
#include "support/counting_allocator.h"

namespace toonamp {
namespace {

TEST(NoAllocation, TheWindowCountsAllocations) {
  test::AllocationWindow window;
  auto* p = new std::vector<int>(100);
  delete p;
  EXPECT_EQ(window.allocations(), 2u);  // the vector and its buffer
}

TEST(NoAllocation, StepAndPerFrameCallsDoNotAllocate) {
  World w;
  AmplifierSettings all;
  all.slow_in_out.enabled = all.squash_stretch.enabled = all.follow_through.enabled = true;
  all.arcs.enabled = all.anticipation.enabled = all.staging.enabled = true;
  all.secondary_motion.enabled = true;
  all.staging.threshold = 10.f;
  all.slow_in_out.slow_points.push_back({0.3f, 0.5f, 0.05f});
  std::vector<ObjectId> ids;
  for (int k = 0; k < 4; ++k) {
    ObjectDesc d;
    d.strokes = test::square({100.f * float(k), 0.f}, 60.f);
    d.sprite = SpriteDesc{{100.f * float(k), 0.f}, {100.f * float(k) + 30.f, 30.f}};
    if (k == 0) d.motion = test::back_and_forth({0.f, 0.f}, {300.f, 100.f}, 2.f);
    if (k == 1) d.motion = test::rotation({0.f, 1.f, -1.f, 0.f}, {100.f, 0.f}, 1.5f);
    if (k == 2) d.motion.kind = MotionKind::kDriven;
    d.amplifiers = all;
    ObjectId id;
    ASSERT_TRUE(w.create_object(d, id).ok());
    ids.push_back(id);
  }
  ASSERT_TRUE(w.set_parent(ids[3], ids[0]).ok());
  std::vector<glm::vec2> buffer(w.deformed_stroke(ids[0], 0).size());

  test::AllocationWindow window;
  float checksum = 0.f;
  for (int f = 0; f < 300; ++f) {
    ASSERT_TRUE(w.set_transform(ids[2], Rigid2{0.01f * float(f), {3.f * float(f), 0.f}}).ok());
    if (f == 100) {
      ASSERT_TRUE(w.anticipate(ids[2], {1.f, 0.f}, 0.3f).ok());
    }
    if (f % 40 == 20) ASSERT_TRUE(w.impact(ids[f / 40 % 4], {0.f, -1.f}, 900.f).ok());
    if (f == 150) ASSERT_TRUE(w.teleport(ids[2], Rigid2{0.f, {-4000.f, 200.f}}).ok());
    if (f == 170) ASSERT_TRUE(w.set_transform(ids[2], Rigid2{0.f, {9000.f, 0.f}}).ok());  // a jump: found
    if (f == 200) ASSERT_TRUE(w.reset(ids[f % 4]).ok());
    w.step(f % 50 == 49 ? 0.5f : (f % 3 ? 1.f / 60.f : 1.f / 144.f));
    for (ObjectId id : ids) {
      const LatticeView v = w.lattice(id);
      checksum += v.x[0] + float(w.trails(id).size()) + w.line_of_action(id)[0].x + w.sprite_vertices(id)[0].x;
      for (const Trail& t : w.trails(id)) checksum += t.points[0].x;
    }
    ASSERT_TRUE(w.read_deformed_stroke(ids[0], 0, buffer).ok());
  }
  EXPECT_EQ(window.allocations(), 0u);
  EXPECT_EQ(w.stats().teleports, 4u);  // 150 and 170, and the jumps back on the frames after
  EXPECT_GT(w.stats().impacts, 5u);
  EXPECT_TRUE(std::isfinite(checksum));
  EXPECT_GT(w.trails(ids[0]).size() + w.trails(ids[1]).size(), 0u);  // the staging path ran too
}

}  // namespace
}  // namespace toonamp
