// A style learned through the C API from two BVH walks with the default settings: the cycles come
// from the foot's landings (the first leg found from the skeleton), as the C++ foot_cycles finds
// them, and the character with the style plays bit for bit as the C++ Character with the style
// the C++ API learns from the same clips and cycles.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <string>

#include "io_status.h"
#include "toonamp/io/bvh.h"
#include "toonamp/toonamp.h"
#include "toonamp/toonamp_io_c.h"

namespace toonamp::c_test {
namespace {

const std::string kWalk = std::string(TOONAMP_SOURCE_DIR) + "/assets/clips/walk.bvh";

// The channel `channel` (e.g. Channel::x_rotation) of joint `name` in the curves' layout.
int channel_of(const io::Bvh& bvh, const char* name, Channel channel) {
  const int j = bvh.skeleton.find(name);
  const JointChannels& jc = bvh.curves.layout[std::size_t(j)];
  for (int k = 0; k < jc.count; ++k)
    if (jc.channels[std::size_t(k)] == channel) return bvh.curves.first_channel[std::size_t(j)] + k;
  return -1;
}

TEST(CApiStyleLoad, TheDefaultLearnsOnTheFootsLandingsAsCppDoes) {
  // The swagger: the walk's arms swing 1.8 times as far about their mean, its head is 10 degrees
  // further back.
  const io::Bvh neutral = toonamp::test::load_bvh(kWalk);
  io::Bvh swagger = neutral;
  for (const char* arm : {"LeftArm", "RightArm"}) {
    const int ch = channel_of(neutral, arm, Channel::x_rotation);
    ASSERT_GE(ch, 0) << arm;
    double mean = 0.0;
    for (int f = 0; f < neutral.curves.frame_count; ++f) mean += neutral.curves.value(f, ch);
    mean /= neutral.curves.frame_count;
    for (int f = 0; f < neutral.curves.frame_count; ++f)
      swagger.curves.value(f, ch) = float(mean + 1.8 * (neutral.curves.value(f, ch) - mean));
  }
  const int head = channel_of(neutral, "Head", Channel::x_rotation);
  for (int f = 0; f < neutral.curves.frame_count; ++f) swagger.curves.value(f, head) -= 10.f;
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "toonamp_c_api_style";
  std::filesystem::create_directories(dir);
  const std::string swagger_path = (dir / "swagger.bvh").string();
  ASSERT_TRUE(io::write_bvh(swagger_path, swagger.skeleton, swagger.curves).ok());

  toonamp_skeleton *skeleton = nullptr, *swagger_skeleton = nullptr;
  toonamp_clip *walk = nullptr, *swagger_clip = nullptr;
  ASSERT_EQ(toonamp_clip_load(kWalk.c_str(), nullptr, nullptr, &skeleton, &walk), TOONAMP_OK) << toonamp_last_error();
  ASSERT_EQ(toonamp_clip_load(swagger_path.c_str(), nullptr, nullptr, &swagger_skeleton, &swagger_clip), TOONAMP_OK)
      << toonamp_last_error();
  // The swagger's own skeleton handle is another of the same shape: learning takes one of them.
  toonamp_style* style = nullptr;
  ASSERT_EQ(toonamp_style_learn(skeleton, walk, swagger_clip, nullptr, &style), TOONAMP_OK) << toonamp_last_error();

  // The C++ twin: the same clips (as the reader's clips), cycles from the first leg's landings.
  const Skeleton& s = neutral.skeleton;
  const Clip neutral_clip = to_clip(s, neutral.curves);
  const Clip swagger_cpp = to_clip(swagger.skeleton, toonamp::test::load_bvh(swagger_path).curves);
  const std::vector<Limb> legs = find_legs_from_topology(s, &neutral_clip);
  ASSERT_FALSE(legs.empty());
  const std::vector<int> nc = foot_cycles(s, neutral_clip, legs[0]), sc = foot_cycles(s, swagger_cpp, legs[0]);
  ASSERT_GE(nc.size(), 2u) << "the walk's foot lands";
  ASSERT_GE(sc.size(), 2u);
  CharacterStyle cpp_style;
  cpp_style.layout = neutral.curves.layout;  // the file's layout is the one the C API learns in
  for (const Joint& j : s.joints)
    ASSERT_EQ(cpp_style.layout[std::size_t(&j - s.joints.data())],
              j.end_site ? JointChannels{} : j.parent < 0 ? root_channels() : joint_channels());
  ASSERT_TRUE(learn_style(to_channel_curves(s, neutral_clip, cpp_style.layout), nc,
                          to_channel_curves(s, swagger_cpp, cpp_style.layout), sc, cpp_style.coefficients)
                  .ok());
  cpp_style.amount = 1.f;

  toonamp_character_settings settings = toonamp_default_character_settings();
  settings.exaggerate = 20.f;
  settings.foot_lock = true;
  settings.style = style;
  toonamp_character* c = nullptr;
  ASSERT_EQ(toonamp_character_create(swagger_skeleton, walk, &settings, &c), TOONAMP_OK) << toonamp_last_error();
  toonamp_style_destroy(style);
  CharacterSettings cs;
  cs.exaggerate = 20.f;
  cs.foot_lock = true;
  cs.style = cpp_style;
  Character cpp, plain;
  ASSERT_TRUE(Character::create(s, neutral_clip, cs, cpp).ok());
  cs.style = {};
  ASSERT_TRUE(Character::create(s, neutral_clip, cs, plain).ok());
  std::vector<toonamp_mat4> model(s.joints.size());
  const int arm = s.find("LeftArm");
  float arm_turn = 0.f;
  for (int f = 0; f < 120; ++f) {
    ASSERT_EQ(toonamp_character_step(c, 1.f / 60.f), TOONAMP_OK);
    cpp.step(1.f / 60.f);
    plain.step(1.f / 60.f);
    std::size_t n = 0;
    ASSERT_EQ(toonamp_character_read_model_matrices(c, model.data(), model.size(), &n), TOONAMP_OK);
    ASSERT_EQ(std::memcmp(model.data(), cpp.model_matrices().data(), n * sizeof(glm::mat4)), 0) << "frame " << f;
    const float dot = std::fabs(glm::dot(cpp.local_pose().rotations[std::size_t(arm)], plain.local_pose().rotations[std::size_t(arm)]));
    arm_turn = std::max(arm_turn, 2.f * std::acos(std::min(1.f, dot)));
  }
  EXPECT_GT(arm_turn, 0.05f) << "the style swings the arm further";
  toonamp_character_destroy(c);
  toonamp_clip_destroy(walk);
  toonamp_clip_destroy(swagger_clip);
  toonamp_skeleton_destroy(skeleton);
  toonamp_skeleton_destroy(swagger_skeleton);
}

}  // namespace
}  // namespace toonamp::c_test
