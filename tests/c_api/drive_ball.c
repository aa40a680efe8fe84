/* A C99 program that drives a 2-D world through toonamp_c.h alone, as a game written in C would:
 * a ball with squash & stretch, follow-through, staging and anticipation is dropped onto a floor
 * by a trajectory this program computes, lands, anticipates a jump and jumps; a sprite box plays a
 * recorded translation and carries a child by secondary motion. It checks what a player would see:
 * the ball stretched along a fast fall, squashed after the landing, pulled down before the jump,
 * trails only above the speed threshold, no NaN anywhere. Exit status 0 when every check holds. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "c_check.h"
#include "toonamp/toonamp_c.h"

enum { kRingPoints = 33, kCrossPoints = 9, kMaxPoints = 64, kFrames = 140 };
static const float kPi = 3.14159265f;
static const float kRadius = 40.f, kFloor = 400.f, kGravity = 1800.f, kDt = 1.f / 60.f;

/* The outline's bounding box: its width over its height, and its centre. */
typedef struct Outline {
  float ratio, cx, cy;
  int finite;
} Outline;

static Outline measure(toonamp_world* world, toonamp_object_id ball) {
  toonamp_vec2 p[kMaxPoints];
  size_t n = 0, i;
  Outline o = {0.f, 0.f, 0.f, 1};
  float lx = 1e30f, hx = -1e30f, ly = 1e30f, hy = -1e30f;
  OK(toonamp_world_read_stroke(world, ball, 0, p, kMaxPoints, &n));
  for (i = 0; i < n; ++i) {
    if (!isfinite(p[i].x) || !isfinite(p[i].y)) o.finite = 0;
    lx = fminf(lx, p[i].x), hx = fmaxf(hx, p[i].x), ly = fminf(ly, p[i].y), hy = fmaxf(hy, p[i].y);
  }
  o.ratio = (hx - lx) / (hy - ly);
  o.cx = 0.5f * (lx + hx);
  o.cy = 0.5f * (ly + hy);
  return o;
}

/* Every output of an object is finite (lattice, line of action, strokes, trails). */
static int all_finite(toonamp_world* world, toonamp_object_id id) {
  toonamp_vec2 p[4096];
  size_t n = 0, i, k, strokes = 0, trails = 0;
  OK(toonamp_world_read_lattice_positions(world, id, p, 4096, &n));
  for (i = 0; i < n; ++i)
    if (!isfinite(p[i].x) || !isfinite(p[i].y)) return 0;
  OK(toonamp_world_read_line_of_action(world, id, p, 4096, &n));
  for (i = 0; i < n; ++i)
    if (!isfinite(p[i].x) || !isfinite(p[i].y)) return 0;
  OK(toonamp_world_stroke_count(world, id, &strokes));
  for (k = 0; k < strokes; ++k) {
    OK(toonamp_world_read_stroke(world, id, k, p, 4096, &n));
    for (i = 0; i < n; ++i)
      if (!isfinite(p[i].x) || !isfinite(p[i].y)) return 0;
  }
  OK(toonamp_world_trail_count(world, id, &trails));
  for (k = 0; k < trails; ++k) {
    float width = -1.f;
    OK(toonamp_world_read_trail(world, id, k, p, 4096, &n, &width));
    if (!(width >= 0.f) || n < 2) return 0;
    for (i = 0; i < n; ++i)
      if (!isfinite(p[i].x) || !isfinite(p[i].y)) return 0;
  }
  return 1;
}

/* A ring and a cross through it, centred on the origin. */
static toonamp_object_id make_ball(toonamp_world* world) {
  static toonamp_stroke_point ring[kRingPoints], across[kCrossPoints], down[kCrossPoints];
  toonamp_stroke strokes[3];
  toonamp_object_desc desc = toonamp_default_object_desc();
  toonamp_object_id ball = {0, 0};
  int i;
  for (i = 0; i < kRingPoints; ++i) {
    const float a = 2.f * kPi * (float)i / (float)(kRingPoints - 1);
    ring[i] = toonamp_default_stroke_point();
    ring[i].position.x = kRadius * cosf(a);
    ring[i].position.y = kRadius * sinf(a);
  }
  for (i = 0; i < kCrossPoints; ++i) {
    const float t = -kRadius + 2.f * kRadius * (float)i / (float)(kCrossPoints - 1);
    across[i] = down[i] = toonamp_default_stroke_point();
    across[i].position.x = t, across[i].position.y = 0.f;
    down[i].position.x = 0.f, down[i].position.y = t;
  }
  for (i = 0; i < 3; ++i) strokes[i] = toonamp_default_stroke();
  strokes[0].points = ring, strokes[0].point_count = kRingPoints;
  strokes[1].points = across, strokes[1].point_count = kCrossPoints;
  strokes[2].points = down, strokes[2].point_count = kCrossPoints;
  strokes[0].color.r = 0.9f;
  desc.strokes = strokes;
  desc.stroke_count = 3;
  desc.motion.kind = TOONAMP_MOTION_DRIVEN;
  desc.amplifiers.squash_stretch.enabled = true;
  desc.amplifiers.follow_through.enabled = true;
  desc.amplifiers.staging.enabled = true;
  desc.amplifiers.anticipation.enabled = true;
  OK(toonamp_world_create_object(world, &desc, &ball));
  return ball;
}

