#include "toonamp/io/error.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace toonamp::io {

namespace {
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
}  // namespace

ParseError::ParseError(std::string file, std::uint32_t line, std::uint32_t column,
                       std::string message)
    : std::runtime_error(locate(file, line, column, message)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      message_(std::move(message)) {}

std::string read_file(const std::string& path, std::size_t max_bytes) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw ParseError(path, 0, 0, "cannot read file: it is a folder");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(path, 0, 0, std::string("cannot open file: ") + std::strerror(errno));
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw ParseError(path, 0, 0, "cannot read file (is it a directory?)");
  if (static_cast<std::size_t>(size) > max_bytes)
    throw ParseError(path, 0, 0,
                     "file is " + std::to_string(size) + " bytes; the limit is " +
                         std::to_string(max_bytes));
  in.seekg(0, std::ios::beg);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  if (!in.read(bytes.data(), size)) throw ParseError(path, 0, 0, "cannot read file");
  return bytes;
}

void write_file_atomic(const std::string& path, const std::string& bytes) {
  // Same directory as the target so rename() is atomic on one file system.
  std::string tmp = path + ".tmp-XXXXXX";
  int fd = mkstemp(tmp.data());
  if (fd < 0) throw std::runtime_error(path + ": cannot create a file there: " + std::strerror(errno));
  auto fail = [&](const char* what) {
    const int err = errno;
    ::close(fd);
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": " + what + ": " + std::strerror(err));
  };
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("cannot write");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fchmod(fd, 0644) != 0) fail("cannot set permissions");
  if (::fsync(fd) != 0) fail("cannot flush to disk");
  if (::close(fd) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot close: " + std::strerror(errno));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot replace: " + std::strerror(err));
  }
}

}  // namespace toonamp::io
