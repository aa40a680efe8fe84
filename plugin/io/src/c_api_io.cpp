// toonamp_io_c.h: the file readers (BVH, glTF) behind the C API. A loaded skeleton and clip are
// handed to toonamp_skeleton_create and toonamp_clip_create as plain data, so a file's handles
// are checked and built exactly as a game's own data would be; errors go to toonamp_last_error()
// through toonamp_set_last_error (this library sees only the core's public API).
#include "toonamp/toonamp_io_c.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include "toonamp/io/bvh.h"
#include "toonamp/io/gltf.h"
#include "toonamp/skeleton/channels.h"

namespace {

using namespace toonamp;

// Records a printf-formatted message, prefixed by the function's name, as the thread's last
// error; returns code.
toonamp_result fail(toonamp_result code, const char* function, const char* format, ...)
    __attribute__((format(printf, 3, 4)));
toonamp_result fail(toonamp_result code, const char* function, const char* format, ...) {
  char message[1024];
  const int n = std::snprintf(message, sizeof message, "%s: ", function);
  std::va_list args;
  va_start(args, format);
  std::vsnprintf(message + n, sizeof message - std::size_t(n), format, args);
  va_end(args);
  return toonamp_set_last_error(code, message);
}

// A reader's failure as a file error: its message names the file and, for a malformed one, the
// line and column.
toonamp_result file_error(const char* function, const Status& st) {
  return fail(TOONAMP_ERROR_FILE, function, "%s", st.message().c_str());
}

// Runs body() so that no exception leaves: no memory is out of memory, anything else internal.
template <class Body>
toonamp_result guarded(const char* function, Body&& body) noexcept {
  try {
    return body();
  } catch (const std::bad_alloc&) {
    return fail(TOONAMP_ERROR_OUT_OF_MEMORY, function, "out of memory");
  } catch (const std::length_error&) {
    return fail(TOONAMP_ERROR_OUT_OF_MEMORY, function, "out of memory (a size too large to allocate)");
  } catch (const std::exception& e) {
    return fail(TOONAMP_ERROR_INTERNAL, function, "internal error: %s", e.what());
  } catch (...) {
    return fail(TOONAMP_ERROR_INTERNAL, function, "internal error (an unknown exception)");
  }
}

enum class Format { bvh, gltf, unknown };

Format format_of(const char* path) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (e == ".bvh") return Format::bvh;
  if (e == ".gltf" || e == ".glb") return Format::gltf;
  return Format::unknown;
}

toonamp_vec3 to_c(const glm::vec3& v) { return {v.x, v.y, v.z}; }
toonamp_quat to_c(const glm::quat& q) { return {q.x, q.y, q.z, q.w}; }

// The text after the failing C function's "name: " prefix (the loader names itself instead).
std::string last_error_without_prefix() {
  const std::string e = toonamp_last_error();
  const std::size_t colon = e.find(": ");
  return colon == std::string::npos ? e : e.substr(colon + 2);
}

// A checked toonamp_clip_load_settings (NULL: the defaults) into `out`; false after recording the failure.
bool load_settings(const char* function, const toonamp_clip_load_settings* settings, toonamp_clip_load_settings& out) {
  out = settings ? *settings : toonamp_default_clip_load_settings();
  if (out.gltf_frame_rate >= 1.0 && out.gltf_frame_rate <= 1000.0) return true;
  if (std::isfinite(out.gltf_frame_rate))
    fail(TOONAMP_ERROR_INVALID_ARGUMENT, function, "settings.gltf_frame_rate = %.9g is out of range [1, 1000]",
         out.gltf_frame_rate);
  else
    fail(TOONAMP_ERROR_INVALID_ARGUMENT, function, "settings.gltf_frame_rate = %f is not finite", out.gltf_frame_rate);
  return false;
}

