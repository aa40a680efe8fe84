#pragma once
// Inside the C API: the world behind the opaque handle, the per-thread error text, argument
// checks that name the field at fault, the guard that keeps exceptions from crossing into C,
// and the conversions between the C structs and the C++ ones (exact: field for field, no
// arithmetic, so the C and C++ paths give the same bits).

#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <new>
#include <stdexcept>
#include <vector>

#include "toonamp/toonamp_c.h"
#include "toonamp/world.h"

namespace toonamp::capi {

// The C copies of one object's amplifier arrays, handed out by toonamp_world_get_amplifiers.
struct AmplifierArrays {
  std::vector<toonamp_profile_knot> slow_profile, squash_profile;
  std::vector<toonamp_slow_point> slow_points;
  std::vector<toonamp_vec2> pose;
};

}  // namespace toonamp::capi

struct toonamp_world {
  explicit toonamp_world(const toonamp::WorldSettings& settings) : world(settings) {}
  toonamp::World world;
  std::vector<toonamp::capi::AmplifierArrays> arrays;  // by object index, grown on demand
};

namespace toonamp::capi {

// --- errors ----------------------------------------------------------------------------------

// Records `code` and the printf-formatted message as this thread's last error; returns code.
// Never allocates (a fixed per-thread buffer; long messages are cut).
toonamp_result fail(toonamp_result code, const char* format, ...) __attribute__((format(printf, 2, 3)));
toonamp_result fail_v(toonamp_result code, const char* format, std::va_list args);

// A C++ Status as a result, its message prefixed by the C function's name.
toonamp_result from_status(const char* function, const Status& status);

// Runs body() (returning toonamp_result) so that no exception leaves: std::bad_alloc and
// std::length_error become TOONAMP_ERROR_OUT_OF_MEMORY, anything else TOONAMP_ERROR_INTERNAL.
template <class Body>
toonamp_result guarded(const char* function, Body&& body) noexcept {
  try {
    return body();
  } catch (const std::bad_alloc&) {
    return fail(TOONAMP_ERROR_OUT_OF_MEMORY, "%s: out of memory", function);
  } catch (const std::length_error&) {
    return fail(TOONAMP_ERROR_OUT_OF_MEMORY, "%s: out of memory (a size too large to allocate)", function);
  } catch (const std::exception& e) {
    return fail(TOONAMP_ERROR_INTERNAL, "%s: internal error: %s", function, e.what());
  } catch (...) {
    return fail(TOONAMP_ERROR_INTERNAL, "%s: internal error (an unknown exception)", function);
  }
}

// --- argument checks -------------------------------------------------------------------------

// Checks arguments in order and keeps the first failure as the thread's last error, prefixed by
// the function's name; later checks do nothing. Field names are printf formats, formatted only
// on failure (so checking a million points costs no formatting).
class Check {
 public:
  explicit Check(const char* function) : function_(function) {}
  bool ok() const { return !failed_; }
  // TOONAMP_OK, or the code of the first failure.
  toonamp_result result() const { return failed_ ? code_ : TOONAMP_OK; }
  const char* function() const { return function_; }

  // v finite and within [lo, hi].
  bool number(double v, double lo, double hi, const char* field, ...) __attribute__((format(printf, 5, 6)));
  // v within [lo, hi].
  bool integer(long long v, long long lo, long long hi, const char* field, ...)
      __attribute__((format(printf, 5, 6)));
  // A position: both coordinates finite, |x|, |y| <= TOONAMP_MAX_COORDINATE.
  bool position(toonamp_vec2 p, const char* field, ...) __attribute__((format(printf, 3, 4)));
  // `p` is not NULL when `count` > 0.
  bool array(const void* p, std::size_t count, const char* field, ...) __attribute__((format(printf, 4, 5)));
  // `p` is not NULL.
  bool pointer(const void* p, const char* field, ...) __attribute__((format(printf, 3, 4)));
  // A failure of `code` with the whole message after "function: " when `condition` is false.
  bool that(bool condition, toonamp_result code, const char* message, ...) __attribute__((format(printf, 4, 5)));

