/* A C99 program that drives the skeletal half of toonamp_c.h alone, as a game with its own loader
 * would: a five-joint chain (a hip and a tail of four bones) built from plain data, and a clip in
 * which every bone swings about z, all made here. It checks what the API promises:
 * - C = 0 plays the clip: the model matrices equal the forward kinematics this program computes
 *   from the clip's keys (interpolated at the character's time), within 1e-4;
 * - C > 0 moves the extremes: the first bone's peak swings C degrees farther;
 * - a spring chain lags: the tail tip's sideways peak comes later than the clip's;
 * - teleport does not swing: a teleported character's pose equals its unmoved twin's, while the
 *   same move as a placement does swing it;
 * - the rest-pose palette is the model matrix times the inverse rest matrix;
 * - a style learned from the clip and a stylised copy of it (tail1 swinging 1.5 times as far,
 *   tail2 turned 0.2 rad further) turns a character's tail so at amount 1 and leaves the clip
 *   bit for bit at amount 0; set_clip plays the stylised copy from its start.
 * Exit status 0 when every check holds. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "c_check.h"
#include "toonamp/toonamp_c.h"

enum { kJoints = 5, kKeys = 33, kTail = 4 };
static const double kPi = 3.14159265358979;
static const double kFrameTime = 1.0 / 32.0; /* exact in binary: key times are exact */
static const float kDt = 1.f / 64.f;         /* every other frame lands on a key */

/* The clip's swing of joint j at key k (radians about z) and the hip's sideways drift. */
static double key_angle(int j, int k) {
  static const double amplitude[kJoints] = {0.0, 0.6, 0.3, 0.3, 0.0};
  return amplitude[j] * sin(2.0 * kPi * k / (kKeys - 1) - 0.4 * j);
}
static double key_hip_x(int k) { return 0.25 * sin(2.0 * kPi * k / (kKeys - 1)); }

typedef struct Rig {
  toonamp_joint_desc joints[kJoints];
  toonamp_quat rotations[kKeys * kJoints];
  toonamp_vec3 hips[kKeys];
  toonamp_skeleton* skeleton;
  toonamp_clip* clip;
} Rig;

static toonamp_quat about_z(double angle) {
  toonamp_quat q;
  q.x = 0.f, q.y = 0.f, q.z = (float)sin(0.5 * angle), q.w = (float)cos(0.5 * angle);
  return q;
}

static void build_rig(Rig* rig) {
  static const char* names[kJoints] = {"hips", "tail1", "tail2", "tail3", "tail_tip"};
  toonamp_clip_desc desc = toonamp_default_clip_desc();
  int j, k;
  for (j = 0; j < kJoints; ++j) {
    rig->joints[j] = toonamp_default_joint_desc();
    rig->joints[j].name = names[j];
    rig->joints[j].parent = j - 1;
    rig->joints[j].rest_offset.y = j == 0 ? 0.f : 1.f;
    rig->joints[j].end_site = j == kJoints - 1;
  }
  for (k = 0; k < kKeys; ++k) {
    for (j = 0; j < kJoints; ++j) rig->rotations[k * kJoints + j] = about_z(key_angle(j, k));
    rig->hips[k].x = (float)key_hip_x(k), rig->hips[k].y = 0.f, rig->hips[k].z = 0.f;
  }
  OK(toonamp_skeleton_create(rig->joints, kJoints, &rig->skeleton));
  desc.frame_time = kFrameTime;
  desc.frame_count = kKeys;
  desc.joint_count = kJoints;
  desc.rotations = rig->rotations;
  desc.root_translations = rig->hips;
  OK(toonamp_clip_create(rig->skeleton, &desc, &rig->clip));
}

static toonamp_character* make_character(const Rig* rig, const toonamp_character_settings* settings) {
  toonamp_character* c = NULL;
  OK(toonamp_character_create(rig->skeleton, rig->clip, settings, &c));
  return c;
}

