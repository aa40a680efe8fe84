// The C API's errors: the per-thread text of the last failure, result names, and the argument
// checks that write it. Nothing here allocates, so a failure can always be reported, out of
// memory included.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "c_api.h"

namespace toonamp::capi {
namespace {

constexpr std::size_t kMessageSize = 1024;
thread_local char t_message[kMessageSize] = "";

// Appends the printf-formatted text at `at` within the message buffer; returns the new end.
std::size_t append_v(std::size_t at, const char* format, std::va_list args) {
  if (at >= kMessageSize - 1) return at;
  const int n = std::vsnprintf(t_message + at, kMessageSize - at, format, args);
  return n < 0 ? at : std::min(kMessageSize - 1, at + std::size_t(n));
}
std::size_t append(std::size_t at, const char* format, ...) __attribute__((format(printf, 2, 3)));
std::size_t append(std::size_t at, const char* format, ...) {
  std::va_list args;
  va_start(args, format);
  at = append_v(at, format, args);
  va_end(args);
  return at;
}

}  // namespace

toonamp_result fail_v(toonamp_result code, const char* format, std::va_list args) {
  append_v(0, format, args);
  return code;
}

toonamp_result fail(toonamp_result code, const char* format, ...) {
  std::va_list args;
  va_start(args, format);
  fail_v(code, format, args);
  va_end(args);
  return code;
}

toonamp_result from_status(const char* function, const Status& status) {
  toonamp_result code = TOONAMP_ERROR_INTERNAL;
  switch (status.code()) {
    case StatusCode::kOk: return TOONAMP_OK;
    case StatusCode::kInvalidArgument: code = TOONAMP_ERROR_INVALID_ARGUMENT; break;
    case StatusCode::kNotFound: code = TOONAMP_ERROR_NOT_FOUND; break;
    case StatusCode::kCycle: code = TOONAMP_ERROR_CYCLE; break;
    case StatusCode::kParse:
    case StatusCode::kIo: code = TOONAMP_ERROR_FILE; break;
  }
  return fail(code, "%s: %s", function, status.message().c_str());
}

bool Check::record(toonamp_result code, const char* field, std::va_list field_args, const char* what, ...) {
  failed_ = true;
  code_ = code;
  std::size_t at = append(0, "%s: ", function_);
  at = append_v(at, field, field_args);
  std::va_list args;
  va_start(args, what);
  append_v(at, what, args);
  va_end(args);
  return false;
}

bool Check::number(double v, double lo, double hi, const char* field, ...) {
  if (failed_) return false;
  if (v >= lo && v <= hi) return true;
  std::va_list args;
  va_start(args, field);
  if (std::isfinite(v)) record(TOONAMP_ERROR_INVALID_ARGUMENT, field, args, " = %.9g is out of range [%.9g, %.9g]", v, lo, hi);
  else record(TOONAMP_ERROR_INVALID_ARGUMENT, field, args, " = %f is not finite", v);
  va_end(args);
  return false;
}

bool Check::integer(long long v, long long lo, long long hi, const char* field, ...) {
  if (failed_) return false;
  if (v >= lo && v <= hi) return true;
  std::va_list args;
  va_start(args, field);
  record(TOONAMP_ERROR_INVALID_ARGUMENT, field, args, " = %lld is out of range [%lld, %lld]", v, lo, hi);
  va_end(args);
  return false;
}

bool Check::position(toonamp_vec2 p, const char* field, ...) {
  if (failed_) return false;
  constexpr double m = TOONAMP_MAX_COORDINATE;
  const auto fine = [](double x) { return x >= -m && x <= m; };
  if (fine(p.x) && fine(p.y)) return true;
  std::va_list args;
  va_start(args, field);
  if (std::isfinite(p.x) && std::isfinite(p.y))
    record(TOONAMP_ERROR_INVALID_ARGUMENT, field, args, " = (%.9g, %.9g) is out of range (|x|, |y| <= %.9g)",
           double(p.x), double(p.y), m);
  else
    record(TOONAMP_ERROR_INVALID_ARGUMENT, field, args, " = (%f, %f) is not finite", double(p.x), double(p.y));
  va_end(args);
  return false;
}

bool Check::array(const void* p, std::size_t count, const char* field, ...) {
  if (failed_) return false;
  if (p || count == 0) return true;
  std::va_list args;
  va_start(args, field);
  record(TOONAMP_ERROR_INVALID_ARGUMENT, field, args, " is NULL but its count is %zu", count);
  va_end(args);
  return false;
}

bool Check::pointer(const void* p, const char* field, ...) {
  if (failed_) return false;
  if (p) return true;
  std::va_list args;
  va_start(args, field);
  record(TOONAMP_ERROR_INVALID_ARGUMENT, field, args, " is NULL");
  va_end(args);
  return false;
}

bool Check::that(bool condition, toonamp_result code, const char* message, ...) {
  if (failed_) return false;
  if (condition) return true;
  std::va_list args;
  va_start(args, message);
  record(code, message, args, "%s", "");
  va_end(args);
  return false;
}

bool live(Check& check, const toonamp_world* world, toonamp_object_id id, const char* what) {
  if (!check.pointer(world, "world")) return false;
  return check.that(world->world.valid(to_cpp(id)), TOONAMP_ERROR_NOT_FOUND,
                    "%s {index %u, generation %u} names no live object", what, unsigned(id.index),
                    unsigned(id.generation));
}

}  // namespace toonamp::capi

using namespace toonamp::capi;

extern "C" {

const char* toonamp_last_error(void) { return t_message; }

const char* toonamp_result_name(toonamp_result result) {
  switch (result) {
    case TOONAMP_OK: return "TOONAMP_OK";
    case TOONAMP_ERROR_INVALID_ARGUMENT: return "TOONAMP_ERROR_INVALID_ARGUMENT";
    case TOONAMP_ERROR_NOT_FOUND: return "TOONAMP_ERROR_NOT_FOUND";
    case TOONAMP_ERROR_CYCLE: return "TOONAMP_ERROR_CYCLE";
    case TOONAMP_ERROR_BUFFER_TOO_SMALL: return "TOONAMP_ERROR_BUFFER_TOO_SMALL";
    case TOONAMP_ERROR_OUT_OF_MEMORY: return "TOONAMP_ERROR_OUT_OF_MEMORY";
    case TOONAMP_ERROR_INTERNAL: return "TOONAMP_ERROR_INTERNAL";
    case TOONAMP_ERROR_FILE: return "TOONAMP_ERROR_FILE";
    case TOONAMP_RESULT_MAX_ENUM: break;
  }
  return "unknown toonamp_result";
}

}  // extern "C"
