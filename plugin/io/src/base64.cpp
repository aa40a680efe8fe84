#include "toonamp/io/base64.h"

#include <cstdint>
#include <string>

namespace toonamp::io {

namespace {
Status bad_character(std::string_view in, std::size_t at, const char* what) {
  const unsigned char c = static_cast<unsigned char>(in[at]);
  const std::string shown = c >= 0x20 && c < 0x7F ? std::string("'") + static_cast<char>(c) + "'" : "byte " + std::to_string(c);
  return {StatusCode::kParse, "base64: " + shown + " at " + std::to_string(at) + " " + what};
}
}  // namespace

Status decode_base64(std::string_view in, std::string& out) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+' || c == '-') return 62;
    if (c == '/' || c == '_') return 63;
    return -1;
  };
  out.clear();
  out.reserve(in.size() / 4 * 3);
  std::uint32_t acc = 0;
  int bits = 0;
  std::size_t i = 0;
  for (; i < in.size() && in[i] != '='; ++i) {
    const int v = value(in[i]);
    if (v < 0) return bad_character(in, i, "is not in the alphabet");
    acc = (acc << 6) | static_cast<std::uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((acc >> bits) & 0xFF));
    }
  }
  for (; i < in.size(); ++i)
    if (in[i] != '=') return bad_character(in, i, "follows the padding");
  return {};
}

}  // namespace toonamp::io
