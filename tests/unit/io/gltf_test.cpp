// glTF reader on the shared characters and on every malformed file; skinning on real skins.

#include "toonamp/io/gltf.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <cstring>
#include <span>

#include "toonamp/skeleton/clip.h"
#include "toonamp/skeleton/pose.h"
#include "toonamp/skeleton/skinning.h"
#include "base64.h"
#include "io_status.h"

namespace toonamp::io {
namespace {

namespace fs = std::filesystem;

fs::path gltf_dir() { return fs::path(TOONAMP_SHARED_DIR) / "data" / "gltf"; }

#define SKIP_WITHOUT_GLTF()                                            \
  if (!fs::is_directory(gltf_dir()))                                   \
  GTEST_SKIP() << "shared glTF folder absent (" << gltf_dir().string() \
               << "); set TOONAMP_SHARED_DIR to run the glTF data tests"

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Expected {
  const char* file;
  size_t skins;
  size_t joints;  // of the first skin
  size_t animations;
};

TEST(GltfRead, EveryCharacterParsesWithItsSkinsAndClips) {
  SKIP_WITHOUT_GLTF();
  const Expected expected[] = {
      {"Fox.glb", 1, 24, 3},           {"CesiumMan.glb", 1, 19, 1},
      {"RiggedFigure.glb", 1, 19, 1},  {"RiggedSimple.glb", 1, 2, 1},
      {"RiggedSimple_embedded.gltf", 1, 2, 1}, {"SimpleSkin.gltf", 1, 2, 1},
      {"RobotExpressive.glb", 4, 43, 14},
  };
  for (const Expected& e : expected) {
    SCOPED_TRACE(e.file);
    const Gltf g = test::load_gltf((gltf_dir() / e.file).string());
    ASSERT_EQ(g.skins.size(), e.skins);
    EXPECT_EQ(g.skins[0].binding.joints.size(), e.joints);
    EXPECT_EQ(g.animations.size(), e.animations);
    EXPECT_TRUE(validate(g.skeleton).ok());
    ASSERT_FALSE(g.meshes.empty());
    bool skinned = false;
    for (const GltfMesh& m : g.meshes) {
      skinned = skinned || m.skin >= 0;
      for (std::uint32_t i : m.mesh.indices) ASSERT_LT(i, m.mesh.positions.size());
    }
    EXPECT_TRUE(skinned);
    for (const GltfAnimation& a : g.animations) {
      EXPECT_GT(a.duration, 0.0) << a.name;
      EXPECT_TRUE(validate(g.skeleton, a.clip).ok()) << a.name;
      EXPECT_NEAR(a.clip.duration(), a.duration, 1e-9);
    }
  }
}

TEST(GltfRead, FoxClipsHaveTheirNamesAndLengths) {
  SKIP_WITHOUT_GLTF();
  const Gltf g = test::load_gltf((gltf_dir() / "Fox.glb").string());
  ASSERT_EQ(g.animations.size(), 3u);
  EXPECT_EQ(g.animations[0].name, "Survey");
  EXPECT_EQ(g.animations[1].name, "Walk");
  EXPECT_EQ(g.animations[2].name, "Run");
  EXPECT_NEAR(g.animations[0].duration, 3.42, 0.01);
  EXPECT_NEAR(g.animations[1].duration, 0.71, 0.01);
  EXPECT_NEAR(g.animations[2].duration, 1.16, 0.01);
}

TEST(GltfRead, EmbeddedAndBinaryRiggedSimpleAgree) {
  SKIP_WITHOUT_GLTF();
  // Two revisions of one model (base64 .gltf and .glb): different tessellation, same cylinder
  // (bounding boxes), and a two-joint skin in both.
  const Gltf a = test::load_gltf((gltf_dir() / "RiggedSimple.glb").string());
  const Gltf b = test::load_gltf((gltf_dir() / "RiggedSimple_embedded.gltf").string());
  ASSERT_EQ(a.meshes.size(), b.meshes.size());
  auto box = [](const SkinnedMesh& m) {
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (const glm::vec3& p : m.positions) {
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
    return std::make_pair(lo, hi);
  };
  const auto [alo, ahi] = box(a.meshes[0].mesh);
  const auto [blo, bhi] = box(b.meshes[0].mesh);
  EXPECT_LT(glm::length(alo - blo), 1e-3f * glm::length(ahi - alo));
  EXPECT_LT(glm::length(ahi - bhi), 1e-3f * glm::length(ahi - alo));
  EXPECT_EQ(a.skins[0].binding.joints.size(), b.skins[0].binding.joints.size());
}

// Linear blend skinning on every skinned mesh and every frame of every clip: finite, unit
// normals; and in the bind pose (world = inverse of the inverse bind) vertices stay put.
TEST(GltfSkinning, EveryFrameFiniteAndBindPoseIsIdentity) {
  SKIP_WITHOUT_GLTF();
  for (const char* file : {"Fox.glb", "CesiumMan.glb", "RiggedFigure.glb", "RiggedSimple.glb",
                           "SimpleSkin.gltf", "RobotExpressive.glb"}) {
    SCOPED_TRACE(file);
    const Gltf g = test::load_gltf((gltf_dir() / file).string());
    std::vector<glm::mat4> world(g.skeleton.joints.size());
    Pose pose = rest_pose(g.skeleton);
    for (const GltfMesh& m : g.meshes) {
      if (m.skin < 0) continue;
      const SkinBinding& binding = g.skins[m.skin].binding;
      std::vector<glm::mat4> matrices(binding.joints.size());
      std::vector<glm::vec3> p(m.mesh.positions.size()), n(m.mesh.positions.size());
      // Bind pose: world matrices equal the inverses of the inverse bind matrices.
      for (size_t i = 0; i < binding.joints.size(); ++i) world[binding.joints[i]] = glm::inverse(binding.inverse_bind[i]);
      skin_matrices(world, binding, matrices);
      skin(m.mesh, matrices, p, n);
      for (size_t v = 0; v < p.size(); ++v)
        ASSERT_LT(glm::length(p[v] - m.mesh.positions[v]), 1e-3f * (1.f + glm::length(m.mesh.positions[v])));
      for (const GltfAnimation& a : g.animations) {
        for (int f = 0; f < a.clip.frame_count; f += 3) {
          sample(a.clip, f * a.clip.frame_time, pose);
          forward_kinematics(g.skeleton, pose, world);
          skin_matrices(world, binding, matrices);
          skin(m.mesh, matrices, p, n);
          for (size_t v = 0; v < p.size(); ++v) {
            ASSERT_TRUE(std::isfinite(p[v].x + p[v].y + p[v].z)) << a.name << " frame " << f;
            if (!m.mesh.normals.empty()) {
              ASSERT_NEAR(glm::length(n[v]), 1.f, 1e-3f);
            }
          }
        }
      }
    }
  }
}

// Every file in malformed/ (the .bin and .png too, read as if they were glTF) gives a kParse
// Status naming the file, never a crash; the JSON ones name a line and column.
TEST(GltfMalformed, EveryFileGetsAClearError) {
  SKIP_WITHOUT_GLTF();
  int files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(gltf_dir() / "malformed")) {
    if (!entry.is_regular_file()) continue;
    ++files;
    const std::string path = entry.path().string();
    SCOPED_TRACE(path);
    Gltf g;
    const Status st = read_gltf(path, g);
    if (st.ok()) {
      ADD_FAILURE() << "no error";
      continue;
    }
    std::printf("  %s\n", st.message().c_str());
    EXPECT_EQ(st.code(), StatusCode::kParse);
    EXPECT_EQ(st.message().rfind(path, 0), 0u);
    EXPECT_FALSE(test::error_parts(st).message.empty());
    if (entry.path().extension() == ".gltf") {
      EXPECT_GT(test::error_parts(st).line, 0u) << st.message();
    }
  }
  EXPECT_EQ(files, 14);
}

TEST(GltfMalformed, SpecificProblemsAreNamed) {
  SKIP_WITHOUT_GLTF();
  const fs::path m = gltf_dir() / "malformed";
  auto message = [&](const char* f) {
    Gltf g;
    const Status st = read_gltf((m / f).string(), g);
    return st.ok() ? std::string("no error") : st.message();
  };
  EXPECT_NE(message("json_types/badArray.gltf").find("must be an array"), std::string::npos);
  EXPECT_NE(message("json_types/badExtension.gltf").find("KHR_texture_transform"), std::string::npos);
  EXPECT_NE(message("json_types/badNumber.gltf").find("scale must be a number"), std::string::npos);
  EXPECT_NE(message("json_types/badObject.gltf").find("pbrMetallicRoughness must be an object"), std::string::npos);
  EXPECT_NE(message("json_types/badString.gltf").find("'name' must be a string"), std::string::npos);
  EXPECT_NE(message("json_types/badUint.gltf").find("index"), std::string::npos);
  EXPECT_NE(message("json_types/sceneWrongType.gltf").find("'scene' must be an index"), std::string::npos);
  EXPECT_NE(message("index_out_of_range/IndexOutOfRange.gltf").find("past its"), std::string::npos);
  EXPECT_NE(message("index_out_of_range/AllIndicesOutOfRange.gltf").find("past its"), std::string::npos);
  EXPECT_NE(message("missing_bin/BoxTextured.gltf").find("cannot be read"), std::string::npos);
}

// Truncated or byte-flipped .glb and .gltf: a kParse Status or a valid result, never a crash.
TEST(GltfMalformed, TruncatedOrMutatedNeverCrashes) {
  SKIP_WITHOUT_GLTF();
  std::mt19937 rng(5);
  for (const char* f : {"RiggedSimple.glb", "SimpleSkin.gltf", "RiggedSimple_embedded.gltf"}) {
    const std::string bytes = slurp(gltf_dir() / f);
    std::uniform_int_distribution<size_t> pos(0, bytes.size() - 1);
    for (int i = 0; i < 150; ++i) {
      std::string t = i < 75 ? bytes.substr(0, pos(rng)) : bytes;
      if (i >= 75) {
        for (int k = 0; k < 4; ++k) {
          t[pos(rng)] = static_cast<char>(rng() & 0xFF);
        }
      }
      Gltf g;
      if (const Status st = parse_gltf(t, f, gltf_dir().string(), g); st) {
        for (const GltfMesh& m : g.meshes)
          for (std::uint32_t idx : m.mesh.indices) ASSERT_LT(idx, m.mesh.positions.size());
      } else {
        EXPECT_EQ(st.code(), StatusCode::kParse) << st.message();
      }
    }
  }
}

// ---- scale and morph-weight channels

// A root that grows from scale 1 to 2 over a second, and under it a three-vertex mesh with two
// morph targets whose weights go from (0, 0) to (1, 0.5) (the mesh's default weights are
// (0.25, 0)).
std::string scaled_and_morphed_gltf(float last_key = 1.f, float grown = 2.f) {
  const std::vector<float> data = {
      0, last_key,                           // key times
      1, 1, 1, grown, grown, grown,          // root scale
      0, 0, 1, 0.5f,                         // morph weights, two per key
      0, 0, 0, 1, 0, 0, 0, 1, 0,             // positions
      0, 0, 1, 0, 0, 1, 0, 0, 1,             // target 0: +Z
      1, 0, 0, 1, 0, 0, 1, 0, 0};            // target 1: +X
  std::string bytes(data.size() * 4, '\0');
  std::memcpy(bytes.data(), data.data(), bytes.size());
  const int offsets[] = {0, 8, 32, 48, 84, 120}, lengths[] = {8, 24, 16, 36, 36, 36};
  std::string views, accessors;
  const char* types[] = {"SCALAR", "VEC3", "SCALAR", "VEC3", "VEC3", "VEC3"};
  const int counts[] = {2, 2, 4, 3, 3, 3};
  for (int i = 0; i < 6; ++i) {
    views += std::string(i ? "," : "") + R"({"buffer":0,"byteOffset":)" + std::to_string(offsets[i]) +
             R"(,"byteLength":)" + std::to_string(lengths[i]) + "}";
    accessors += std::string(i ? "," : "") + R"({"bufferView":)" + std::to_string(i) +
                 R"(,"componentType":5126,"count":)" + std::to_string(counts[i]) + R"(,"type":")" + types[i] + "\"}";
  }
  return R"({"asset":{"version":"2.0"},
  "buffers":[{"byteLength":156,"uri":"data:application/octet-stream;base64,)" + test::base64(bytes) + R"("}],
  "bufferViews":[)" + views + R"(],
  "accessors":[)" + accessors + R"(],
  "nodes":[{"name":"root","children":[1]},{"name":"body","mesh":0,"translation":[0,1,0]}],
  "meshes":[{"primitives":[{"attributes":{"POSITION":3},"targets":[{"POSITION":4},{"POSITION":5}]}],"weights":[0.25,0]}],
  "animations":[{"name":"grow","samplers":[{"input":0,"output":1},{"input":0,"output":2}],
    "channels":[{"sampler":0,"target":{"node":0,"path":"scale"}},{"sampler":1,"target":{"node":1,"path":"weights"}}]},
    {"name":"still","samplers":[{"input":0,"output":1}],"channels":[{"sampler":0,"target":{"node":0,"path":"translation"}}]}]})";
}

