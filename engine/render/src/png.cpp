// PNG reading and atomic writing with libpng. libpng reports errors by longjmp, so each libpng
// call sequence lives in a function with only trivially destructible locals, and the error
// text is carried out in a PngError.

#include <png.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <system_error>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "toonamp/render/error.h"
#include "toonamp/render/image.h"

namespace toonamp::render {

namespace {

struct PngError {
  char message[256] = "";
};

void on_png_error(png_structp png, png_const_charp message) {
  auto* err = static_cast<PngError*>(png_get_error_ptr(png));
  std::snprintf(err->message, sizeof err->message, "%s", message ? message : "libpng error");
  png_longjmp(png, 1);
}

void on_png_warning(png_structp, png_const_charp) {}

// Returns false with err filled on failure. Only plain locals: longjmp skips destructors.
bool encode(std::FILE* file, const Image& image, PngError& err) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &err, on_png_error, on_png_warning);
  if (!png) {
    std::snprintf(err.message, sizeof err.message, "out of memory");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, info ? &info : nullptr);
    if (!err.message[0]) std::snprintf(err.message, sizeof err.message, "out of memory");
    return false;
  }
  png_init_io(png, file);
  png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (std::uint32_t y = 0; y < image.height; ++y)
    png_write_row(png, image.rgba.data() + std::size_t(y) * image.width * 4);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

struct Decoded {
  std::uint32_t width = 0, height = 0;
  unsigned char* pixels = nullptr;  // malloc'ed, width * height * 4
  png_bytep* rows = nullptr;        // malloc'ed; here (not a local) so it survives longjmp
};

bool decode(std::FILE* file, Decoded& out, PngError& err) {
  unsigned char signature[8];
  if (std::fread(signature, 1, 8, file) != 8 || png_sig_cmp(signature, 0, 8) != 0) {
    std::snprintf(err.message, sizeof err.message, "not a PNG file");
    return false;
  }
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &err, on_png_error, on_png_warning);
  if (!png) {
    std::snprintf(err.message, sizeof err.message, "out of memory");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
    std::free(out.rows);
    out.rows = nullptr;
    std::free(out.pixels);
    out.pixels = nullptr;
    if (!err.message[0]) std::snprintf(err.message, sizeof err.message, "out of memory");
    return false;
  }
  png_set_user_limits(png, 1u << 16, 1u << 16);
  png_init_io(png, file);
  png_set_sig_bytes(png, 8);
  png_read_info(png, info);
  const png_uint_32 w = png_get_image_width(png, info), h = png_get_image_height(png, info);
  const int color = png_get_color_type(png, info);
  if (png_get_bit_depth(png, info) == 16) png_set_strip_16(png);
  if (color == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if ((color & PNG_COLOR_MASK_COLOR) == 0) png_set_gray_to_rgb(png);
  if (png_get_bit_depth(png, info) < 8) png_set_expand(png);
  if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
  if ((color & PNG_COLOR_MASK_ALPHA) == 0 && !png_get_valid(png, info, PNG_INFO_tRNS))
    png_set_filler(png, 0xff, PNG_FILLER_AFTER);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  if (png_get_rowbytes(png, info) != std::size_t(w) * 4) png_error(png, "unsupported pixel layout");
  out.pixels = static_cast<unsigned char*>(std::malloc(std::size_t(w) * h * 4));
  out.rows = static_cast<png_bytep*>(std::malloc(sizeof(png_bytep) * h));
  if (!out.pixels || !out.rows) png_error(png, "out of memory");
  for (png_uint_32 y = 0; y < h; ++y) out.rows[y] = out.pixels + std::size_t(y) * w * 4;
  png_read_image(png, out.rows);
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  std::free(out.rows);
  out.rows = nullptr;
  out.width = w;
  out.height = h;
  return true;
}

std::string errno_text() { return std::system_category().message(errno); }

}  // namespace

void write_png(const std::filesystem::path& path, const Image& image) {
  const std::string name = path.string();
  if (image.width == 0 || image.height == 0 || image.rgba.size() != std::size_t(image.width) * image.height * 4)
    throw Error(name + ": cannot write a PNG of an image " + std::to_string(image.width) + "x" +
                std::to_string(image.height) + " with " + std::to_string(image.rgba.size()) + " bytes");
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::string temp_name = ".";  // built with += : GCC 12 warns falsely on "." + string (-Wrestrict)
  temp_name += path.filename().string();
  temp_name += ".tmp.XXXXXX";
  std::string temp = (dir / temp_name).string();
  const int fd = ::mkstemp(temp.data());
  if (fd < 0) throw Error(name + ": cannot create a temporary file in " + dir.string() + ": " + errno_text());
  // mkstemp makes the file 0600; give it the mode a plain create would (0666 less umask).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  std::FILE* file = ::fdopen(fd, "wb");
  if (!file) {
    const std::string why = errno_text();
    ::close(fd);
    ::unlink(temp.c_str());
    throw Error(name + ": cannot write: " + why);
  }
  PngError err;
  bool ok = encode(file, image, err);
  std::string why = err.message;
  if (ok && (std::fflush(file) != 0 || ::fsync(fd) != 0)) {
    ok = false;
    why = errno_text();
  }
  if (std::fclose(file) != 0 && ok) {
    ok = false;
    why = errno_text();
  }
  if (ok && std::rename(temp.c_str(), name.c_str()) != 0) {
    ok = false;
    why = errno_text();
  }
  if (!ok) {
    ::unlink(temp.c_str());
    throw Error(name + ": cannot write PNG: " + why);
  }
  // Make the rename itself durable.
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

Image read_png(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::FILE* file = std::fopen(name.c_str(), "rb");
  if (!file) throw Error(name + ": cannot open PNG: " + errno_text());
  Decoded decoded;
  PngError err;
  const bool ok = decode(file, decoded, err);
  std::fclose(file);
  if (!ok) throw Error(name + ": cannot read PNG: " + err.message);
  Image image;
  image.width = decoded.width;
  image.height = decoded.height;
  image.rgba.assign(decoded.pixels, decoded.pixels + std::size_t(decoded.width) * decoded.height * 4);
  std::free(decoded.pixels);
  return image;
}

}  // namespace toonamp::render
