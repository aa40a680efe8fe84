#pragma once
// BVH motion capture: read and write (docs/ARCHITECTURE.md, Skeleton and clip).
//
// Reads any rotation order per joint, 0 to 6 channels on any joint in any order (rotation
// before position on the root included), End Sites, CRLF / LF / CR / mixed line endings,
// tabs, and frame times of any precision (kept exactly as a double). Bad input throws
// toonamp::io::ParseError whose what() is "file:line:column: what is wrong"; no input crashes.

#include <string>
#include <string_view>

#include "toonamp/export.h"
#include "toonamp/io/error.h"
#include "toonamp/skeleton/channels.h"
#include "toonamp/skeleton/skeleton.h"

namespace toonamp TOONAMP_VISIBLE {
namespace io {

// A BVH file in memory: the skeleton (End Sites as joints with end_site = true) and the
// MOTION block as channel curves, one JointChannels per skeleton joint.
struct Bvh {
  Skeleton skeleton;
  ChannelCurves curves;
};

// Takes BVH text and the name to report in errors; returns the parsed file. Throws ParseError
// naming line and column for: a missing HIERARCHY or MOTION, unbalanced braces, unknown
// keywords or channel names, a channel listed twice, a non-numeric or non-finite value, a row
// with too few or too many values, a Frames count that disagrees with the rows. Costs O(bytes).
Bvh parse_bvh(std::string_view text, const std::string& file_name);

// Takes a path; reads and parses it (files over 1 GiB are refused). Throws ParseError.
Bvh read_bvh(const std::string& path);

// Takes a skeleton and its channel curves (same joint count); returns BVH text with LF line
// endings, tab indentation, and every value written in the shortest form that reads back to
// the same float (frame time: the same double). parse_bvh(format_bvh(s, c)) == (s, c).
std::string format_bvh(const Skeleton& skeleton, const ChannelCurves& curves);

// Writes format_bvh() to path atomically (temp file, fsync, rename). Throws std::runtime_error
// naming the path on failure; the previous file is then untouched.
void write_bvh(const std::string& path, const Skeleton& skeleton, const ChannelCurves& curves);

}  // namespace io
}  // namespace toonamp
