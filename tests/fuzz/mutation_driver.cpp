// A deterministic stand-in for libFuzzer, so the readers' fuzz entry points run in every build
// (GCC, AddressSanitizer) as a ctest in bounded time: each seed file as it is, then
// `iterations` mutants of it (truncations, flipped bytes, deleted or doubled spans, numbers
// and tokens a reader must survive), the same on every run.
//
//   toonamp-fuzz-READER ITERATIONS SEED_FILE_OR_FOLDER...
//
// Missing seed paths are reported and skipped (the shared data is absent in a fresh clone);
// files over 64 KiB are skipped to keep the run short.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

namespace fs = std::filesystem;

// What readers trip over: structure, numbers at and past the limits, the formats' keywords.
const std::string kTokens[] = {
    "{", "}", "[", "]", "\"", ",", ":", "-", "0", "-1", "1e39", "-1e39", "1e309", "nan", "inf",
    "4294967295", "4294967296", "2147483648", "99999999999999999999", "0.0000001", "\n", "\r\n",
    "\r", "\t", " ", "ROOT", "JOINT", "End Site", "CHANNELS 6", "CHANNELS 7", "CHANNELS -3",
    "OFFSET", "MOTION", "HIERARCHY", "Frames: 1000000000", "Frame Time: 0", "Frame Time: -1",
    "Xrotation", "Yposition", "Zrotation Zrotation", "\"accessors\"", "\"bufferView\"",
    "\"byteOffset\"", "\"byteLength\"", "\"count\"", "\"uri\"", "\"nodes\"", "\"children\"",
    "\"path\"", "\"weights\"", "\"targets\"", "\"sparse\"", "\"CUBICSPLINE\"", "null", "true",
    "data:application/octet-stream;base64,", "glTF", std::string(1, '\0')};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string mutate(std::string t, std::mt19937& rng) {
  const int edits = 1 + static_cast<int>(rng() % 4);
  for (int e = 0; e < edits; ++e) {
    const size_t n = t.size();
    const size_t at = n ? rng() % n : 0;
    switch (rng() % 7) {
      case 0: t.resize(at); break;                                              // truncate
      case 1: if (n) t[at] = static_cast<char>(rng() & 0xFF); break;           // flip a byte
      case 2: t.insert(at, kTokens[rng() % std::size(kTokens)]); break;        // insert a token
      case 3: t.erase(at, std::min<size_t>(n - at, 1 + rng() % 64)); break;    // delete a span
      case 4: t.insert(at, t.substr(at, 1 + rng() % 256)); break;              // double a span
      case 5: {                                                                // replace a number
        size_t d = t.find_first_of("0123456789", at);
        if (d == std::string::npos) break;
        size_t end = t.find_first_not_of("0123456789.eE+-", d);
        t.replace(d, (end == std::string::npos ? t.size() : end) - d, kTokens[8 + rng() % 12]);
        break;
      }
      case 6: if (n > 1) std::swap(t[at], t[rng() % n]); break;                // swap two bytes
    }
  }
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s ITERATIONS SEED_FILE_OR_FOLDER...\n", argv[0]);
    return 2;
  }
  const int iterations = std::atoi(argv[1]);
  std::vector<fs::path> seeds;
  for (int i = 2; i < argc; ++i) {
    const fs::path p(argv[i]);
    if (fs::is_directory(p)) {
      for (const auto& e : fs::recursive_directory_iterator(p))
        if (e.is_regular_file()) seeds.push_back(e.path());
    } else if (fs::is_regular_file(p)) {
      seeds.push_back(p);
    } else {
      std::printf("seed path absent, skipped: %s\n", p.string().c_str());
    }
  }
  std::sort(seeds.begin(), seeds.end());
  std::size_t inputs = 0, files = 0;
  for (size_t s = 0; s < seeds.size(); ++s) {
    const std::string original = slurp(seeds[s]);
    if (original.size() > (64u << 10)) continue;
    ++files;
    std::mt19937 rng(static_cast<std::uint32_t>(1000 + s));
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(original.data()), original.size());
    for (int i = 0; i < iterations; ++i) {
      const std::string t = mutate(original, rng);
      LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(t.data()), t.size());
    }
    inputs += 1 + static_cast<std::size_t>(iterations);
  }
  std::printf("%zu inputs from %zu seed files: no crash\n", inputs, files);
  return files > 0 ? 0 : 1;
}
