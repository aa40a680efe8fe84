#pragma once
// Channel curves: the per-channel form of a clip that an animator sees in a graph editor and a
// BVH MOTION block stores — position in file units, rotation as Euler angles in degrees, in
// whatever order each joint lists its channels. The paper's exaggeration works on these.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "toonamp/export.h"
#include "toonamp/skeleton/clip.h"
#include "toonamp/skeleton/skeleton.h"

namespace toonamp TOONAMP_VISIBLE {

enum class Channel : std::uint8_t {
  x_position, y_position, z_position, x_rotation, y_rotation, z_rotation
};

// Takes a channel; returns its BVH spelling ("Xposition" ... "Zrotation").
std::string_view channel_name(Channel channel);
inline bool is_rotation(Channel c) { return c >= Channel::x_rotation; }
// 0, 1 or 2 for the X, Y or Z axis of a position or rotation channel.
inline int channel_axis(Channel c) { return static_cast<int>(c) % 3; }

// The channels one joint lists, in the order listed (0 to 6, each at most once). The rotation
// is the product of the rotation channels in that order: "Zrotation Xrotation Yrotation" means
// R = Rz * Rx * Ry. Position channels replace the matching component of the rest offset.
struct JointChannels {
  std::uint8_t count = 0;
  std::array<Channel, 6> channels{};

  bool has_position() const;
  int rotation_count() const;
  friend bool operator==(const JointChannels&, const JointChannels&) = default;
};

// The usual layouts: 6 channels (XYZ position then Z X Y rotation) for a root, 3 (ZXY) for
// other joints, none for an End Site.
JointChannels root_channels();
JointChannels joint_channels();

// Per-frame channel values, frame-major: value(frame, c) = values[frame * channel_count + c].
// Channels are numbered joint by joint in skeleton order.
struct ChannelCurves {
  double frame_time = 1.0 / 30.0;
  int frame_count = 0;
  std::vector<JointChannels> layout;  // one per skeleton joint
  std::vector<int> first_channel;     // one per skeleton joint: index of its first channel
  int channel_count = 0;
  std::vector<float> values;

  float value(int frame, int channel) const {
    return values[static_cast<size_t>(frame) * channel_count + channel];
  }
  float& value(int frame, int channel) {
    return values[static_cast<size_t>(frame) * channel_count + channel];
  }
};

// Takes a layout per joint; fills first_channel and channel_count and sizes values for
// frame_count frames (zeros). Allocates.
void set_layout(ChannelCurves& curves, std::vector<JointChannels> layout, int frame_count);

// Takes a skeleton and its channel curves; returns the clip (quaternions inside), one key per
// frame. Promises unit quaternions. Costs O(frames * joints), computed in double precision.
Clip to_clip(const Skeleton& skeleton, const ChannelCurves& curves);

// Takes a skeleton, a clip and the channel layout to write; returns channel curves whose
// to_clip() reproduces the clip (exactly up to rounding for joints with 3 rotation channels
// and for translations on joints with 3 position channels). Euler angles are kept continuous
// from frame to frame (the solution nearest the previous frame, no ±360° jumps), so the
// curves are fit for editing. Costs O(frames * joints).
ChannelCurves to_channel_curves(const Skeleton& skeleton, const Clip& clip,
                                const std::vector<JointChannels>& layout);

// As above, in the layout of `reference` (the source's own curves), each frame's Euler angles
// chosen nearest the reference's values at that frame (its 360° copy and of the two Euler
// solutions, the one an animator sees in the source's curves), so a bake of an edit of the
// source has no curve jump the source does not have. Where the frame counts differ (a retimed
// clip), the nearest to the previous frame, starting nearest the reference's first frame.
// Costs O(frames * joints).
ChannelCurves to_channel_curves(const Skeleton& skeleton, const Clip& clip,
                                const ChannelCurves& reference);

}  // namespace toonamp
