// Fuzz entry point of the BVH reader (libFuzzer's LLVMFuzzerTestOneInput; the same function is
// driven by mutation_driver.cpp where clang's libFuzzer is not available). Any bytes must give
// a parsed file or a kParse Status, never a crash, a hang or an exception, and what parses
// must keep the reader's promises: a valid skeleton, a clip with a finite pose on every frame,
// and a file that writes and reads back.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "toonamp/io/bvh.h"
#include "broken_promise.h"
#include "toonamp/skeleton/channels.h"

namespace {
[[noreturn]] void broken(const char* what, const std::string& detail) { toonamp::fuzz::broken("BVH", what, detail); }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace toonamp;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  io::Bvh b;
  if (const Status st = io::parse_bvh(text, "fuzz.bvh", b); !st) {
    if (st.code() != StatusCode::kParse) broken("error", "not a parse error: " + st.message());
    return 0;  // a clear error is the right answer to bad input
  }
  if (const Status st = validate(b.skeleton); !st) broken("skeleton", st.message());
  const Clip clip = to_clip(b.skeleton, b.curves);
  if (const Status st = validate(b.skeleton, clip); !st) broken("clip", st.message());
  std::string written;
  if (const Status st = io::format_bvh(b.skeleton, b.curves, written); !st) broken("write", st.message());
  io::Bvh back;
  if (const Status st = io::parse_bvh(written, "again.bvh", back); !st) broken("round trip", st.message());
  if (back.skeleton.size() != b.skeleton.size() || back.curves.frame_count != b.curves.frame_count)
    broken("round trip", "the written file reads back with another shape");
  return 0;
}
