#pragma once
// toonamp::io in the tests: readers that fail the test (with the Status's message) instead of
// returning a Status, for tests that need a file to go on; and a failure's message read back into
// its parts ("file:line:column: what").

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>

#include "toonamp/io/bvh.h"
#include "toonamp/io/gltf.h"
#include "toonamp/io/scene.h"

namespace toonamp::test {

inline io::Bvh load_bvh(const std::string& path) {
  io::Bvh b;
  const Status st = io::read_bvh(path, b);
  EXPECT_TRUE(st.ok()) << st.message();
  return b;
}

inline io::Bvh bvh_of(std::string_view text, const std::string& name) {
  io::Bvh b;
  const Status st = io::parse_bvh(text, name, b);
  EXPECT_TRUE(st.ok()) << st.message();
  return b;
}

inline std::string bvh_text(const Skeleton& skeleton, const ChannelCurves& curves) {
  std::string text;
  const Status st = io::format_bvh(skeleton, curves, text);
  EXPECT_TRUE(st.ok()) << st.message();
  return text;
}

inline io::Gltf load_gltf(const std::string& path, const io::GltfOptions& options = {}) {
  io::Gltf g;
  const Status st = io::read_gltf(path, g, options);
  EXPECT_TRUE(st.ok()) << st.message();
  return g;
}

inline io::Gltf gltf_of(std::string_view bytes, const std::string& name, const std::string& base_dir,
                        const io::GltfOptions& options = {}) {
  io::Gltf g;
  const Status st = io::parse_gltf(bytes, name, base_dir, g, options);
  EXPECT_TRUE(st.ok()) << st.message();
  return g;
}

inline io::Scene scene_of(const std::string& text, const std::string& file, const io::SceneLimits& limits = {}) {
  io::Scene s;
  const Status st = io::parse_scene(text, file, s, limits);
  EXPECT_TRUE(st.ok()) << st.message();
  return s;
}

inline io::Scene load_scene_file(const std::string& path) {
  io::Scene s;
  const Status st = io::load_scene(path, s);
  EXPECT_TRUE(st.ok()) << st.message();
  return s;
}

// A failure's message "file:line:column: what" in parts (line and column 0 where the message has
// none, as for a file that cannot be opened: "path: what").
struct ErrorParts {
  std::string file;
  std::uint32_t line = 0, column = 0;
  std::string message;  // what follows the location
};

inline ErrorParts error_parts(const Status& st) {
  ErrorParts p;
  const std::string& m = st.message();
  const std::size_t colon = m.find(": ");
  if (colon == std::string::npos) {
    p.message = m;
    return p;
  }
  std::string where = m.substr(0, colon);
  p.message = m.substr(colon + 2);
  // Up to two numbers at the end of the location: :line, then :line:column.
  std::uint32_t numbers[2] = {0, 0};
  int found = 0;
  while (found < 2) {
    const std::size_t at = where.rfind(':');
    if (at == std::string::npos || at + 1 == where.size()) break;
    const std::string tail = where.substr(at + 1);
    if (tail.find_first_not_of("0123456789") != std::string::npos) break;
    numbers[found++] = static_cast<std::uint32_t>(std::stoul(tail));
    where.resize(at);
  }
  p.file = where;
  if (found == 2) {
    p.line = numbers[1];
    p.column = numbers[0];
  } else if (found == 1) {
    p.line = numbers[0];
  }
  return p;
}

// A failed Status as the tests check it: the whole message (what()) and its parts.
struct Failed {
  explicit Failed(Status st = {}) : status(std::move(st)), parts(error_parts(status)) {}
  std::uint32_t line() const { return parts.line; }
  std::uint32_t column() const { return parts.column; }
  const std::string& message() const { return parts.message; }
  const char* what() const { return status.message().c_str(); }

  Status status;
  ErrorParts parts;
};

}  // namespace toonamp::test
