// Scene files with animated objects: every runtime setting survives a round trip, and bad
// links, kinds and fields are reported where they are.
#include <gtest/gtest.h>

#include <cmath>

#include "io_status.h"
#include "toonamp/io/scene.h"

namespace toonamp::io {
namespace {

test::Failed expect_error(const std::string& text) {
  Scene s;
  Status st = parse_scene(text, "o.json", s);
  if (st.ok()) ADD_FAILURE() << "no error for:\n" << text;
  EXPECT_TRUE(st.ok() || st.code() == StatusCode::kParse) << st.message();
  return test::Failed(std::move(st));
}

std::string with_objects(const std::string& objects) {
  return "{\"toonamp\": 1, \"objects\": [" + objects + "]}";
}

const char* kDot = R"("strokes": [{"points": [[10, 10], [20, 20]]}])";

TEST(SceneObjects, EverySettingRoundTripsExactly) {
  Scene s;
  s.playback = {30.f, 2.5f};
  SceneObject cart;
  cart.name = "cart";
  cart.desc.strokes.push_back({{{{0.f, 0.f}, 3.f}, {{100.f, 20.f}, 5.5f}}, {0.2f, 0.3f, 0.4f, 1.f}});
  cart.desc.motion.kind = MotionKind::kTranslation;
  cart.desc.motion.period = 1.75f;
  cart.desc.motion.translation = {{0.f, {0.f, 0.f}}, {0.5f, {40.f, -3.f}}, {1.f, {80.1f, 0.f}}};
  auto& a = cart.desc.amplifiers;
  a.slow_in_out.enabled = true;
  a.slow_in_out.profile.knots = {{0.f, 0.1f}, {0.3f, 0.9f}, {1.f, 0.2f}};
  a.slow_in_out.slow_points = {{0.25f, 0.6f, 0.1f}};
  a.slow_in_out.min_speed = 0.12f;
  a.slow_in_out.control_point = 0.7f;
  a.squash_stretch.enabled = true;
  a.squash_stretch.strength = 0.45f;
  a.squash_stretch.profile = Profile::ramp();
  a.follow_through.enabled = true;
  a.follow_through.strength = 0.21f;
  a.arcs.enabled = true;
  a.arcs.strength = 0.8f;
  a.anticipation.enabled = true;
  a.anticipation.pose = {{0.f, 0.f}, {50.f, 10.f}, {100.f, 0.f}};
  a.anticipation.lead = 0.3f;
  a.staging.enabled = true;
  a.staging.density = 9;
  a.staging.seed = 4000000000u;
  a.time_warp.lag = 0.2f;
  cart.desc.lattice.resolution = 16;
  cart.desc.lattice.margin = 1.f;
  cart.desc.solver.region_half_width = 2;
  cart.desc.solver.damping = 0.1f;
  cart.roles = {{NodeRole::kRigid, {{0.f, 0.f}, {10.f, 0.f}, {10.f, 10.f}}},
                {NodeRole::kStationary, {{50.f, 0.f}, {60.f, 0.f}, {60.f, 10.f}, {50.f, 10.f}}}};
  s.objects.push_back(cart);

  SceneObject rat;
  rat.name = "rat";
  rat.desc.sprite = SpriteDesc{{10.f, -40.f}, {40.f, -5.f}, 6, 5};
  rat.sprite_image = "sprites/rat.png";
  rat.desc.motion.kind = MotionKind::kRotation;
  rat.desc.motion.pivot = {25.f, -5.f};
  rat.desc.motion.rotation = {{0.f, 0.f}, {1.f, 0.5f}};
  rat.desc.amplifiers.secondary_motion.enabled = true;
  rat.parent = "cart";
  s.objects.push_back(rat);

  SceneObject driven;
  driven.desc.strokes.push_back({{{{1.f, 1.f}, 1.f}}, {}});
  driven.desc.motion.kind = MotionKind::kDriven;
  s.objects.push_back(driven);

  const std::string text = to_scene_json(s);
  const Scene back = test::scene_of(text, "rt.json");
  EXPECT_TRUE(back == s) << text;
  EXPECT_EQ(to_scene_json(back), text);
}

TEST(SceneObjects, DefaultsFillWhatIsLeftOut) {
  const Scene s = test::scene_of(with_objects(std::string("{") + kDot +
                                           R"(, "amplifiers": {"squash_stretch": {"enabled": true}}})"), "d.json");
  ASSERT_EQ(s.objects.size(), 1u);
  const auto& a = s.objects[0].desc.amplifiers;
  EXPECT_TRUE(a.squash_stretch.enabled);
  EXPECT_EQ(a.squash_stretch.strength, SquashStretchSettings{}.strength);
  EXPECT_EQ(a.squash_stretch.profile, Profile::bell());
  EXPECT_FALSE(a.follow_through.enabled);
  EXPECT_EQ(s.objects[0].desc.lattice, LatticeSettings{});
}

TEST(SceneObjects, SketchedProfilesAreFitted) {
  const Scene s = test::scene_of(with_objects(std::string("{") + kDot +
                   R"(, "amplifiers": {"slow_in_out": {"profile": {"sketch": [[0, 0], [0.25, 0.5], [0.5, 1], [0.75, 0.5], [1, 0]]}}}})"), "p.json");
  const Profile& p = s.objects[0].desc.amplifiers.slow_in_out.profile;
  EXPECT_GE(p.knots.size(), 2u);
  EXPECT_NEAR(p.evaluate(0.5f), 1.f, 0.05f);
  EXPECT_NEAR(p.evaluate(0.f), 0.f, 0.05f);
}

TEST(SceneObjects, LinksAreChecked) {
  test::Failed e = expect_error(with_objects(std::string("{\"name\": \"a\", ") + kDot + ", \"parent\": \"ghost\"}"));
  EXPECT_NE(e.message().find("no object is named 'ghost'"), std::string::npos) << e.what();
  EXPECT_EQ(e.column(), 99u);

  e = expect_error(with_objects(std::string("{\"name\": \"a\", ") + kDot + ", \"parent\": \"b\"},\n{\"name\": \"b\", " +
                                kDot + ", \"parent\": \"c\"},\n{\"name\": \"c\", " + kDot + ", \"parent\": \"a\"}"));
  EXPECT_NE(e.message().find("cycle"), std::string::npos) << e.what();

  e = expect_error(with_objects(std::string("{\"name\": \"a\", ") + kDot + ", \"parent\": \"a\"}"));
  EXPECT_NE(e.message().find("cycle"), std::string::npos) << e.what();

  e = expect_error(with_objects(std::string("{\"name\": \"a\", ") + kDot + "},\n{\"name\": \"a\", " + kDot + "}"));
  EXPECT_NE(e.message().find("two objects are named 'a'"), std::string::npos) << e.what();
  EXPECT_EQ(e.line(), 2u);
}

TEST(SceneObjects, BadSettingsArePointedAt) {
  test::Failed e = expect_error(with_objects(std::string("{") + kDot +
                                           ",\n \"amplifiers\": {\"squash_stretch\": {\"strenght\": 1}}}"));
  EXPECT_NE(e.message().find("unknown field 'strenght' in \"squash_stretch\""), std::string::npos) << e.what();
  EXPECT_EQ(e.line(), 2u);
  EXPECT_EQ(e.column(), 36u);

  e = expect_error(with_objects(std::string("{") + kDot + ", \"amplifiers\": {\"wobble\": {}}}"));
  EXPECT_NE(e.message().find("unknown field 'wobble' in the amplifiers"), std::string::npos) << e.what();
  e = expect_error(with_objects(std::string("{") + kDot + ", \"amplifiers\": {\"staging\": {\"density\": 1000}}}"));
  EXPECT_NE(e.message().find("density is 1000 but must be between 1 and 64"), std::string::npos) << e.what();
  e = expect_error(with_objects(std::string("{") + kDot + ", \"motion\": {\"kind\": \"teleport\"}}"));
  EXPECT_NE(e.message().find("unknown motion kind 'teleport'"), std::string::npos) << e.what();
  e = expect_error(with_objects(std::string("{") + kDot + ", \"motion\": {\"kind\": \"translation\"}}"));
  EXPECT_NE(e.message().find("missing the field 'samples'"), std::string::npos) << e.what();
  e = expect_error(with_objects(std::string("{") + kDot + ", \"roles\": [{\"role\": \"wobbly\", \"polygon\": []}]}"));
  EXPECT_NE(e.message().find("unknown role 'wobbly'"), std::string::npos) << e.what();
  e = expect_error(with_objects(std::string("{") + kDot + ", \"roles\": [{\"role\": \"rigid\", \"polygon\": [[0,0],[1,1]]}]}"));
  EXPECT_NE(e.message().find("has 2 items"), std::string::npos) << e.what();
  e = expect_error(with_objects("{\"name\": \"empty\"}"));
  EXPECT_NE(e.message().find("needs strokes or a sprite"), std::string::npos) << e.what();
  e = expect_error(with_objects(std::string("{") + kDot + ", \"amplifiers\": {\"slow_in_out\": {\"profile\": \"wiggle\"}}}"));
  EXPECT_NE(e.message().find("unknown profile 'wiggle'"), std::string::npos) << e.what();
  e = expect_error(with_objects(R"({"sprite": {"image": "x.png", "min": [10, 10], "max": [5, 20]}})"));
  EXPECT_NE(e.message().find("max corner"), std::string::npos) << e.what();
}

TEST(SceneObjects, LoopLengthComesFromTheLongestMotion) {
  Scene s;
  EXPECT_EQ(loop_seconds(s), 1.f);
  SceneObject a;
  a.desc.motion.kind = MotionKind::kTranslation;
  a.desc.motion.translation = {{0.f, {0.f, 0.f}}, {1.5f, {10.f, 0.f}}};
  s.objects.push_back(a);
  EXPECT_EQ(loop_seconds(s), 1.5f);
  s.objects[0].desc.motion.period = 3.f;
  EXPECT_EQ(loop_seconds(s), 3.f);
  s.playback.seconds = 2.f;
  EXPECT_EQ(loop_seconds(s), 2.f);
}

// A scene the runtime refuses (made by hand: parse_scene would refuse it first) fails with the
// runtime's Status naming the object, and takes back the objects it built before it.
TEST(SceneObjects, ARefusedObjectLeavesTheWorldAsItWas) {
  Scene scene = test::scene_of(with_objects(std::string("{\"name\": \"cart\", ") + kDot + "},\n{\"name\": \"wheel\", " + kDot +
                                            ", \"parent\": \"cart\"}"),
                               "o.json");
  World world;
  std::vector<ObjectId> kept;
  ASSERT_TRUE(build_world(scene, world, kept).ok());
  ASSERT_EQ(kept.size(), 2u);
  scene.objects[1].desc.strokes[0].points[1].position.x = std::nanf("");
  std::vector<ObjectId> ids = kept;
  const Status st = build_world(scene, world, ids);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(st.message().rfind("object 'wheel': ", 0), 0u) << st.message();
  EXPECT_NE(st.message().find("not finite"), std::string::npos) << st.message();
  EXPECT_EQ(ids, kept) << "ids unchanged";
  // Only the first build's two objects are alive: the refused build's cart was destroyed again.
  std::size_t alive = 0;
  for (std::uint32_t index = 0; index < 8; ++index)
    for (std::uint32_t generation = 0; generation < 4; ++generation) alive += world.valid(ObjectId{index, generation});
  EXPECT_EQ(alive, 2u);
  EXPECT_TRUE(world.valid(kept[0]) && world.valid(kept[1]));
}

}  // namespace
}  // namespace toonamp::io
