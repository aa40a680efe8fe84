/* walk: a motion-capture walk made cartoony by toonamp, in plain C.
 *
 * The program is the game's animation layer: it loads a BVH walk (toonamp_clip_load, from
 * toonamp_io), makes two characters of it, one playing the clip as it is (C = 0) and one
 * amplified (C = 40 degrees, the feet locked and brought together, a spring on the neck so the
 * head follows through, the chest's bone squashing), and steps both at 60 frames a second as a
 * game would, reading the skinning palette a renderer would upload. Halfway it teleports the
 * amplified one to a new spawn point. No window: it prints one line per frame (time, clip time,
 * the left hand's and the head's model-space height for both) and a summary, and exits 0 when the
 * amplified walk swings wider than the clip, the teleport did not swing the head, and every
 * number is finite.
 *
 *   cc walk.c $(pkg-config --cflags --libs toonamp-io) -lm -o walk && ./walk assets/clips/walk.bvh */
#include <math.h>
#include <stdio.h>

#include <toonamp/toonamp_io_c.h>

#define FRAMES 200
#define MAX_JOINTS 256

static const float kDt = 1.f / 60.f;

/* Stops with the library's message when a call fails. */
static int ok(toonamp_result r, const char* what) {
  if (r != TOONAMP_OK) fprintf(stderr, "walk: %s: %s (%s)\n", what, toonamp_last_error(), toonamp_result_name(r));
  return r == TOONAMP_OK;
}

/* The model-space position of joint j: the translation column of its matrix. */
static void position(const toonamp_mat4* model, int j, float out[3]) {
  out[0] = model[j].m[12], out[1] = model[j].m[13], out[2] = model[j].m[14];
}

static float distance(const float a[3], const float b[3]) {
  const float x = a[0] - b[0], y = a[1] - b[1], z = a[2] - b[2];
  return sqrtf(x * x + y * y + z * z);
}

/* The widest the hand swings about the chest over the run: the largest distance between two of
 * its chest-relative positions. */
static float swing_extent(float hand[][3], int count) {
  float widest = 0.f;
  int a, b;
  for (a = 0; a < count; ++a)
    for (b = a + 1; b < count; ++b) widest = fmaxf(widest, distance(hand[a], hand[b]));
  return widest;
}

