#pragma once
// Fixtures of the Character tests: a walker with a tail, clips of it, and small helpers.

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "toonamp/character.h"

#include <gtest/gtest.h>

namespace toonamp::test_character {

inline constexpr float kPi = std::numbers::pi_v<float>;

// Hips with two legs (foot and toe), a spine and head, and a four-bone tail hanging back (-Z).
inline Skeleton tailed_walker() {
  Skeleton s;
  const auto add = [&](const char* name, int parent, glm::vec3 offset, bool end_site = false) {
    s.joints.push_back({name, parent, offset, glm::quat(1, 0, 0, 0), end_site});
    return s.size() - 1;
  };
  const int hips = add("Hips", -1, {0.f, 1.f, 0.f});
  for (const float side : {1.f, -1.f}) {
    const int up = add(side > 0 ? "LeftUpLeg" : "RightUpLeg", hips, {0.1f * side, 0.f, 0.f});
    const int knee = add(side > 0 ? "LeftLeg" : "RightLeg", up, {0.f, -0.45f, 0.02f});
    const int foot = add(side > 0 ? "LeftFoot" : "RightFoot", knee, {0.f, -0.45f, -0.02f});
    add(side > 0 ? "LeftToe" : "RightToe", foot, {0.f, -0.05f, 0.12f});
  }
  const int spine = add("Spine", hips, {0.f, 0.25f, 0.f});
  add("Head", spine, {0.f, 0.35f, 0.f});
  int parent = hips;
  for (const char* name : {"Tail0", "Tail1", "Tail2", "Tail3"}) parent = add(name, parent, {0.f, 0.f, -0.2f});
  add("Tail_End", parent, {0.f, 0.f, -0.2f}, true);
  return s;
}

// A clip of `frames` keys at `fps`; `pose_at(t, pose)` poses each key, starting from rest.
inline Clip make_clip(const Skeleton& s, int frames, double fps, const std::function<void(double, Pose&)>& pose_at) {
  Clip c;
  c.frame_time = 1.0 / fps;
  c.frame_count = frames;
  c.joint_count = s.size();
  for (int f = 0; f < frames; ++f) {
    Pose p = rest_pose(s);
    pose_at(f / fps, p);
    c.rotations.insert(c.rotations.end(), p.rotations.begin(), p.rotations.end());
    c.translations.insert(c.translations.end(), p.translations.begin(), p.translations.end());
  }
  return c;
}

// Two seconds of walking in place: each foot in turn lifts (thigh forward, knee bent) and plants
// (leg straight and still: a contact for the foot lock), the hips bob and sway, the spine and
// tail swing (every joint has extremes for the exaggeration to move).
inline Clip swinging(const Skeleton& s) {
  return make_clip(s, 61, 30.0, [&](double t, Pose& p) {
    const float w = 2.f * kPi * static_cast<float>(t);  // one stride cycle a second
    p.translations[0] = {0.05f * std::sin(w), 1.f + 0.04f * std::cos(2.f * w), 0.f};
    for (int j = 1; j < s.size(); ++j) {
      if (s.joints[j].end_site) continue;
      const float phase = 0.7f * static_cast<float>(j);
      p.rotations[j] = glm::angleAxis(0.35f * std::sin(w + phase), glm::vec3(1, 0, 0)) *
                       glm::angleAxis(0.15f * std::sin(2.f * w + 2.f * phase), glm::vec3(0, 0, 1));
    }
    for (const char* side : {"Left", "Right"}) {
      const float lift = std::max(0.f, std::sin(w + (side[0] == 'L' ? 0.f : kPi)));
      const std::string name(side);
      p.rotations[s.find(name + "UpLeg")] = glm::angleAxis(-0.6f * lift, glm::vec3(1, 0, 0));
      p.rotations[s.find(name + "Leg")] = glm::angleAxis(1.1f * lift, glm::vec3(1, 0, 0));
      p.rotations[s.find(name + "Foot")] = glm::angleAxis(-0.5f * lift, glm::vec3(1, 0, 0));
    }
  });
}

// Four seconds: the body slides sideways (+X) at 1 unit/s for the first second, then stands.
inline Clip slide_and_stop(const Skeleton& s) {
  return make_clip(s, 121, 30.0, [](double t, Pose& p) { p.translations[0].x = static_cast<float>(std::min(t, 1.0)); });
}

// The angle of the rotation between two unit quaternions (atan2: exact near zero too).
inline float angle_between(const glm::quat& a, const glm::quat& b) {
  const glm::quat d = glm::inverse(glm::normalize(a)) * glm::normalize(b);
  return 2.f * std::atan2(glm::length(glm::vec3(d.x, d.y, d.z)), std::fabs(d.w));
}

inline CharacterSettings plain(float exaggerate = 0.f) {
  CharacterSettings s;
  s.exaggerate = exaggerate;
  return s;
}

inline Character make(const Skeleton& s, const Clip& c, const CharacterSettings& settings) {
  Character ch;
  const Status st = Character::create(s, c, settings, ch);
  EXPECT_TRUE(st.ok()) << st.message();
  return ch;
}

inline SpringChain tail_chain() {
  SpringChain c;
  c.base = "Tail0";
  return c;  // down to Tail_End
}

// The world position of a joint in a model-space pose.
inline glm::vec3 model_position(const Skeleton& s, const Pose& p, int joint) {
  std::vector<glm::mat4> world(static_cast<size_t>(s.size()));
  forward_kinematics(s, p, world);
  return position_of(world[joint]);
}

}  // namespace toonamp::test_character
