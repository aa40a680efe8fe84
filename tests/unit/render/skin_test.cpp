// GPU linear blend skinning (render/skinned.h) against the CPU reference toonamp::skin(): the
// silhouette the GPU draws is the one the CPU-skinned triangles cover, pixel for pixel but for
// the edge rule, for a generated cartoon body and for CesiumMan (four influences per vertex,
// when the shared data is there). Also: depth testing among meshes, meshes under strokes and
// over sprites, the camera, bad meshes refused.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "render_test_util.h"
#include "toonamp/io/gltf.h"
#include "toonamp/render/error.h"
#include "toonamp/render/skinned_character.h"
#include "toonamp/render/stroke_renderer.h"
#include "toonamp/skeleton/clip.h"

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

Mask cpu_mask(const SkinnedCharacter& character, const Camera& camera, std::uint32_t w, std::uint32_t h,
              std::span<const std::vector<glm::mat4>> palettes) {
  Mask m{std::vector<std::uint8_t>(std::size_t(w) * h, 0), std::vector<std::uint8_t>(std::size_t(w) * h, 0)};
  for (std::size_t k = 0; k < character.models().size(); ++k) {
    const SkinnedMesh& mesh = character.models()[k].mesh;
    std::vector<glm::vec3> skinned(mesh.positions.size());
    skin(mesh, palettes[k], skinned, {});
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
  const io::Gltf gltf = io::read_gltf(path.string());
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