/* out = a · b, column-major 4×4. */
static void mul(const double* a, const double* b, double* out) {
  int r, c, k;
  for (c = 0; c < 4; ++c)
    for (r = 0; r < 4; ++r) {
      double s = 0.0;
      for (k = 0; k < 4; ++k) s += a[4 * k + r] * b[4 * c + k];
      out[4 * c + r] = s;
    }
}

/* The clip's model matrices at time t, from its keys: angles and the hip lerped (about one axis,
 * the sampler's interpolation of rotations is exactly this), then forward kinematics. */
static void clip_model(double t, double model[kJoints][16]) {
  double f = t / kFrameTime, alpha;
  int k = (int)floor(f), j;
  if (k >= kKeys - 1) k = kKeys - 2;
  alpha = f - k;
  for (j = 0; j < kJoints; ++j) {
    const double angle = (1.0 - alpha) * key_angle(j, k) + alpha * key_angle(j, k + 1);
    double local[16] = {0};
    local[0] = cos(angle), local[1] = sin(angle), local[4] = -sin(angle), local[5] = cos(angle);
    local[10] = 1.0, local[15] = 1.0;
    if (j == 0) local[12] = (1.0 - alpha) * key_hip_x(k) + alpha * key_hip_x(k + 1);
    else local[13] = 1.0;
    if (j == 0) memcpy(model[0], local, sizeof local);
    else mul(model[j - 1], local, model[j]);
  }
}

static void read_models(toonamp_character* c, toonamp_mat4 out[kJoints]) {
  size_t n = 0;
  OK(toonamp_character_read_model_matrices(c, out, kJoints, &n));
  CHECK(n == kJoints, "%lu model matrices", (unsigned long)n);
}

/* The largest difference between two characters' model matrices. */
static double pose_difference(toonamp_character* a, toonamp_character* b) {
  toonamp_mat4 ma[kJoints], mb[kJoints];
  double worst = 0.0;
  int j, e;
  read_models(a, ma);
  read_models(b, mb);
  for (j = 0; j < kJoints; ++j)
    for (e = 0; e < 16; ++e) worst = fmax(worst, fabs((double)ma[j].m[e] - mb[j].m[e]));
  return worst;
}

/* The angle about z of joint j's local rotation now. */
static double local_angle(toonamp_character* c, int j) {
  toonamp_joint_transform pose[kJoints];
  size_t n = 0;
  OK(toonamp_character_read_local_pose(c, pose, kJoints, &n));
  return 2.0 * atan2(pose[j].rotation.z, pose[j].rotation.w);
}

static void check_zero_exaggeration_plays_the_clip(const Rig* rig) {
  toonamp_character_settings s = toonamp_default_character_settings();
  toonamp_character* c;
  double worst = 0.0, t = 0.0, duration = 0.0;
  int frame, j, e;
  s.exaggerate = 0.f;
  c = make_character(rig, &s);
  OK(toonamp_character_duration(c, &duration));
  CHECK(fabs(duration - (kKeys - 1) * kFrameTime) < 1e-12, "duration %.9f", duration);
  for (frame = 0; frame < 150; ++frame) { /* over two loops, on keys and between them */
    toonamp_mat4 got[kJoints];
    double want[kJoints][16];
    OK(toonamp_character_step(c, kDt));
    OK(toonamp_character_time(c, &t));
    read_models(c, got);
    clip_model(t, want);
    for (j = 0; j < kJoints; ++j)
      for (e = 0; e < 16; ++e) worst = fmax(worst, fabs(got[j].m[e] - want[j][e]));
  }
  CHECK(worst <= 1e-4, "C = 0: model matrices differ from the clip's by %.3g", worst);
  printf("C = 0: largest difference from the clip's forward kinematics over 150 frames: %.3g\n", worst);
  toonamp_character_destroy(c);
}

