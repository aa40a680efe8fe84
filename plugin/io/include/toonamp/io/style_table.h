#pragma once
// The stylised walk's coefficients as a table an animator can read and edit: per joint *name*
// and rotation channel, how far its peaks (maximum) and troughs (minimum) move, in degrees. By
// name, so a table learned on one skeleton applies to any skeleton with the same joint names.
//
//   { "toonamp_style": 1,
//     "joints": { "Spine": { "Xrotation": { "maximum": 4.1, "minimum": -3.2 }, ... }, ... } }
//
// Errors read "file:line:column: what", as the scene reader's do.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "toonamp/export.h"
#include "toonamp/skeleton/channels.h"
#include "toonamp/skeleton/style.h"
#include "toonamp/status.h"

namespace toonamp TOONAMP_VISIBLE {
namespace io {

// One learned channel of one joint, by name; where it was read (0: not from a file).
struct NamedStyleChannel {
  std::string joint;
  Channel channel = Channel::x_rotation;
  float maximum_shift = 0.f;
  float minimum_shift = 0.f;
  std::uint32_t line = 0, column = 0;
};

struct NamedStyle {
  std::string file;  // where it was read ("" when made in memory): errors name it
  std::vector<NamedStyleChannel> channels;
};

// Takes a skeleton, the layout the coefficients were learned in and the coefficients; returns
// every learned channel by joint name. Fails with kInvalidArgument when the three do not fit
// together; `out` is then unchanged. O(channels).
Status name_style(const Skeleton& skeleton, const std::vector<JointChannels>& layout,
                  const StyleCoefficients& style, NamedStyle& out);

// Takes a named style, a skeleton and the layout of the clip to style (one per joint); writes to
// `out` coefficients for that layout (channels the table does not name: not learned). Fails
// with kInvalidArgument naming the joint (and, from a file, its line and column) when a joint is
// not in the skeleton or does not list that rotation channel; `out` is then unchanged.
// O(channels * joints).
Status resolve_style(const NamedStyle& named, const Skeleton& skeleton, const std::vector<JointChannels>& layout,
                     StyleCoefficients& out);

// Returns the table as JSON text (shortest round-trip floats: reading it back gives the same
// numbers). O(channels).
std::string format_style_table(const NamedStyle& named);

// Takes JSON text and the name to report; writes the table to `out`. Fails with kParse
// ("file:line:column: what") on bad JSON, an unknown field, a channel that is not a rotation
// ("Xrotation", "Yrotation", "Zrotation"), a shift that is not a number in [-360, 360], or a
// missing maximum or minimum; `out` is then unchanged. O(bytes).
Status parse_style_table(std::string_view text, const std::string& file, NamedStyle& out);

// read_file + parse_style_table (files over 64 MiB are refused). O(bytes).
Status read_style_table(const std::string& path, NamedStyle& out);

// Writes format_style_table atomically (temp file, fsync, rename); on failure the previous file
// is untouched. O(bytes).
Status write_style_table(const std::string& path, const NamedStyle& named);

}  // namespace io
}  // namespace toonamp
