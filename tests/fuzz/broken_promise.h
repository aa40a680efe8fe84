#pragma once
// What a fuzz entry point does when a reader breaks one of its promises: say which and stop
// (libFuzzer and the mutation driver both report an abort as a crash, with the input).

#include <cstdio>
#include <cstdlib>
#include <string>

namespace toonamp::fuzz {

[[noreturn]] inline void broken(const char* reader, const char* what, const std::string& detail) {
  std::fprintf(stderr, "%s reader broke its promise: %s: %s\n", reader, what, detail.c_str());
  std::abort();
}

}  // namespace toonamp::fuzz