static void check_exaggeration_moves_the_extremes(const Rig* rig) {
  toonamp_character_settings s = toonamp_default_character_settings();
  toonamp_character *plain, *big;
  double peak_plain = 0.0, peak_big = 0.0;
  int frame;
  s.exaggerate = 0.f;
  plain = make_character(rig, &s);
  s.exaggerate = 30.f;
  big = make_character(rig, &s);
  for (frame = 0; frame < 64; ++frame) { /* one loop */
    OK(toonamp_character_step(plain, kDt));
    OK(toonamp_character_step(big, kDt));
    peak_plain = fmax(peak_plain, local_angle(plain, 1));
    peak_big = fmax(peak_big, local_angle(big, 1));
  }
  /* At an extreme, eq. (1) moves the curve by exactly C away from its median. */
  CHECK(fabs((peak_big - peak_plain) * 180.0 / kPi - 30.0) < 0.5, "C = 30 moved the peak by %.3f degrees",
        (peak_big - peak_plain) * 180.0 / kPi);
  CHECK(fabs(peak_plain - 0.6) < 1e-3, "the clip's peak is %.4f rad", peak_plain);
  printf("C = 30: tail1 peaks at %.2f degrees (the clip at %.2f)\n", peak_big * 180.0 / kPi, peak_plain * 180.0 / kPi);
  toonamp_character_destroy(plain);
  toonamp_character_destroy(big);
}

/* The frame (of 64, one loop after two loops of settling) at which the tail tip is farthest right. */
static int tip_peak_frame(toonamp_character* c) {
  int frame, best = -1;
  float best_x = -1e30f;
  for (frame = 0; frame < 3 * 64; ++frame) {
    toonamp_mat4 m[kJoints];
    OK(toonamp_character_step(c, kDt));
    read_models(c, m);
    if (frame >= 2 * 64 && m[kTail].m[12] > best_x) best_x = m[kTail].m[12], best = frame - 2 * 64;
  }
  return best;
}

static void check_a_spring_chain_lags(const Rig* rig) {
  toonamp_character_settings s = toonamp_default_character_settings();
  toonamp_spring_chain tail = toonamp_default_spring_chain();
  toonamp_character *plain, *springy;
  int plain_peak, springy_peak;
  s.exaggerate = 0.f;
  plain = make_character(rig, &s);
  tail.base = 1; /* tail1 down to the tip */
  s.springs = &tail;
  s.spring_count = 1;
  springy = make_character(rig, &s);
  plain_peak = tip_peak_frame(plain);
  springy_peak = tip_peak_frame(springy);
  /* Behind by at least 1/16 of the swing (4 frames of 64), at most half a swing. */
  CHECK(springy_peak - plain_peak >= 4 && springy_peak - plain_peak <= 32, "the tip peaks at frame %d, the clip's at %d",
        springy_peak, plain_peak);
  printf("spring chain: the tip peaks %d frames (%.0f ms) after the clip's\n", springy_peak - plain_peak,
         1000.0 * (springy_peak - plain_peak) * kDt);
  toonamp_character_destroy(plain);
  toonamp_character_destroy(springy);
}

static void check_teleport_does_not_swing(const Rig* rig) {
  toonamp_character_settings s = toonamp_default_character_settings();
  toonamp_spring_chain tail = toonamp_default_spring_chain();
  toonamp_character *still, *teleported, *moved;
  toonamp_placement far = toonamp_default_placement(), near = toonamp_default_placement(), got;
  double teleport_worst = 0.0, move_worst = 0.0;
  int frame;
  tail.base = 1;
  s.springs = &tail;
  s.spring_count = 1;
  still = make_character(rig, &s);
  teleported = make_character(rig, &s);
  moved = make_character(rig, &s);
  far.position.x = 40.f, far.position.z = -25.f;
  far.rotation.y = (float)sin(0.25 * kPi), far.rotation.w = (float)cos(0.25 * kPi); /* a quarter turn */
  near.position.x = 0.8f;                                                          /* within the teleport distance */
  for (frame = 0; frame < 120; ++frame) {
    if (frame == 50) {
      OK(toonamp_character_teleport(teleported, far));
      OK(toonamp_character_set_placement(moved, near));
    }
    OK(toonamp_character_step(still, kDt));
    OK(toonamp_character_step(teleported, kDt));
    OK(toonamp_character_step(moved, kDt));
    teleport_worst = fmax(teleport_worst, pose_difference(still, teleported));
    move_worst = fmax(move_worst, pose_difference(still, moved));
  }
  OK(toonamp_character_get_placement(teleported, &got));
  CHECK(got.position.x == far.position.x && got.position.z == far.position.z, "placement (%g, %g)", got.position.x,
        got.position.z);
  CHECK(teleport_worst < 1e-3, "the teleport swung the tail by %.3g", teleport_worst);
  CHECK(move_worst > 5e-2, "a move did not swing the tail (%.3g): the check would not see a swing", move_worst);
  printf("teleport: %.2g from the unmoved twin; the same move as a placement swings it by %.3f\n", teleport_worst,
         move_worst);
  toonamp_character_destroy(still);
  toonamp_character_destroy(teleported);
  toonamp_character_destroy(moved);
}

