#pragma once
// The engine's tools stop on the first file they cannot use. toonamp::io reports every failure
// as a Status; these turn one into the tools' exceptions: InputError for a file that cannot be
// read or is malformed (bad input: the CLI exits 2), std::runtime_error for one that cannot be
// written.

#include <stdexcept>

#include "toonamp/status.h"

namespace toonamp::scene {

// A file that cannot be read or is malformed: what() is the Status's message ("file:line:column:
// what", or "path: why" for a file that cannot be opened).
struct InputError : std::runtime_error {
  explicit InputError(const Status& st) : std::runtime_error(st.message()), code(st.code()) {}
  StatusCode code;
};

// Takes the Status of a read; throws InputError when it failed. O(1).
inline void check_read(const Status& st) {
  if (!st) throw InputError(st);
}

// Takes the Status of a write; throws std::runtime_error with its message when it failed. O(1).
inline void check_written(const Status& st) {
  if (!st) throw std::runtime_error(st.message());
}

}  // namespace toonamp::scene