 private:
  bool record(toonamp_result code, const char* field, std::va_list field_args, const char* what, ...)
      __attribute__((format(printf, 5, 6)));
  const char* function_;
  bool failed_ = false;
  toonamp_result code_ = TOONAMP_OK;
};

// The world and object a call names: fails (NULL world: invalid argument; stale id: not found)
// and returns nullptr / false otherwise.
bool live(Check& check, const toonamp_world* world, toonamp_object_id id, const char* what = "id");

// --- readers into arrays the caller owns -----------------------------------------------------

// The rule of every reader into an array the caller owns (`name` is the array parameter's name):
// `out` may be NULL only with capacity 0 (else invalid argument); the output's size goes to
// *count when count is not NULL, so a too-small array still learns it; and `capacity` must hold
// `size` elements (else buffer too small). TOONAMP_OK: the elements may be written. No allocation.
inline toonamp_result check_out(Check& c, const char* name, const void* out, std::size_t capacity,
                                std::size_t* count, std::size_t size) {
  if (!c.that(out || capacity == 0, TOONAMP_ERROR_INVALID_ARGUMENT, "%s is NULL but its capacity is %zu", name, capacity))
    return c.result();
  if (count) *count = size;
  if (capacity < size)
    return fail(TOONAMP_ERROR_BUFFER_TOO_SMALL, "%s: %s holds %zu elements but the output has %zu", c.function(),
                name, capacity, size);
  return TOONAMP_OK;
}

// check_out, then the `size` elements copied through get(i) when they fit.
template <class T, class Get>
toonamp_result copy_out(Check& c, const char* name, T* out, std::size_t capacity, std::size_t* count,
                        std::size_t size, Get&& get) {
  if (const toonamp_result r = check_out(c, name, out, capacity, count, size); r != TOONAMP_OK) return r;
  for (std::size_t i = 0; i < size; ++i) out[i] = get(i);
  return TOONAMP_OK;
}

// --- a reader of one value -------------------------------------------------------------------

// The whole of a C function that reads one value: checks that `handle` and `out` are not NULL
// (named `handle_name` and `out_name` in messages), then writes get() to *out. `function` names
// the C function in messages; nothing escapes (guarded).
template <class Handle, class T, class Get>
toonamp_result value_out(const char* function, const Handle* handle, const char* handle_name, T* out,
                         const char* out_name, Get&& get) noexcept {
  return guarded(function, [&] {
    Check c(function);
    c.pointer(handle, handle_name);
    c.pointer(out, out_name);
    if (!c.ok()) return c.result();
    *out = get();
    return TOONAMP_OK;
  });
}

// --- checks of whole structs (validate_c.cpp); `at` names the struct in messages -------------

void check_world_settings(Check& c, const char* at, const toonamp_world_settings& s);
void check_lattice(Check& c, const char* at, const toonamp_lattice_settings& s);
void check_solver(Check& c, const char* at, const toonamp_solver_settings& s);
void check_motion(Check& c, const char* at, const toonamp_motion& m);
void check_amplifiers(Check& c, const char* at, const toonamp_amplifier_settings& a);
void check_object_desc(Check& c, const char* at, const toonamp_object_desc& d);
void check_transform(Check& c, const char* at, const toonamp_rigid2& t);

// --- conversions (settings_c.cpp); the C structs must have passed their checks ---------------

WorldSettings to_cpp(const toonamp_world_settings& s);
LatticeSettings to_cpp(const toonamp_lattice_settings& s);
SolverSettings to_cpp(const toonamp_solver_settings& s);
Motion to_cpp(const toonamp_motion& m);
AmplifierSettings to_cpp(const toonamp_amplifier_settings& a);
ObjectDesc to_cpp(const toonamp_object_desc& d);
Rigid2 to_cpp(const toonamp_rigid2& t);
inline ObjectId to_cpp(toonamp_object_id id) { return {id.index, id.generation}; }
inline toonamp_object_id to_c(ObjectId id) { return {id.index, id.generation}; }
inline toonamp_vec2 to_c(glm::vec2 v) { return {v.x, v.y}; }
inline glm::vec2 to_cpp(toonamp_vec2 v) { return {v.x, v.y}; }

toonamp_world_settings to_c(const WorldSettings& s);
toonamp_lattice_settings to_c(const LatticeSettings& s);
toonamp_solver_settings to_c(const SolverSettings& s);
// The amplifier settings with their arrays copied into `arrays` (which `out` then points to).
void to_c(const AmplifierSettings& a, AmplifierArrays& arrays, toonamp_amplifier_settings& out);

}  // namespace toonamp::capi
