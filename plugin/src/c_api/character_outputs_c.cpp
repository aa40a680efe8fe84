// The C API's character readers: the pose, model matrices and skinning palettes copied into arrays
// the caller owns, with their sizes written back, the joints' names and parents, and the legs the
// foot lock holds. No allocation.
#include <cmath>

#include "skeletal_c.h"

using namespace toonamp;
using namespace toonamp::capi;

namespace {

const Character& cpp(const toonamp_character* c) { return c->character; }
std::size_t joint_count(const toonamp_character* c) { return cpp(c).model_matrices().size(); }

// The whole of a reader of a character: checks the handle, then returns body(c), which checks the
// rest and reads. `function` names the C function in messages; nothing escapes.
template <class Body>
toonamp_result read_character(const char* function, const toonamp_character* character, Body&& body) noexcept {
  return guarded(function, [&] {
    Check c(function);
    if (!c.pointer(character, "character")) return c.result();
    return body(c);
  });
}

bool finite(const toonamp_mat4& m) {
  for (float v : m.m)
    if (!std::isfinite(v)) return false;
  return true;
}

}  // namespace

extern "C" {

toonamp_result toonamp_character_joint_count(const toonamp_character* character, size_t* count) {
  return value_out(__func__, character, "character", count, "count", [&] { return joint_count(character); });
}

toonamp_result toonamp_character_read_parents(const toonamp_character* character, int32_t* parents, size_t capacity,
                                              size_t* count) {
  return read_character(__func__, character, [&](Check& c) {
    const std::vector<Joint>& joints = cpp(character).skeleton().joints;
    return copy_out(c, "parents", parents, capacity, count, joints.size(),
                    [&](std::size_t j) { return int32_t(joints[j].parent); });
  });
}

toonamp_result toonamp_character_joint_name(const toonamp_character* character, size_t joint, const char** name) {
  static constexpr const char* fn = "toonamp_character_joint_name";
  return guarded(fn, [&] {
    Check c(fn);
    if (c.pointer(character, "character"))
      c.that(joint < joint_count(character), TOONAMP_ERROR_INVALID_ARGUMENT, "joint = %zu but the character has %zu joints",
             joint, joint_count(character));
    c.pointer(name, "name");
    if (!c.ok()) return c.result();
    *name = cpp(character).skeleton().joints[joint].name.c_str();
    return TOONAMP_OK;
  });
}

toonamp_result toonamp_character_find_joint(const toonamp_character* character, const char* name, int32_t* index) {
  return find_joint(__func__, character, "character", name, index);
}

toonamp_result toonamp_character_read_legs(const toonamp_character* character, toonamp_leg* legs, size_t capacity,
                                           size_t* count) {
  return read_character(__func__, character, [&](Check& c) {
    const std::span<const Limb> found = cpp(character).legs();
    return copy_out(c, "legs", legs, capacity, count, found.size(), [&](std::size_t l) {
      return toonamp_leg{int32_t(found[l].upper), int32_t(found[l].middle), int32_t(found[l].end)};
    });
  });
}

toonamp_result toonamp_character_read_local_pose(const toonamp_character* character, toonamp_joint_transform* pose,
                                                 size_t capacity, size_t* count) {
  return read_character(__func__, character, [&](Check& c) {
    const Pose& p = cpp(character).local_pose();
    return copy_out(c, "pose", pose, capacity, count, std::size_t(p.size()), [&](std::size_t j) {
      const glm::vec3 scale = j < p.scales.size() ? p.scales[j] : glm::vec3(1.f);
      return toonamp_joint_transform{to_c(p.translations[j]), to_c(p.rotations[j]), to_c(scale)};
    });
  });
}

toonamp_result toonamp_character_read_model_matrices(const toonamp_character* character, toonamp_mat4* matrices,
                                                     size_t capacity, size_t* count) {
  return read_character(__func__, character, [&](Check& c) {
    const std::span<const glm::mat4> model = cpp(character).model_matrices();
    return copy_out(c, "matrices", matrices, capacity, count, model.size(),
                    [&](std::size_t j) { return to_c(model[j]); });
  });
}

toonamp_result toonamp_character_read_skinning_palette(const toonamp_character* character, toonamp_mat4* palette,
                                                       size_t capacity, size_t* count) {
  return read_character(__func__, character, [&](Check& c) {
    const std::size_t n = joint_count(character);
    if (const toonamp_result r = check_out(c, "palette", palette, capacity, count, n); r != TOONAMP_OK) return r;
    const std::span<glm::mat4> scratch(character->palette);
    if (Status st = cpp(character).skinning_palette(scratch); !st) return from_status(c.function(), st);
    for (std::size_t j = 0; j < n; ++j) palette[j] = to_c(scratch[j]);
    return TOONAMP_OK;
  });
}

toonamp_result toonamp_character_read_bound_palette(const toonamp_character* character, const int32_t* joints,
                                                    const toonamp_mat4* inverse_bind, size_t binding_count,
                                                    toonamp_mat4* palette, size_t capacity, size_t* count) {
  return read_character(__func__, character, [&](Check& c) {
    const std::size_t n = joint_count(character);
    c.array(joints, binding_count, "joints");
    c.array(inverse_bind, binding_count, "inverse_bind");
    for (std::size_t k = 0; k < binding_count && c.ok(); ++k) {
      c.that(joints[k] >= 0 && std::size_t(joints[k]) < n, TOONAMP_ERROR_INVALID_ARGUMENT,
             "joints[%zu] = %d is not a joint of the character (it has %zu)", k, int(joints[k]), n);
      c.that(finite(inverse_bind[k]), TOONAMP_ERROR_INVALID_ARGUMENT, "inverse_bind[%zu] is not finite", k);
    }
    if (!c.ok()) return c.result();
    // What Character::skinning_palette(binding) computes (skin_matrices), without building a
    // SkinBinding (that would allocate every frame).
    const std::span<const glm::mat4> model = cpp(character).model_matrices();
    return copy_out(c, "palette", palette, capacity, count, binding_count,
                    [&](std::size_t k) { return to_c(model[std::size_t(joints[k])] * to_cpp(inverse_bind[k])); });
  });
}

}  // extern "C"
