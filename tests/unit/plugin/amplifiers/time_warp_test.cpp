// Time warp (docs/ARCHITECTURE.md, Time warp): with arcs, slow-in/out and squash & stretch on, the
// back of the object reaches a path point later than the front — later than the stretch alone
// explains.
#include <gtest/gtest.h>

#include <cmath>

#include "../scene_helpers.h"

namespace toonamp {
namespace {

// Seconds between the front and the back of the line of action each getting 150 px from rest.
float back_delay(bool warp, bool arcs = true) {
  World w;
  ObjectDesc d;
  d.strokes = test::square({0.f, 0.f}, 60.f);
  d.motion = test::translation({{0.f, 0.f}, {200.f, 0.f}, {400.f, 0.f}}, 2.f);
  d.amplifiers.slow_in_out.enabled = true;
  d.amplifiers.squash_stretch.enabled = true;
  d.amplifiers.arcs.enabled = arcs;
  d.amplifiers.time_warp.enabled = warp;
  ObjectId id;
  EXPECT_TRUE(w.create_object(d, id).ok());
  const LatticeView v0 = w.lattice(id);
  const int row = v0.grid.line_of_action_row();
  const float front0 = test::node(v0, v0.grid.nx - 1, row).x, back0 = test::node(v0, 0, row).x;
  float t_front = -1.f, t_back = -1.f;
  for (int k = 1; k < 230; ++k) {
    w.step(1.f / 120.f);
    const LatticeView v = w.lattice(id);
    if (t_front < 0.f && test::node(v, v.grid.nx - 1, row).x - front0 >= 150.f) t_front = float(k) / 120.f;
    if (t_back < 0.f && test::node(v, 0, row).x - back0 >= 150.f) t_back = float(k) / 120.f;
  }
  EXPECT_GT(t_front, 0.f);
  EXPECT_GT(t_back, 0.f);
  return t_back - t_front;
}

TEST(TimeWarp, TheBackReachesAPathPointLaterThanTheFront) {
  const float plain = back_delay(false), warped = back_delay(true);
  EXPECT_GE(plain, 0.f);
  EXPECT_GT(warped, plain + 0.05f) << "plain " << plain << " warped " << warped;
}

TEST(TimeWarp, OnlyWithArcsSlowInOutAndSquashTogether) {
  EXPECT_TRUE(time_warp::active({}, true, true, true));
  EXPECT_FALSE(time_warp::active({}, false, true, true));
  EXPECT_FALSE(time_warp::active({}, true, false, true));
  EXPECT_FALSE(time_warp::active({}, true, true, false));
  EXPECT_FALSE(time_warp::active({.enabled = false}, true, true, true));
  EXPECT_NEAR(back_delay(true, false), back_delay(false, false), 1e-6f);
}

}  // namespace
}  // namespace toonamp
