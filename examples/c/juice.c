/* juice: a ball that hops across the floor, made juicy by toonamp through its C API.
 *
 * The program is the game: it moves the ball itself (gravity, a floor, a hop after each rest) and
 * tells toonamp where the ball is each frame. toonamp adds the juice: the ball stretches along a
 * fast fall, squashes after it lands, is pulled back before each hop (anticipation), wobbles as it
 * settles (follow-through) and leaves trails while it moves fast (staging). No window: it prints
 * one line per frame (time, centre, squash as width/height, trails) and exits 0 when the ball did
 * what a player would expect.
 *
 *   cc juice.c $(pkg-config --cflags --libs toonamp) -o juice && ./juice */
#include <math.h>
#include <stdio.h>

#include <toonamp/toonamp_c.h>

#define RING 33
#define FRAMES 300

static const float kRadius = 40.f, kFloor = 400.f, kGravity = 1800.f, kHopSpeed = 850.f, kDt = 1.f / 60.f;
static const float kRest = 0.8f, kWindUp = 0.25f; /* seconds on the floor; of them, anticipating */

/* Stops with the library's message when a call fails. */
static int ok(toonamp_result r, const char* what) {
  if (r != TOONAMP_OK) fprintf(stderr, "juice: %s: %s (%s)\n", what, toonamp_last_error(), toonamp_result_name(r));
  return r == TOONAMP_OK;
}

int main(void) {
  toonamp_world* world = NULL;
  toonamp_stroke_point ring[RING];
  toonamp_stroke outline = toonamp_default_stroke();
  toonamp_object_desc ball_desc = toonamp_default_object_desc();
  toonamp_object_id ball;
  toonamp_vec2 points[RING];
  const float x0 = 100.f, y0 = 150.f; /* where the ball is drawn, and starts */
  float x = x0, y = y0, vx = 0.f, vy = 0.f, rest_timer = 0.f;
  float squash_after_landing = 0.f, stretch_in_fall = 10.f, worst_squash = 0.f;
  int frame, i, landings = 0, judged = 0, squashed = 0, on_floor = 0, frames_since_landing = 0;
  int fast_frames = 0, fast_with_trails = 0, still_frames = 0, still_with_trails = 0;

  /* The ball: a ring stroke, every amplifier a bouncing ball wants. */
  for (i = 0; i < RING; ++i) {
    const float a = 6.2831853f * (float)i / (float)(RING - 1);
    ring[i] = toonamp_default_stroke_point();
    ring[i].position.x = x0 + kRadius * cosf(a);
    ring[i].position.y = y0 + kRadius * sinf(a);
  }
  outline.points = ring;
  outline.point_count = RING;
  ball_desc.strokes = &outline;
  ball_desc.stroke_count = 1;
  ball_desc.motion.kind = TOONAMP_MOTION_DRIVEN;
  ball_desc.amplifiers.squash_stretch.enabled = true;
  ball_desc.amplifiers.follow_through.enabled = true;
  ball_desc.amplifiers.anticipation.enabled = true;
  ball_desc.amplifiers.staging.enabled = true;
  if (!ok(toonamp_world_create(NULL, &world), "create the world")) return 1;
  if (!ok(toonamp_world_create_object(world, &ball_desc, &ball), "create the ball")) return 1;

  printf("# toonamp %s: time  centre_x centre_y  squash(width/height)  trails\n", toonamp_version());
  for (frame = 0; frame < FRAMES; ++frame) {
    toonamp_rigid2 place = {0.f, {0.f, 0.f}};
    size_t n = 0, trails = 0;
    float lx = 1e30f, hx = -1e30f, ly = 1e30f, hy = -1e30f, squash;
    const float speed = sqrtf(vx * vx + vy * vy);

    /* The game's own physics: fall, land (a jelly does not bounce), rest, hop. */
    if (!on_floor) {
      vy += kGravity * kDt;
      x += vx * kDt, y += vy * kDt;
      if (y >= kFloor) y = kFloor, vx = vy = 0.f, on_floor = 1, rest_timer = 0.f, ++landings, frames_since_landing = 0;
    } else {
      rest_timer += kDt;
      /* Tell toonamp a hop up and to the right is coming, a quarter second before it. */
      if (fabsf(rest_timer - (kRest - kWindUp)) < 0.5f * kDt &&
          !ok(toonamp_world_anticipate(world, ball, (toonamp_vec2){0.3f, -1.f}, kWindUp, 0.f), "anticipate"))
        return 1;
      if (rest_timer >= kRest) on_floor = 0, vx = 160.f, vy = -kHopSpeed;
    }
    place.translation.x = x - x0, place.translation.y = y - y0; /* from where it was drawn */
    if (!ok(toonamp_world_set_transform(world, ball, place), "set the transform")) return 1;
    if (!ok(toonamp_world_step(world, kDt), "step")) return 1;

    /* What the player sees: the deformed outline, and the trails. */
    if (!ok(toonamp_world_read_stroke(world, ball, 0, points, RING, &n), "read the outline")) return 1;
    if (!ok(toonamp_world_trail_count(world, ball, &trails), "count the trails")) return 1;
    for (i = 0; i < (int)n; ++i) {
      lx = fminf(lx, points[i].x), hx = fmaxf(hx, points[i].x);
      ly = fminf(ly, points[i].y), hy = fmaxf(hy, points[i].y);
    }
    squash = (hx - lx) / (hy - ly);
    printf("%.3f  %7.2f %7.2f  %.3f  %zu\n", (frame + 1) * kDt, 0.5f * (lx + hx), 0.5f * (ly + hy), squash, trails);

    if (!isfinite(squash)) return 1;
    if (on_floor && frames_since_landing++ < 30) squash_after_landing = fmaxf(squash_after_landing, squash);
    if (on_floor && frames_since_landing == 30) {
      ++judged, squashed += squash_after_landing > 1.05f;
      worst_squash = fmaxf(worst_squash, squash_after_landing), squash_after_landing = 0.f;
    }
    if (!on_floor && vy > 600.f) stretch_in_fall = fminf(stretch_in_fall, squash);
    if (speed > 300.f) ++fast_frames, fast_with_trails += trails > 0;
    if (on_floor && rest_timer > 0.35f && rest_timer < kRest - kWindUp) ++still_frames, still_with_trails += trails > 0;
  }
  toonamp_world_destroy(world);

  printf("# %d landings, %d of %d squashed (up to %.3f); falling fast the ball stretched to %.3f; "
         "trails on %d of %d fast frames and %d of %d still ones\n",
         landings, squashed, judged, worst_squash, stretch_in_fall, fast_with_trails, fast_frames,
         still_with_trails, still_frames);
  /* What a player would expect, or a non-zero exit. */
  if (judged < 3 || squashed != judged) return 2;
  if (!(stretch_in_fall < 0.85f)) return 3;
  if (fast_with_trails * 10 < fast_frames * 8 || still_with_trails != 0 || still_frames == 0) return 4;
  return 0;
}
