#include "toonamp/skeleton/channels.h"

#include <cmath>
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

namespace {
// The decomposition both overloads share: `reference` (null for none) gives each frame's
// nearest angles when it has the clip's frame count, else only the first frame's.
ChannelCurves decompose(const Skeleton& skeleton, const Clip& clip, const std::vector<JointChannels>& layout,
                        const ChannelCurves* reference) {
  ChannelCurves curves;
  curves.frame_time = clip.frame_time;
  set_layout(curves, layout, clip.frame_count);
  const bool per_frame = reference && reference->frame_count == clip.frame_count;
  for (int j = 0; j < skeleton.size(); ++j) {
    const JointChannels& jc = curves.layout[j];
    const int first = curves.first_channel[j];
    const RotationOrder order = rotation_order(jc);
    // The reference's angles at frame f in this joint's Euler order (radians).
    auto reference_at = [&](int f) {
      glm::dvec3 a(0.0);
      for (int r = 0; r < order.listed; ++r) a[r] = reference->value(f, first + order.slot[r]) * kDegToRad;
      return a;
    };
    glm::dvec3 near = reference && reference->frame_count > 0 && order.listed == 3 ? reference_at(0) : glm::dvec3(0.0);
    for (int f = 0; f < clip.frame_count; ++f) {
      const glm::vec3 t = clip.translation(f, j);
      for (int c = 0; c < jc.count; ++c)
        if (!is_rotation(jc.channels[c])) curves.value(f, first + c) = t[channel_axis(jc.channels[c])];
      if (order.listed == 0) continue;
      if (per_frame && order.listed == 3) near = reference_at(f);
      const glm::dquat q = glm::normalize(glm::dquat(clip.rotation(f, j)));
      glm::dvec3 angles = quat_to_euler(q, order.axes, near);
      // The reference's own angles where they are this rotation (to float precision, 0.0005
      // deg): near gimbal lock the decomposition may split the same turn differently.
      if (per_frame && order.listed == 3 && std::fabs(glm::dot(euler_to_quat(order.axes, near), q)) > 1.0 - 1e-11)
        angles = near;
      near = angles;
      for (int r = 0; r < order.listed; ++r)
        curves.value(f, first + order.slot[r]) = static_cast<float>(angles[r] / kDegToRad);
    }
  }
  return curves;
}
}  // namespace

ChannelCurves to_channel_curves(const Skeleton& skeleton, const Clip& clip,
                                const std::vector<JointChannels>& layout) {
  return decompose(skeleton, clip, layout, nullptr);
}

ChannelCurves to_channel_curves(const Skeleton& skeleton, const Clip& clip, const ChannelCurves& reference) {
  return decompose(skeleton, clip, reference.layout, &reference);
}

}  // namespace toonamp
