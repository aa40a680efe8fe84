#pragma once
// Inside the C API: the world behind the opaque handle, the per-thread error text, argument
// checks that name the field at fault, the guard that keeps exceptions from crossing into C,
// and the conversions between the C structs and the C++ ones (exact: field for field, no
// arithmetic, so the C and C++ paths give the same bits).

#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <memory_resource>
#include <new>
#include <stdexcept>
#include <vector>

#include "toonamp/toonamp_c.h"
#include "toonamp/world.h"

namespace toonamp::capi {

// The C copies of one object's amplifier arrays, handed out by toonamp_world_get_amplifiers, in
// the world's memory (allocator-aware, so the world's list of them hands its resource on).
struct AmplifierArrays {
  using allocator_type = std::pmr::polymorphic_allocator<>;
  AmplifierArrays() = default;
  explicit AmplifierArrays(const allocator_type& a) : slow_profile(a), squash_profile(a), slow_points(a), pose(a) {}
  AmplifierArrays(const AmplifierArrays& o, const allocator_type& a)
      : slow_profile(o.slow_profile, a), squash_profile(o.squash_profile, a), slow_points(o.slow_points, a), pose(o.pose, a) {}
  AmplifierArrays(AmplifierArrays&& o, const allocator_type& a)
      : slow_profile(std::move(o.slow_profile), a), squash_profile(std::move(o.squash_profile), a),
        slow_points(std::move(o.slow_points), a), pose(std::move(o.pose), a) {}
  AmplifierArrays(const AmplifierArrays&) = default;
  AmplifierArrays(AmplifierArrays&&) = default;
  AmplifierArrays& operator=(const AmplifierArrays&) = default;
  AmplifierArrays& operator=(AmplifierArrays&&) = default;
  allocator_type get_allocator() const { return pose.get_allocator(); }
  // Gives the arrays' memory back. No allocation.
  void release();

  std::pmr::vector<toonamp_profile_knot> slow_profile, squash_profile;
  std::pmr::vector<toonamp_slow_point> slow_points;
  std::pmr::vector<toonamp_vec2> pose;
};

// A C host's allocate/deallocate pair as a memory resource; std::bad_alloc when allocate has none.
class HostMemory final : public std::pmr::memory_resource {
 public:
  HostMemory(toonamp_allocate_fn take, toonamp_deallocate_fn give_back, void* user)
      : allocate_(take), deallocate_(give_back), user_(user) {}

 private:
  void* do_allocate(std::size_t bytes, std::size_t align) override {
    if (void* p = allocate_(bytes, align, user_)) return p;
    throw std::bad_alloc();
  }
  void do_deallocate(void* p, std::size_t bytes, std::size_t align) override { deallocate_(p, bytes, align, user_); }
  bool do_is_equal(const std::pmr::memory_resource& o) const noexcept override { return this == &o; }
  toonamp_allocate_fn allocate_;
  toonamp_deallocate_fn deallocate_;
  void* user_;
};

}  // namespace toonamp::capi

// The world behind the handle: made in the host's memory where the settings give one (then the
// handle, the world and its arrays all live there), else on the heap with the plugin's memory.
struct toonamp_world {
  // Makes a world for checked settings; throws std::bad_alloc. Frees it with destroy().
  static toonamp_world* make(const toonamp_world_settings& settings);
  static void destroy(toonamp_world* world);

  explicit toonamp_world(const toonamp_world_settings& settings);
  toonamp_world_settings c_settings;             // as given (get_settings returns them)
  toonamp::capi::HostMemory host;                // unused without allocate/deallocate
  std::pmr::memory_resource* memory;             // &host, or the plugin's
  toonamp::World world;
  std::pmr::vector<toonamp::capi::AmplifierArrays> arrays;  // by object index, grown on demand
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
    c.pointer(handle, "%s", handle_name);
    c.pointer(out, "%s", out_name);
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

WorldSettings to_cpp(const toonamp_world_settings& s);  // (memory: nullptr; the C world sets it)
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
