#pragma once
// BVH motion capture: read and write (docs/ARCHITECTURE.md, Skeleton and clip).
//
// Reads any rotation order per joint, 0 to 6 channels on any joint in any order (rotation
// before position on the root included), End Sites, CRLF / LF / CR / mixed line endings,
// tabs, and frame times of any precision (kept exactly as a double). Bad input is a kParse Status
// whose message is "file:line:column: what is wrong"; no input crashes. What reads but is off the
// format in a way other tools accept (more data rows than the Frames line says) is read, with a
// warning "file:line: warning: what".

#include <string>
#include <string_view>
#include <vector>

#include "toonamp/export.h"
#include "toonamp/status.h"
#include "toonamp/skeleton/channels.h"
#include "toonamp/skeleton/skeleton.h"

namespace toonamp TOONAMP_VISIBLE {
namespace io {

// A BVH file in memory: the skeleton (End Sites as joints with end_site = true) and the
// MOTION block as channel curves, one JointChannels per skeleton joint; and what the reader
// accepted but a user should hear ("file:line: warning: what"), in file order.
struct Bvh {
  Skeleton skeleton;
  ChannelCurves curves;
  std::vector<std::string> warnings;
};

// Takes BVH text and the name to report in errors; writes the parsed file to `out`. Fails with
// kParse naming line and column for: a missing HIERARCHY or MOTION, unbalanced braces, unknown
// keywords or channel names, a channel listed twice, a non-numeric or non-finite value, a row
// with too few or too many values (a cut row included), fewer whole rows than the Frames count;
// `out` is then unchanged. More rows than the count are all read (frame_count is the rows read)
// with one warning naming the first extra row's line. Costs O(bytes).
Status parse_bvh(std::string_view text, const std::string& file_name, Bvh& out);

// Takes a path; reads and parses it into `out` (files over 1 GiB are refused). Fails with kIo
// naming the path when it cannot be read, or as parse_bvh. Costs O(bytes).
Status read_bvh(const std::string& path, Bvh& out);

// Takes a skeleton and its channel curves (same joint count); writes to `text` BVH with LF line
// endings, tab indentation, and every value written in the shortest form that reads back to
// the same float (frame time: the same double): parse_bvh of it gives (s, c) back. Fails with
// kInvalidArgument when the curves do not match the skeleton or its parents are out of order.
// Costs O(keys).
Status format_bvh(const Skeleton& skeleton, const ChannelCurves& curves, std::string& text);

// Writes format_bvh() to path atomically (temp file, fsync, rename). Fails as format_bvh, or
// with kIo naming the path; the previous file is then untouched. Costs O(keys).
Status write_bvh(const std::string& path, const Skeleton& skeleton, const ChannelCurves& curves);

}  // namespace io
}  // namespace toonamp
