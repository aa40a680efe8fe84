#pragma once
// Base64 as glTF data URIs use it (standard and URL-safe alphabets, '=' padding).

#include <string>
#include <string_view>

#include "toonamp/export.h"
#include "toonamp/status.h"

namespace toonamp TOONAMP_VISIBLE {
namespace io {

// Decodes `in` into `out`. Fails with kParse naming the position ("base64: character '#' at 12
// is not in the alphabet") on a character outside the alphabet or anything but padding after the
// first '='; `out` then holds what was decoded before it. O(size).
Status decode_base64(std::string_view in, std::string& out);

}  // namespace io
}  // namespace toonamp
