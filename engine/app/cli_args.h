#pragma once
// Command-line parsing for the toonamp CLI: small, strict, and with messages a user can act on.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace toonamp::cli {

// A mistake in how the tool was called; main() prints it and exits with 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Size {
  std::uint32_t width = 0, height = 0;
};

// Largest side and pixel count an output image may have (the GPU target and the PNG in memory).
constexpr std::uint32_t kMaxSide = 16384;
constexpr std::uint64_t kMaxPixels = 8192ull * 8192ull;

// Parses "WxH" (e.g. 1280x720). Throws UsageError naming the flag and what is wrong.
Size parse_size(const std::string& text, const std::string& flag);

// Walks argv: positional arguments and --flag value pairs.
class Args {
 public:
  Args(int argc, char** argv, int first);
  bool done() const { return i_ >= args_.size(); }
  const std::string& peek() const { return args_[i_]; }
  std::string next();                          // the next argument
  std::string value_of(const std::string& flag);  // the value after a flag, or UsageError

 private:
  std::vector<std::string> args_;
  std::size_t i_ = 0;
};

}  // namespace toonamp::cli
