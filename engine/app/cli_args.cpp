#include "cli_args.h"

#include <charconv>

namespace toonamp::cli {

Size parse_size(const std::string& text, const std::string& flag) {
  const auto bad = [&](const std::string& why) {
    return UsageError(flag + " " + text + ": " + why);
  };
  const auto x = text.find('x');
  if (x == std::string::npos || x == 0 || x + 1 == text.size())
    throw bad("expected WIDTHxHEIGHT, for example 1280x720");
  std::uint64_t v[2] = {0, 0};
  const std::string parts[2] = {text.substr(0, x), text.substr(x + 1)};
  for (int i = 0; i < 2; ++i) {
    const auto& p = parts[i];
    const auto r = std::from_chars(p.data(), p.data() + p.size(), v[i]);
    if (r.ec != std::errc() || r.ptr != p.data() + p.size())
      throw bad("expected WIDTHxHEIGHT with whole numbers, for example 1280x720");
  }
  if (v[0] < 1 || v[1] < 1 || v[0] > kMaxSide || v[1] > kMaxSide)
    throw bad("each side must be between 1 and " + std::to_string(kMaxSide) + " pixels");
  if (v[0] * v[1] > kMaxPixels)
    throw bad("that is " + std::to_string(v[0] * v[1]) + " pixels; the most is " +
              std::to_string(kMaxPixels) + " (8192x8192)");
  return {static_cast<std::uint32_t>(v[0]), static_cast<std::uint32_t>(v[1])};
}

Args::Args(int argc, char** argv, int first) {
  for (int i = first; i < argc; ++i) args_.emplace_back(argv[i]);
}

std::string Args::next() { return args_[i_++]; }

std::string Args::value_of(const std::string& flag) {
  if (done() || (peek().size() > 1 && peek().rfind("--", 0) == 0))
    throw UsageError(flag + " needs a value");
  return next();
}

}  // namespace toonamp::cli
