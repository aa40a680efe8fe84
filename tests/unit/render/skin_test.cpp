// GPU linear blend skinning (render/skinned.h) against the CPU reference toonamp::skin(): the
// silhouette the GPU draws is the one the CPU-skinned triangles cover, pixel for pixel but for
// the edge rule, for a generated cartoon body and for CesiumMan (four influences per vertex,
// when the shared data is there). Morph targets: a glTF authored here whose clip animates a
// blend shape is drawn morphed (the silhouette of apply_morph_targets + skin), drawn as before
// at weight 0, and follows the amplified clip's time. Also: depth testing among meshes, meshes
// under strokes and over sprites, the camera, bad meshes refused.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "../plugin/support/counting_allocator.h"
#include "render_test_util.h"
#include "base64.h"
#include "toonamp/io/gltf.h"
#include "toonamp/render/error.h"
#include "toonamp/render/skinned_character.h"
#include "toonamp/render/stroke_renderer.h"
#include "toonamp/scene/clip.h"
#include "toonamp/skeleton/clip.h"
#include "toonamp/skeleton/time_shift.h"
#include "io_status.h"

namespace toonamp::render {
namespace {

using test::test_device;

class SkinTest : public ::testing::Test {
 protected:
  void TearDown() override { EXPECT_EQ(test_device().validation_messages(), 0u); }
};

// Pixels whose centre some CPU-skinned triangle covers, projected by the camera. `unsure`
// marks pixel centres within 0.02 px of a covering triangle's edge (the GPU's tie rule).
struct Mask {
  std::vector<std::uint8_t> covered, unsure;
};

// `binds` (when given): each model's bind pose to skin instead of its mesh's (a morphed one).
Mask cpu_mask(const SkinnedCharacter& character, const Camera& camera, std::uint32_t w, std::uint32_t h,
              std::span<const std::vector<glm::mat4>> palettes, std::span<const std::vector<glm::vec3>> binds = {}) {
  Mask m{std::vector<std::uint8_t>(std::size_t(w) * h, 0), std::vector<std::uint8_t>(std::size_t(w) * h, 0)};
  for (std::size_t k = 0; k < character.models().size(); ++k) {
    const SkinnedMesh& mesh = character.models()[k].mesh;
    std::vector<glm::vec3> skinned(mesh.positions.size());
    skin(mesh, binds.empty() ? std::span<const glm::vec3>(mesh.positions) : std::span<const glm::vec3>(binds[k]), {},
         palettes[k], skinned, {});
    std::vector<glm::vec2> px(skinned.size());
    for (std::size_t i = 0; i < skinned.size(); ++i) px[i] = glm::vec2(camera.project(skinned[i]));
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
      const glm::vec2 a = px[mesh.indices[t]], b = px[mesh.indices[t + 1]], c = px[mesh.indices[t + 2]];
      const float area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
      if (std::fabs(area) < 1e-9f) continue;
      const int x0 = std::max(0, int(std::floor(std::min({a.x, b.x, c.x})))),
                x1 = std::min(int(w) - 1, int(std::ceil(std::max({a.x, b.x, c.x}))));
      const int y0 = std::max(0, int(std::floor(std::min({a.y, b.y, c.y})))),
                y1 = std::min(int(h) - 1, int(std::ceil(std::max({a.y, b.y, c.y}))));
      const glm::vec2 e[3][2] = {{b, c}, {c, a}, {a, b}};
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          const glm::vec2 p{float(x) + 0.5f, float(y) + 0.5f};
          float nearest = 1e30f;
          bool inside = true;
          for (const auto& [p0, p1] : e) {
            // Signed distance to the edge line, positive inside.
            const glm::vec2 d = p1 - p0;
            const float s = ((d.x) * (p.y - p0.y) - (d.y) * (p.x - p0.x)) * (area > 0 ? 1.f : -1.f) / glm::length(d);
            nearest = std::min(nearest, s);
            inside = inside && s >= -0.02f;
          }
          if (!inside) continue;
          const std::size_t i = std::size_t(y) * w + x;
          if (nearest >= 0.02f) m.covered[i] = 1;
          else m.unsure[i] = 1;
        }
    }
  }
  return m;
}

