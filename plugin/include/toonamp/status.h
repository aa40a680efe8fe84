#pragma once
// Status: how every toonamp call that can fail says what went wrong, in the core and in
// toonamp::io alike (docs/API.md, Errors: a clear error naming what and where, never a crash and
// never an exception of toonamp's). Calls that cannot fail return nothing.

#include <string>
#include <utility>

#include "toonamp/export.h"

namespace toonamp TOONAMP_VISIBLE {

enum class StatusCode {
  kOk = 0,
  kInvalidArgument,  // an argument is out of range, empty where it may not be, NaN, ...
  kNotFound,         // a handle that does not name a live object (destroyed or never made)
  kCycle,            // a parent link that would make an object its own ancestor
  kParse,            // malformed input text or bytes; the message reads "file:line:column: what"
                     // (line and column left out where they mean nothing; "file: byte N: what")
  kIo,               // a file that cannot be opened, read or written; the message names the path
};

// The result of a fallible call: ok(), or a code and a message naming the argument at fault.
// Costs a std::string only on failure.
class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}
  static Status ok_status() { return {}; }

  bool ok() const { return code_ == StatusCode::kOk; }
  explicit operator bool() const { return ok(); }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

}  // namespace toonamp
