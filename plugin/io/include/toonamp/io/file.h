#pragma once
// Whole files in and out, as every reader and writer of toonamp::io uses them. Failures are a
// Status (kIo) naming the path: "path: cannot open file: No such file or directory".

#include <cstddef>
#include <string>

#include "toonamp/export.h"
#include "toonamp/status.h"

namespace toonamp TOONAMP_VISIBLE {
namespace io {

// Reads a whole file into `out`, refusing files over max_bytes (so a huge or endless file cannot
// exhaust memory). Fails with kIo naming the file when it is missing, a folder, too big or cannot
// be read; `out` is then unchanged. O(bytes).
Status read_file(const std::string& path, std::size_t max_bytes, std::string& out);

// Writes bytes atomically: a temporary file beside the target, fsync, rename. Fails with kIo
// naming the path and the reason; the target is then untouched and no temporary is left behind.
// O(bytes).
Status write_file_atomic(const std::string& path, const std::string& bytes);

}  // namespace io
}  // namespace toonamp