// GPU pixels that are not the (white) background, against the CPU mask: how many sure pixels
// disagree. The mesh is drawn red, so green tells them apart however it is shaded.
struct Agreement {
  int covered = 0, disagree = 0;
};
Agreement compare(const Image& img, const Mask& m) {
  Agreement a;
  for (std::size_t i = 0; i < m.covered.size(); ++i) {
    const bool gpu = img.rgba[i * 4 + 1] != 255;
    if (m.covered[i]) ++a.covered;
    if (m.unsure[i] && !m.covered[i]) continue;
    if (gpu != bool(m.covered[i])) ++a.disagree;
  }
  return a;
}

// A three-bone arm standing on a root, with an End Site.
Skeleton arm() {
  Skeleton s;
  s.joints.push_back({"root", -1, {0.f, 0.f, 0.f}});
  s.joints.push_back({"shoulder", 0, {0.f, 0.4f, 0.f}});
  s.joints.push_back({"elbow", 1, {0.f, 1.f, 0.f}});
  s.joints.push_back({"wrist", 2, {0.f, 0.9f, 0.f}});
  Joint end{"end", 3, {0.f, 0.5f, 0.f}};
  end.end_site = true;
  s.joints.push_back(end);
  return s;
}

Frame white(std::uint32_t w, std::uint32_t h) {
  Frame f;
  f.width = w;
  f.height = h;
  f.background = {1.f, 1.f, 1.f, 1.f};
  return f;
}

// Renders `character` in its current pose, flat red, and checks its silhouette against the CPU
// skinning of the same pose -- and that the CPU skinning of another pose would not pass.
void expect_gpu_matches_cpu(SkinnedCharacter& character, const Pose& pose, const Pose& other) {
  character.set_pose(pose);
  Bounds b;
  character.add_to(b);
  const std::uint32_t W = 240, H = 200;
  MeshScene scene;
  scene.camera = side_view(b, W, H, {.elevation = 15.f});
  std::vector<SkinnedDraw> draws(character.draws().begin(), character.draws().end());
  for (SkinnedDraw& d : draws) {
    d.base_color = {1.f, 0.f, 0.f, 1.f};
    d.texture = nullptr;
  }
  scene.meshes = draws;
  StrokeRenderer r(test_device());
  const Image img = r.render(white(W, H), {}, scene, {});
  // The palettes of this pose and of the other one.
  std::vector<std::vector<glm::mat4>> palettes(character.models().size()), other_palettes(palettes.size());
  for (std::size_t k = 0; k < palettes.size(); ++k) model_palette(character.models()[k], character.world(), palettes[k]);
  const Mask mask = cpu_mask(character, scene.camera, W, H, palettes);
  const Agreement same = compare(img, mask);
  character.set_pose(other);
  for (std::size_t k = 0; k < palettes.size(); ++k)
    model_palette(character.models()[k], character.world(), other_palettes[k]);
  const Agreement wrong = compare(img, cpu_mask(character, scene.camera, W, H, other_palettes));
  ::testing::Test::RecordProperty("covered_pixels", same.covered);
  ::testing::Test::RecordProperty("gpu_cpu_disagree", same.disagree);
  ::testing::Test::RecordProperty("other_pose_disagree", wrong.disagree);
  ASSERT_GT(same.covered, 2000) << "the character should fill a good part of the frame";
  EXPECT_LE(same.disagree, 2) << "GPU and CPU skinning differ on " << same.disagree << " of " << same.covered
                              << " pixels";
  EXPECT_GT(wrong.disagree, same.covered / 20) << "the test must see a different pose";
}

TEST_F(SkinTest, GpuSkinningMatchesTheCpuReferenceOnACartoonBody) {
  SkinnedCharacter character(arm(), {cartoon_body(arm(), 0)});
  ASSERT_EQ(character.models().size(), 1u);
  EXPECT_GT(character.models()[0].mesh.positions.size(), 100u);
  Pose pose = rest_pose(character.skeleton());
  pose.rotations[0] = glm::angleAxis(0.4f, glm::vec3(0.f, 1.f, 0.f));
  pose.translations[0] = {0.3f, 0.1f, -0.2f};
  pose.rotations[1] = glm::angleAxis(1.0f, glm::vec3(0.f, 0.f, 1.f));
  pose.rotations[2] = glm::angleAxis(-1.3f, glm::vec3(0.f, 0.f, 1.f));
  pose.rotations[3] = glm::angleAxis(0.7f, glm::normalize(glm::vec3(1.f, 0.f, 1.f)));
  expect_gpu_matches_cpu(character, pose, rest_pose(character.skeleton()));
}

