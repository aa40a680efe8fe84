#include "toonamp/skeleton/channels.h"

#include <numbers>

#include "toonamp/skeleton/rotation.h"

namespace toonamp {

namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;

// The rotation axes a joint lists, completed to three distinct axes (missing ones appended)
// so a decomposition exists; `listed` says how many were really listed.
struct RotationOrder {
  int axes[3] = {2, 0, 1};
  int listed = 0;
  int slot[3] = {-1, -1, -1};  // channel index within the joint for each of the three axes
};

RotationOrder rotation_order(const JointChannels& jc) {
  RotationOrder r;
  bool used[3] = {false, false, false};
  for (int c = 0; c < jc.count; ++c)
    if (is_rotation(jc.channels[c])) {
      const int axis = channel_axis(jc.channels[c]);
      r.axes[r.listed] = axis;
      r.slot[r.listed] = c;
      used[axis] = true;
      ++r.listed;
    }
  int n = r.listed;
  for (int axis = 0; axis < 3 && n < 3; ++axis)
    if (!used[axis]) r.axes[n++] = axis;
  return r;
}
}  // namespace

std::string_view channel_name(Channel channel) {
  static constexpr std::string_view names[] = {"Xposition", "Yposition", "Zposition",
                                               "Xrotation", "Yrotation", "Zrotation"};
  return names[static_cast<int>(channel)];
}

bool JointChannels::has_position() const {
  for (int c = 0; c < count; ++c)
    if (!is_rotation(channels[c])) return true;
  return false;
}

int JointChannels::rotation_count() const {
  int n = 0;
  for (int c = 0; c < count; ++c) n += is_rotation(channels[c]) ? 1 : 0;
  return n;
}

JointChannels root_channels() {
  return {6,
          {Channel::x_position, Channel::y_position, Channel::z_position, Channel::z_rotation,
           Channel::x_rotation, Channel::y_rotation}};
}

JointChannels joint_channels() {
  return {3, {Channel::z_rotation, Channel::x_rotation, Channel::y_rotation}};
}

void set_layout(ChannelCurves& curves, std::vector<JointChannels> layout, int frame_count) {
  curves.layout = std::move(layout);
  curves.first_channel.resize(curves.layout.size());
  int next = 0;
  for (size_t j = 0; j < curves.layout.size(); ++j) {
    curves.first_channel[j] = next;
    next += curves.layout[j].count;
  }
  curves.channel_count = next;
  curves.frame_count = frame_count;
  curves.values.assign(static_cast<size_t>(frame_count) * next, 0.f);
}

Clip to_clip(const Skeleton& skeleton, const ChannelCurves& curves) {
  Clip clip;
  clip.frame_time = curves.frame_time;
  clip.frame_count = curves.frame_count;
  clip.joint_count = skeleton.size();
  const size_t keys = static_cast<size_t>(clip.frame_count) * clip.joint_count;
  clip.rotations.resize(keys);
  clip.translations.resize(keys);
  for (int j = 0; j < clip.joint_count; ++j) {
    const JointChannels& jc = curves.layout[j];
    const int first = curves.first_channel[j];
    const int rotation_count = jc.rotation_count();
    for (int f = 0; f < clip.frame_count; ++f) {
      glm::vec3 t = skeleton.joints[j].rest_offset;
      glm::dquat q(1.0, 0.0, 0.0, 0.0);
      for (int c = 0; c < jc.count; ++c) {
        const Channel ch = jc.channels[c];
        const double v = curves.value(f, first + c);
        if (is_rotation(ch)) {
          glm::dvec3 axis(0.0);
          axis[channel_axis(ch)] = 1.0;
          q = q * glm::angleAxis(v * kDegToRad, axis);
        } else {
          t[channel_axis(ch)] = static_cast<float>(v);
        }
      }
      clip.rotation(f, j) =
          rotation_count > 0 ? glm::quat(glm::normalize(q)) : skeleton.joints[j].rest_rotation;
      clip.translation(f, j) = t;
    }
  }
  return clip;
}

ChannelCurves to_channel_curves(const Skeleton& skeleton, const Clip& clip,
                                const std::vector<JointChannels>& layout) {
  ChannelCurves curves;
  curves.frame_time = clip.frame_time;
  set_layout(curves, layout, clip.frame_count);
  for (int j = 0; j < skeleton.size(); ++j) {
    const JointChannels& jc = curves.layout[j];
    const int first = curves.first_channel[j];
    const RotationOrder order = rotation_order(jc);
    glm::dvec3 near(0.0);
    for (int f = 0; f < clip.frame_count; ++f) {
      const glm::vec3 t = clip.translation(f, j);
      for (int c = 0; c < jc.count; ++c)
        if (!is_rotation(jc.channels[c])) curves.value(f, first + c) = t[channel_axis(jc.channels[c])];
      if (order.listed == 0) continue;
      const glm::dvec3 angles = quat_to_euler(glm::dquat(clip.rotation(f, j)), order.axes, near);
      near = angles;
      for (int r = 0; r < order.listed; ++r)
        curves.value(f, first + order.slot[r]) = static_cast<float>(angles[r] / kDegToRad);
    }
  }
  return curves;
}

}  // namespace toonamp