/* A sprite box sliding right and back, and a small child stroke above it that follows it. */
static void sprite_and_child(toonamp_world* world) {
  toonamp_translation_sample samples[3] = {{0.f, {0.f, 0.f}}, {1.f, {300.f, 0.f}}, {2.f, {0.f, 0.f}}};
  toonamp_stroke_point tuft[5];
  toonamp_stroke stroke = toonamp_default_stroke();
  toonamp_object_desc box = toonamp_default_object_desc(), child = toonamp_default_object_desc();
  toonamp_object_id box_id = {0, 0}, child_id = {0, 0};
  toonamp_vec2 v[256], uv[256];
  size_t n = 0, m = 0, i;
  int32_t columns = 0, rows = 0;
  float x0, x1;
  int k;
  box.has_sprite = true;
  box.sprite = toonamp_default_sprite_desc();
  box.sprite.min.x = 500.f, box.sprite.min.y = 100.f, box.sprite.max.x = 580.f, box.sprite.max.y = 160.f;
  box.sprite.columns = 4, box.sprite.rows = 3;
  box.motion.kind = TOONAMP_MOTION_TRANSLATION;
  box.motion.translation = samples;
  box.motion.translation_count = 3;
  box.amplifiers.slow_in_out.enabled = true;
  OK(toonamp_world_create_object(world, &box, &box_id));
  for (k = 0; k < 5; ++k) {
    tuft[k] = toonamp_default_stroke_point();
    tuft[k].position.x = 540.f + 4.f * (float)k, tuft[k].position.y = 80.f - 3.f * (float)k;
  }
  stroke.points = tuft, stroke.point_count = 5;
  child.strokes = &stroke, child.stroke_count = 1;
  child.amplifiers.secondary_motion.enabled = true;
  child.amplifiers.follow_through.enabled = true;
  OK(toonamp_world_create_object(world, &child, &child_id));
  OK(toonamp_world_set_parent(world, child_id, box_id));
  CHECK(toonamp_world_set_parent(world, box_id, child_id) == TOONAMP_ERROR_CYCLE, "a cycle is refused: %s",
        toonamp_last_error());

  OK(toonamp_world_sprite_mesh_size(world, box_id, &columns, &rows));
  CHECK(columns == 4 && rows == 3, "the sprite mesh is %d x %d", (int)columns, (int)rows);
  OK(toonamp_world_read_sprite_uvs(world, box_id, uv, 256, &m));
  CHECK(m == 20, "(4+1)*(3+1) uvs, got %zu", m);
  CHECK(uv[0].x == 0.f && uv[0].y == 0.f && uv[19].x == 1.f && uv[19].y == 1.f, "uvs span [0,1]^2");
  OK(toonamp_world_read_sprite_vertices(world, box_id, v, 256, &n));
  x0 = v[0].x;
  CHECK(n == 20 && v[0].x == 500.f && v[0].y == 100.f && v[19].x == 580.f && v[19].y == 160.f,
        "at rest the mesh covers the box: (%g, %g) .. (%g, %g)", v[0].x, v[0].y, v[19].x, v[19].y);
  OK(toonamp_world_read_stroke(world, child_id, 0, uv, 256, &m));
  x1 = uv[0].x;
  for (k = 0; k < 30; ++k) OK(toonamp_world_step(world, kDt));
  OK(toonamp_world_read_sprite_vertices(world, box_id, v, 256, &n));
  CHECK(v[0].x - x0 > 20.f, "the box moved right along its path: %g px", v[0].x - x0);
  OK(toonamp_world_read_stroke(world, child_id, 0, uv, 256, &m));
  CHECK(uv[0].x - x1 > 10.f, "the child went with its parent: %g px", uv[0].x - x1);
  CHECK(all_finite(world, box_id) && all_finite(world, child_id), "the box's and child's outputs are finite");
  for (i = 0; i < n; ++i) CHECK(isfinite(v[i].x) && isfinite(v[i].y), "sprite vertex %zu is finite", i);
}

