// What the skeletal half of the C API accepts: every joint, key and setting, checked before
// anything changes. Where the C++ Character clamps a value (time shift, feet together) the range
// is the clamp's, refused here instead; where it takes any finite number, the range is the one a
// game can mean (documented field by field in toonamp_c.h). Joint indices are checked against
// the skeleton here; how they are used (a chain's tip below its base, a bone to squash) the C++
// side checks, naming the same fields.
#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "skeletal_c.h"

namespace toonamp::capi {
namespace {

// The field name, printf-formatted into `buffer` (only on failure: a passing check formats nothing).
void name_field(char (&buffer)[256], const char* field, std::va_list args) {
  std::vsnprintf(buffer, sizeof buffer, field, args);
}

bool within(float v, double limit) { return v >= -limit && v <= limit; }

// Each |component| of a scale within [low, TOONAMP_MAX_SCALE] (a rest scale may not be 0: its
// inverse makes the rest-pose palette).
bool check_scale(Check& c, const toonamp_vec3& s, double low, const char* field, ...)
    __attribute__((format(printf, 4, 5)));
bool check_scale(Check& c, const toonamp_vec3& s, double low, const char* field, ...) {
  if (!c.ok()) return false;
  const float v[3] = {s.x, s.y, s.z};
  for (int k = 0; k < 3; ++k) {
    const double a = std::fabs(double(v[k]));
    if (a >= low && a <= TOONAMP_MAX_SCALE) continue;
    char name[256];
    std::va_list args;
    va_start(args, field);
    name_field(name, field, args);
    va_end(args);
    if (!std::isfinite(v[k]))
      return c.that(false, TOONAMP_ERROR_INVALID_ARGUMENT, "%s.%c = %f is not finite", name, "xyz"[k], double(v[k]));
    return c.that(false, TOONAMP_ERROR_INVALID_ARGUMENT, "%s.%c = %.9g is out of range (|value| in [%.9g, %.9g])", name,
                  "xyz"[k], double(v[k]), low, double(TOONAMP_MAX_SCALE));
  }
  return true;
}

void check_spring(Check& c, const char* at, std::size_t k, const toonamp_spring_chain& s, std::size_t joints) {
  const long long last = static_cast<long long>(joints) - 1;
  c.integer(s.base, 0, last, "%s->springs[%zu].base", at, k);
  c.integer(s.tip, -1, last, "%s->springs[%zu].tip", at, k);
  c.number(s.frequency, double(1e-3f), double(1e3f), "%s->springs[%zu].frequency", at, k);
  c.number(s.damping, 0.0, double(1e3f), "%s->springs[%zu].damping", at, k);
  c.number(s.strength, 0.0, 1.0, "%s->springs[%zu].strength", at, k);
  c.number(s.teleport_distance, double(1e-3f), double(1e9f), "%s->springs[%zu].teleport_distance", at, k);
}

void check_squash(Check& c, const char* at, const toonamp_bone_squash_settings& s) {
  c.number(s.strength, 0.0, double(1e3f), "%s->squash.strength", at);
  c.number(s.max_stretch, 1.0, double(1e3f), "%s->squash.max_stretch", at);
  c.number(s.frequency, double(1e-3f), double(1e3f), "%s->squash.frequency", at);
  c.number(s.damping, 0.0, double(1e3f), "%s->squash.damping", at);
  c.number(s.teleport_speed, double(1e-3f), double(1e9f), "%s->squash.teleport_speed", at);
}

// The amount, and a style learned on a skeleton of the same shape: as many joints, the same
// parents and End Sites (so the same channels).
void check_style(Check& c, const char* at, const toonamp_character_settings& s, const Skeleton& skeleton) {
  c.number(s.style_amount, -10.0, 10.0, "%s->style_amount", at);
  if (!s.style || !c.ok()) return;
  const LearnedStyle* learned = s.style->learned.get();
  if (!c.that(learned != nullptr, TOONAMP_ERROR_INVALID_ARGUMENT, "%s->style holds no style", at)) return;
  const std::size_t n = skeleton.joints.size();
  if (!c.that(learned->parents.size() == n, TOONAMP_ERROR_INVALID_ARGUMENT,
              "%s->style was learned on a skeleton of %zu joints; the character's has %zu", at,
              learned->parents.size(), n))
    return;
  for (std::size_t j = 0; j < n && c.ok(); ++j) {
    const Joint& joint = skeleton.joints[j];
    c.that(learned->parents[j] == joint.parent && learned->style.layout[j] == style_channels(joint),
           TOONAMP_ERROR_INVALID_ARGUMENT,
           "%s->style was learned on a skeleton of another shape: joint %zu ('%s') has parent %d%s there, "
           "parent %d%s here",
           at, j, joint.name.c_str(), learned->parents[j], learned->style.layout[j].count ? "" : " (an End Site)",
           joint.parent, joint.end_site ? " (an End Site)" : "");
  }
}

}  // namespace

bool check_vec3(Check& c, const toonamp_vec3& v, double limit, const char* field, ...) {
  if (!c.ok()) return false;
  if (within(v.x, limit) && within(v.y, limit) && within(v.z, limit)) return true;
  char name[256];
  std::va_list args;
  va_start(args, field);
  name_field(name, field, args);
  va_end(args);
  c.number(v.x, -limit, limit, "%s.x", name);
  c.number(v.y, -limit, limit, "%s.y", name);
  c.number(v.z, -limit, limit, "%s.z", name);
  return false;
}

bool check_quat(Check& c, const toonamp_quat& q, const char* field, ...) {
  if (!c.ok()) return false;
  const double length = std::sqrt(double(q.x) * q.x + double(q.y) * q.y + double(q.z) * q.z + double(q.w) * q.w);
  if (std::fabs(length - 1.0) <= 1e-3) return true;  // false for NaN too
  char name[256];
  std::va_list args;
  va_start(args, field);
  name_field(name, field, args);
  va_end(args);
  const bool finite = std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) && std::isfinite(q.w);
  return c.that(false, TOONAMP_ERROR_INVALID_ARGUMENT, "%s = (%.9g, %.9g, %.9g, %.9g) %s (length %.9g; within 1e-3 of 1)",
                name, double(q.x), double(q.y), double(q.z), double(q.w),
                finite ? "is not a unit quaternion" : "is not finite", length);
}