TEST_F(SkinTest, GpuSkinningMatchesTheCpuReferenceOnCesiumMan) {
  const auto path = std::filesystem::path(TOONAMP_SHARED_DIR) / "data/gltf/CesiumMan.glb";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent (TOONAMP_SHARED_DIR): skipped";
  const io::Gltf gltf = toonamp::test::load_gltf(path.string());
  ASSERT_FALSE(gltf.animations.empty());
  SkinnedCharacter character(gltf.skeleton, read_gltf_models(path.string(), gltf));
  // Four influences are used somewhere.
  int four = 0;
  for (const glm::vec4& w : character.models()[0].mesh.weights) four += w.w > 0.f;
  EXPECT_GT(four, 0);
  Pose pose = rest_pose(character.skeleton()), other = pose;
  sample(gltf.animations[0].clip, 0.6, pose);
  sample(gltf.animations[0].clip, 0.0, other);
  expect_gpu_matches_cpu(character, pose, other);
}

// ---- morph targets

// The head's rest rotation (30 degrees about +Z) and the blend shape's offset of the box's top.
constexpr float kHeadTurn = 0.5235988f;
const glm::vec3 kStretch{0.6f, 0.8f, 0.f};

// A box 0.6 wide and 1.5 tall skinned to two joints: its bottom to "hips" (at the origin), its
// top to "head" (at y = 1, turned 30 degrees about +Z, so the skinned top leans). One morph
// target moves the four top vertices by kStretch in bind space. The clip "stretch" (1 s, 5 keys)
// bobs the hips up and down (extremes for a time shift) and, when `animate_weights`, takes the
// weight from 0 to 1 linearly; the mesh's default weight is `default_weight`.
std::string morphing_box_gltf(bool animate_weights, float default_weight) {
  std::string bin;
  auto put = [&bin](const void* p, std::size_t n) { bin.append(static_cast<const char*>(p), n); };
  struct View {
    std::size_t offset, length;
  };
  std::vector<View> views;
  auto floats = [&](std::initializer_list<float> f) {
    views.push_back({bin.size(), f.size() * 4});
    for (float v : f) put(&v, 4);
  };
  std::vector<float> pos, target;
  std::vector<std::uint16_t> joints;
  std::vector<float> weights;
  for (int v = 0; v < 8; ++v) {  // v = x | y << 1 | z << 2
    const bool top = (v & 2) != 0;
    pos.insert(pos.end(), {(v & 1) ? 0.3f : -0.3f, top ? 1.5f : 0.f, (v & 4) ? 0.3f : -0.3f});
    const glm::vec3 d = top ? kStretch : glm::vec3(0.f);
    target.insert(target.end(), {d.x, d.y, d.z});
    joints.insert(joints.end(), {std::uint16_t(top ? 1 : 0), 0, 0, 0});
    weights.insert(weights.end(), {1.f, 0.f, 0.f, 0.f});
  }
  const std::uint32_t indices[36] = {0, 2, 6, 0, 6, 4, 1, 5, 7, 1, 7, 3, 0, 4, 5, 0, 5, 1,
                                     2, 3, 7, 2, 7, 6, 0, 1, 3, 0, 3, 2, 4, 6, 7, 4, 7, 5};
  auto block = [&](const void* p, std::size_t n) {
    views.push_back({bin.size(), n});
    put(p, n);
  };
  block(pos.data(), pos.size() * 4);              // 0 POSITION
  block(joints.data(), joints.size() * 2);        // 1 JOINTS_0
  block(weights.data(), weights.size() * 4);      // 2 WEIGHTS_0
  block(indices, sizeof indices);                 // 3 indices
  block(target.data(), target.size() * 4);        // 4 target POSITION
  glm::mat4 ib[2] = {glm::mat4(1.f), glm::mat4(1.f)};
  ib[1][3] = glm::vec4(0.f, -1.f, 0.f, 1.f);      // the head is bound at y = 1
  block(ib, sizeof ib);                           // 5 inverse bind matrices
  floats({0.f, 0.25f, 0.5f, 0.75f, 1.f});         // 6 key times
  floats({0.f, 0.25f, 0.5f, 0.75f, 1.f});         // 7 morph weight per key
  floats({0, 0, 0, 0, 2.f, 0, 0, 0, 0, 0, 2.f, 0, 0, 0, 0});  // 8 hips translation per key (2 > the extremes' prominence)
  struct Accessor {
    int view, component, count;
    const char* type;
  };
  const Accessor accessors[] = {{0, 5126, 8, "VEC3"},  {1, 5123, 8, "VEC4"},   {2, 5126, 8, "VEC4"},
                                {3, 5125, 36, "SCALAR"}, {4, 5126, 8, "VEC3"}, {5, 5126, 2, "MAT4"},
                                {6, 5126, 5, "SCALAR"},  {7, 5126, 5, "SCALAR"}, {8, 5126, 5, "VEC3"}};
  std::string v, a;
  for (std::size_t i = 0; i < views.size(); ++i)
    v += std::string(i ? "," : "") + R"({"buffer":0,"byteOffset":)" + std::to_string(views[i].offset) +
         R"(,"byteLength":)" + std::to_string(views[i].length) + "}";
  for (std::size_t i = 0; i < std::size(accessors); ++i)
    a += std::string(i ? "," : "") + R"({"bufferView":)" + std::to_string(accessors[i].view) +
         R"(,"componentType":)" + std::to_string(accessors[i].component) + R"(,"count":)" +
         std::to_string(accessors[i].count) + R"(,"type":")" + accessors[i].type + "\"}";
  const std::string weight_channel = animate_weights ? R"(,{"sampler":1,"target":{"node":2,"path":"weights"}})" : "";
  return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0,2]}],
  "buffers":[{"byteLength":)" + std::to_string(bin.size()) + R"(,"uri":"data:application/octet-stream;base64,)" +
         toonamp::test::base64(bin) + R"("}],
  "bufferViews":[)" + v + R"(],
  "accessors":[)" + a + R"(],
  "nodes":[{"name":"hips","children":[1]},
           {"name":"head","translation":[0,1,0],"rotation":[0,0,)" + std::to_string(std::sin(kHeadTurn / 2)) + "," +
         std::to_string(std::cos(kHeadTurn / 2)) + R"(]},
           {"name":"box","mesh":0,"skin":0}],
  "skins":[{"joints":[0,1],"inverseBindMatrices":5}],
  "meshes":[{"primitives":[{"attributes":{"POSITION":0,"JOINTS_0":1,"WEIGHTS_0":2},"indices":3,
             "targets":[{"POSITION":4}]}],"weights":[)" + std::to_string(default_weight) + R"(]}],
  "animations":[{"name":"stretch","samplers":[{"input":6,"output":8},{"input":6,"output":7}],
    "channels":[{"sampler":0,"target":{"node":0,"path":"translation"}})" + weight_channel + "]}]}";
}

