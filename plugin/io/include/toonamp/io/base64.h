#pragma once
// Base64 as glTF data URIs use it (standard and URL-safe alphabets, '=' padding).

#include <string>
#include <string_view>

#include "toonamp/export.h"

namespace toonamp TOONAMP_VISIBLE {
namespace io {

// Decodes `in` into `out`. Returns false on a character outside the alphabet or anything but
// padding after the first '='. O(size).
bool decode_base64(std::string_view in, std::string& out);

}  // namespace io
}  // namespace toonamp