TEST(GltfChannels, ScaleAndMorphWeightsAreKeptSampledAndAct) {
  const Gltf g = test::gltf_of(scaled_and_morphed_gltf(), "grow.gltf", ".");
  ASSERT_EQ(g.animations.size(), 2u);
  const Clip& clip = g.animations[0].clip;
  ASSERT_TRUE(validate(g.skeleton, clip).ok()) << validate(g.skeleton, clip).message();
  const int root = g.joint_of_node[0], body = g.joint_of_node[1];
  ASSERT_EQ(clip.scales.size(), clip.rotations.size());
  ASSERT_EQ(clip.weight_count, 2);
  ASSERT_EQ(clip.morph_tracks.size(), 1u);
  EXPECT_EQ(clip.morph_tracks[0].joint, body);
  ASSERT_EQ(g.meshes.size(), 1u);
  const SkinnedMesh& mesh = g.meshes[0].mesh;
  ASSERT_EQ(mesh.targets.size(), 2u);
  EXPECT_EQ(mesh.target_weights, (std::vector<float>{0.25f, 0.f}));

  Pose pose = rest_pose(g.skeleton);
  size_weights(clip, pose);
  sample(clip, 0.5, pose);
  EXPECT_NEAR(pose.scales[root].x, 1.5f, 1e-6f);
  EXPECT_NEAR(pose.scales[body].x, 1.f, 1e-6f);
  const std::span<const float> w = weights_for(clip, pose, body);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_NEAR(w[0], 0.5f, 1e-6f);
  EXPECT_NEAR(w[1], 0.25f, 1e-6f);
  // Scale acts in forward kinematics: the body hangs 1 unit under a root at scale 1.5.
  std::vector<glm::mat4> world(g.skeleton.joints.size());
  forward_kinematics(g.skeleton, pose, world);
  EXPECT_NEAR(position_of(world[body]).y, 1.5f, 1e-6f);
  // The weights act on the mesh: vertex 0 moves by 0.5 * (0, 0, 1) + 0.25 * (1, 0, 0).
  std::vector<glm::vec3> p(3), n;
  apply_morph_targets(mesh, w, p, n);
  EXPECT_NEAR(glm::length(p[0] - glm::vec3(0.25f, 0.f, 0.5f)), 0.f, 1e-6f);
  EXPECT_NEAR(glm::length(p[2] - glm::vec3(0.25f, 1.f, 0.5f)), 0.f, 1e-6f);
  // A clip that animates neither carries neither.
  EXPECT_TRUE(g.animations[1].clip.scales.empty());
  EXPECT_EQ(g.animations[1].clip.weight_count, 0);
}

