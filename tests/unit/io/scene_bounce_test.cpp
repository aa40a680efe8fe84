// The "bounce" motion of sample scenes: read, written back exactly, refused with a position when
// wrong, and the flight it describes.
#include <gtest/gtest.h>

#include <cmath>

#include "io_status.h"
#include "toonamp/io/scene.h"

namespace toonamp::io {
namespace {

const char* kBall = R"({"toonamp": 1, "objects": [{"name": "ball",
  "strokes": [{"points": [[0, 0], [10, 0], [10, 10]]}],
  "motion": {"kind": "bounce", "height": 250, "gravity": 2500, "contact": 0.1, "normal": [0, -2]}}]})";

TEST(SceneBounce, ReadsWritesBackAndLoopsOverOneBounce) {
  const Scene s = test::scene_of(kBall, "ball.json");
  ASSERT_EQ(s.objects.size(), 1u);
  const SceneObject& o = s.objects[0];
  ASSERT_TRUE(o.bounce.has_value());
  EXPECT_EQ(o.desc.motion.kind, MotionKind::kDriven);
  EXPECT_FLOAT_EQ(o.bounce->normal.y, -1.f) << "normalised";
  const float flight = 2.f * std::sqrt(2.f * 250.f / 2500.f);
  EXPECT_FLOAT_EQ(o.bounce->period(), 0.1f + flight);
  EXPECT_FLOAT_EQ(loop_seconds(s), 0.1f + flight);
  EXPECT_FLOAT_EQ(o.bounce->speed(), std::sqrt(2.f * 2500.f * 250.f));
  EXPECT_EQ(o.bounce->lift(0.05), 0.f) << "on the floor while in contact";
  EXPECT_NEAR(o.bounce->lift(0.1 + flight / 2), 250.f, 1e-2f) << "the top of the flight";
  EXPECT_NEAR(o.bounce->lift(o.bounce->period() + 0.1 + flight / 2), 250.f, 1e-2f) << "and again";
  const Scene back = test::scene_of(to_scene_json(s), "back.json");
  EXPECT_EQ(back, s);
}

TEST(SceneBounce, BadValuesNameTheirPlace) {
  const auto error = [](const std::string& motion) -> std::string {
    Scene s;
    const Status st = parse_scene(R"({"toonamp": 1, "objects": [{"motion": )" + motion + "}]}", "bad.json", s);
    EXPECT_EQ(st.code(), StatusCode::kParse);
    return st.ok() ? "no error" : st.message();
  };
  EXPECT_NE(error(R"({"kind": "bounce", "normal": [0, 0]})").find("normal is zero"), std::string::npos)
      << error(R"({"kind": "bounce", "normal": [0, 0]})");
  EXPECT_NE(error(R"({"kind": "bounce", "height": 0})").find("bad.json:1:"), std::string::npos);
  EXPECT_NE(error(R"({"kind": "bounce", "gravity": -5})").find("gravity"), std::string::npos);
  EXPECT_NE(error(R"({"kind": "bounce", "contact": 20})").find("contact"), std::string::npos);
  EXPECT_NE(error(R"({"kind": "bounce", "spin": 1})").find("spin"), std::string::npos);
  EXPECT_NE(error(R"({"kind": "hop"})").find("bounce"), std::string::npos) << "the kinds are listed";
}

}  // namespace
}  // namespace toonamp::io
