#pragma once
// How the readers stop inside toonamp::io: at the first problem, deep in a parser, they throw a
// Failure; every public function catches it at its boundary (guarded) and returns it as a
// Status, so no exception of toonamp's leaves the library. Out of memory stays std::bad_alloc.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>

#include "toonamp/status.h"

namespace toonamp::io::detail {

// A problem that ends a read or a write: its Status code and message.
class Failure : public std::runtime_error {
 public:
  Failure(StatusCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  StatusCode code() const { return code_; }

 private:
  StatusCode code_;
};

// Takes a file, a line and column (0: none) and a message; returns "file:line:column: message"
// (line and column left out when 0), what every reader's error reads.
std::string locate(const std::string& file, std::uint32_t line, std::uint32_t column, const std::string& message);

// A malformed input (kParse), located as locate() writes it.
class ParseError : public Failure {
 public:
  ParseError(const std::string& file, std::uint32_t line, std::uint32_t column, const std::string& message)
      : Failure(StatusCode::kParse, locate(file, line, column, message)) {}
};

// A file that cannot be opened, read or written (kIo): "path: why".
[[noreturn]] inline void io_failure(const std::string& message) { throw Failure(StatusCode::kIo, message); }

// Throws a failed Status of a public call made inside a reader as it is; returns on ok.
inline void rethrow(const Status& st) {
  if (!st) throw Failure(st.code(), st.message());
}

// Runs body(); returns ok, or the Failure it threw as a Status.
template <class Body>
Status guarded(Body&& body) {
  try {
    std::forward<Body>(body)();
    return {};
  } catch (const Failure& f) {
    return {f.code(), f.what()};
  }
}

// Reads a whole file, refusing files over max_bytes (so a huge or endless file cannot exhaust
// memory); throws a kIo Failure naming the file when it cannot be read.
std::string read_whole_file(const std::string& path, std::size_t max_bytes);

}  // namespace toonamp::io::detail
