#include "toonamp/io/file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "failure.h"

namespace toonamp::io {

namespace detail {

std::string locate(const std::string& file, std::uint32_t line, std::uint32_t column,
                   const std::string& message) {
  std::ostringstream s;
  s << file;
  if (line > 0) {
    s << ':' << line;
    if (column > 0) s << ':' << column;
  }
  s << ": " << message;
  return s.str();
}

std::string read_whole_file(const std::string& path, std::size_t max_bytes) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) io_failure(path + ": cannot read file: it is a folder");
  std::ifstream in(path, std::ios::binary);
  if (!in) io_failure(path + ": cannot open file: " + std::strerror(errno));
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) io_failure(path + ": cannot read file (is it a directory?)");
  if (static_cast<std::size_t>(size) > max_bytes)
    io_failure(path + ": file is " + std::to_string(size) + " bytes; the limit is " + std::to_string(max_bytes));
  in.seekg(0, std::ios::beg);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  if (!in.read(bytes.data(), size)) io_failure(path + ": cannot read file");
  return bytes;
}

}  // namespace detail

Status read_file(const std::string& path, std::size_t max_bytes, std::string& out) {
  return detail::guarded([&] { out = detail::read_whole_file(path, max_bytes); });
}

Status write_file_atomic(const std::string& path, const std::string& bytes) {
  // Same directory as the target so rename() is atomic on one file system.
  std::string tmp = path + ".tmp-XXXXXX";
  int fd = mkstemp(tmp.data());
  if (fd < 0) return {StatusCode::kIo, path + ": cannot create a file there: " + std::strerror(errno)};
  auto fail = [&](const char* what) -> Status {
    const int err = errno;
    ::close(fd);
    std::remove(tmp.c_str());
    return {StatusCode::kIo, path + ": " + what + ": " + std::strerror(err)};
  };
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return fail("cannot write");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fchmod(fd, 0644) != 0) return fail("cannot set permissions");
  if (::fsync(fd) != 0) return fail("cannot flush to disk");
  if (::close(fd) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    return {StatusCode::kIo, path + ": cannot close: " + std::strerror(err)};
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    return {StatusCode::kIo, path + ": cannot replace: " + std::strerror(err)};
  }
  return {};
}

}  // namespace toonamp::io