// The glTF above as a file (read_gltf_models and load_clip read files).
std::string write_morphing_box(const std::string& name, bool animate_weights, float default_weight) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path, std::ios::binary) << morphing_box_gltf(animate_weights, default_weight);
  return path.string();
}

// The character's draws, flat red, through `camera`.
Image render_red(const SkinnedCharacter& character, const Camera& camera, std::uint32_t w, std::uint32_t h) {
  std::vector<SkinnedDraw> draws(character.draws().begin(), character.draws().end());
  for (SkinnedDraw& d : draws) {
    d.base_color = {1.f, 0.f, 0.f, 1.f};
    d.texture = nullptr;
  }
  StrokeRenderer r(test_device());
  return r.render(white(w, h), {}, MeshScene{camera, draws}, {});
}

// The CPU reference of a posed character: each model's bind pose morphed by `weights` (one
// span per model) and its palette.
struct Reference {
  std::vector<std::vector<glm::vec3>> binds;
  std::vector<std::vector<glm::mat4>> palettes;
  Bounds bounds;
};
Reference reference(const SkinnedCharacter& character, std::span<const std::span<const float>> weights) {
  Reference r;
  for (std::size_t k = 0; k < character.models().size(); ++k) {
    const SkinnedModel& m = character.models()[k];
    std::vector<glm::vec3> p(m.mesh.positions.size()), n(m.mesh.normals.size()), skinned(p.size());
    apply_morph_targets(m.mesh, weights[k], p, n);
    r.palettes.emplace_back();
    model_palette(m, character.world(), r.palettes.back());
    skin(m.mesh, p, {}, r.palettes.back(), skinned, {});
    for (const glm::vec3& q : skinned) r.bounds.add(q);
    r.binds.push_back(std::move(p));
  }
  return r;
}

