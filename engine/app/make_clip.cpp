// toonamp-makeclip: our own motion clips (assets/clips), made procedurally and written as BVH
// with toonamp::io's writer. Deterministic: the same program writes the same bytes.
//
//   toonamp-makeclip walk OUT.bvh    a walk: three strides, feet planted during stance (two-bone
//                                    IK from planned foot paths), hips bobbing and swaying, arms
//                                    swinging against the legs
//   toonamp-makeclip jump OUT.bvh    a standing jump forward: stand, crouch (anticipation), push,
//                                    ballistic flight with tucked legs, landing absorbed, recover
//
// Units are centimetres, Y up, the character faces and travels along +Z. 30 frames a second.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "toonamp/io/bvh.h"
#include "toonamp/skeleton/channels.h"
#include "toonamp/skeleton/clip.h"
#include "toonamp/skeleton/pose.h"

namespace {

using toonamp::Clip;
using toonamp::Joint;
using toonamp::Skeleton;

constexpr double kFps = 30.0;
constexpr float kDeg = std::numbers::pi_v<float> / 180.f;
constexpr float kThigh = 43.f, kShin = 42.f, kAnkleHeight = 6.f;

enum J { hips, spine, chest, neck, head, head_end, l_arm, l_forearm, l_hand, l_hand_end, r_arm, r_forearm, r_hand,
         r_hand_end, l_upleg, l_leg, l_foot, l_toe_end, r_upleg, r_leg, r_foot, r_toe_end, joint_count };

Skeleton humanoid() {
  Skeleton s;
  auto add = [&](const char* name, int parent, glm::vec3 offset, bool end = false) {
    Joint j;
    j.name = name;
    j.parent = parent;
    j.rest_offset = offset;
    j.end_site = end;
    s.joints.push_back(j);
  };
  add("Hips", -1, {0.f, 0.f, 0.f});
  add("Spine", hips, {0.f, 10.f, 0.f});
  add("Chest", spine, {0.f, 18.f, 0.f});
  add("Neck", chest, {0.f, 20.f, 0.f});
  add("Head", neck, {0.f, 9.f, 0.f});
  add("Head_End", head, {0.f, 18.f, 2.f}, true);
  add("LeftArm", chest, {17.f, 15.f, 0.f});
  add("LeftForeArm", l_arm, {0.f, -28.f, 0.f});
  add("LeftHand", l_forearm, {0.f, -25.f, 0.f});
  add("LeftHand_End", l_hand, {0.f, -14.f, 0.f}, true);
  add("RightArm", chest, {-17.f, 15.f, 0.f});
  add("RightForeArm", r_arm, {0.f, -28.f, 0.f});
  add("RightHand", r_forearm, {0.f, -25.f, 0.f});
  add("RightHand_End", r_hand, {0.f, -14.f, 0.f}, true);
  add("LeftUpLeg", hips, {9.f, -3.f, 0.f});
  add("LeftLeg", l_upleg, {0.f, -kThigh, 0.f});
  add("LeftFoot", l_leg, {0.f, -kShin, 0.f});
  add("LeftToe_End", l_foot, {0.f, -kAnkleHeight, 14.f}, true);
  add("RightUpLeg", hips, {-9.f, -3.f, 0.f});
  add("RightLeg", r_upleg, {0.f, -kThigh, 0.f});
  add("RightFoot", r_leg, {0.f, -kShin, 0.f});
  add("RightToe_End", r_foot, {0.f, -kAnkleHeight, 14.f}, true);
  return s;
}

glm::quat rot_x(float deg) { return glm::angleAxis(deg * kDeg, glm::vec3(1.f, 0.f, 0.f)); }
glm::quat rot_y(float deg) { return glm::angleAxis(deg * kDeg, glm::vec3(0.f, 1.f, 0.f)); }
glm::quat rot_z(float deg) { return glm::angleAxis(deg * kDeg, glm::vec3(0.f, 0.f, 1.f)); }

float smooth(float s) {
  s = std::clamp(s, 0.f, 1.f);
  return s * s * (3.f - 2.f * s);
}

// Cubic Hermite from (p0, v0) to (p1, v1) over `duration` seconds, at s in [0, 1].
float hermite(float p0, float v0, float p1, float v1, float duration, float s) {
  const float s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * v0 * duration + (-2 * s3 + 3 * s2) * p1 +
         (s3 - s2) * v1 * duration;
}

// A pose of the humanoid being built for one frame.
struct Frame {
  glm::vec3 root{0.f};
  glm::quat rotation[joint_count];
  Frame() {
    for (auto& q : rotation) q = glm::quat(1.f, 0.f, 0.f, 0.f);
  }
};

// Sets hip and knee (and the ankle, keeping the foot level and facing the hips' heading) so
// that the ankle reaches `target` (world): two-bone IK in the plane of the leg.
void place_leg(const Skeleton& s, Frame& f, int upleg, glm::vec3 target, float heading_deg, float toe_deg = 0.f) {
  const glm::quat pelvis = f.rotation[hips];
  const glm::vec3 hip = f.root + pelvis * s.joints[upleg].rest_offset;
  glm::vec3 v = glm::inverse(pelvis) * (target - hip);
  const float roll = std::atan2(v.x, -v.y);  // about Z, towards the side
  v = glm::inverse(glm::angleAxis(roll, glm::vec3(0.f, 0.f, 1.f))) * v;
  const float d = std::clamp(glm::length(v), 1.f, kThigh + kShin - 0.05f);
  const float to_target = std::atan2(-v.z, -v.y);  // pitch pointing the whole leg at the target
  const float knee = std::numbers::pi_v<float> - std::acos((kThigh * kThigh + kShin * kShin - d * d) / (2 * kThigh * kShin));
  const float lean = std::acos(std::clamp((kThigh * kThigh + d * d - kShin * kShin) / (2 * kThigh * d), -1.f, 1.f));
  f.rotation[upleg] = glm::angleAxis(roll, glm::vec3(0.f, 0.f, 1.f)) * glm::angleAxis(to_target - lean, glm::vec3(1.f, 0.f, 0.f));
  f.rotation[upleg + 1] = glm::angleAxis(knee, glm::vec3(1.f, 0.f, 0.f));
  // Foot: level, heading with the hips, optionally the toes pointed down.
  const glm::quat above = pelvis * f.rotation[upleg] * f.rotation[upleg + 1];
  f.rotation[upleg + 2] = glm::inverse(above) * rot_y(heading_deg) * rot_x(toe_deg);
}

// Arms hanging with a swing (degrees, + = backwards) and an elbow bend.
void place_arms(Frame& f, float left_swing, float right_swing, float elbow_left, float elbow_right, float spread = 6.f) {
  f.rotation[l_arm] = rot_z(spread) * rot_x(left_swing);
  f.rotation[r_arm] = rot_z(-spread) * rot_x(right_swing);
  f.rotation[l_forearm] = rot_x(-elbow_left);
  f.rotation[r_forearm] = rot_x(-elbow_right);
}

Clip to_clip(const Skeleton& s, const std::vector<Frame>& frames) {
  Clip c;
  c.frame_time = 1.0 / kFps;
  c.frame_count = static_cast<int>(frames.size());
  c.joint_count = s.size();
  for (const Frame& f : frames)
    for (int j = 0; j < s.size(); ++j) {
      c.rotations.push_back(glm::normalize(f.rotation[j]));
      c.translations.push_back(j == hips ? f.root : s.joints[j].rest_offset);
    }
  return c;
}

// ---- walk

Clip walk(const Skeleton& s) {
  const float period = 1.1f, speed = 100.f, stride = speed * period, stance = 0.6f;
  const int count = static_cast<int>(std::lround(3 * period * kFps)) + 1;
  std::vector<Frame> frames(static_cast<std::size_t>(count));
  // Where a foot is at cycle time u (cycles, any real): planted during [k, k + stance), then a
  // swing that lifts it and carries it to the next plant.
  auto foot = [&](float u, float x, float phase) {
    const float w = u - phase;
    const float k = std::floor(w), in = w - k;
    const float plant = (k + 0.3f) * stride + phase * stride;
    if (in < stance) return glm::vec3(x, kAnkleHeight, plant);
    const float sw = (in - stance) / (1.f - stance);
    return glm::vec3(x, kAnkleHeight + 9.f * std::sin(std::numbers::pi_v<float> * sw) * (1.f - 0.3f * sw),
                     plant + stride * smooth(sw));
  };
  for (int i = 0; i < count; ++i) {
    Frame& f = frames[static_cast<std::size_t>(i)];
    const float t = static_cast<float>(i / kFps), u = t / period, a = 2.f * std::numbers::pi_v<float> * u;
    // Hips: lowest just after each heel strike (u = 0.05, 0.55), highest at mid-stance.
    f.root = {2.f * std::sin(a), 85.f + 2.2f * std::cos(2.f * a - 2.f * std::numbers::pi_v<float> * 0.6f), speed * t};
    const float yaw = -4.f * std::cos(a), roll = 2.5f * std::sin(a);
    f.rotation[hips] = rot_y(yaw) * rot_z(roll);
    f.rotation[spine] = rot_y(-0.6f * yaw) * rot_x(4.f);
    f.rotation[chest] = rot_y(-0.8f * yaw) * rot_z(-0.6f * roll);
    f.rotation[neck] = rot_y(0.4f * yaw);
    f.rotation[head] = rot_x(-4.f) * rot_z(-0.4f * roll);
    place_leg(s, f, l_upleg, foot(u, 9.f, 0.f), 0.f);
    place_leg(s, f, r_upleg, foot(u, -9.f, 0.5f), 0.f);
    // Arms against the legs: the left arm forward as the right leg is.
    const float swing = 22.f * std::cos(a);
    place_arms(f, -swing, swing, 18.f - 8.f * std::cos(a), 18.f + 8.f * std::cos(a));
  }
  return to_clip(s, frames);
}

// ---- jump

Clip jump(const Skeleton& s) {
  // Phase boundaries (seconds) and heights (root, cm).
  const float stand_end = 0.3f, crouch_end = 0.7f, push_end = 0.85f, flight = 0.5f, land = push_end + flight;
  const float absorb_end = land + 0.3f, recover_end = absorb_end + 0.5f, total = recover_end + 0.4f;
  const float g = 981.f, v_up = g * flight / 2.f, stand_y = 91.f, crouch_y = 66.f, toes_y = 94.f, absorb_y = 68.f;
  const float v_fwd = 120.f;
  const int count = static_cast<int>(std::lround(total * kFps)) + 1;
  // Root forward position: still, pushed to v_fwd, flying at v_fwd, braking after landing.
  auto root_z = [&](float t) {
    const float push_z = hermite(0.f, 0.f, 9.f, v_fwd, push_end - crouch_end, 1.f);
    if (t < crouch_end) return 0.f;
    if (t < push_end) return hermite(0.f, 0.f, push_z, v_fwd, push_end - crouch_end, (t - crouch_end) / (push_end - crouch_end));
    if (t < land) return push_z + v_fwd * (t - push_end);
    const float land_z = push_z + v_fwd * flight;
    if (t < absorb_end) return hermite(land_z, v_fwd, land_z + 16.f, 0.f, absorb_end - land, (t - land) / (absorb_end - land));
    return land_z + 16.f;
  };
  auto root_y = [&](float t) {
    if (t < stand_end) return stand_y;
    if (t < crouch_end) return hermite(stand_y, 0.f, crouch_y, 0.f, crouch_end - stand_end, (t - stand_end) / (crouch_end - stand_end));
    if (t < push_end) return hermite(crouch_y, 0.f, toes_y, v_up, push_end - crouch_end, (t - crouch_end) / (push_end - crouch_end));
    if (t < land) {
      const float dt = t - push_end;
      return toes_y + v_up * dt - 0.5f * g * dt * dt;
    }
    if (t < absorb_end) return hermite(toes_y, -v_up, absorb_y, 0.f, absorb_end - land, (t - land) / (absorb_end - land));
    if (t < recover_end) return hermite(absorb_y, 0.f, stand_y, 0.f, recover_end - absorb_end, (t - absorb_end) / (recover_end - absorb_end));
    return stand_y;
  };
  const float start_foot_z = 0.f, end_foot_z = root_z(land) + 4.f;
  // Keyed values (time, value) eased between: spine lean, arm swing (+ back), elbow, toes.
  struct Key {
    float t, v;
  };
  auto keyed = [](std::initializer_list<Key> keys, float t) {
    const Key* prev = keys.begin();
    if (t <= prev->t) return prev->v;
    for (const Key* k = keys.begin() + 1; k != keys.end(); ++k) {
      if (t <= k->t) return prev->v + (k->v - prev->v) * smooth((t - prev->t) / (k->t - prev->t));
      prev = k;
    }
    return prev->v;
  };
  std::vector<Frame> frames(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    Frame& f = frames[static_cast<std::size_t>(i)];
    const float t = static_cast<float>(i / kFps);
    f.root = {0.f, root_y(t), root_z(t)};
    const float lean = keyed({{stand_end, 0.f}, {crouch_end, 28.f}, {push_end, 4.f}, {land, 8.f}, {land + 0.15f, 24.f},
                              {recover_end, 2.f}, {total, 0.f}}, t);
    f.rotation[hips] = rot_x(0.4f * lean);
    f.rotation[spine] = rot_x(0.3f * lean);
    f.rotation[chest] = rot_x(0.3f * lean);
    f.rotation[head] = rot_x(-0.5f * lean);
    const float arms = keyed({{stand_end, 0.f}, {crouch_end, 45.f}, {push_end + 0.05f, -150.f}, {land - 0.1f, -100.f},
                              {land + 0.15f, -30.f}, {recover_end, 0.f}}, t);
    const float elbow = keyed({{stand_end, 8.f}, {crouch_end, 20.f}, {push_end, 10.f}, {land, 25.f}, {recover_end, 10.f}}, t);
    place_arms(f, arms, arms, elbow, elbow, 8.f);
    // Feet: planted until the push ends, tucked under the hips in flight, planted again.
    const float toes = keyed({{crouch_end, 0.f}, {push_end, 30.f}, {land - 0.12f, 20.f}, {land, 0.f}}, t);
    for (int side = 0; side < 2; ++side) {
      const float x = side == 0 ? 9.f : -9.f;
      glm::vec3 target;
      if (t < push_end) {
        target = {x, kAnkleHeight, start_foot_z};
      } else if (t < land) {
        const float sft = (t - push_end) / flight;
        target = {x, kAnkleHeight + 34.f * std::sin(std::numbers::pi_v<float> * sft),
                  start_foot_z + (end_foot_z - start_foot_z) * smooth(sft)};
      } else {
        target = {x, kAnkleHeight, end_foot_z};
      }
      place_leg(s, f, side == 0 ? l_upleg : r_upleg, target, 0.f, toes);
    }
  }
  return to_clip(s, frames);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3 || (std::string(argv[1]) != "walk" && std::string(argv[1]) != "jump")) {
    std::fprintf(stderr, "usage: toonamp-makeclip walk|jump OUT.bvh\n");
    return 2;
  }
  try {
    const Skeleton skeleton = humanoid();
    const Clip clip = std::string(argv[1]) == "walk" ? walk(skeleton) : jump(skeleton);
    std::vector<toonamp::JointChannels> layout;
    for (const Joint& j : skeleton.joints)
      layout.push_back(j.end_site ? toonamp::JointChannels{} : j.parent < 0 ? toonamp::root_channels() : toonamp::joint_channels());
    if (const toonamp::Status st = toonamp::io::write_bvh(argv[2], skeleton, toonamp::to_channel_curves(skeleton, clip, layout)); !st)
      throw std::runtime_error(st.message());
    std::printf("%s\n", argv[2]);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "toonamp-makeclip: %s\n", e.what());
    return 1;
  }
}
