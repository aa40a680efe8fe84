#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

#include <glm/geometric.hpp>
#include <glm/gtc/constants.hpp>
#include <glm/matrix.hpp>

#include "toonamp/render/skinned_model.h"
#include "toonamp/skeleton/pose.h"

namespace toonamp::render {

void model_palette(const SkinnedModel& model, std::span<const glm::mat4> world, std::vector<glm::mat4>& palette) {
  palette.resize(model.binding.joints.size());
  skin_matrices(world, model.binding, palette);
}

SkinnedDraw draw_of(const SkinnedModel& model, std::span<const glm::mat4> palette) {
  SkinnedDraw d;
  d.positions = model.mesh.positions;
  d.normals = model.mesh.normals;
  d.uvs = model.uvs;
  d.joints = model.mesh.joints;
  d.weights = model.mesh.weights;
  d.indices = model.mesh.indices;
  d.matrices = palette;
  d.base_color = model.base_color;
  d.texture = model.texture.width > 0 && !model.uvs.empty() ? &model.texture : nullptr;
  return d;
}

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

float smoothstep(float a, float b, float x) {
  const float t = std::clamp((x - a) / (b - a), 0.f, 1.f);
  return t * t * (3.f - 2.f * t);
}

// Any unit vector perpendicular to d.
glm::vec3 perpendicular(glm::vec3 d) {
  const glm::vec3 h = std::fabs(d.y) < 0.9f ? glm::vec3(0.f, 1.f, 0.f) : glm::vec3(1.f, 0.f, 0.f);
  return glm::normalize(glm::cross(d, h));
}

}  // namespace

SkinnedModel cartoon_body(const Skeleton& skeleton, int motion_root, const CartoonBodySettings& settings) {
  SkinnedModel model;
  model.name = "cartoon body";
  model.base_color = settings.color;
  const int n = skeleton.size();
  if (n == 0) return model;
  const Pose rest = rest_pose(skeleton);
  std::vector<glm::mat4> world(static_cast<std::size_t>(n));
  forward_kinematics(skeleton, rest, world);
  // The palette is the skeleton: entry j is joint j, bound at the rest pose.
  model.binding.joints.resize(static_cast<std::size_t>(n));
  model.binding.inverse_bind.resize(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) {
    model.binding.joints[j] = j;
    model.binding.inverse_bind[j] = glm::inverse(world[j]);
  }
  // Joints at or above the motion root carry no bone into it (a fixed reference root).
  std::vector<bool> above(static_cast<std::size_t>(n), false);
  if (motion_root >= 0 && motion_root < n)
    for (int j = motion_root; j >= 0; j = skeleton.joints[j].parent) above[j] = true;
  // Size: the rest pose's extent.
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const glm::mat4& m : world) {
    lo = glm::min(lo, position_of(m));
    hi = glm::max(hi, position_of(m));
  }
  const float height = std::max(glm::length(hi - lo), 1e-6f);

  std::vector<int> children(static_cast<std::size_t>(n), 0);
  for (const Joint& jt : skeleton.joints)
    if (jt.parent >= 0) ++children[jt.parent];
  const int segments = std::clamp(settings.segments, 4, 64);
  const int cap_rings = std::max(2, segments / 3);
  SkinnedMesh& mesh = model.mesh;
  for (int j = 0; j < n; ++j) {
    const int p = skeleton.joints[j].parent;
    if (p < 0 || above[j]) continue;
    const glm::vec3 a = position_of(world[p]), b = position_of(world[j]);
    const float length = glm::length(b - a);
    if (!(length > 1e-4f * height)) continue;
    float r = std::clamp(settings.radius * length, settings.min_radius * height, settings.max_radius * height);
    if (children[j] > 1 || above[p] || skeleton.joints[p].parent < 0) r = settings.trunk_radius * height;
    if (skeleton.joints[j].end_site && lower(skeleton.joints[p].name).find("head") != std::string::npos)
      r = std::max(r, settings.head_radius * height);
    r = std::min(r, 0.5f * length + settings.min_radius * height);  // short bones stay round, not long
    const glm::vec3 d = (b - a) / length, u = perpendicular(d), v = glm::cross(d, u);
    const int pp = skeleton.joints[p].parent;
    // Rings from a's cap pole to b's: a hemisphere, the cylinder (with rings inside, so that
    // it bends smoothly), a hemisphere. Each ring: its centre on the axis, its offset along the
    // axis past an end (caps), its radius factor.
    struct Ring {
      glm::vec3 centre;
      float along, radial;
    };
    std::vector<Ring> ring_list;
    for (int k = 0; k <= cap_rings; ++k) {
      const float phi = glm::half_pi<float>() * (1.f - float(k) / float(cap_rings));  // pole -> equator
      ring_list.push_back({a, -std::sin(phi) * r, std::cos(phi)});
    }
    for (int k = 1; k < 4; ++k) ring_list.push_back({a + (b - a) * (float(k) / 4.f), 0.f, 1.f});
    for (int k = 0; k <= cap_rings; ++k) {
      const float phi = glm::half_pi<float>() * float(k) / float(cap_rings);  // equator -> pole
      ring_list.push_back({b, std::sin(phi) * r, std::cos(phi)});
    }
    const std::uint32_t first = static_cast<std::uint32_t>(mesh.positions.size());
    int rings = 0;
    for (const Ring& ring : ring_list) {
      const glm::vec3 centre = ring.centre;
      const float along = ring.along, radial = ring.radial;
      const glm::vec3 axis_point = centre + d * along;
      // Where along the bone the ring is (0 at a, 1 at b) for the weights.
      const float t = glm::dot(axis_point - a, d) / length;
      // Blend half into the parent's bone near a, half into the child's near b.
      const float w_child = 0.5f * smoothstep(0.7f, 1.15f, t);
      const float w_parent = pp >= 0 && !above[pp] ? 0.5f * (1.f - smoothstep(-0.15f, 0.3f, t)) : 0.f;
      for (int s = 0; s < segments; ++s) {
        const float theta = glm::two_pi<float>() * float(s) / float(segments);
        const glm::vec3 radial_dir = u * std::cos(theta) + v * std::sin(theta);
        const glm::vec3 normal = glm::normalize(radial_dir * radial + d * (along / std::max(r, 1e-12f)));
        mesh.positions.push_back(axis_point + radial_dir * (radial * r));
        mesh.normals.push_back(normal);
        mesh.joints.push_back({static_cast<std::uint16_t>(p), static_cast<std::uint16_t>(j),
                               static_cast<std::uint16_t>(pp >= 0 ? pp : p), 0});
        mesh.weights.emplace_back(1.f - w_child - w_parent, w_child, w_parent, 0.f);
      }
      ++rings;
    }
    for (int k = 0; k + 1 < rings; ++k)
      for (int s = 0; s < segments; ++s) {
        const std::uint32_t s1 = static_cast<std::uint32_t>((s + 1) % segments);
        const std::uint32_t i00 = first + std::uint32_t(k * segments + s), i01 = first + std::uint32_t(k * segments) + s1;
        const std::uint32_t i10 = i00 + std::uint32_t(segments), i11 = i01 + std::uint32_t(segments);
        mesh.indices.insert(mesh.indices.end(), {i00, i10, i11, i00, i11, i01});
      }
  }
  return model;
}

}  // namespace toonamp::render