TEST_F(SkinTest, MorphTargetsTheClipAnimatesAreDrawnAsTheCpuMorphsAndSkinsThem) {
  const std::string path = write_morphing_box("toonamp_morph_box.gltf", true, 0.f);
  // The CLI's test (tests/cli/clip.sh) draws the same file.
  std::ifstream fixture(std::string(TOONAMP_SOURCE_DIR) + "/tests/fixtures/gltf/morph_box.gltf", std::ios::binary);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(fixture), {}), morphing_box_gltf(true, 0.f))
      << "tests/fixtures/gltf/morph_box.gltf is not morphing_box_gltf(true, 0): write it again";
  const io::Gltf g = toonamp::test::load_gltf(path);
  ASSERT_EQ(g.animations.size(), 1u);
  const Clip& clip = g.animations[0].clip;
  ASSERT_EQ(clip.morph_tracks.size(), 1u);
  SkinnedCharacter character(g.skeleton, read_gltf_models(path, g), clip.morph_tracks);
  ASSERT_EQ(character.models().size(), 1u);
  const SkinnedModel& model = character.models()[0];
  ASSERT_EQ(model.mesh.targets.size(), 1u);
  EXPECT_EQ(model.node, clip.morph_tracks[0].joint);
  // The same box without its blend shape: what was drawn before morph targets were.
  std::vector<SkinnedModel> stripped = read_gltf_models(path, g);
  stripped[0].mesh.targets.clear();
  stripped[0].mesh.target_weights.clear();
  SkinnedCharacter plain(g.skeleton, std::move(stripped));

  Pose pose = rest_pose(g.skeleton);
  size_weights(clip, pose);
  // One camera for every frame, framing the box at weight 0 and 1.
  Bounds frame;
  for (double t : {0.0, 1.0}) {
    sample(clip, t, pose);
    character.set_pose(pose);
    character.add_to(frame);
  }
  const std::uint32_t W = 200, H = 240;
  const Camera camera = side_view(frame, W, H);

  Bounds rest;
  for (double t : {0.0, 0.5, 1.0}) {
    SCOPED_TRACE(t);
    sample(clip, t, pose);
    character.set_pose(pose);
    const std::span<const float> w = weights_for(clip, pose, model.node);
    ASSERT_EQ(w.size(), 1u);
    EXPECT_NEAR(w[0], float(t), 1e-6f);
    const std::span<const float> per_model[1] = {w};
    const Reference ref = reference(character, per_model);
    // The CPU bounds are the morphed and skinned vertices'.
    Bounds b;
    character.add_to(b);
    EXPECT_EQ(b.min, ref.bounds.min);
    EXPECT_EQ(b.max, ref.bounds.max);
    if (t == 0.0) rest = b;
    // The blend shape lifts the top by the head's turn of kStretch (the morph is in bind space).
    const float lift = kStretch.x * std::sin(kHeadTurn) + kStretch.y * std::cos(kHeadTurn);
    EXPECT_NEAR(b.max.y - rest.max.y, float(t) * lift, 1e-4f);
    EXPECT_NEAR(b.min.y, rest.min.y, 1e-6f);

    const Image img = render_red(character, camera, W, H);
    const Agreement same = compare(img, cpu_mask(character, camera, W, H, ref.palettes, ref.binds));
    ASSERT_GT(same.covered, 3000);
    EXPECT_LE(same.disagree, 2) << "GPU and the CPU's morph + skin differ on " << same.disagree << " of "
                                << same.covered << " pixels";
    plain.set_pose(pose);
    const Image before = render_red(plain, camera, W, H);
    if (t == 0.0) {
      // Weight 0: the mesh's own bind pose is drawn, the very image as without morph targets.
      EXPECT_EQ(character.draws()[0].positions.data(), model.mesh.positions.data());
      EXPECT_EQ(character.draws()[0].normals.data(), model.mesh.normals.data());
      EXPECT_EQ(img.rgba, before.rgba);
    } else {
      EXPECT_NE(character.draws()[0].positions.data(), model.mesh.positions.data());
      // The unmorphed box's silhouette is not what was drawn: the test sees the morph.
      const Agreement unmorphed = compare(img, cpu_mask(character, camera, W, H, ref.palettes));
      EXPECT_GT(unmorphed.disagree, int(t * 800)) << unmorphed.disagree;
      EXPECT_GT(test::compare_images(img, before, 0).over_tolerance, std::uint64_t(t * 800));
    }
  }
}

