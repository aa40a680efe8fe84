// The stylised walk's coefficient table: by joint name and channel, in JSON.

#include "toonamp/io/style_table.h"

#include <cmath>
#include <utility>

#include "failure.h"
#include "json_read.h"
#include "toonamp/io/file.h"
#include "toonamp/io/json.h"

namespace toonamp::io {

namespace {

constexpr int kVersion = 1;
constexpr double kMaxShift = 360.0;  // degrees: a shift past a whole turn is a typo
constexpr std::size_t kMaxFileBytes = std::size_t(64) << 20;

Status invalid(std::string what) { return {StatusCode::kInvalidArgument, std::move(what)}; }

// "Xrotation" -> Channel::x_rotation; false for anything else (positions are not style channels).
bool rotation_channel(std::string_view name, Channel& out) {
  for (Channel c : {Channel::x_rotation, Channel::y_rotation, Channel::z_rotation})
    if (channel_name(c) == name) {
      out = c;
      return true;
    }
  return false;
}

// "file:line:column: " when the entry was read from a file, else "".
std::string where(const NamedStyle& named, const NamedStyleChannel& c) {
  if (named.file.empty() || c.line == 0) return {};
  return detail::locate(named.file, c.line, c.column, "");
}

NamedStyle parse(std::string_view text, const std::string& file) {
  using namespace detail;
  const Json doc = detail::parse_json(text, file);
  ObjectFields root(file, doc, "the style table");
  const std::int64_t version = read_integer(file, root.required("toonamp_style"), "toonamp_style", 1, 1000);
  if (version != kVersion)
    fail_at(file, *root.optional("toonamp_style"),
            "toonamp_style is " + std::to_string(version) + "; this toonamp reads version " + std::to_string(kVersion));
  const Json& joints = root.required("joints");
  if (joints.kind != Json::Kind::object)
    fail_at(file, joints, std::string("joints must be an object of joint names, not ") + Json::kind_name(joints.kind));
  root.finish();
  NamedStyle out;
  out.file = file;
  for (const auto& [joint, channels] : joints.members) {
    if (joint.empty()) fail_at(file, channels, "a joint name is empty");
    if (channels.kind != Json::Kind::object)
      fail_at(file, channels, "joint '" + joint + "' must be an object of channels, not " + Json::kind_name(channels.kind));
    for (const auto& [name, shifts] : channels.members) {
      NamedStyleChannel c;
      c.joint = joint;
      c.line = shifts.key_line;
      c.column = shifts.key_column;
      if (!rotation_channel(name, c.channel)) {
        Json at;
        at.line = shifts.key_line;
        at.column = shifts.key_column;
        fail_at(file, at, "joint '" + joint + "' lists channel '" + name +
                              "'; a style moves rotation channels only (Xrotation, Yrotation, Zrotation)");
      }
      ObjectFields f(file, shifts, "joint '" + joint + "' channel " + name);
      const std::string what = joint + " " + name;
      c.maximum_shift = static_cast<float>(read_number(file, f.required("maximum"), what + " maximum", -kMaxShift, kMaxShift));
      c.minimum_shift = static_cast<float>(read_number(file, f.required("minimum"), what + " minimum", -kMaxShift, kMaxShift));
      f.finish();
      out.channels.push_back(std::move(c));
    }
  }
  return out;
}

}  // namespace

Status name_style(const Skeleton& skeleton, const std::vector<JointChannels>& layout, const StyleCoefficients& style,
                  NamedStyle& out) {
  if (layout.size() != skeleton.joints.size())
    return invalid("the style's layout has " + std::to_string(layout.size()) + " joints; the skeleton has " +
                   std::to_string(skeleton.joints.size()));
  std::size_t channels = 0;
  for (const JointChannels& jc : layout) channels += jc.count;
  if (style.maximum_shift.size() != channels || style.minimum_shift.size() != channels ||
      style.learned.size() != channels)
    return invalid("the style has " + std::to_string(style.maximum_shift.size()) + " channels; its layout has " +
                   std::to_string(channels));
  NamedStyle named;
  std::size_t ch = 0;
  for (std::size_t j = 0; j < layout.size(); ++j)
    for (int k = 0; k < layout[j].count; ++k, ++ch)
      if (style.learned[ch] && is_rotation(layout[j].channels[k]))
        named.channels.push_back({skeleton.joints[j].name, layout[j].channels[k], style.maximum_shift[ch],
                                  style.minimum_shift[ch], 0, 0});
  out = std::move(named);
  return {};
}

Status resolve_style(const NamedStyle& named, const Skeleton& skeleton, const std::vector<JointChannels>& layout,
                     StyleCoefficients& out) {
  if (layout.size() != skeleton.joints.size())
    return invalid("the clip's layout has " + std::to_string(layout.size()) + " joints; the skeleton has " +
                   std::to_string(skeleton.joints.size()));
  std::vector<int> first(layout.size(), 0);
  int channels = 0;
  for (std::size_t j = 0; j < layout.size(); ++j) {
    first[j] = channels;
    channels += layout[j].count;
  }
  StyleCoefficients s;
  s.maximum_shift.assign(std::size_t(channels), 0.f);
  s.minimum_shift.assign(std::size_t(channels), 0.f);
  s.learned.assign(std::size_t(channels), 0);
  for (const NamedStyleChannel& c : named.channels) {
    const int j = skeleton.find(c.joint);
    if (j < 0)
      return invalid(where(named, c) + "the style moves joint '" + c.joint +
                     "', which this skeleton does not have (learned on a skeleton of another shape?)");
    const JointChannels& jc = layout[std::size_t(j)];
    int k = 0;
    while (k < jc.count && jc.channels[std::size_t(k)] != c.channel) ++k;
    if (k == jc.count)
      return invalid(where(named, c) + "the style moves joint '" + c.joint + "' about " +
                     std::string(channel_name(c.channel)) + ", a channel this skeleton's '" + c.joint +
                     "' does not list");
    if (!std::isfinite(c.maximum_shift) || !std::isfinite(c.minimum_shift))
      return invalid(where(named, c) + "the style's shifts of '" + c.joint + "' " +
                     std::string(channel_name(c.channel)) + " are not finite");
    const std::size_t ch = std::size_t(first[std::size_t(j)] + k);
    s.maximum_shift[ch] = c.maximum_shift;
    s.minimum_shift[ch] = c.minimum_shift;
    s.learned[ch] = 1;
  }
  out = std::move(s);
  return {};
}

std::string format_style_table(const NamedStyle& named) {
  Json root = Json::make_object();
  root.add("toonamp_style", Json::make_number(kVersion));
  Json joints = Json::make_object();
  for (const NamedStyleChannel& c : named.channels) {
    Json shifts = Json::make_object();
    shifts.add("maximum", Json::make_float(c.maximum_shift));
    shifts.add("minimum", Json::make_float(c.minimum_shift));
    Json* joint = nullptr;
    for (auto& [name, value] : joints.members)
      if (name == c.joint) joint = &value;
    if (!joint) joint = &joints.add(c.joint, Json::make_object());
    joint->add(std::string(channel_name(c.channel)), std::move(shifts));
  }
  root.add("joints", std::move(joints));
  return write_json(root);
}

Status parse_style_table(std::string_view text, const std::string& file, NamedStyle& out) {
  return detail::guarded([&] { out = parse(text, file); });
}

Status read_style_table(const std::string& path, NamedStyle& out) {
  return detail::guarded([&] { out = parse(detail::read_whole_file(path, kMaxFileBytes), path); });
}

Status write_style_table(const std::string& path, const NamedStyle& named) {
  return write_file_atomic(path, format_style_table(named));
}

}  // namespace toonamp::io