bool check_flag(Check& c, const bool& b, const char* field, ...) {
  if (!c.ok()) return false;
  unsigned char raw;
  static_assert(sizeof(bool) == 1);
  std::memcpy(&raw, &b, 1);
  if (raw <= 1) return true;
  char name[256];
  std::va_list args;
  va_start(args, field);
  name_field(name, field, args);
  va_end(args);
  return c.integer(raw, 0, 1, "%s", name);
}

void check_joints(Check& c, const toonamp_joint_desc* joints, std::size_t count) {
  if (!c.array(joints, count, "joints")) return;
  c.integer(static_cast<long long>(count), 1, TOONAMP_MAX_JOINTS, "joint_count");
  for (std::size_t j = 0; j < count && c.ok(); ++j) {
    const toonamp_joint_desc& d = joints[j];
    c.integer(d.parent, -1, static_cast<long long>(j) - 1, "joints[%zu].parent", j);
    check_vec3(c, d.rest_offset, TOONAMP_MAX_SKELETON_COORDINATE, "joints[%zu].rest_offset", j);
    check_quat(c, d.rest_rotation, "joints[%zu].rest_rotation", j);
    check_scale(c, d.rest_scale, 1e-6, "joints[%zu].rest_scale", j);
    check_flag(c, d.end_site, "joints[%zu].end_site", j);
  }
}

void check_clip_desc(Check& c, const toonamp_clip_desc& d, std::size_t skeleton_joints) {
  c.number(d.frame_time, 1e-4, 10.0, "desc->frame_time");
  c.integer(d.frame_count, 2, TOONAMP_MAX_CLIP_KEYS, "desc->frame_count");
  c.that(d.joint_count >= 0 && std::size_t(d.joint_count) == skeleton_joints, TOONAMP_ERROR_INVALID_ARGUMENT,
         "desc->joint_count = %d but the skeleton has %zu joints: the clip does not fit it", int(d.joint_count),
         skeleton_joints);
  if (!c.ok()) return;
  const long long keys = static_cast<long long>(d.frame_count) * d.joint_count;
  c.that(keys <= TOONAMP_MAX_CLIP_KEYS, TOONAMP_ERROR_INVALID_ARGUMENT,
         "desc: frame_count %d × joint_count %d = %lld keys is more than TOONAMP_MAX_CLIP_KEYS (%lld)",
         int(d.frame_count), int(d.joint_count), keys, static_cast<long long>(TOONAMP_MAX_CLIP_KEYS));
  c.pointer(d.rotations, "desc->rotations");
  c.that(!(d.translations && d.root_translations), TOONAMP_ERROR_INVALID_ARGUMENT,
         "desc->translations and desc->root_translations are both set: give at most one");
  const std::size_t n = static_cast<std::size_t>(keys);
  for (std::size_t k = 0; k < n && c.ok(); ++k) check_quat(c, d.rotations[k], "desc->rotations[%zu]", k);
  if (d.translations)
    for (std::size_t k = 0; k < n && c.ok(); ++k)
      check_vec3(c, d.translations[k], TOONAMP_MAX_SKELETON_COORDINATE, "desc->translations[%zu]", k);
  if (d.root_translations)
    for (std::size_t k = 0; k < std::size_t(d.frame_count) && c.ok(); ++k)
      check_vec3(c, d.root_translations[k], TOONAMP_MAX_SKELETON_COORDINATE, "desc->root_translations[%zu]", k);
  if (d.scales)
    for (std::size_t k = 0; k < n && c.ok(); ++k) check_scale(c, d.scales[k], 0.0, "desc->scales[%zu]", k);
}