int main(int argc, char** argv) {
  const char* path = argc > 1 ? argv[1] : "assets/clips/walk.bvh";
  toonamp_skeleton* skeleton = NULL;
  toonamp_clip* clip = NULL;
  toonamp_character *plain = NULL, *toon = NULL;
  toonamp_character_settings settings = toonamp_default_character_settings();
  toonamp_spring_chain neck = toonamp_default_spring_chain();
  toonamp_placement spawn = toonamp_default_placement();
  toonamp_clip_info info;
  static toonamp_mat4 model[MAX_JOINTS], palette[MAX_JOINTS], twin[MAX_JOINTS];
  static float hand_plain[FRAMES][3], hand_toon[FRAMES][3];
  int32_t chest = -1, hand = -1, head = -1, squash[1];
  size_t joints = 0, n = 0;
  int frame, j, e, finite = 1, status = 0;
  float teleport_jolt = 0.f, plain_swing, toon_swing;

  if (!ok(toonamp_clip_load(path, NULL, NULL, &skeleton, &clip), "loading the clip")) return 1;
  if (!ok(toonamp_clip_get_info(clip, &info), "clip info") || !ok(toonamp_skeleton_joint_count(skeleton, &joints), "joints"))
    return 1;
  if (joints > MAX_JOINTS) {
    fprintf(stderr, "walk: %s has %lu joints; this example holds %d\n", path, (unsigned long)joints, MAX_JOINTS);
    return 1;
  }
  if (!ok(toonamp_skeleton_find_joint(skeleton, "Chest", &chest), "the chest") ||
      !ok(toonamp_skeleton_find_joint(skeleton, "LeftHand", &hand), "the left hand") ||
      !ok(toonamp_skeleton_find_joint(skeleton, "Head", &head), "the head") ||
      !ok(toonamp_skeleton_find_joint(skeleton, "Neck", &neck.base), "the neck"))
    return 1;

  settings.exaggerate = 0.f;
  if (!ok(toonamp_character_create(skeleton, clip, &settings, &plain), "the plain character")) return 1;
  settings.exaggerate = 40.f;
  settings.foot_lock = true;
  settings.feet_together = 0.3f;
  neck.frequency = 2.f;
  neck.damping = 0.3f;
  settings.springs = &neck;
  settings.spring_count = 1;
  squash[0] = chest;
  settings.bone_squash = squash;
  settings.bone_squash_count = 1;
  if (!ok(toonamp_character_create(skeleton, clip, &settings, &toon), "the amplified character")) return 1;
  /* The characters hold what they play: the handles can go. */
  toonamp_skeleton_destroy(skeleton);
  toonamp_clip_destroy(clip);

  printf("# toonamp %s: %s, %lu joints, %d frames at %.1f Hz (%.2f s)\n", toonamp_version(), path,
         (unsigned long)joints, (int)info.frame_count, 1.0 / info.frame_time, info.duration);
  printf("# time  clip_time  hand_y(clip) hand_y(amplified)  head_y(clip) head_y(amplified)\n");
  spawn.position.x = 500.f, spawn.position.z = -200.f;
  spawn.rotation.y = 0.70710678f, spawn.rotation.w = 0.70710678f; /* facing a quarter turn away */
  for (frame = 0; frame < FRAMES; ++frame) {
    double t = 0.0;
    float plain_hand[3], toon_hand[3], plain_head[3], toon_head[3], c[3];
    if (frame == FRAMES / 2 && !ok(toonamp_character_teleport(toon, spawn), "teleport")) return 1;
    if (!ok(toonamp_character_step(plain, kDt), "step") || !ok(toonamp_character_step(toon, kDt), "step")) return 1;
    if (!ok(toonamp_character_time(toon, &t), "time")) return 1;
    /* What a renderer uploads: the palette against the rest pose. */
    if (!ok(toonamp_character_read_skinning_palette(toon, palette, MAX_JOINTS, &n), "palette")) return 1;
    for (j = 0; j < (int)n; ++j)
      for (e = 0; e < 16; ++e) finite = finite && isfinite(palette[j].m[e]);
    if (!ok(toonamp_character_read_model_matrices(plain, model, MAX_JOINTS, &n), "model matrices")) return 1;
    position(model, hand, plain_hand), position(model, head, plain_head), position(model, chest, c);
    for (e = 0; e < 3; ++e) hand_plain[frame][e] = plain_hand[e] - c[e];
    if (!ok(toonamp_character_read_model_matrices(toon, model, MAX_JOINTS, &n), "model matrices")) return 1;
    position(model, hand, toon_hand), position(model, head, toon_head), position(model, chest, c);
    for (e = 0; e < 3; ++e) hand_toon[frame][e] = toon_hand[e] - c[e];
    printf("%.3f  %.3f  %7.2f %7.2f  %7.2f %7.2f\n", (frame + 1) * kDt, t, plain_hand[1], toon_hand[1], plain_head[1],
           toon_head[1]);
    finite = finite && isfinite(toon_hand[1]) && isfinite(toon_head[1]) && isfinite(plain_hand[1]);
  }

  /* The teleport, again on a twin that stays: the head (on its spring) must not have jolted. */
  {
    toonamp_character* still = NULL;
    toonamp_character* moved = NULL;
    if (!ok(toonamp_character_load(path, NULL, NULL, &settings, &still), "twin") ||
        !ok(toonamp_character_load(path, NULL, NULL, &settings, &moved), "twin"))
      return 1;
    for (frame = 0; frame < 90; ++frame) {
      if (frame == 45 && !ok(toonamp_character_teleport(moved, spawn), "teleport")) return 1;
      if (!ok(toonamp_character_step(still, kDt), "step") || !ok(toonamp_character_step(moved, kDt), "step")) return 1;
      if (!ok(toonamp_character_read_model_matrices(still, model, MAX_JOINTS, &n), "model") ||
          !ok(toonamp_character_read_model_matrices(moved, twin, MAX_JOINTS, &n), "model"))
        return 1;
      {
        float a[3], b[3];
        position(model, head, a), position(twin, head, b);
        teleport_jolt = fmaxf(teleport_jolt, distance(a, b));
      }
    }
    toonamp_character_destroy(still);
    toonamp_character_destroy(moved);
  }

  plain_swing = swing_extent(hand_plain, FRAMES);
  toon_swing = swing_extent(hand_toon, FRAMES);
  printf("# the left hand swings %.1f units about the chest in the clip, %.1f amplified (x%.2f); "
         "the teleport moved the head %.4f units off its twin\n",
         plain_swing, toon_swing, toon_swing / plain_swing, teleport_jolt);
  if (!(toon_swing > 1.1f * plain_swing)) {
    fprintf(stderr, "walk: the amplified swing is not wider\n");
    status = 1;
  }
  if (!(teleport_jolt < 1e-2f)) {
    fprintf(stderr, "walk: the teleport swung the head\n");
    status = 1;
  }
  if (!finite) {
    fprintf(stderr, "walk: a number is not finite\n");
    status = 1;
  }
  toonamp_character_destroy(plain);
  toonamp_character_destroy(toon);
  return status;
}
