// The C API's skeletons, clips and characters: each function checks all its arguments first (so a
// failing call changes nothing), converts them to the C++ structs, and calls toonamp::Character.
#include <cfloat>
#include <string>

#include "skeletal_c.h"

using namespace toonamp;
using namespace toonamp::capi;

namespace {

// The whole of a C function that places the character by `move` (set_placement or teleport):
// checks the character and the placement, then returns the move's status.
toonamp_result place(const char* function, toonamp_character* character, const toonamp_placement& placement,
                     Status (Character::*move)(const CharacterPlacement&)) noexcept {
  return guarded(function, [&] {
    Check c(function);
    c.pointer(character, "character");
    check_placement(c, "placement", placement);
    if (!c.ok()) return c.result();
    return from_status(function, (character->character.*move)(to_cpp(placement)));
  });
}

}  // namespace

extern "C" {

toonamp_result toonamp_set_last_error(toonamp_result code, const char* message) {
  return fail(code, "%s", message ? message : "");
}

// --- skeletons ----------------------------------------------------------------------------------

toonamp_result toonamp_skeleton_create(const toonamp_joint_desc* joints, size_t joint_count, toonamp_skeleton** out) {
  static constexpr const char* fn = "toonamp_skeleton_create";
  return guarded(fn, [&] {
    Check c(fn);
    c.pointer(out, "out");
    check_joints(c, joints, joint_count);
    if (!c.ok()) return c.result();
    auto skeleton = std::make_shared<const Skeleton>(to_cpp(joints, joint_count));
    if (const Status st = validate(*skeleton); !st)  // the checks above cover it; kept as a guard
      return fail(TOONAMP_ERROR_INTERNAL, "%s: %s", fn, st.message().c_str());
    *out = new toonamp_skeleton{std::move(skeleton)};
    return TOONAMP_OK;
  });
}

void toonamp_skeleton_destroy(toonamp_skeleton* skeleton) { delete skeleton; }

toonamp_result toonamp_skeleton_joint_count(const toonamp_skeleton* skeleton, size_t* count) {
  return value_out(__func__, skeleton, "skeleton", count, "count", [&] { return skeleton->skeleton->joints.size(); });
}

toonamp_result toonamp_skeleton_get_joint(const toonamp_skeleton* skeleton, size_t joint, toonamp_joint_desc* out) {
  static constexpr const char* fn = "toonamp_skeleton_get_joint";
  return guarded(fn, [&] {
    Check c(fn);
    if (c.pointer(skeleton, "skeleton")) {
      const std::size_t n = skeleton->skeleton->joints.size();
      c.that(joint < n, TOONAMP_ERROR_INVALID_ARGUMENT, "joint = %zu but the skeleton has %zu joints", joint, n);
    }
    c.pointer(out, "out");
    if (!c.ok()) return c.result();
    const Joint& j = skeleton->skeleton->joints[joint];
    *out = {j.name.c_str(), int32_t(j.parent), to_c(j.rest_offset), to_c(j.rest_rotation), to_c(j.rest_scale),
            j.end_site};
    return TOONAMP_OK;
  });
}

toonamp_result toonamp_skeleton_find_joint(const toonamp_skeleton* skeleton, const char* name, int32_t* index) {
  return find_joint(__func__, skeleton, "skeleton", name, index);
}

// --- clips --------------------------------------------------------------------------------------

toonamp_result toonamp_clip_create(const toonamp_skeleton* skeleton, const toonamp_clip_desc* desc, toonamp_clip** out) {
  static constexpr const char* fn = "toonamp_clip_create";
  return guarded(fn, [&] {
    Check c(fn);
    c.pointer(skeleton, "skeleton");
    c.pointer(desc, "desc");
    c.pointer(out, "out");
    if (c.ok()) check_clip_desc(c, *desc, skeleton->skeleton->joints.size());
    if (!c.ok()) return c.result();
    auto clip = std::make_shared<const Clip>(to_cpp(*desc, *skeleton->skeleton));
    if (!check_clip_fits(c, "clip", *skeleton->skeleton, *clip)) return c.result();
    *out = new toonamp_clip{std::move(clip)};
    return TOONAMP_OK;
  });
}

void toonamp_clip_destroy(toonamp_clip* clip) { delete clip; }

toonamp_result toonamp_clip_get_info(const toonamp_clip* clip, toonamp_clip_info* out) {
  return value_out(__func__, clip, "clip", out, "out", [&] {
    const Clip& k = *clip->clip;
    return toonamp_clip_info{k.frame_time, int32_t(k.frame_count), int32_t(k.joint_count), k.duration()};
  });
}

// --- characters ---------------------------------------------------------------------------------

toonamp_result toonamp_character_create(const toonamp_skeleton* skeleton, const toonamp_clip* clip,
                                        const toonamp_character_settings* settings, toonamp_character** out) {
  static constexpr const char* fn = "toonamp_character_create";
  return guarded(fn, [&] {
    Check c(fn);
    c.pointer(skeleton, "skeleton");
    c.pointer(clip, "clip");
    c.pointer(out, "out");
    if (!c.ok()) return c.result();
    const toonamp_character_settings s = settings ? *settings : toonamp_default_character_settings();
    if (!check_clip_fits(c, "clip", *skeleton->skeleton, *clip->clip)) return c.result();
    check_character_settings(c, "settings", s, *skeleton->skeleton);
    if (!c.ok()) return c.result();
    auto made = std::make_unique<toonamp_character>();
    to_cpp(s, made->scratch);
    if (Status st = Character::create(skeleton->skeleton, clip->clip, made->scratch, made->character); !st)
      return from_status(fn, st);
    if (s.style) made->style = *s.style;
    made->palette.resize(made->character.model_matrices().size());
    *out = made.release();
    return TOONAMP_OK;
  });
}

void toonamp_character_destroy(toonamp_character* character) { delete character; }

toonamp_result toonamp_character_set_settings(toonamp_character* character, const toonamp_character_settings* settings) {
  static constexpr const char* fn = "toonamp_character_set_settings";
  return guarded(fn, [&] {
    Check c(fn);
    c.pointer(character, "character");
    c.pointer(settings, "settings");
    if (c.ok()) check_character_settings(c, "settings", *settings, character->character.skeleton());
    if (!c.ok()) return c.result();
    // Copied first: settings->style may be the character's own handle (from get_settings).
    const toonamp_style style = settings->style ? *settings->style : toonamp_style{};
    to_cpp(*settings, character->scratch);
    if (Status st = character->character.set_settings(character->scratch); !st) return from_status(fn, st);
    character->style = style;
    return TOONAMP_OK;
  });
}

toonamp_result toonamp_character_set_clip(toonamp_character* character, const toonamp_clip* clip) {
  static constexpr const char* fn = "toonamp_character_set_clip";
  return guarded(fn, [&] {
    Check c(fn);
    c.pointer(character, "character");
    c.pointer(clip, "clip");
    if (!c.ok()) return c.result();
    if (!check_clip_fits(c, "clip", character->character.skeleton(), *clip->clip)) return c.result();
    return from_status(fn, character->character.set_clip(clip->clip));
  });
}

toonamp_result toonamp_character_get_settings(toonamp_character* character, toonamp_character_settings* out) {
  static constexpr const char* fn = "toonamp_character_get_settings";
  return guarded(fn, [&] {
    Check c(fn);
    c.pointer(character, "character");
    c.pointer(out, "out");
    if (!c.ok()) return c.result();
    to_c(character->character.settings(), character->character.skeleton(), *character, *out);
    return TOONAMP_OK;
  });
}

toonamp_result toonamp_character_set_placement(toonamp_character* character, toonamp_placement placement) {
  return place(__func__, character, placement, &Character::set_placement);
}

toonamp_result toonamp_character_teleport(toonamp_character* character, toonamp_placement placement) {
  return place(__func__, character, placement, &Character::teleport);
}

toonamp_result toonamp_character_get_placement(const toonamp_character* character, toonamp_placement* out) {
  return value_out(__func__, character, "character", out, "out", [&] { return to_c(character->character.placement()); });
}

toonamp_result toonamp_character_reset(toonamp_character* character) {
  static constexpr const char* fn = "toonamp_character_reset";
  return guarded(fn, [&] {
    Check c(fn);
    if (!c.pointer(character, "character")) return c.result();
    character->character.reset();
    return TOONAMP_OK;
  });
}

toonamp_result toonamp_character_step(toonamp_character* character, float dt) {
  static constexpr const char* fn = "toonamp_character_step";
  return guarded(fn, [&] {
    Check c(fn);
    c.pointer(character, "character");
    c.number(dt, 0.0, FLT_MAX, "dt");
    if (!c.ok()) return c.result();
    character->character.step(dt);
    return TOONAMP_OK;
  });
}

toonamp_result toonamp_character_time(const toonamp_character* character, double* out) {
  return value_out(__func__, character, "character", out, "out", [&] { return character->character.time(); });
}

toonamp_result toonamp_character_duration(const toonamp_character* character, double* out) {
  return value_out(__func__, character, "character", out, "out", [&] { return character->character.duration(); });
}

}  // extern "C"