// The skeleton and clip as C handles, made through the public C API (their checks included).
toonamp_result make_handles(const char* function, const char* path, const Skeleton& skeleton, const Clip& clip,
                            toonamp_skeleton** skeleton_out, toonamp_clip** clip_out) {
  std::vector<toonamp_joint_desc> joints(skeleton.joints.size());
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const Joint& in = skeleton.joints[j];
    joints[j] = {in.name.c_str(), int32_t(in.parent), to_c(in.rest_offset), to_c(in.rest_rotation),
                 to_c(in.rest_scale), in.end_site};
  }
  toonamp_skeleton* s = nullptr;
  if (toonamp_result r = toonamp_skeleton_create(joints.data(), joints.size(), &s); r != TOONAMP_OK) {
    if (r == TOONAMP_ERROR_INVALID_ARGUMENT) r = TOONAMP_ERROR_FILE;
    return fail(r, function, "%s: the file's skeleton is refused: %s", path, last_error_without_prefix().c_str());
  }
  std::vector<toonamp_quat> rotations(clip.rotations.size());
  std::vector<toonamp_vec3> translations(clip.translations.size()), scales(clip.scales.size());
  for (std::size_t k = 0; k < rotations.size(); ++k) rotations[k] = to_c(clip.rotations[k]);
  for (std::size_t k = 0; k < translations.size(); ++k) translations[k] = to_c(clip.translations[k]);
  for (std::size_t k = 0; k < scales.size(); ++k) scales[k] = to_c(clip.scales[k]);
  toonamp_clip_desc desc = toonamp_default_clip_desc();
  desc.frame_time = clip.frame_time;
  desc.frame_count = clip.frame_count;
  desc.joint_count = clip.joint_count;
  desc.rotations = rotations.data();
  desc.translations = translations.size() == rotations.size() ? translations.data() : nullptr;
  desc.scales = scales.empty() ? nullptr : scales.data();
  toonamp_clip* c = nullptr;
  if (toonamp_result r = toonamp_clip_create(s, &desc, &c); r != TOONAMP_OK) {
    const std::string why = last_error_without_prefix();
    toonamp_skeleton_destroy(s);
    if (r == TOONAMP_ERROR_INVALID_ARGUMENT) r = TOONAMP_ERROR_FILE;
    return fail(r, function, "%s: the file's clip is refused: %s", path, why.c_str());
  }
  *skeleton_out = s;
  *clip_out = c;
  return TOONAMP_OK;
}

toonamp_result load(const char* function, const char* path, const char* animation,
                    const toonamp_clip_load_settings* settings, toonamp_skeleton** skeleton, toonamp_clip** clip) {
  if (!path) return fail(TOONAMP_ERROR_INVALID_ARGUMENT, function, "path is NULL");
  toonamp_clip_load_settings s;
  if (!load_settings(function, settings, s)) return TOONAMP_ERROR_INVALID_ARGUMENT;
  const Format format = format_of(path);
  const bool named = animation && animation[0] != '\0';
  if (format == Format::unknown)
    return fail(TOONAMP_ERROR_INVALID_ARGUMENT, function, "path '%s' is not a .bvh, .gltf or .glb file", path);
  if (format == Format::bvh) {
    if (named)
      return fail(TOONAMP_ERROR_INVALID_ARGUMENT, function,
                  "animation = '%s', but a BVH file has one clip (pass NULL or \"\")", animation);
    io::Bvh bvh;
    if (Status st = io::read_bvh(path, bvh); !st) return file_error(function, st);
    if (bvh.curves.frame_count < 2)
      return fail(TOONAMP_ERROR_FILE, function, "%s: the clip has %d frame(s); it needs at least 2", path,
                  bvh.curves.frame_count);
    return make_handles(function, path, bvh.skeleton, to_clip(bvh.skeleton, bvh.curves), skeleton, clip);
  }
  io::GltfOptions options;
  options.frame_rate = s.gltf_frame_rate;
  io::Gltf gltf;
  if (Status st = io::read_gltf(path, gltf, options); !st) return file_error(function, st);
  if (gltf.animations.empty()) return fail(TOONAMP_ERROR_FILE, function, "%s: the file has no animation", path);
  const io::GltfAnimation* chosen = named ? nullptr : &gltf.animations.front();
  std::string names;
  for (const io::GltfAnimation& a : gltf.animations) {
    if (named && !chosen && a.name == animation) chosen = &a;
    names += (names.empty() ? "" : ", ") + (a.name.empty() ? std::string("(unnamed)") : "'" + a.name + "'");
  }
  if (!chosen)
    return fail(TOONAMP_ERROR_NOT_FOUND, function, "%s has no animation named '%s' (it has: %s)", path, animation,
                names.c_str());
  if (chosen->clip.frame_count < 2)
    return fail(TOONAMP_ERROR_FILE, function, "%s: the animation has %d key(s); it needs at least 2", path,
                chosen->clip.frame_count);
  return make_handles(function, path, gltf.skeleton, chosen->clip, skeleton, clip);
}