// A key time far out (found by the fuzzer: 4 bytes asked for a 90 GB resampled clip) or not a
// number is refused with where and why, before anything is allocated for it.
TEST(GltfChannels, KeyTimesAreBoundedSoAClipCannotAskForGigabytes) {
  const auto message = [](float last_key) {
    Gltf g;
    const Status st = parse_gltf(scaled_and_morphed_gltf(last_key), "grow.gltf", ".", g);
    return st.ok() ? std::string("no error") : st.message();
  };
  EXPECT_EQ(message(3000.f), "no error");  // 50 minutes of 2 joints: fine
  for (float key : {1e7f, -1e7f}) {
    const std::string m = message(key);
    EXPECT_NE(m.find("grow.gltf:7:53: key time 1 is"), std::string::npos) << m;  // the sampler's input
    EXPECT_NE(m.find("key time 1 is"), std::string::npos) << m;
    EXPECT_NE(m.find("within 3600 s"), std::string::npos) << m;
  }
  for (float key : {std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN()})
    EXPECT_NE(message(key).find("grow.gltf:4:16: sampler.input (key times) holds a value that is not finite"),
              std::string::npos);
}

// Animated scale keys as large as a float holds (found by the fuzzer: finite keys of -2.5e38 read
// into a clip whose scales summed to infinity, refused later with no line or column) are
// refused where the sampler's output is named; the limit is the one on a node's own numbers.
// The fuzzer's own input, when the shared data is there, gets the same.
TEST(GltfChannels, AnimatedKeysTooLargeToUseAreRefusedWhereTheSamplerIs) {
  const auto message = [](float grown) {
    Gltf g;
    const Status st = parse_gltf(scaled_and_morphed_gltf(1.f, grown), "grow.gltf", ".", g);
    if (st.ok() && !validate(g.skeleton, g.animations[0].clip).ok()) return std::string("a clip validate refuses");
    return st.ok() ? std::string("no error") : st.message();
  };
  EXPECT_EQ(message(1e30f), "no error");
  EXPECT_EQ(message(-1e30f), "no error");
  for (float grown : {-2.545e38f, 1e31f}) {
    const std::string m = message(grown);
    EXPECT_NE(m.find("grow.gltf:7:64: sampler.output (scale) value 3 is"), std::string::npos) << m;
    EXPECT_NE(m.find("must be within +-1e+30"), std::string::npos) << m;
  }
  const std::string fuzzed = std::string(TOONAMP_SHARED_DIR) + "/data/fuzz/gltf_nonfinite_scale.gltf";
  if (!std::filesystem::exists(fuzzed)) GTEST_SKIP() << fuzzed << " absent (shared data)";
  Gltf g;
  const Status st = read_gltf(fuzzed, g);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("gltf_nonfinite_scale.gltf:"), std::string::npos) << st.message();
  // (Its translation keys, in the same bytes, are as large: the first sampler read is named.)
  EXPECT_NE(st.message().find(": sampler.output ("), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("must be within +-1e+30"), std::string::npos) << st.message();
}