/* The rest-pose palette of a skeleton whose rest pose is translation only: model · rest⁻¹. */
static void check_the_palette(const Rig* rig) {
  toonamp_character* c = make_character(rig, NULL);
  toonamp_mat4 model[kJoints], palette[kJoints];
  size_t n = 0;
  double worst = 0.0;
  int j, e, frame;
  int32_t parents[kJoints], tip = -1;
  const char* name = NULL;
  for (frame = 0; frame < 20; ++frame) OK(toonamp_character_step(c, kDt));
  read_models(c, model);
  CHECK(toonamp_character_read_skinning_palette(c, palette, kJoints - 1, &n) == TOONAMP_ERROR_BUFFER_TOO_SMALL,
        "a short palette array");
  CHECK(n == kJoints, "the size written back is %lu", (unsigned long)n);
  OK(toonamp_character_read_skinning_palette(c, palette, kJoints, &n));
  for (j = 0; j < kJoints; ++j) {
    /* The rest model matrix of joint j is a translation by (0, j, 0): its inverse moves back. */
    double want[16];
    for (e = 0; e < 16; ++e) want[e] = model[j].m[e];
    for (e = 0; e < 3; ++e) want[12 + e] = model[j].m[12 + e] - j * model[j].m[4 + e];
    for (e = 0; e < 16; ++e) worst = fmax(worst, fabs(palette[j].m[e] - want[e]));
  }
  CHECK(worst < 1e-5, "the palette differs from model · rest⁻¹ by %.3g", worst);
  OK(toonamp_character_read_parents(c, parents, kJoints, &n));
  for (j = 0; j < kJoints; ++j) CHECK(parents[j] == j - 1, "parent of %d is %d", j, (int)parents[j]);
  OK(toonamp_character_find_joint(c, "tail_tip", &tip));
  CHECK(tip == kTail, "tail_tip is joint %d", (int)tip);
  OK(toonamp_character_joint_name(c, 2, &name));
  CHECK(name && strcmp(name, "tail2") == 0, "joint 2 is '%s'", name ? name : "(null)");
  CHECK(toonamp_character_find_joint(c, "wing", &tip) == TOONAMP_ERROR_NOT_FOUND, "no wing");
  toonamp_character_destroy(c);
}

