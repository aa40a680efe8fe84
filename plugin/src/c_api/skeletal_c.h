#pragma once
// Inside the C API's skeletal half: the skeleton, clip and character behind their opaque handles,
// the checks of the skeletal structs (naming the field at fault), and the exact conversions to
// and from the C++ ones (toonamp/character.h). Built on c_api.h's errors, Check and guarded().

#include <cstring>
#include <memory>
#include <vector>

#include "c_api.h"
#include "toonamp/character.h"

struct toonamp_skeleton {
  std::shared_ptr<const toonamp::Skeleton> skeleton;
};

struct toonamp_clip {
  std::shared_ptr<const toonamp::Clip> clip;
};

namespace toonamp::capi {
// What a style handle holds: the C++ style (its amount unused: the settings give it) and the shape
// of the skeleton it was learned on, which a character's skeleton must have to take it.
struct LearnedStyle {
  CharacterStyle style;
  std::vector<int> parents;  // per joint
};
}  // namespace toonamp::capi

// Shared: characters given the style keep it after its handle is destroyed.
struct toonamp_style {
  std::shared_ptr<const toonamp::capi::LearnedStyle> learned;
};

struct toonamp_character {
  toonamp::Character character;
  // The style as last set (empty for none): toonamp_character_get_settings hands out its address.
  toonamp_style style;
  // The C settings converted, kept so a change of numbers only reuses its capacity (no
  // allocation on the live path).
  toonamp::CharacterSettings scratch;
  // What toonamp_character_get_settings hands out.
  std::vector<toonamp_leg> legs;
  std::vector<toonamp_spring_chain> springs;
  std::vector<int32_t> squash;
  // The rest-pose palette's C++ output, sized at creation (a reader fills it, so it is mutable:
  // a handle is used from one thread at a time).
  mutable std::vector<glm::mat4> palette;
};

namespace toonamp::capi {

// --- checks (skeletal_check_c.cpp); `at` names the struct in messages --------------------------

// Each of v's components finite and within [-limit, limit].
bool check_vec3(Check& c, const toonamp_vec3& v, double limit, const char* field, ...)
    __attribute__((format(printf, 4, 5)));
// A unit quaternion: finite, its length within 1e-3 of 1.
bool check_quat(Check& c, const toonamp_quat& q, const char* field, ...) __attribute__((format(printf, 3, 4)));
// A bool read through an FFI may hold any byte: only 0 and 1 are booleans.
bool check_flag(Check& c, const bool& b, const char* field, ...) __attribute__((format(printf, 3, 4)));

void check_joints(Check& c, const toonamp_joint_desc* joints, std::size_t count);
void check_clip_desc(Check& c, const toonamp_clip_desc& d, std::size_t skeleton_joints);
// Joint indices are checked against `skeleton`'s joints, the style against its shape.
void check_character_settings(Check& c, const char* at, const toonamp_character_settings& s, const Skeleton& skeleton);
void check_placement(Check& c, const char* at, const toonamp_placement& p);
// The clip (named `name` in messages: "clip", "neutral clip") fits the skeleton: its joint count,
// then the C++ check, which names the frame and joint at fault.
bool check_clip_fits(Check& c, const char* name, const Skeleton& skeleton, const Clip& clip);

// --- conversions (skeletal_convert_c.cpp); the C structs must have passed their checks --------

Skeleton to_cpp(const toonamp_joint_desc* joints, std::size_t count);
Clip to_cpp(const toonamp_clip_desc& d, const Skeleton& skeleton);
// Into `out`, reusing its vectors' capacity.
void to_cpp(const toonamp_character_settings& s, CharacterSettings& out);
// The settings with their arrays copied into the character's storage (which `out` points to).
void to_c(const CharacterSettings& s, const Skeleton& skeleton, toonamp_character& storage,
          toonamp_character_settings& out);
CharacterPlacement to_cpp(const toonamp_placement& p);
// The channel layout a style is learned in: six channels (XYZ position, ZXY rotation) on a root,
// three rotations (ZXY) on every other joint, none on an End Site, as BVH files mostly list them.
std::vector<JointChannels> style_layout(const Skeleton& skeleton);
// One joint's channels in that layout.
JointChannels style_channels(const Joint& joint);
toonamp_placement to_c(const CharacterPlacement& p);

inline toonamp_vec3 to_c(const glm::vec3& v) { return {v.x, v.y, v.z}; }
inline glm::vec3 to_cpp(const toonamp_vec3& v) { return {v.x, v.y, v.z}; }
inline toonamp_quat to_c(const glm::quat& q) { return {q.x, q.y, q.z, q.w}; }
inline glm::quat to_cpp(const toonamp_quat& q) {
  glm::quat r;  // by name: the constructor's argument order depends on GLM's configuration
  r.x = q.x, r.y = q.y, r.z = q.z, r.w = q.w;
  return r;
}
inline toonamp_mat4 to_c(const glm::mat4& m) {
  static_assert(sizeof(glm::mat4) == sizeof(toonamp_mat4), "glm::mat4 is 16 packed floats, column-major");
  toonamp_mat4 r;
  std::memcpy(r.m, &m[0][0], sizeof r.m);
  return r;
}
inline glm::mat4 to_cpp(const toonamp_mat4& m) {
  glm::mat4 r;
  std::memcpy(&r[0][0], m.m, sizeof m.m);
  return r;
}

// --- the shapes the skeletal C functions share --------------------------------------------------

// The skeleton behind a handle that has one.
inline const Skeleton& skeleton_of(const toonamp_skeleton& s) { return *s.skeleton; }
inline const Skeleton& skeleton_of(const toonamp_character& c) { return c.character.skeleton(); }

// The whole of a C function that finds a joint by name: checks `handle` (named `handle_name` in
// messages), `name` and `index`, then writes the index of the joint named `name`, or fails with
// TOONAMP_ERROR_NOT_FOUND naming it. O(joints); nothing escapes.
template <class Handle>
toonamp_result find_joint(const char* function, const Handle* handle, const char* handle_name, const char* name,
                          int32_t* index) noexcept {
  return guarded(function, [&] {
    Check c(function);
    c.pointer(handle, "%s", handle_name);
    c.pointer(name, "name");
    c.pointer(index, "index");
    if (!c.ok()) return c.result();
    const int j = skeleton_of(*handle).find(name);
    if (!c.that(j >= 0, TOONAMP_ERROR_NOT_FOUND, "no joint is named '%s'", name)) return c.result();
    *index = j;
    return TOONAMP_OK;
  });
}

}  // namespace toonamp::capi