TEST_F(SkinTest, AMeshsDefaultMorphWeightsAreDrawnWhereTheClipDoesNotAnimateThem) {
  const std::string path = write_morphing_box("toonamp_morph_default.gltf", false, 0.5f);
  const io::Gltf g = toonamp::test::load_gltf(path);
  const Clip& clip = g.animations[0].clip;
  EXPECT_EQ(clip.weight_count, 0);
  SkinnedCharacter character(g.skeleton, read_gltf_models(path, g), clip.morph_tracks);
  ASSERT_EQ(character.models()[0].mesh.target_weights, std::vector<float>{0.5f});
  Pose pose = rest_pose(g.skeleton);
  size_weights(clip, pose);
  sample(clip, 0.25, pose);
  character.set_pose(pose);
  const std::span<const float> per_model[1] = {character.models()[0].mesh.target_weights};
  const Reference ref = reference(character, per_model);
  ASSERT_EQ(character.draws()[0].positions.size(), ref.binds[0].size());
  for (std::size_t v = 0; v < ref.binds[0].size(); ++v) EXPECT_EQ(character.draws()[0].positions[v], ref.binds[0][v]);
  Bounds b;
  character.add_to(b);
  const std::uint32_t W = 200, H = 240;
  const Camera camera = side_view(b, W, H);
  const Image img = render_red(character, camera, W, H);
  const Agreement same = compare(img, cpu_mask(character, camera, W, H, ref.palettes, ref.binds));
  ASSERT_GT(same.covered, 3000);
  EXPECT_LE(same.disagree, 2);
  EXPECT_GT(compare(img, cpu_mask(character, camera, W, H, ref.palettes)).disagree, 400);
}

// The clip pipeline the CLI and the editor pose characters with: the amplified pose carries the
// morph weights at the time shift's source time (the joints' time), not the output time; and
// posing frame after frame allocates nothing once the character exists.
TEST_F(SkinTest, MorphWeightsFollowTheAmplifiedClipsTimeAndAllocateNothingPerFrame) {
  const std::string path = write_morphing_box("toonamp_morph_pipeline.gltf", true, 0.f);
  const scene::ClipSource source = scene::load_clip(path);
  scene::ClipSettings settings;
  settings.exaggerate = 20.f;
  settings.time_shift = 0.6f;
  scene::AmplifiedClip clip(source, settings);
  TimeShiftSettings ts;
  ts.amount = settings.time_shift;
  const TimeShift shift = prepare_time_shift(source.skeleton, source.clip, ts);
  SkinnedCharacter character(source.skeleton, read_gltf_models(path, *source.gltf), source.clip.morph_tracks);
  const int node = character.models()[0].node;
  Pose pose = rest_pose(source.skeleton), expected = pose;
  size_weights(source.clip, pose);
  size_weights(source.clip, expected);
  double largest_shift = 0.0;
  for (int i = 0; i <= 20; ++i) {
    const double t = clip.duration() * i / 20.0, s = source_time(shift, t);
    largest_shift = std::max(largest_shift, std::abs(s - t));
    clip.pose_at(t, pose);
    sample(source.clip, s, expected);
    ASSERT_EQ(pose.weights.size(), 1u);
    EXPECT_NEAR(pose.weights[0], expected.weights[0], 1e-5f) << "t " << t;
    character.set_pose(pose);
    const std::span<const float> per_model[1] = {weights_for(source.clip, pose, node)};
    const Reference ref = reference(character, per_model);
    Bounds b;
    character.add_to(b);
    EXPECT_EQ(b.max, ref.bounds.max) << "t " << t;
  }
  EXPECT_GT(largest_shift, 0.02) << "the test needs a time shift that moves the clip's time";

  Bounds b;
  clip.pose_at(0.3, pose);
  character.set_pose(pose);
  character.add_to(b);
  toonamp::test::AllocationWindow window;
  for (int i = 0; i < 100; ++i) {
    // Weights on, off (t = 0) and unchanged (a paused clip) in turn.
    const double t = i % 3 == 0 ? 0.0 : clip.duration() * (i % 50) / 50.0;
    clip.pose_at(t, pose);
    character.set_pose(pose);
    character.add_to(b);
    clip.original_at(t, pose);
    character.set_pose(pose);
    character.set_pose(pose);
  }
  EXPECT_EQ(window.allocations(), 0u);
}