static void check_a_style_and_set_clip(const Rig* rig) {
  toonamp_quat stylised[kKeys * kJoints];
  toonamp_clip_desc desc = toonamp_default_clip_desc();
  toonamp_clip* swagger = NULL;
  toonamp_style* style = NULL;
  toonamp_style_learn_settings ls = toonamp_default_style_learn_settings();
  const int32_t cycle[2] = {0, kKeys - 1}; /* the clip is one cycle */
  toonamp_character_settings s = toonamp_default_character_settings();
  toonamp_character *plain, *zero, *styled;
  double tail1_peak = 0.0, tail2_turn = 0.0, t = -1.0;
  size_t channels = 0;
  int k, j, frame;
  for (k = 0; k < kKeys; ++k)
    for (j = 0; j < kJoints; ++j) {
      const double a = key_angle(j, k);
      stylised[k * kJoints + j] = about_z(j == 1 ? 1.5 * a : j == 2 ? a + 0.2 : a);
    }
  desc.frame_time = kFrameTime;
  desc.frame_count = kKeys;
  desc.joint_count = kJoints;
  desc.rotations = stylised;
  desc.root_translations = rig->hips;
  OK(toonamp_clip_create(rig->skeleton, &desc, &swagger));
  ls.neutral_cycles = ls.stylised_cycles = cycle;
  ls.neutral_cycle_count = ls.stylised_cycle_count = 2;
  OK(toonamp_style_learn(rig->skeleton, rig->clip, swagger, &ls, &style));
  OK(toonamp_style_channel_count(style, &channels));
  CHECK(channels == 3 * (kJoints - 1), "the style learned %lu channels", (unsigned long)channels);

  s.exaggerate = 0.f;
  plain = make_character(rig, &s);
  s.style = style;
  s.style_amount = 0.f;
  zero = make_character(rig, &s);
  s.style_amount = 1.f;
  styled = make_character(rig, &s);
  toonamp_style_destroy(style); /* the characters keep it */
  for (frame = 0; frame < 2 * (kKeys - 1); ++frame) {
    OK(toonamp_character_step(plain, kDt));
    OK(toonamp_character_step(zero, kDt));
    OK(toonamp_character_step(styled, kDt));
    CHECK(pose_difference(plain, zero) == 0.0, "amount 0 differs from the clip at frame %d", frame);
    tail1_peak = fmax(tail1_peak, fabs(local_angle(styled, 1)));
    tail2_turn = fmax(tail2_turn, fabs(local_angle(styled, 2) - local_angle(plain, 2)));
  }
  CHECK(fabs(tail1_peak - 0.9) < 0.02, "tail1 swings to %.4f rad with the style (1.5 × 0.6 = 0.9)", tail1_peak);
  CHECK(fabs(tail2_turn - 0.2) < 0.01, "the style turns tail2 by %.4f rad (0.2 learned)", tail2_turn);

  OK(toonamp_character_set_clip(plain, swagger));
  toonamp_clip_destroy(swagger); /* the character keeps it */
  OK(toonamp_character_time(plain, &t));
  CHECK(t == 0.0, "set_clip starts the clip: time %.9f", t);
  CHECK(fabs(local_angle(plain, 2) - (key_angle(2, 0) + 0.2)) < 1e-4, "the new clip's first pose: tail2 at %.5f",
        local_angle(plain, 2));
  CHECK(toonamp_character_set_clip(plain, NULL) == TOONAMP_ERROR_INVALID_ARGUMENT, "a NULL clip is refused");
  toonamp_character_destroy(plain);
  toonamp_character_destroy(zero);
  toonamp_character_destroy(styled);
}

int main(void) {
  Rig rig;
  toonamp_clip_info info;
  build_rig(&rig);
  OK(toonamp_clip_get_info(rig.clip, &info));
  CHECK(info.frame_count == kKeys && info.joint_count == kJoints, "clip %d × %d", (int)info.frame_count,
        (int)info.joint_count);
  check_zero_exaggeration_plays_the_clip(&rig);
  check_exaggeration_moves_the_extremes(&rig);
  check_a_spring_chain_lags(&rig);
  check_teleport_does_not_swing(&rig);
  check_the_palette(&rig);
  check_a_style_and_set_clip(&rig);
  /* The character keeps its skeleton and clip: the handles can go first. */
  {
    toonamp_character* c = make_character(&rig, NULL);
    double t = 0.0;
    toonamp_skeleton_destroy(rig.skeleton);
    toonamp_clip_destroy(rig.clip);
    OK(toonamp_character_step(c, 0.5f));
    OK(toonamp_character_time(c, &t));
    CHECK(fabs(t - 0.5) < 1e-9, "time %.9f after the handles went", t);
    toonamp_character_destroy(c);
  }
  return check_summary();
}
