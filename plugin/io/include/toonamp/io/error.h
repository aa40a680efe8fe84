#pragma once
// The one error type every toonamp reader throws: what is wrong and where.

#include <cstdint>
#include <stdexcept>
#include <string>

#include "toonamp/export.h"

namespace toonamp TOONAMP_VISIBLE {
namespace io {

// A problem in an input file. what() reads "file:line:column: message" (line/column omitted
// when zero, e.g. for a file that cannot be opened), so a user can jump straight to it.
class ParseError : public std::runtime_error {
 public:
  ParseError(std::string file, std::uint32_t line, std::uint32_t column, std::string message);

  const std::string& file() const { return file_; }
  std::uint32_t line() const { return line_; }
  std::uint32_t column() const { return column_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  std::uint32_t line_;
  std::uint32_t column_;
  std::string message_;
};

// Reads a whole file into memory, refusing files over max_bytes (so a huge or endless file
// cannot exhaust memory). Throws ParseError naming the file when it cannot be read.
std::string read_file(const std::string& path, std::size_t max_bytes);

// Writes bytes atomically: a temporary file beside the target, fsync, rename. On failure the
// target is untouched and no temporary is left behind. Throws std::runtime_error naming the path.
void write_file_atomic(const std::string& path, const std::string& bytes);

}  // namespace io
}  // namespace toonamp