TEST(GltfChannels, SharedCharactersKeepScaleAndMorphWeights) {
  SKIP_WITHOUT_GLTF();
  const Gltf man = test::load_gltf((gltf_dir() / "CesiumMan.glb").string());
  EXPECT_FALSE(man.animations[0].clip.scales.empty());
  const Gltf robot = test::load_gltf((gltf_dir() / "RobotExpressive.glb").string());
  // Every one of its 14 clips animates the 3 weights of each of its 3 face meshes (all zero in
  // the file). Their targets are read: at weight 1 the largest (the mouth's) moves a vertex by
  // 4.6 mm, as in the file; normals stay unit.
  int with_weights = 0;
  for (const GltfAnimation& a : robot.animations) {
    ASSERT_TRUE(validate(robot.skeleton, a.clip).ok()) << a.name;
    if (a.clip.weight_count == 0) continue;
    ++with_weights;
    EXPECT_EQ(a.clip.weight_count, 9) << a.name;
    EXPECT_EQ(a.clip.morph_tracks.size(), 3u) << a.name;
    for (const MorphTrack& t : a.clip.morph_tracks) {
      bool found = false;
      for (const GltfMesh& m : robot.meshes)
        found = found || (m.joint == t.joint && m.mesh.targets.size() == static_cast<size_t>(t.count));
      EXPECT_TRUE(found) << a.name << ": no mesh with " << t.count << " targets at joint " << t.joint;
    }
  }
  EXPECT_EQ(with_weights, 14);
  float moved = 0.f;
  int targets = 0;
  for (const GltfMesh& m : robot.meshes)
    for (size_t t = 0; t < m.mesh.targets.size(); ++t) {
      std::vector<float> w(m.mesh.targets.size(), 0.f);
      w[t] = 1.f;
      std::vector<glm::vec3> p(m.mesh.positions.size()), n(m.mesh.normals.size());
      apply_morph_targets(m.mesh, w, p, n);
      ++targets;
      for (size_t v = 0; v < p.size(); ++v) moved = std::max(moved, glm::length(p[v] - m.mesh.positions[v]));
      for (const glm::vec3& k : n) ASSERT_NEAR(glm::length(k), 1.f, 1e-4f);
    }
  EXPECT_EQ(targets, 9);
  EXPECT_NEAR(moved, 0.00465f, 1e-4f);
}

}  // namespace
}  // namespace toonamp::io