// A flat square at depth z in a camera that maps world x, y to pixels and z to depth.
struct Square {
  std::vector<glm::vec3> positions, normals;
  std::vector<std::array<std::uint16_t, 4>> joints;
  std::vector<glm::vec4> weights;
  std::vector<std::uint32_t> indices{0, 1, 2, 2, 1, 3};
  glm::mat4 palette{1.f};
  Square(float x, float y, float size, float z) {
    positions = {{x, y, z}, {x + size, y, z}, {x, y + size, z}, {x + size, y + size, z}};
    normals.assign(4, {0.f, 0.f, -1.f});
    joints.assign(4, {0, 0, 0, 0});
    weights.assign(4, {1.f, 0.f, 0.f, 0.f});
  }
  SkinnedDraw draw(Color c) const {
    SkinnedDraw d;
    d.positions = positions;
    d.normals = normals;
    d.joints = joints;
    d.weights = weights;
    d.indices = indices;
    d.matrices = std::span(&palette, 1);
    d.base_color = c;
    return d;
  }
};

Camera flat_camera() {
  Camera c;  // identity: x, y pixels, z depth
  c.light = {0.f, 0.f, -1.f};
  c.forward = {0.f, 0.f, 1.f};
  return c;
}

TEST_F(SkinTest, NearerMeshesHideFartherOnesWhateverTheOrder) {
  const Square near_sq(4.f, 4.f, 20.f, 0.2f), far_sq(14.f, 14.f, 20.f, 0.7f);
  StrokeRenderer r(test_device());
  for (int order = 0; order < 2; ++order) {
    const SkinnedDraw a = near_sq.draw({0.f, 0.f, 1.f, 1.f}), b = far_sq.draw({1.f, 0.f, 0.f, 1.f});
    const SkinnedDraw draws[2] = {order ? b : a, order ? a : b};
    const Image img = r.render(white(40, 40), {}, MeshScene{flat_camera(), draws}, {});
    auto px = [&](int x, int y) { return &img.rgba[(std::size_t(y) * 40 + x) * 4]; };
    EXPECT_GT(px(18, 18)[2], 200) << "order " << order;  // the overlap is the near, blue one
    EXPECT_LT(px(18, 18)[0], 50) << "order " << order;
    EXPECT_GT(px(30, 30)[0], 200) << "order " << order;  // the far one elsewhere
    EXPECT_EQ(r.last_stats().meshes, 2u);
  }
}

TEST_F(SkinTest, MeshesLieOverSpritesAndUnderStrokes) {
  const Square sq(0.f, 0.f, 30.f, 0.5f);
  const SkinnedDraw d = sq.draw({0.f, 0.f, 1.f, 1.f});
  Image green{1, 1, {0, 255, 0, 255}};
  const std::vector<glm::vec2> pos = {{0.f, 0.f}, {40.f, 0.f}, {0.f, 40.f}, {40.f, 40.f}};
  const std::vector<glm::vec2> uv = {{0.f, 0.f}, {1.f, 0.f}, {0.f, 1.f}, {1.f, 1.f}};
  const SpriteMesh sprite{pos, uv, 1, 1, &green};
  Stroke s;
  s.points = {{{0.f, 15.f}, 4.f}, {{40.f, 15.f}, 4.f}};
  s.color = {1.f, 0.f, 0.f, 1.f};
  StrokeRenderer r(test_device());
  const Image img = r.render(white(40, 40), std::span(&sprite, 1), MeshScene{flat_camera(), std::span(&d, 1)},
                             std::span(&s, 1));
  auto px = [&](int x, int y) { return &img.rgba[(std::size_t(y) * 40 + x) * 4]; };
  EXPECT_GT(px(35, 35)[1], 200);  // the sprite alone
  EXPECT_GT(px(10, 5)[2], 200);   // the mesh over it
  EXPECT_LT(px(10, 5)[1], 50);
  EXPECT_GT(px(10, 15)[0], 250);  // the stroke over both
  EXPECT_LT(px(10, 15)[2], 5);
}

TEST_F(SkinTest, TexturedMeshesSampleTheirTexture) {
  Square sq(0.f, 0.f, 32.f, 0.5f);
  const std::vector<glm::vec2> uv = {{0.f, 0.f}, {1.f, 0.f}, {0.f, 1.f}, {1.f, 1.f}};
  // Left half yellow, right half cyan (wide enough that repeat filtering keeps the halves pure).
  Image tex{8, 1, {}};
  for (int i = 0; i < 8; ++i) tex.rgba.insert(tex.rgba.end(), {std::uint8_t(i < 4 ? 255 : 0), 255, std::uint8_t(i < 4 ? 0 : 255), 255});
  SkinnedDraw d = sq.draw({1.f, 1.f, 1.f, 1.f});
  d.uvs = uv;
  d.texture = &tex;
  Camera cam = flat_camera();
  cam.light = {0.f, 0.f, -1.f};
  StrokeRenderer r(test_device());
  const Image img = r.render(white(32, 32), {}, MeshScene{cam, std::span(&d, 1)}, {});
  auto px = [&](int x, int y) { return &img.rgba[(std::size_t(y) * 32 + x) * 4]; };
  EXPECT_GT(px(6, 10)[0], 160);
  EXPECT_LT(px(6, 10)[2], 10);
  EXPECT_LT(px(25, 10)[0], 10);
  EXPECT_GT(px(25, 10)[2], 160);
}