int main(void) {
  toonamp_world* world = NULL;
  toonamp_object_id ball;
  toonamp_rigid2 place = {0.f, {0.f, 0.f}};
  toonamp_rigid2 bad = {0.f, {0.f, 0.f}};
  toonamp_lattice_grid grid;
  float y = 0.f, vy = 0.f;
  float fall_ratio = 10.f, landed_ratio = 0.f, rest_cy = 0.f, anticipation_drop = 0.f;
  int frame, landed_at = -1, fast_frames = 0, fast_with_trails = 0, still_frames = 0, still_with_trails = 0;
  int finite = 1;
  double clock = 0.0;

  CHECK(strcmp(toonamp_version(), TOONAMP_VERSION_STRING) == 0, "library %s, headers %s", toonamp_version(),
        TOONAMP_VERSION_STRING);
  OK(toonamp_world_create(NULL, &world));
  if (!world) return 1;
  ball = make_ball(world);
  OK(toonamp_world_get_lattice(world, ball, &grid));
  CHECK(grid.nx % 2 == 1 && grid.ny % 2 == 1 && grid.nx >= 3, "an odd lattice: %d x %d", (int)grid.nx, (int)grid.ny);

  /* A failing call says why and changes nothing. */
  bad.translation.x = (float)NAN;
  CHECK(toonamp_world_set_transform(world, ball, bad) == TOONAMP_ERROR_INVALID_ARGUMENT, "a NaN transform is refused");
  CHECK(strstr(toonamp_last_error(), "transform.translation") != NULL, "the message names the field: %s",
        toonamp_last_error());

  for (frame = 0; frame < kFrames; ++frame) {
    Outline o;
    size_t trails = 0;
    const float speed_before = fabsf(vy);
    vy += kGravity * kDt;
    y += vy * kDt;
    if (y >= kFloor) {
      if (landed_at < 0) landed_at = frame;
      y = kFloor, vy = 0.f;
    }
    if (frame == 85) OK(toonamp_world_anticipate(world, ball, (toonamp_vec2){0.f, -1.f}, 0.25f, 0.f));
    if (frame == 100) vy = -900.f; /* the jump, when the anticipation has played */
    place.translation.y = y;
    OK(toonamp_world_set_transform(world, ball, place));
    OK(toonamp_world_step(world, kDt));
    o = measure(world, ball);
    OK(toonamp_world_trail_count(world, ball, &trails));
    finite = finite && o.finite && all_finite(world, ball);
    printf("frame %3d  y %6.1f  vy %7.1f  width/height %.3f  trails %zu\n", frame, y, vy, o.ratio, trails);

    if (landed_at < 0 && vy > 600.f) fall_ratio = fminf(fall_ratio, o.ratio);
    if (landed_at >= 0 && frame <= landed_at + 30) landed_ratio = fmaxf(landed_ratio, o.ratio);
    if (landed_at < 0 && speed_before > 300.f) fast_frames++, fast_with_trails += trails > 0;
    if (frame >= 70 && frame < 85) still_frames++, still_with_trails += trails > 0, rest_cy = o.cy;
    if (frame >= 86 && frame < 100) anticipation_drop = fmaxf(anticipation_drop, o.cy - rest_cy);
  }
  OK(toonamp_world_time(world, &clock));

  printf("fall %.3f  landing %.3f  anticipation drop %.2f px  trails %d/%d fast, %d/%d still\n", fall_ratio,
         landed_ratio, anticipation_drop, fast_with_trails, fast_frames, still_with_trails, still_frames);
  CHECK(landed_at > 0, "the ball landed (frame %d)", landed_at);
  CHECK(fall_ratio < 0.8f, "falling fast, the ball is stretched along the fall: width/height %.3f", fall_ratio);
  CHECK(landed_ratio > 1.05f, "after the landing, the ball squashes: width/height up to %.3f", landed_ratio);
  CHECK(fast_frames > 10 && fast_with_trails * 10 >= fast_frames * 8,
        "trails above the threshold: %d of %d fast frames", fast_with_trails, fast_frames);
  CHECK(still_frames == 15 && still_with_trails == 0, "no trails at rest: %d of %d still frames", still_with_trails,
        still_frames);
  CHECK(anticipation_drop > 3.f, "before the jump up the ball is pulled down: %.2f px", anticipation_drop);
  CHECK(finite, "every output stayed finite");
  CHECK(fabs(clock - kFrames * (double)kDt) < 1e-3, "the clock is %.4f s", clock);

  sprite_and_child(world);

  OK(toonamp_world_destroy_object(world, ball));
  CHECK(!toonamp_world_is_valid(world, ball), "a destroyed ball's id is dead");
  CHECK(toonamp_world_step(world, kDt) == TOONAMP_OK, "the world steps on without it");
  toonamp_world_destroy(world);

  return check_summary();
}
