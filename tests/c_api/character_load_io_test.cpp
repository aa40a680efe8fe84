// Loading clips through toonamp_io_c.h: a BVH and a glTF file give the skeleton and clip the C++
// readers give (joint count, names, parents, keys, duration) and a character with the very same
// palettes as the C++ Character made from the C++ reader's output; a glTF skin reads back as the
// C++ reader has it; a malformed file fails with TOONAMP_ERROR_FILE naming its line and column;
// a missing animation lists the ones there are.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "toonamp/io/bvh.h"
#include "toonamp/io/gltf.h"
#include "io_status.h"
#include "toonamp/toonamp.h"
#include "toonamp/toonamp_io_c.h"

namespace toonamp::c_test {
namespace {

const std::string kWalk = std::string(TOONAMP_SOURCE_DIR) + "/assets/clips/walk.bvh";
const std::string kJump = std::string(TOONAMP_SOURCE_DIR) + "/assets/clips/jump.bvh";
const std::string kMorphBox = std::string(TOONAMP_SOURCE_DIR) + "/tests/fixtures/gltf/morph_box.gltf";

std::string write_temp(const std::string& name, const std::string& text) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "toonamp_c_api_load";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The loaded handles hold what the C++ reader read.
void expect_same(const toonamp_skeleton* s, const toonamp_clip* c, const Skeleton& skeleton, const Clip& clip) {
  std::size_t n = 0;
  ASSERT_EQ(toonamp_skeleton_joint_count(s, &n), TOONAMP_OK);
  ASSERT_EQ(n, skeleton.joints.size());
  for (std::size_t j = 0; j < n; ++j) {
    toonamp_joint_desc d{};
    ASSERT_EQ(toonamp_skeleton_get_joint(s, j, &d), TOONAMP_OK);
    EXPECT_EQ(std::string(d.name), skeleton.joints[j].name) << j;
    EXPECT_EQ(d.parent, skeleton.joints[j].parent) << j;
    EXPECT_EQ(d.end_site, skeleton.joints[j].end_site) << j;
    EXPECT_EQ(d.rest_offset.y, skeleton.joints[j].rest_offset.y) << j;
  }
  toonamp_clip_info info{};
  ASSERT_EQ(toonamp_clip_get_info(c, &info), TOONAMP_OK);
  EXPECT_EQ(info.joint_count, clip.joint_count);
  EXPECT_EQ(info.frame_count, clip.frame_count);
  EXPECT_EQ(info.frame_time, clip.frame_time);
  EXPECT_EQ(info.duration, clip.duration());
}

// A character from the loaded handles and one from the C++ reader's data give the same bits.
void expect_same_character(const toonamp_skeleton* s, const toonamp_clip* c, const Skeleton& skeleton,
                           const Clip& clip) {
  toonamp_character_settings settings = toonamp_default_character_settings();
  settings.exaggerate = 35.f;
  settings.foot_lock = true;
  toonamp_character* character = nullptr;
  ASSERT_EQ(toonamp_character_create(s, c, &settings, &character), TOONAMP_OK) << toonamp_last_error();
  CharacterSettings cpp_settings;
  cpp_settings.exaggerate = 35.f;
  cpp_settings.foot_lock = true;
  Character cpp;
  ASSERT_TRUE(Character::create(skeleton, clip, cpp_settings, cpp).ok());
  std::vector<toonamp_mat4> palette(skeleton.joints.size());
  std::vector<glm::mat4> want(skeleton.joints.size());
  for (int f = 0; f < 90; ++f) {
    ASSERT_EQ(toonamp_character_step(character, 1.f / 60.f), TOONAMP_OK);
    cpp.step(1.f / 60.f);
    std::size_t n = 0;
    ASSERT_EQ(toonamp_character_read_skinning_palette(character, palette.data(), palette.size(), &n), TOONAMP_OK);
    ASSERT_TRUE(cpp.skinning_palette(want).ok());
    ASSERT_EQ(std::memcmp(palette.data(), want.data(), n * sizeof(glm::mat4)), 0) << "frame " << f;
  }
  toonamp_character_destroy(character);
}

TEST(CApiClipLoad, ABvhGivesWhatTheCppReaderReads) {
  for (const std::string& path : {kWalk, kJump}) {
    toonamp_skeleton* s = nullptr;
    toonamp_clip* c = nullptr;
    ASSERT_EQ(toonamp_clip_load(path.c_str(), nullptr, nullptr, &s, &c), TOONAMP_OK) << toonamp_last_error();
    const io::Bvh bvh = toonamp::test::load_bvh(path);
    const Clip clip = to_clip(bvh.skeleton, bvh.curves);
    ASSERT_NO_FATAL_FAILURE(expect_same(s, c, bvh.skeleton, clip));
    EXPECT_GT(bvh.skeleton.size(), 10);
    EXPECT_GT(clip.duration(), 0.5);
    ASSERT_NO_FATAL_FAILURE(expect_same_character(s, c, bvh.skeleton, clip));
    toonamp_clip_destroy(c);
    toonamp_skeleton_destroy(s);
  }
}

TEST(CApiClipLoad, ACharacterLoadsInOneCall) {
  toonamp_character_settings settings = toonamp_default_character_settings();
  settings.exaggerate = 20.f;
  toonamp_character* c = nullptr;
  ASSERT_EQ(toonamp_character_load(kWalk.c_str(), "", nullptr, &settings, &c), TOONAMP_OK) << toonamp_last_error();
  const io::Bvh bvh = toonamp::test::load_bvh(kWalk);
  std::size_t n = 0;
  double duration = 0.0;
  ASSERT_EQ(toonamp_character_joint_count(c, &n), TOONAMP_OK);
  ASSERT_EQ(toonamp_character_duration(c, &duration), TOONAMP_OK);
  EXPECT_EQ(n, std::size_t(bvh.skeleton.size()));
  EXPECT_EQ(duration, (bvh.curves.frame_count - 1) * bvh.curves.frame_time);
  int32_t hips = -1;
  ASSERT_EQ(toonamp_character_find_joint(c, "Hips", &hips), TOONAMP_OK);
  EXPECT_EQ(hips, 0);
  toonamp_character_destroy(c);
}

TEST(CApiClipLoad, AGltfGivesWhatTheCppReaderReadsAtTheChosenRate) {
  for (double rate : {60.0, 24.0}) {
    toonamp_clip_load_settings settings = toonamp_default_clip_load_settings();
    EXPECT_EQ(settings.gltf_frame_rate, 60.0);
    settings.gltf_frame_rate = rate;
    toonamp_skeleton* s = nullptr;
    toonamp_clip* c = nullptr;
    ASSERT_EQ(toonamp_clip_load(kMorphBox.c_str(), "stretch", &settings, &s, &c), TOONAMP_OK) << toonamp_last_error();
    io::GltfOptions options;
    options.frame_rate = rate;
    const io::Gltf gltf = toonamp::test::load_gltf(kMorphBox, options);
    ASSERT_FALSE(gltf.animations.empty());
    ASSERT_NO_FATAL_FAILURE(expect_same(s, c, gltf.skeleton, gltf.animations[0].clip));
    ASSERT_NO_FATAL_FAILURE(expect_same_character(s, c, gltf.skeleton, gltf.animations[0].clip));
    toonamp_clip_destroy(c);
    toonamp_skeleton_destroy(s);
  }
}

TEST(CApiClipLoad, AGltfSkinReadsBackForTheBoundPalette) {
  std::size_t skins = 0;
  ASSERT_EQ(toonamp_gltf_skin_count(kMorphBox.c_str(), &skins), TOONAMP_OK) << toonamp_last_error();
  const io::Gltf gltf = toonamp::test::load_gltf(kMorphBox);
  ASSERT_EQ(skins, gltf.skins.size());
  ASSERT_EQ(skins, 1u);
  std::size_t n = 0;
  EXPECT_EQ(toonamp_gltf_read_skin(kMorphBox.c_str(), 0, nullptr, nullptr, 0, &n), TOONAMP_ERROR_BUFFER_TOO_SMALL);
  const SkinBinding& binding = gltf.skins[0].binding;
  ASSERT_EQ(n, binding.joints.size());
  std::vector<int32_t> joints(n);
  std::vector<toonamp_mat4> inverse(n);
  ASSERT_EQ(toonamp_gltf_read_skin(kMorphBox.c_str(), 0, joints.data(), inverse.data(), n, &n), TOONAMP_OK);
  for (std::size_t k = 0; k < n; ++k) {
    EXPECT_EQ(joints[k], binding.joints[k]);
    EXPECT_EQ(std::memcmp(inverse[k].m, &binding.inverse_bind[k][0][0], sizeof inverse[k].m), 0);
  }
  // The bound palette of a loaded character equals the C++ one.
  toonamp_character* c = nullptr;
  ASSERT_EQ(toonamp_character_load(kMorphBox.c_str(), nullptr, nullptr, nullptr, &c), TOONAMP_OK) << toonamp_last_error();
  Character cpp;
  ASSERT_TRUE(Character::create(gltf.skeleton, gltf.animations[0].clip, CharacterSettings{}, cpp).ok());
  for (int f = 0; f < 30; ++f) {
    ASSERT_EQ(toonamp_character_step(c, 1.f / 30.f), TOONAMP_OK);
    cpp.step(1.f / 30.f);
  }
  std::vector<toonamp_mat4> palette(n);
  std::vector<glm::mat4> want(n);
  ASSERT_EQ(toonamp_character_read_bound_palette(c, joints.data(), inverse.data(), n, palette.data(), n, &n), TOONAMP_OK);
  ASSERT_TRUE(cpp.skinning_palette(binding, want).ok());
  EXPECT_EQ(std::memcmp(palette.data(), want.data(), n * sizeof(glm::mat4)), 0);
  toonamp_character_destroy(c);
  EXPECT_EQ(toonamp_gltf_read_skin(kMorphBox.c_str(), 1, joints.data(), inverse.data(), n, &n), TOONAMP_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(toonamp_last_error()).find("skin = 1 but"), std::string::npos) << toonamp_last_error();
}

// --- failures ---------------------------------------------------------------------------------------

TEST(CApiClipLoad, AMalformedBvhNamesLineAndColumn) {
  // walk.bvh with its 8th line's OFFSET (the spine's) given a word for a number.
  std::string text = read_text(kWalk);
  std::size_t at = 0;
  for (int line = 1; line < 8; ++line) at = text.find('\n', at) + 1;
  const std::size_t offset = text.find("OFFSET", at);
  ASSERT_LT(offset, text.find('\n', at)) << "line 8 of walk.bvh has an OFFSET";
  text.replace(offset + 7, 1, "ten");
  const std::string path = write_temp("broken.bvh", text);
  io::Bvh bvh;
  const Status st = io::read_bvh(path, bvh);
  ASSERT_FALSE(st.ok()) << "the C++ reader refuses it too";
  const std::string cpp_message = st.message();
  EXPECT_EQ(toonamp::test::error_parts(st).line, 8u);
  EXPECT_EQ(toonamp::test::error_parts(st).column, 10u);
  toonamp_skeleton* s = reinterpret_cast<toonamp_skeleton*>(0x1);
  toonamp_clip* c = reinterpret_cast<toonamp_clip*>(0x1);
  EXPECT_EQ(toonamp_clip_load(path.c_str(), nullptr, nullptr, &s, &c), TOONAMP_ERROR_FILE);
  const std::string message = toonamp_last_error();
  EXPECT_EQ(message, "toonamp_clip_load: " + cpp_message);
  // Line 8 is "\t\tOFFSET ten 10 0": the bad number starts at column 10.
  EXPECT_NE(message.find("broken.bvh:8:10: "), std::string::npos) << message;
  EXPECT_EQ(s, reinterpret_cast<toonamp_skeleton*>(0x1)) << "nothing written";
  EXPECT_EQ(c, reinterpret_cast<toonamp_clip*>(0x1));
  toonamp_character* character = reinterpret_cast<toonamp_character*>(0x1);
  EXPECT_EQ(toonamp_character_load(path.c_str(), nullptr, nullptr, nullptr, &character), TOONAMP_ERROR_FILE);
  EXPECT_NE(std::string(toonamp_last_error()).find("toonamp_character_load: "), std::string::npos);
  EXPECT_EQ(character, reinterpret_cast<toonamp_character*>(0x1));
}

TEST(CApiClipLoad, AMalformedGltfNamesLineAndColumn) {
  const std::string path = write_temp("broken.gltf", "{\"asset\":{\"version\":\"2.0\"},\n  \"nodes\":[{\"name\": ]}\n");
  toonamp_skeleton* s = nullptr;
  toonamp_clip* c = nullptr;
  EXPECT_EQ(toonamp_clip_load(path.c_str(), nullptr, nullptr, &s, &c), TOONAMP_ERROR_FILE);
  const std::string message = toonamp_last_error();
  EXPECT_NE(message.find("broken.gltf:2:"), std::string::npos) << message;
  EXPECT_EQ(s, nullptr);
}

TEST(CApiClipLoad, OtherFailuresSayWhat) {
  toonamp_skeleton* s = nullptr;
  toonamp_clip* c = nullptr;
  const std::string missing = write_temp("x.txt", "") + ".nothing.bvh";
  EXPECT_EQ(toonamp_clip_load(missing.c_str(), nullptr, nullptr, &s, &c), TOONAMP_ERROR_FILE);
  EXPECT_NE(std::string(toonamp_last_error()).find(missing), std::string::npos) << toonamp_last_error();
  EXPECT_EQ(toonamp_clip_load("clip.fbx", nullptr, nullptr, &s, &c), TOONAMP_ERROR_INVALID_ARGUMENT);
  EXPECT_STREQ(toonamp_last_error(), "toonamp_clip_load: path 'clip.fbx' is not a .bvh, .gltf or .glb file");
  EXPECT_EQ(toonamp_clip_load(kWalk.c_str(), "run", nullptr, &s, &c), TOONAMP_ERROR_INVALID_ARGUMENT);
  EXPECT_STREQ(toonamp_last_error(), "toonamp_clip_load: animation = 'run', but a BVH file has one clip (pass NULL or \"\")");
  EXPECT_EQ(toonamp_clip_load(kMorphBox.c_str(), "dance", nullptr, &s, &c), TOONAMP_ERROR_NOT_FOUND);
  EXPECT_NE(std::string(toonamp_last_error()).find("has no animation named 'dance' (it has: 'stretch')"), std::string::npos)
      << toonamp_last_error();
  EXPECT_EQ(toonamp_clip_load(nullptr, nullptr, nullptr, &s, &c), TOONAMP_ERROR_INVALID_ARGUMENT);
  EXPECT_STREQ(toonamp_last_error(), "toonamp_clip_load: path is NULL");
  EXPECT_EQ(toonamp_clip_load(kWalk.c_str(), nullptr, nullptr, nullptr, &c), TOONAMP_ERROR_INVALID_ARGUMENT);
  EXPECT_STREQ(toonamp_last_error(), "toonamp_clip_load: skeleton is NULL");
  toonamp_clip_load_settings settings = toonamp_default_clip_load_settings();
  settings.gltf_frame_rate = 0.0;
  EXPECT_EQ(toonamp_clip_load(kMorphBox.c_str(), nullptr, &settings, &s, &c), TOONAMP_ERROR_INVALID_ARGUMENT);
  EXPECT_STREQ(toonamp_last_error(), "toonamp_clip_load: settings.gltf_frame_rate = 0 is out of range [1, 1000]");
  // A BVH of one frame has no motion to play.
  std::string text = read_text(kWalk);
  const std::size_t frames = text.find("Frames:");
  ASSERT_NE(frames, std::string::npos);
  const std::size_t rows = text.find('\n', text.find("Frame Time:")) + 1;
  const std::size_t second = text.find('\n', rows) + 1;
  text = text.substr(0, frames) + "Frames: 1\n" + text.substr(text.find("Frame Time:"), second - text.find("Frame Time:"));
  const std::string one = write_temp("one_frame.bvh", text);
  EXPECT_EQ(toonamp_clip_load(one.c_str(), nullptr, nullptr, &s, &c), TOONAMP_ERROR_FILE) << toonamp_last_error();
  EXPECT_NE(std::string(toonamp_last_error()).find("the clip has 1 frame(s); it needs at least 2"), std::string::npos)
      << toonamp_last_error();
  // A character's settings that do not suit the file's skeleton.
  toonamp_character_settings bad = toonamp_default_character_settings();
  const int32_t joint = 500;
  bad.bone_squash = &joint;
  bad.bone_squash_count = 1;
  toonamp_character* character = nullptr;
  EXPECT_EQ(toonamp_character_load(kWalk.c_str(), nullptr, nullptr, &bad, &character), TOONAMP_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(toonamp_last_error()).find("settings->bone_squash[0] = 500 is out of range"), std::string::npos)
      << toonamp_last_error();
  EXPECT_EQ(character, nullptr);
  EXPECT_EQ(s, nullptr);
  EXPECT_EQ(c, nullptr);
  EXPECT_STREQ(toonamp_result_name(TOONAMP_ERROR_FILE), "TOONAMP_ERROR_FILE");
}

}  // namespace
}  // namespace toonamp::c_test