TEST_F(SkinTest, SideViewFramesTheBoundsWithTheGroundNearTheBottom) {
  Bounds b;
  b.add({-1.f, 0.f, -0.2f});
  b.add({3.f, 1.8f, 0.2f});
  const Camera c = side_view(b, 400, 300);
  // Travel along +X (the longer side) goes left to right; up is up.
  EXPECT_LT(c.project({-1.f, 0.f, 0.f}).x, c.project({3.f, 0.f, 0.f}).x);
  EXPECT_LT(c.project({0.f, 1.8f, 0.f}).y, c.project({0.f, 0.f, 0.f}).y);
  // Inside the frame, the ground 12 % above the bottom, depth in (0, 1).
  for (int k = 0; k < 8; ++k) {
    const glm::vec3 p = c.project({(k & 1) ? 3.f : -1.f, (k & 2) ? 1.8f : 0.f, (k & 4) ? 0.2f : -0.2f});
    EXPECT_GE(p.x, 0.f);
    EXPECT_LE(p.x, 400.f);
    EXPECT_GE(p.y, 0.f);
    EXPECT_LE(p.y, 300.f);
    EXPECT_GT(p.z, 0.f);
    EXPECT_LT(p.z, 1.f);
  }
  EXPECT_NEAR(c.project({0.f, 0.f, 0.f}).y, 300.f * 0.88f, 0.5f);
  EXPECT_NEAR(c.pixels_per_unit({0.f, 0.f, 0.f}), 400.f * 0.84f / 4.f, 0.5f);
}

TEST_F(SkinTest, BonesAreTaperedStrokesBetweenProjectedJoints) {
  const Skeleton s = arm();
  std::vector<glm::mat4> world(s.joints.size());
  forward_kinematics(s, rest_pose(s), world);
  Bounds b;
  for (const glm::mat4& m : world) b.add(position_of(m));
  const Camera c = side_view(b, 200, 200);
  std::vector<Stroke> strokes;
  bone_strokes(s, world, c, {}, strokes);
  ASSERT_EQ(strokes.size(), 4u);  // every joint but the root
  for (const Stroke& st : strokes) {
    ASSERT_EQ(st.points.size(), 3u);
    EXPECT_GT(st.points[1].width, st.points[2].width);  // tapered towards the child
  }
  EXPECT_NEAR(glm::length(strokes[1].points[0].position - glm::vec2(c.project(position_of(world[1])))), 0.f, 1e-3f);
  std::vector<Stroke> no_ends;
  bone_strokes(s, world, c, {.end_sites = false}, no_ends);
  EXPECT_EQ(no_ends.size(), 3u);
}

TEST_F(SkinTest, BadMeshesAreRefused) {
  Square sq(0.f, 0.f, 8.f, 0.5f);
  StrokeRenderer r(test_device());
  SkinnedDraw d = sq.draw({1.f, 0.f, 0.f, 1.f});
  sq.indices[5] = 9;  // past the vertices
  d.indices = sq.indices;
  EXPECT_THROW(r.render(white(8, 8), {}, MeshScene{flat_camera(), std::span(&d, 1)}, {}), Error);
  sq.indices[5] = 3;
  sq.joints[2] = {0, 3, 0, 0};  // past the palette of one
  d = sq.draw({1.f, 0.f, 0.f, 1.f});
  EXPECT_THROW(r.render(white(8, 8), {}, MeshScene{flat_camera(), std::span(&d, 1)}, {}), Error);
  sq.joints[2] = {0, 0, 0, 0};
  d = sq.draw({1.f, 0.f, 0.f, 1.f});
  d.normals = {};
  EXPECT_THROW(r.render(white(8, 8), {}, MeshScene{flat_camera(), std::span(&d, 1)}, {}), Error);
}

}  // namespace
}  // namespace toonamp::render