// The file at `path`, as glTF; false after recording the failure.
bool gltf_path(const char* function, const char* path) {
  if (!path) {
    fail(TOONAMP_ERROR_INVALID_ARGUMENT, function, "path is NULL");
    return false;
  }
  if (format_of(path) != Format::gltf) {
    fail(TOONAMP_ERROR_INVALID_ARGUMENT, function, "path '%s' is not a .gltf or .glb file", path);
    return false;
  }
  return true;
}

}  // namespace

extern "C" {

toonamp_clip_load_settings toonamp_default_clip_load_settings(void) { return {io::GltfOptions{}.frame_rate}; }

toonamp_result toonamp_clip_load(const char* path, const char* animation, const toonamp_clip_load_settings* settings,
                                 toonamp_skeleton** skeleton, toonamp_clip** clip) {
  static constexpr const char* fn = "toonamp_clip_load";
  return guarded(fn, [&] {
    if (!skeleton) return fail(TOONAMP_ERROR_INVALID_ARGUMENT, fn, "skeleton is NULL");
    if (!clip) return fail(TOONAMP_ERROR_INVALID_ARGUMENT, fn, "clip is NULL");
    return load(fn, path, animation, settings, skeleton, clip);
  });
}

toonamp_result toonamp_character_load(const char* path, const char* animation, const toonamp_clip_load_settings* settings,
                                      const toonamp_character_settings* character_settings, toonamp_character** out) {
  static constexpr const char* fn = "toonamp_character_load";
  return guarded(fn, [&] {
    if (!out) return fail(TOONAMP_ERROR_INVALID_ARGUMENT, fn, "out is NULL");
    toonamp_skeleton* skeleton = nullptr;
    toonamp_clip* clip = nullptr;
    if (toonamp_result r = load(fn, path, animation, settings, &skeleton, &clip); r != TOONAMP_OK) return r;
    const toonamp_result r = toonamp_character_create(skeleton, clip, character_settings, out);
    toonamp_skeleton_destroy(skeleton);  // the character shares what it needs
    toonamp_clip_destroy(clip);
    return r;
  });
}

toonamp_result toonamp_gltf_skin_count(const char* path, size_t* count) {
  static constexpr const char* fn = "toonamp_gltf_skin_count";
  return guarded(fn, [&] {
    if (!gltf_path(fn, path)) return TOONAMP_ERROR_INVALID_ARGUMENT;
    if (!count) return fail(TOONAMP_ERROR_INVALID_ARGUMENT, fn, "count is NULL");
    io::Gltf gltf;
    if (Status st = io::read_gltf(path, gltf); !st) return file_error(fn, st);
    *count = gltf.skins.size();
    return TOONAMP_OK;
  });
}

toonamp_result toonamp_gltf_read_skin(const char* path, size_t skin, int32_t* joints, toonamp_mat4* inverse_bind,
                                      size_t capacity, size_t* count) {
  static constexpr const char* fn = "toonamp_gltf_read_skin";
  return guarded(fn, [&] {
    if (!gltf_path(fn, path)) return TOONAMP_ERROR_INVALID_ARGUMENT;
    if (capacity > 0 && !joints) return fail(TOONAMP_ERROR_INVALID_ARGUMENT, fn, "joints is NULL but the capacity is %zu", capacity);
    if (capacity > 0 && !inverse_bind)
      return fail(TOONAMP_ERROR_INVALID_ARGUMENT, fn, "inverse_bind is NULL but the capacity is %zu", capacity);
    io::Gltf gltf;
    if (Status st = io::read_gltf(path, gltf); !st) return file_error(fn, st);
    if (skin >= gltf.skins.size())
      return fail(TOONAMP_ERROR_INVALID_ARGUMENT, fn, "skin = %zu but %s has %zu skin(s)", skin, path, gltf.skins.size());
    const SkinBinding& b = gltf.skins[skin].binding;
    const std::size_t n = std::min(b.joints.size(), b.inverse_bind.size());
    if (count) *count = n;
    if (capacity < n)
      return fail(TOONAMP_ERROR_BUFFER_TOO_SMALL, fn, "joints and inverse_bind hold %zu entries but the skin has %zu",
                  capacity, n);
    for (std::size_t k = 0; k < n; ++k) {
      joints[k] = int32_t(b.joints[k]);
      std::memcpy(inverse_bind[k].m, &b.inverse_bind[k][0][0], sizeof inverse_bind[k].m);
    }
    return TOONAMP_OK;
  });
}

}  // extern "C"