void check_character_settings(Check& c, const char* at, const toonamp_character_settings& s, const Skeleton& skeleton) {
  const std::size_t joints = skeleton.joints.size();
  const long long last = static_cast<long long>(joints) - 1;
  c.number(s.exaggerate, -TOONAMP_MAX_EXAGGERATE, TOONAMP_MAX_EXAGGERATE, "%s->exaggerate", at);
  c.integer(int32_t(s.mode), TOONAMP_EXAGGERATE_PAPER, TOONAMP_EXAGGERATE_DETAIL_PRESERVING, "%s->mode", at);
  check_flag(c, s.jump, "%s->jump", at);
  c.number(s.time_shift, -double(0.9f), double(0.9f), "%s->time_shift", at);
  check_style(c, at, s, skeleton);
  c.number(s.cartoon_filter, -10.0, 10.0, "%s->cartoon_filter", at);
  check_flag(c, s.foot_lock, "%s->foot_lock", at);
  c.number(s.feet_together, 0.0, 1.0, "%s->feet_together", at);
  if (c.array(s.legs, s.leg_count, "%s->legs", at))
    for (std::size_t l = 0; l < s.leg_count && c.ok(); ++l) {
      c.integer(s.legs[l].hip, 0, last, "%s->legs[%zu].hip", at, l);
      c.integer(s.legs[l].knee, 0, last, "%s->legs[%zu].knee", at, l);
      c.integer(s.legs[l].ankle, 0, last, "%s->legs[%zu].ankle", at, l);
    }
  if (c.array(s.springs, s.spring_count, "%s->springs", at))
    for (std::size_t k = 0; k < s.spring_count && c.ok(); ++k) check_spring(c, at, k, s.springs[k], joints);
  if (c.array(s.bone_squash, s.bone_squash_count, "%s->bone_squash", at))
    for (std::size_t b = 0; b < s.bone_squash_count && c.ok(); ++b)
      c.integer(s.bone_squash[b], 0, last, "%s->bone_squash[%zu]", at, b);
  check_squash(c, at, s.squash);
  c.integer(int32_t(s.wrap), TOONAMP_WRAP_CLAMP, TOONAMP_WRAP_LOOP, "%s->wrap", at);
  c.number(s.speed, -100.0, 100.0, "%s->speed", at);
  c.number(s.step, double(1e-4f), double(0.1f), "%s->step", at);
  c.integer(s.max_substeps, 1, 100000, "%s->max_substeps", at);
}

bool check_clip_fits(Check& c, const char* name, const Skeleton& skeleton, const Clip& clip) {
  if (!c.that(clip.joint_count == skeleton.size(), TOONAMP_ERROR_INVALID_ARGUMENT,
              "the %s has %d joints but the skeleton has %d: the %s does not fit it", name, clip.joint_count,
              skeleton.size(), name))
    return false;
  const Status st = validate(skeleton, clip);
  return c.that(st.ok(), TOONAMP_ERROR_INVALID_ARGUMENT, "the %s does not fit the skeleton: %s", name,
                st.message().c_str());
}

void check_placement(Check& c, const char* at, const toonamp_placement& p) {
  check_vec3(c, p.position, TOONAMP_MAX_SKELETON_COORDINATE, "%s.position", at);
  check_quat(c, p.rotation, "%s.rotation", at);
}

}  // namespace toonamp::capi
