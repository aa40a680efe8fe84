#ifndef TOONAMP_TOONAMP_C_H
#define TOONAMP_TOONAMP_C_H
// The C API of libtoonamp, for C programs and for bindings (C#, Rust, Lua through LuaJIT's FFI,
// GDExtension, Unity native plugins). Valid C99; under C++ every declaration is extern "C". Two
// halves, each a thin layer over the C++ runtime, which stays the reference (the same input gives
// bit-identical outputs through either):
// - the 2-D world (toonamp::World): objects made of strokes or a sprite, every amplifier's
//   settings, driven transforms, anticipation, parents, stepping, and every output (deformed
//   strokes, the sprite mesh, trails, the lattice, the line of action);
// - the skeletal runtime (toonamp::Character), after it: skeletons and clips made from plain
//   data, characters playing a clip with every live setting (C, jump, time shift, cartoon
//   filter, foot lock, a learned style, spring chains, bone squash, playback), switching clips,
//   placement, teleport, reset, stepping, and the local pose, model matrices and skinning
//   palettes. BVH and glTF files are loaded into the same handles by toonamp/toonamp_io_c.h, in
//   libtoonamp_io.
//
//   toonamp_world* world;
//   toonamp_world_create(NULL, &world);                     // NULL: toonamp_default_world_settings()
//   toonamp_object_desc desc = toonamp_default_object_desc();
//   desc.strokes = my_strokes; desc.stroke_count = n;
//   desc.motion.kind = TOONAMP_MOTION_DRIVEN;
//   desc.amplifiers.squash_stretch.enabled = true;
//   toonamp_object_id ball;
//   if (toonamp_world_create_object(world, &desc, &ball) != TOONAMP_OK) puts(toonamp_last_error());
//   each frame: toonamp_world_set_transform(world, ball, t); toonamp_world_step(world, dt);
//               toonamp_world_read_stroke(world, ball, 0, points, capacity, &count); ...
//   toonamp_world_destroy(world);
//
//   toonamp_character* hero;                                // or toonamp_character_load (io)
//   toonamp_character_create(skeleton, clip, NULL, &hero);  // NULL: the default settings
//   each frame: toonamp_character_set_placement(hero, where); toonamp_character_step(hero, dt);
//               toonamp_character_read_skinning_palette(hero, palette, capacity, &count);
//   toonamp_character_destroy(hero);
//
// Conventions of both halves (as Box2D v3's C API; the skeletal section adds its own):
// - Handles: toonamp_world*, toonamp_skeleton*, toonamp_clip* and toonamp_character* are opaque,
//   each made by its _create function and freed by its _destroy. A world's objects are named by
//   toonamp_object_id values, an index and a generation, so the id of a destroyed object stays
//   invalid after its slot is reused; a character's joints by index.
// - Descriptions are plain data. Start from the toonamp_default_*() function of each struct (the
//   C++ defaults, field for field) and change what you need. The library copies what it is given;
//   the caller keeps ownership of every array it passes.
// - Every call that can fail returns a toonamp_result; on failure toonamp_last_error() says what
//   was wrong, naming the argument or field and its value. A call that fails changes nothing: not
//   the world or the character, not an object, not their outputs. Nothing here throws, aborts or
//   crashes on bad input: NULL handles, NULL arrays with a nonzero count, NaN or infinite
//   numbers, values out of the documented ranges (rejected, never clamped), arrays too small,
//   stale ids, joints out of range.
// - Outputs go to arrays the caller owns: pointer + capacity, and a count written back (the size
//   the output has, also when it did not fit). A capacity smaller than that fails with
//   TOONAMP_ERROR_BUFFER_TOO_SMALL and writes nothing else, so NULL with capacity 0 asks for the
//   size; each output's size also has its own query (the _count functions).
// - Units: the 2-D world's coordinates are canvas pixels, y down, and its angles radians; the
//   skeletal half's positions are the clip's own units and C is in degrees. Times are seconds.
// - Threads: a world or a character is not thread-safe (a world's readers even update outputs
//   lazily); distinct ones may be used from distinct threads. The error text is per thread.
// - Costs: the per-frame calls (set_transform, anticipate, set_placement, teleport, step, the
//   readers) never allocate; creating things and changing a world's motion or amplifier
//   settings do, and the skeletal section says which character settings do.

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "toonamp/export.h"
#include "toonamp/version_config.h"  // TOONAMP_VERSION_MAJOR / _MINOR / _PATCH / _STRING

#ifdef __cplusplus
extern "C" {
#endif

// ============================================================================================
// Version and errors

// "MAJOR.MINOR.PATCH" of the linked library (compare with TOONAMP_VERSION_STRING, the headers').
// Static storage. O(1).
TOONAMP_API const char* toonamp_version(void);

typedef enum toonamp_result {
  TOONAMP_OK = 0,
  TOONAMP_ERROR_INVALID_ARGUMENT = 1,  // NULL, NaN, infinite, out of range, malformed
  TOONAMP_ERROR_NOT_FOUND = 2,         // an object id that names no live object (or a NULL world)
  TOONAMP_ERROR_CYCLE = 3,             // a parent link that would make an object its own ancestor
  TOONAMP_ERROR_BUFFER_TOO_SMALL = 4,  // an output array's capacity is below the count written back
  TOONAMP_ERROR_OUT_OF_MEMORY = 5,     // an allocation failed; the call changed nothing it could keep
  TOONAMP_ERROR_INTERNAL = 6,          // an unexpected failure inside the library (a bug: report it)
  TOONAMP_ERROR_FILE = 7,              // a file that cannot be read or is malformed (toonamp_io_c.h):
                                       // the message reads "file:line:column: what is wrong"
  TOONAMP_RESULT_MAX_ENUM = 0x7FFFFFFF
} toonamp_result;

// The text of the last failure on the calling thread ("" if none yet). A successful call leaves
// it as it was. The pointer stays valid until the next failing call on this thread. O(1).
TOONAMP_API const char* toonamp_last_error(void);

// The enumerator's name, e.g. "TOONAMP_ERROR_CYCLE" ("unknown toonamp_result" otherwise). O(1).
TOONAMP_API const char* toonamp_result_name(toonamp_result result);

// ============================================================================================
// Limits (the ranges below are checked on every call; a value outside fails, naming the field)

#define TOONAMP_MAX_COORDINATE 1e6f      // |x|, |y| of every position given (px)
#define TOONAMP_MAX_STROKE_WIDTH 1e4f    // stroke point widths lie in [0, this] (px)
#define TOONAMP_MAX_TIME 3600.f          // sample times and loop periods lie in [0, this] (s)
#define TOONAMP_MAX_ANGLE 1e4f           // |recorded rotation angle| (rad)
#define TOONAMP_MAX_LATTICE_SIDE 129     // most lattice nodes along one side
#define TOONAMP_MAX_REGION_HALF_WIDTH 3  // solver region half-width w lies in [1, this]
#define TOONAMP_MAX_SPRITE_CELLS 64      // sprite mesh columns and rows lie in [1, this]
#define TOONAMP_MAX_TRAILS 64            // staging density lies in [1, this]
#define TOONAMP_MAX_TRAIL_LENGTH 240     // staging length lies in [2, this]

// ============================================================================================
// Plain data

typedef struct toonamp_vec2 {
  float x, y;
} toonamp_vec2;

// Straight (non-premultiplied) RGBA, each in [0, 1], sRGB-encoded.
typedef struct toonamp_color {
  float r, g, b, a;
} toonamp_color;

// x' = R(angle)·x + translation (angle counter-clockwise in a y-up frame, i.e. clockwise on the
// y-down canvas).
typedef struct toonamp_rigid2 {
  float angle;
  toonamp_vec2 translation;
} toonamp_rigid2;

// An object's handle. The zero id {0, 0} never names an object.
typedef struct toonamp_object_id {
  uint32_t index;
  uint32_t generation;  // 0 = null
} toonamp_object_id;

// The world. Opaque: made by toonamp_world_create, freed by toonamp_world_destroy.
typedef struct toonamp_world toonamp_world;

// ============================================================================================
// Descriptions and settings (each with its toonamp_default_*(); ranges are inclusive)

// The host's memory for a world. allocate returns `size` bytes aligned to `alignment` (a power of
// two), or NULL when it has none: the call that asked then fails with TOONAMP_ERROR_OUT_OF_MEMORY
// and changes nothing. deallocate takes a block back with the size and alignment it was given
// for. `user` is the settings' memory_user. Called only from the thread using the world.
typedef void* (*toonamp_allocate_fn)(size_t size, size_t alignment, void* user);
typedef void (*toonamp_deallocate_fn)(void* block, size_t size, size_t alignment, void* user);

typedef struct toonamp_world_settings {
  float fixed_dt;        // the internal step (s), [1/1000, 1/15]; default 1/120
  int32_t max_substeps;  // internal steps one step() may run, [1, 1000]; time beyond is dropped
  float teleport_distance;  // a driven object whose transform moves further than this many of its
                            // sizes from one step to the next is teleported, [0, 1e6]; 8 (0: never)
  // Where the world's memory comes from: both set, or both NULL (the default: the library's own,
  // huge pages for large worlds). With them, the world handle, everything the world holds and the
  // arrays toonamp_world_get_amplifiers hands out come from allocate, and toonamp_world_destroy
  // gives all of it back; what a call converts on the way in (a description, a motion, settings)
  // is a temporary copy on the heap, freed before the call returns. They must work until the
  // world is destroyed.
  toonamp_allocate_fn allocate;
  toonamp_deallocate_fn deallocate;
  void* memory_user;     // passed to both
} toonamp_world_settings;

// One sample of a stroke: position (|x|, |y| <= TOONAMP_MAX_COORDINATE) and full width (pressure),
// [0, TOONAMP_MAX_STROKE_WIDTH].
typedef struct toonamp_stroke_point {
  toonamp_vec2 position;
  float width;  // default 4
} toonamp_stroke_point;

// A polyline with per-point widths, drawn with round joins and caps.
typedef struct toonamp_stroke {
  const toonamp_stroke_point* points;  // point_count points (may be NULL when point_count is 0)
  size_t point_count;
  toonamp_color color;  // default opaque black
} toonamp_stroke;

// A textured rectangle embedded in the lattice as a (columns+1)×(rows+1) vertex mesh over
// [min, max]. max must lie right of and below min.
typedef struct toonamp_sprite_desc {
  toonamp_vec2 min, max;  // default both 0: set them
  int32_t columns, rows;  // mesh resolution, [1, TOONAMP_MAX_SPRITE_CELLS]; default 8
} toonamp_sprite_desc;

// How the lattice is sized (node counts are always odd: there is a centre node and a centred row,
// the line of action).
typedef struct toonamp_lattice_settings {
  int32_t resolution;  // cells along the box's longer side, [2, TOONAMP_MAX_LATTICE_SIDE - 1]; 12
  float cell_size;     // > 0: the cell edge in px (overrides resolution), [0, 1e5]; 0 = unused
  float margin;        // extra border around the box, in cells, [0, 8]; 0.5
} toonamp_lattice_settings;

// The shape-matching solver under follow-through.
typedef struct toonamp_solver_settings {
  int32_t region_half_width;  // w: regions of (2w+1)² nodes, [1, 3]; 1 (larger = stiffer)
  float damping;              // fraction of the relative velocity removed per step, [0, 1]; 0.1
  float inversion_guard;      // cell area fraction below which cells stiffen, [0, 0.95]; 0.3
  float max_speed;            // passive node speed limit, object sizes per second, [0, 1e5]; 60
} toonamp_solver_settings;

typedef enum toonamp_motion_kind {
  TOONAMP_MOTION_NONE = 0,         // stays at rest
  TOONAMP_MOTION_TRANSLATION = 1,  // recorded path, looped
  TOONAMP_MOTION_ROTATION = 2,     // recorded angle about `pivot`, looped
  TOONAMP_MOTION_DRIVEN = 3,       // the game calls toonamp_world_set_transform every frame
  TOONAMP_MOTION_KIND_MAX_ENUM = 0x7FFFFFFF
} toonamp_motion_kind;

// Where the dragged point was at time t, t in [0, TOONAMP_MAX_TIME]. Only differences matter.
typedef struct toonamp_translation_sample {
  float t;
  toonamp_vec2 position;
} toonamp_translation_sample;

// The angle about the pivot at time t, |angle| <= TOONAMP_MAX_ANGLE. Only differences matter.
typedef struct toonamp_rotation_sample {
  float t;
  float angle;
} toonamp_rotation_sample;

// What moves an object. Unsorted or repeated sample times and a single sample are accepted
// (sorted, spread evenly, or treated as still). The arrays not used by `kind` are ignored.
typedef struct toonamp_motion {
  toonamp_motion_kind kind;                        // default TOONAMP_MOTION_NONE
  const toonamp_translation_sample* translation;   // TOONAMP_MOTION_TRANSLATION
  size_t translation_count;
  const toonamp_rotation_sample* rotation;         // TOONAMP_MOTION_ROTATION
  size_t rotation_count;
  toonamp_vec2 pivot;                              // TOONAMP_MOTION_ROTATION: the canvas point turned about
  float period;  // seconds per loop, [0, TOONAMP_MAX_TIME]; 0 = as recorded (else 1 s)
} toonamp_motion;

// One knot of a motion profile: value in [-1, 1] at parameter u in [0, 1].
typedef struct toonamp_profile_knot {
  float u, value;
} toonamp_profile_knot;

// A 1-D curve over [0, 1] through knots (monotone cubic; unsorted knots are sorted; no knots = 0).
typedef struct toonamp_profile {
  const toonamp_profile_knot* knots;
  size_t knot_count;
} toonamp_profile;

// An extra velocity dip tapped on the path.
typedef struct toonamp_slow_point {
  float u;      // where on the path (arc-length parameter), [0, 1]; 0.5
  float depth;  // speed lost at the dip's centre, [0, 1]; 0.8
  float width;  // half-width of the dip in u, [0.001, 1]; 0.05
} toonamp_slow_point;

// Slow-in / slow-out: the speed along a recorded path follows a profile; the period is kept.
typedef struct toonamp_slow_in_out_settings {
  bool enabled;                          // false
  toonamp_profile profile;               // relative speed at u; toonamp_profile_bell()
  float min_speed;                       // floor of the speed, fraction of the peak, [0.01, 1]; 0.08
  const toonamp_slow_point* slow_points; // extra dips (none)
  size_t slow_point_count;
  float control_point;                   // u of the control point shown on path and profile, [0, 1]; 0.5
} toonamp_slow_in_out_settings;

// Squash & stretch: scaled by s = 1 + v along the motion and 1/s across (area kept), |v| <= 0.5.
typedef struct toonamp_squash_stretch_settings {
  bool enabled;             // false
  float strength;           // scales the profile, [-10, 10]; 0.35
  toonamp_profile profile;  // > 0 stretch, < 0 squash along the path; toonamp_profile_bell()
  float driven_full_speed;  // driven: centre speed (px/s) giving v = strength, [0.001, 1e7]; 900
} toonamp_squash_stretch_settings;

// Follow-through: passive nodes lag when motion starts, overshoot when it stops, then settle.
typedef struct toonamp_follow_through_settings {
  bool enabled;    // false
  float strength;  // stiffness, [0.001, 1]; 0.4
} toonamp_follow_through_settings;

// Arcs: the line of action is laid along the motion path.
typedef struct toonamp_arcs_settings {
  bool enabled;    // false
  float strength;  // 0 straight .. 1 exactly on the path, [0, 1]; 1
} toonamp_arcs_settings;

// Secondary motion: on a child, follow the parent it is linked to (toonamp_world_set_parent).
typedef struct toonamp_secondary_motion_settings {
  bool enabled;  // false
} toonamp_secondary_motion_settings;

// Anticipation: before the action the object is pulled back and its line of action bends toward
// the anticipation pose.
typedef struct toonamp_anticipation_settings {
  bool enabled;               // false
  float strength;             // adherence of the line of action to the pose, [0, 1]; 0.7
  float distance;             // translation pull-back, in object sizes, [0, 2]; 0.15
  float angle;                // rotation pull-back, radians, [-3, 3]; 0.35
  float lead;                 // recorded motion: fraction of the loop spent anticipating, [0, 0.9]; 0.2
  const toonamp_vec2* pose;   // the pose, canvas px at rest; none = the line of action squashed to 80 %
  size_t pose_count;
} toonamp_anticipation_settings;

// Staging: motion trails from the solid boundary facing away from the motion, above a speed.
typedef struct toonamp_staging_settings {
  bool enabled;     // false
  float threshold;  // centre speed (px/s) above which trails show, [0, 1e7]; 150
  int32_t density;  // number of trails, [1, TOONAMP_MAX_TRAILS]; 6
  int32_t length;   // internal steps a trail spans, [2, TOONAMP_MAX_TRAIL_LENGTH]; 24
  float width;      // mean trail thickness (px), [0, 1e4]; 3
  float jitter;     // relative randomisation of thickness, position and length, [0, 1]; 0.35
  uint32_t seed;    // 1
} toonamp_staging_settings;

// Time warp: with arcs, slow-in/out and squash & stretch all on, the back trails the front.
typedef struct toonamp_time_warp_settings {
  bool enabled;  // true (it acts only with the three amplifiers above)
  float lag;     // seconds the back end trails the front, [0, 1]; 0.12
} toonamp_time_warp_settings;

// Impact: the squash toonamp_world_impact gives, against the normal, area kept, and back.
typedef struct toonamp_impact_settings {
  bool enabled;      // true (it acts only when the game calls toonamp_world_impact)
  float strength;    // squash at full_speed, [0, 10]; 0.35
  float full_speed;  // px/s, [0.001, 1e7]; 1500
  float max_squash;  // the most any impact squashes, [0, 0.9]; 0.6
  float recovery;    // s until the shape is back, [1/120, 10]; 0.4
  float wobble;      // overshoots on the way back (cycles over the recovery), [0, 8]; 1
} toonamp_impact_settings;

// Every amplifier's settings; switch any at any moment.
typedef struct toonamp_amplifier_settings {
  toonamp_slow_in_out_settings slow_in_out;
  toonamp_squash_stretch_settings squash_stretch;
  toonamp_follow_through_settings follow_through;
  toonamp_arcs_settings arcs;
  toonamp_secondary_motion_settings secondary_motion;
  toonamp_anticipation_settings anticipation;
  toonamp_staging_settings staging;
  toonamp_time_warp_settings time_warp;
  toonamp_impact_settings impact;
} toonamp_amplifier_settings;

// Everything an object is made from. The default is valid: an empty, still object with a 3×3
// lattice around the origin.
typedef struct toonamp_object_desc {
  const toonamp_stroke* strokes;  // stroke_count strokes
  size_t stroke_count;
  bool has_sprite;                // false; true: `sprite` is used
  toonamp_sprite_desc sprite;
  toonamp_lattice_settings lattice;
  toonamp_solver_settings solver;
  toonamp_motion motion;
  toonamp_amplifier_settings amplifiers;
} toonamp_object_desc;

// What a lattice node does under follow-through.
typedef enum toonamp_node_role {
  TOONAMP_NODE_PASSIVE = 0,     // lags and settles
  TOONAMP_NODE_RIGID = 1,       // moves with the motion exactly
  TOONAMP_NODE_STATIONARY = 2,  // stays where it rests
  TOONAMP_NODE_ROLE_MAX_ENUM = 0x7FFFFFFF
} toonamp_node_role;

// The rest geometry of an object's lattice: node (i, j) rests at origin + cell_size·(i, j) and is
// element j·nx + i of every per-node array (row-major, y down); cell (i, j) is element
// j·(nx−1) + i of the per-cell arrays.
typedef struct toonamp_lattice_grid {
  int32_t nx, ny;
  float cell_size;
  toonamp_vec2 origin;
} toonamp_lattice_grid;

// Counters for tests and tools.
typedef struct toonamp_step_stats {
  uint64_t internal_steps;   // since the world was made
  uint64_t dropped_steps;    // skipped because of max_substeps
  uint64_t guard_events;     // goal_blends + lattice_repairs
  uint64_t goal_blends;      // an amplifier folded the goal shape: bent back toward rest
  uint64_t lattice_repairs;  // the dynamics left a cell too thin: its free nodes moved
  uint64_t lattice_snaps;    // of those, the whole lattice took its goal shape (a visible pop)
  uint64_t teleports;        // toonamp_world_teleport calls and jumps found by teleport_distance
  uint64_t impacts;          // toonamp_world_impact calls that squashed
} toonamp_step_stats;

// The defaults of every struct above, field for field the C++ API's. No allocation; O(1).
// Profiles (slow-in/out, squash & stretch) point to the library's static bell knots.
TOONAMP_API toonamp_world_settings toonamp_default_world_settings(void);
TOONAMP_API toonamp_stroke_point toonamp_default_stroke_point(void);
TOONAMP_API toonamp_stroke toonamp_default_stroke(void);
TOONAMP_API toonamp_sprite_desc toonamp_default_sprite_desc(void);
TOONAMP_API toonamp_lattice_settings toonamp_default_lattice_settings(void);
TOONAMP_API toonamp_solver_settings toonamp_default_solver_settings(void);
TOONAMP_API toonamp_motion toonamp_default_motion(void);
TOONAMP_API toonamp_slow_in_out_settings toonamp_default_slow_in_out_settings(void);
TOONAMP_API toonamp_squash_stretch_settings toonamp_default_squash_stretch_settings(void);
TOONAMP_API toonamp_follow_through_settings toonamp_default_follow_through_settings(void);
TOONAMP_API toonamp_arcs_settings toonamp_default_arcs_settings(void);
TOONAMP_API toonamp_secondary_motion_settings toonamp_default_secondary_motion_settings(void);
TOONAMP_API toonamp_anticipation_settings toonamp_default_anticipation_settings(void);
TOONAMP_API toonamp_staging_settings toonamp_default_staging_settings(void);
TOONAMP_API toonamp_time_warp_settings toonamp_default_time_warp_settings(void);
TOONAMP_API toonamp_impact_settings toonamp_default_impact_settings(void);
TOONAMP_API toonamp_amplifier_settings toonamp_default_amplifier_settings(void);
TOONAMP_API toonamp_object_desc toonamp_default_object_desc(void);

// The default bell profile: 0 at both ends, 1 at u = 0.5 (knots in static storage). O(1).
TOONAMP_API toonamp_profile toonamp_profile_bell(void);

// ============================================================================================
// The world

// Makes a world (`settings` NULL: the defaults) and writes it to *out. Fails on a NULL `out`, a
// setting out of range, only one of allocate and deallocate set, or no memory. Allocates (from
// settings->allocate where set); O(1).
TOONAMP_API toonamp_result toonamp_world_create(const toonamp_world_settings* settings, toonamp_world** out);

// Frees the world and every object in it (NULL: nothing). Every id and pointer it gave is then
// dead. O(objects + their sizes).
TOONAMP_API void toonamp_world_destroy(toonamp_world* world);

// The world's settings. O(1).
TOONAMP_API toonamp_result toonamp_world_get_settings(const toonamp_world* world, toonamp_world_settings* out);

// THE per-frame call: advances the clock by dt seconds (finite and >= 0) in fixed internal steps
// (at most max_substeps; time beyond them is dropped), then the outputs show the clock's moment,
// interpolated between internal steps, so they do not depend on the frame rate. Deterministic:
// the same objects and dt sequence give bit-identical outputs. No allocation.
// O(objects · nodes · substeps).
TOONAMP_API toonamp_result toonamp_world_step(toonamp_world* world, float dt);

// The clock (the sum of the dt stepped, less dropped time), in seconds. O(1).
TOONAMP_API toonamp_result toonamp_world_time(const toonamp_world* world, double* out);

// The step counters. O(1).
TOONAMP_API toonamp_result toonamp_world_get_stats(const toonamp_world* world, toonamp_step_stats* out);

// ============================================================================================
// Objects

// Builds an object from `desc` (lattice around its strokes' and sprite's box, embedding, baked
// motion, every buffer the step needs) and writes its id to *out. Every field of desc is checked
// first; the message names the first one at fault (e.g. "desc->strokes[2].points[7].width"). The
// arrays desc points to are copied. Allocates; O(points + nodes).
TOONAMP_API toonamp_result toonamp_world_create_object(toonamp_world* world, const toonamp_object_desc* desc,
                                                      toonamp_object_id* out);

// Removes an object; its children lose their parent link. O(objects).
TOONAMP_API toonamp_result toonamp_world_destroy_object(toonamp_world* world, toonamp_object_id id);

// Whether `id` names a live object of `world` (false for a NULL world). O(1).
TOONAMP_API bool toonamp_world_is_valid(const toonamp_world* world, toonamp_object_id id);

// Replaces the motion (the loop phase is kept). Allocates; O(samples).
TOONAMP_API toonamp_result toonamp_world_set_motion(toonamp_world* world, toonamp_object_id id,
                                                   const toonamp_motion* motion);

// Replaces every amplifier's settings; the animation goes on where it is. Allocates only for new
// pose or trail capacity. O(knots + slow points + pose + nodes).
TOONAMP_API toonamp_result toonamp_world_set_amplifiers(toonamp_world* world, toonamp_object_id id,
                                                       const toonamp_amplifier_settings* settings);

// Writes the object's amplifier settings, as last set, to *out. Its arrays (profile knots, slow
// points, pose) point to storage the world owns, valid until the next get_amplifiers or
// set_amplifiers of this object, its destruction or the world's; *out may be passed back to
// toonamp_world_set_amplifiers as it is. Allocates; O(knots + slow points + pose).
TOONAMP_API toonamp_result toonamp_world_get_amplifiers(toonamp_world* world, toonamp_object_id id,
                                                       toonamp_amplifier_settings* out);

// Replaces / reads the solver settings. O(1).
TOONAMP_API toonamp_result toonamp_world_set_solver(toonamp_world* world, toonamp_object_id id,
                                                   const toonamp_solver_settings* settings);
TOONAMP_API toonamp_result toonamp_world_get_solver(const toonamp_world* world, toonamp_object_id id,
                                                   toonamp_solver_settings* out);

// Paints `role` on the lattice nodes whose rest position lies inside the polygon or on its
// outline (even-odd; canvas px at rest; at least 3 points). O(nodes · points).
TOONAMP_API toonamp_result toonamp_world_paint_roles(toonamp_world* world, toonamp_object_id id,
                                                    const toonamp_vec2* polygon, size_t point_count,
                                                    toonamp_node_role role);

// Sets every node's role at once: `count` must be the node count (nx·ny), each value a
// toonamp_node_role. O(nodes).
TOONAMP_API toonamp_result toonamp_world_set_roles(toonamp_world* world, toonamp_object_id id,
                                                  const uint8_t* roles, size_t count);

// Driven mode: the object's transform this frame (rotation about its rest centre, then the
// translation; |translation| components <= TOONAMP_MAX_COORDINATE, |angle| <= TOONAMP_MAX_ANGLE).
// The motion becomes TOONAMP_MOTION_DRIVEN if it was not. O(1), no allocation.
TOONAMP_API toonamp_result toonamp_world_set_transform(toonamp_world* world, toonamp_object_id id,
                                                      toonamp_rigid2 transform);

// Driven mode: puts the object at `transform` (as set_transform) and moves its whole state with
// it (nodes, velocities, history, trails): nothing smears and no trail crosses the jump. A
// set_transform further than the world's teleport_distance does this by itself. Fails with
// TOONAMP_ERROR_INVALID_ARGUMENT (and changes nothing) for a non-finite or out-of-range
// transform. O(nodes + trail points), no allocation.
TOONAMP_API toonamp_result toonamp_world_teleport(toonamp_world* world, toonamp_object_id id,
                                                 toonamp_rigid2 transform);

// The rest shape where the object is now, with no velocity; wobble, trails, a driven anticipation
// and an impact in flight are dropped. O(nodes), no allocation.
TOONAMP_API toonamp_result toonamp_world_reset(toonamp_world* world, toonamp_object_id id);

// A collision: the object squashes against `normal` (pointing away from what it hit, any
// nonzero length) about its side that touched, by impact.strength · speed / impact.full_speed
// (speed in px/s, [0, 1e7]; 0 does nothing), area kept, and springs back within
// impact.recovery seconds. Fails with TOONAMP_ERROR_INVALID_ARGUMENT (and changes nothing) for a
// zero or non-finite normal or a speed out of range. O(points), no allocation.
TOONAMP_API toonamp_result toonamp_world_impact(toonamp_world* world, toonamp_object_id id, toonamp_vec2 normal,
                                               float speed);

// Driven mode: starts an anticipation of a coming move toward `direction` (normalised here; zero
// keeps the last direction) lasting `duration` seconds, [1/120, 10]; `turn` in [-1, 1] anticipates
// a coming rotation instead when nonzero (its sign is the turn's, as an angle's: + counter-clockwise
// in a y-up frame). Needs amplifiers.anticipation.enabled to show. O(1), no allocation.
TOONAMP_API toonamp_result toonamp_world_anticipate(toonamp_world* world, toonamp_object_id id,
                                                   toonamp_vec2 direction, float duration, float turn);

// Links `child` to `parent` for secondary motion (the child's secondary_motion.enabled decides
// whether it follows). Fails with TOONAMP_ERROR_CYCLE if parent is child or one of its
// descendants. O(objects).
TOONAMP_API toonamp_result toonamp_world_set_parent(toonamp_world* world, toonamp_object_id child,
                                                   toonamp_object_id parent);
// Removes the child's parent link. O(objects).
TOONAMP_API toonamp_result toonamp_world_clear_parent(toonamp_world* world, toonamp_object_id child);

// ============================================================================================
// Outputs (after a step; before the first step, the rest pose). Each reader copies into the
// caller's array and writes the output's size to *count (count may be NULL); a NULL array is
// allowed when capacity is 0 (a size query). The first read after a step brings the object's
// outputs up to date: O(nodes + points + trail points) once, then O(what is copied). No allocation.

// Strokes the object was made from. O(1).
TOONAMP_API toonamp_result toonamp_world_stroke_count(const toonamp_world* world, toonamp_object_id id,
                                                     size_t* count);
// Points of stroke `stroke`. O(1).
TOONAMP_API toonamp_result toonamp_world_stroke_point_count(const toonamp_world* world, toonamp_object_id id,
                                                           size_t stroke, size_t* count);
// The deformed positions of stroke `stroke` (same order as its points).
TOONAMP_API toonamp_result toonamp_world_read_stroke(const toonamp_world* world, toonamp_object_id id,
                                                    size_t stroke, toonamp_vec2* positions, size_t capacity,
                                                    size_t* count);
// The widths of stroke `stroke`'s points, as given (static).
TOONAMP_API toonamp_result toonamp_world_read_stroke_widths(const toonamp_world* world, toonamp_object_id id,
                                                           size_t stroke, float* widths, size_t capacity,
                                                           size_t* count);
// The colour of stroke `stroke`, as given.
TOONAMP_API toonamp_result toonamp_world_get_stroke_color(const toonamp_world* world, toonamp_object_id id,
                                                         size_t stroke, toonamp_color* out);

// The sprite mesh's resolution (0, 0 without a sprite): (columns+1)·(rows+1) vertices, row-major;
// the cell (i, j) is the quad of vertices j·(columns+1) + i, + 1, + columns + 1, + columns + 2.
TOONAMP_API toonamp_result toonamp_world_sprite_mesh_size(const toonamp_world* world, toonamp_object_id id,
                                                         int32_t* columns, int32_t* rows);
// Sprite mesh vertices (0 without a sprite). O(1).
TOONAMP_API toonamp_result toonamp_world_sprite_vertex_count(const toonamp_world* world, toonamp_object_id id,
                                                            size_t* count);
// The deformed sprite mesh vertices.
TOONAMP_API toonamp_result toonamp_world_read_sprite_vertices(const toonamp_world* world, toonamp_object_id id,
                                                             toonamp_vec2* vertices, size_t capacity,
                                                             size_t* count);
// The matching texture coordinates in [0, 1]² (static; v = 0 at the min corner's row).
TOONAMP_API toonamp_result toonamp_world_read_sprite_uvs(const toonamp_world* world, toonamp_object_id id,
                                                        toonamp_vec2* uvs, size_t capacity, size_t* count);

// The staging trails now: how many (0 below the threshold or with staging off), then each one's
// points (newest first) and width (px).
TOONAMP_API toonamp_result toonamp_world_trail_count(const toonamp_world* world, toonamp_object_id id,
                                                    size_t* count);
TOONAMP_API toonamp_result toonamp_world_trail_point_count(const toonamp_world* world, toonamp_object_id id,
                                                          size_t trail, size_t* count);
// `width` may be NULL.
TOONAMP_API toonamp_result toonamp_world_read_trail(const toonamp_world* world, toonamp_object_id id,
                                                   size_t trail, toonamp_vec2* points, size_t capacity,
                                                   size_t* count, float* width);

// The lattice's rest geometry. O(1).
TOONAMP_API toonamp_result toonamp_world_get_lattice(const toonamp_world* world, toonamp_object_id id,
                                                    toonamp_lattice_grid* out);
// Nodes (nx·ny) and cells ((nx−1)·(ny−1)). O(1).
TOONAMP_API toonamp_result toonamp_world_lattice_node_count(const toonamp_world* world, toonamp_object_id id,
                                                           size_t* count);
TOONAMP_API toonamp_result toonamp_world_lattice_cell_count(const toonamp_world* world, toonamp_object_id id,
                                                           size_t* count);
// Node positions now / at rest.
TOONAMP_API toonamp_result toonamp_world_read_lattice_positions(const toonamp_world* world, toonamp_object_id id,
                                                               toonamp_vec2* positions, size_t capacity,
                                                               size_t* count);
TOONAMP_API toonamp_result toonamp_world_read_lattice_rest_positions(const toonamp_world* world,
                                                                    toonamp_object_id id, toonamp_vec2* positions,
                                                                    size_t capacity, size_t* count);
// The painted roles (toonamp_node_role values), one per node.
TOONAMP_API toonamp_result toonamp_world_read_lattice_roles(const toonamp_world* world, toonamp_object_id id,
                                                           uint8_t* roles, size_t capacity, size_t* count);
// Per cell: 1 if a stroke or the sprite touches it (the solid cells staging draws trails from).
TOONAMP_API toonamp_result toonamp_world_read_lattice_solid(const toonamp_world* world, toonamp_object_id id,
                                                           uint8_t* solid, size_t capacity, size_t* count);

// The line of action now: the centred row's nodes, left to right (nx points).
TOONAMP_API toonamp_result toonamp_world_line_of_action_count(const toonamp_world* world, toonamp_object_id id,
                                                             size_t* count);
TOONAMP_API toonamp_result toonamp_world_read_line_of_action(const toonamp_world* world, toonamp_object_id id,
                                                            toonamp_vec2* points, size_t capacity,
                                                            size_t* count);

// ============================================================================================
// The skeletal runtime: a character playing a motion-capture clip, amplified every frame
//
//   toonamp_skeleton* skeleton;  toonamp_clip* clip;  toonamp_character* hero;
//   toonamp_skeleton_create(my_joints, joint_count, &skeleton);      // or toonamp_clip_load
//   toonamp_clip_desc cd = toonamp_default_clip_desc();              // (toonamp/toonamp_io_c.h)
//   cd.frame_count = keys; cd.joint_count = joint_count; cd.rotations = my_rotations;
//   cd.root_translations = my_hips_path;
//   toonamp_clip_create(skeleton, &cd, &clip);
//   toonamp_character_settings cs = toonamp_default_character_settings();
//   cs.exaggerate = 30.f;                                            // C, degrees
//   toonamp_character_create(skeleton, clip, &cs, &hero);
//   toonamp_skeleton_destroy(skeleton); toonamp_clip_destroy(clip);  // the character keeps them
//   each frame: toonamp_character_step(hero, dt);
//               toonamp_character_read_skinning_palette(hero, palette, capacity, &count);
//   toonamp_character_destroy(hero);
//
// The conventions of the 2-D world hold here too (checked arguments, failures that change
// nothing, caller-owned outputs with their sizes written back), and:
// - Handles: a skeleton and a clip are immutable once made. A character shares them (no copy):
//   each handle may be destroyed at any moment; what a character uses lives as long as it does.
//   Every handle is used from one thread at a time; distinct handles from distinct threads.
// - Joints are named by index, 0 .. joint count − 1, parents before children;
//   toonamp_skeleton_find_joint gives the index of a name.
// - Units: skeletal positions are the clip's own (BVH files are mostly centimetres, glTF metres);
//   each coordinate given lies within ±TOONAMP_MAX_SKELETON_COORDINATE. Angles of C: degrees.
// - Quaternions are {x, y, z, w} (as glTF). Those given must have unit length within 1e-3; they
//   are used as given, never normalised here.
// - Matrices are 16 floats, column-major (row r, column c at m[4·c + r]; translation in
//   m[12], m[13], m[14]), as GLM and OpenGL lay them out.
// - Costs: step, placement, teleport, reset and every reader allocate nothing; changing only C,
//   mode, jump, the style's amount, the cartoon filter, the foot lock's switch, feet_together,
//   wrap, speed or the springs' and squash's numbers on the same joints (frequency, damping,
//   strength, teleport distance; the squash's strength, max_stretch, frequency, damping,
//   teleport_speed) allocates nothing either. Creating things, a new time shift, a new style, new
//   legs, spring chains or squash joints, and a new clip allocate (see each function).

#define TOONAMP_MAX_JOINTS 65536                // joints of a skeleton, [1, this]
#define TOONAMP_MAX_CLIP_KEYS 268435456         // frames × joints of a clip
#define TOONAMP_MAX_SKELETON_COORDINATE 1e6f    // |x|, |y|, |z| of offsets, translations, placements
#define TOONAMP_MAX_SCALE 1e6f                  // |each component| of a scale
#define TOONAMP_MAX_EXAGGERATE 360.f            // |C| (degrees)

typedef struct toonamp_vec3 {
  float x, y, z;
} toonamp_vec3;

// A rotation (unit quaternion), {x, y, z, w}.
typedef struct toonamp_quat {
  float x, y, z, w;
} toonamp_quat;

// A 4×4 matrix, column-major: m[4·c + r] is row r of column c.
typedef struct toonamp_mat4 {
  float m[16];
} toonamp_mat4;

// A joint's local transform: x' = translation + rotation · (scale ∘ x) (T · R · S).
typedef struct toonamp_joint_transform {
  toonamp_vec3 translation;
  toonamp_quat rotation;
  toonamp_vec3 scale;
} toonamp_joint_transform;

// The skeleton, the clip and the character. Opaque: made by their _create functions (or the
// loaders of toonamp/toonamp_io_c.h), freed by their _destroy.
typedef struct toonamp_skeleton toonamp_skeleton;
typedef struct toonamp_clip toonamp_clip;
typedef struct toonamp_character toonamp_character;
// A stylised walk learned from two clips (toonamp_style_learn), for a character's settings.
typedef struct toonamp_style toonamp_style;

// One joint of a skeleton.
typedef struct toonamp_joint_desc {
  const char* name;            // NUL-terminated, copied; NULL = no name; default NULL
  int32_t parent;              // -1: a root; else an earlier joint's index; default -1
  toonamp_vec3 rest_offset;    // translation from the parent, in the parent's frame; default 0
  toonamp_quat rest_rotation;  // the rest orientation (glTF; identity for BVH); default identity
  toonamp_vec3 rest_scale;     // each |component| in [1e-6, TOONAMP_MAX_SCALE]; default 1
  bool end_site;               // a BVH End Site: marks the last bone's tip; default false
} toonamp_joint_desc;

// A clip of a skeleton: one key per frame and joint at a fixed frame rate. Keys are frame-major:
// key k of joint j is element k·joint_count + j of every per-key array.
typedef struct toonamp_clip_desc {
  double frame_time;                      // seconds between keys, [1e-4, 10]; default 1/30
  int32_t frame_count;                    // keys per joint, at least 2; default 0: set it
  int32_t joint_count;                    // the skeleton's joint count; default 0: set it
  const toonamp_quat* rotations;          // frame_count·joint_count local rotations (unit)
  // Local translations: at most one of the two arrays. Neither: every joint keeps its rest
  // offset in every key.
  const toonamp_vec3* translations;       // NULL, or frame_count·joint_count
  const toonamp_vec3* root_translations;  // NULL, or frame_count, for joint 0 (the others at rest)
  const toonamp_vec3* scales;             // NULL (rest scales), or frame_count·joint_count
} toonamp_clip_desc;

// The sizes of a clip.
typedef struct toonamp_clip_info {
  double frame_time;  // seconds between keys
  int32_t frame_count;
  int32_t joint_count;
  double duration;    // (frame_count − 1) · frame_time
} toonamp_clip_info;

typedef enum toonamp_exaggerate_mode {
  // As the paper: each curve is rebuilt through its moved extremes (the detail in between, such
  // as motion-capture texture, is smoothed away).
  TOONAMP_EXAGGERATE_PAPER = 0,
  // The extremes move exactly as in the paper and the detail in between is kept; C = 0 plays
  // the clip as it is.
  TOONAMP_EXAGGERATE_DETAIL_PRESERVING = 1,
  TOONAMP_EXAGGERATE_MODE_MAX_ENUM = 0x7FFFFFFF
} toonamp_exaggerate_mode;

// What playback does at the clip's end.
typedef enum toonamp_wrap {
  TOONAMP_WRAP_CLAMP = 0,  // hold the last pose (the first, playing backwards)
  TOONAMP_WRAP_LOOP = 1,
  TOONAMP_WRAP_MAX_ENUM = 0x7FFFFFFF
} toonamp_wrap;

// A chain of bones that swings behind the animation (follow-through): a tail, an ear, a braid.
// The chains of one character turn distinct joints. Its frequency must be stable at the
// character's step h (and the squash's likewise): (h·2π·frequency)² + 4·damping·h·2π·frequency < 4,
// e.g. below 27.1 Hz at damping 0.35 and h = 1/120 s, below 9.01 Hz at damping 2; a stiffer one
// is refused (TOONAMP_ERROR_INVALID_ARGUMENT) naming the largest stable frequency.
typedef struct toonamp_spring_chain {
  int32_t base;             // the first joint that turns; it must have a parent; default -1: set it
  int32_t tip;              // the chain's last joint, below base; -1 = down the first children to a
                            // joint with none; default -1
  float frequency;          // Hz, how quickly a bone catches up, [0.001, 1000]; 2.5
  float damping;            // damping ratio (below 1 it overshoots), [0, 1000]; 0.35
  float strength;           // 0 = the animation as it is, 1 = the full spring, [0, 1]; 1
  float teleport_distance;  // a base moving farther in one internal step (in chain lengths)
                            // restarts the chain at rest, [0.001, 1e9]; 2
} toonamp_spring_chain;

// A leg for the foot lock: hip (upper), knee (middle) below it, ankle (end) below the knee.
typedef struct toonamp_leg {
  int32_t hip, knee, ankle;
} toonamp_leg;

// Bone squash & stretch by velocity: a fast bone stretches along its length and thins across
// (volume kept), and squashes when it stops suddenly.
typedef struct toonamp_bone_squash_settings {
  float strength;        // stretch per (bone lengths per second) of speed, [0, 1000]; 0.04
  float max_stretch;     // the most stretch, and never squashed below its inverse, [1, 1000]; 1.6
  float frequency;       // Hz of the stretch spring, [0.001, 1000]; 4
  float damping;         // its damping ratio, [0, 1000]; 0.4
  float teleport_speed;  // bone lengths per second above which it resets, [0.001, 1e9]; 200
} toonamp_bone_squash_settings;

// How toonamp_style_learn lines the two clips' walk cycles up. Each clip's cycles are the frames
// where its cycles start (ascending, each in [0, frame_count - 1], at least two: one whole
// cycle); given as NULL with count 0 (the default), they are the frames where `leg`'s foot
// lands, which needs a clip whose foot plants at least twice.
typedef struct toonamp_style_learn_settings {
  toonamp_leg leg;                   // the foot that marks the cycles; all -1 (default): the
                                     // first leg found from the skeleton, as the foot lock finds
  const int32_t* neutral_cycles;     // NULL (default): the foot's landings in the neutral clip
  size_t neutral_cycle_count;
  const int32_t* stylised_cycles;    // NULL (default): the foot's landings in the stylised clip
  size_t stylised_cycle_count;
} toonamp_style_learn_settings;

// Every live setting of a character. The default plays the clip looping at normal speed,
// exaggerated by C = 15 degrees, and nothing else. Arrays are copied; the caller keeps them.
typedef struct toonamp_character_settings {
  // The clip's amplifiers (paper order: time shift -> exaggeration -> jump -> style -> cartoon
  // filter -> foot lock).
  float exaggerate;                  // C, degrees, [-TOONAMP_MAX_EXAGGERATE, +]; 15; 0 = the clip
  toonamp_exaggerate_mode mode;      // TOONAMP_EXAGGERATE_DETAIL_PRESERVING
  bool jump;                         // C also lifts the root's apexes and deepens landings; false
  float time_shift;                  // > 0 slows near the root's extremes, < 0 speeds up,
                                     // [-0.9, 0.9]; 0 (a new amount rebuilds a table: allocates)
  const toonamp_style* style;        // the stylised walk layered on the exaggerated pose
                                     // (after the jump); NULL = none (default). Shared, not
                                     // copied: the handle may be destroyed after the call. A new
                                     // style rebuilds the clip's style curves (allocates)
  float style_amount;                // 0 = the clip, 1 = the learned style, live, [-10, 10]; 1
  float cartoon_filter;              // A of the cartoon animation filter, [-10, 10]; 0 = off
  bool foot_lock;                    // planted feet stay put; false
  float feet_together;               // with the foot lock: planted feet move towards the walk's
                                     // centre line, [0, 1]; 0
  const toonamp_leg* legs;           // the legs the foot lock holds; none = found from the
  size_t leg_count;                  // skeleton and clip
  // The pose amplifiers (run at the fixed internal `step`, so frame-rate independent).
  const toonamp_spring_chain* springs;
  size_t spring_count;
  const int32_t* bone_squash;        // joints whose bone (to their first child) squashes
  size_t bone_squash_count;
  toonamp_bone_squash_settings squash;
  // Playback.
  toonamp_wrap wrap;                 // TOONAMP_WRAP_LOOP
  float speed;                       // clip seconds per game second, [-100, 100] (negative plays
                                     // backwards); 1
  float step;                        // seconds of the springs' internal step, [1e-4, 0.1]; 1/120
  int32_t max_substeps;              // internal steps one step may run, [1, 100000] (a longer
                                     // hitch restarts the springs at rest); 24
} toonamp_character_settings;

// Where the game puts the character: its model space rotated, then moved. The outputs stay in
// model space; the springs feel the movement.
typedef struct toonamp_placement {
  toonamp_vec3 position;  // default 0
  toonamp_quat rotation;  // unit; default identity
} toonamp_placement;

// The defaults, field for field the C++ API's (toonamp/character.h). No allocation; O(1).
TOONAMP_API toonamp_joint_desc toonamp_default_joint_desc(void);
TOONAMP_API toonamp_clip_desc toonamp_default_clip_desc(void);
TOONAMP_API toonamp_spring_chain toonamp_default_spring_chain(void);
TOONAMP_API toonamp_bone_squash_settings toonamp_default_bone_squash_settings(void);
TOONAMP_API toonamp_character_settings toonamp_default_character_settings(void);
TOONAMP_API toonamp_placement toonamp_default_placement(void);
TOONAMP_API toonamp_style_learn_settings toonamp_default_style_learn_settings(void);

// Records `message` (copied; cut at 1023 bytes) as this thread's last error and returns `code`:
// for libraries layered on this API (toonamp_io's loaders) and bindings that report their own
// failures the same way. NULL message: "". No allocation; O(length).
TOONAMP_API toonamp_result toonamp_set_last_error(toonamp_result code, const char* message);

// --- the skeleton -----------------------------------------------------------------------------

// Makes a skeleton of `joint_count` joints ([1, TOONAMP_MAX_JOINTS]; each parent an earlier
// joint) and writes it to *out. Fails naming the first joint at fault, e.g. "joints[4].parent".
// Allocates; O(joints + name lengths).
TOONAMP_API toonamp_result toonamp_skeleton_create(const toonamp_joint_desc* joints, size_t joint_count,
                                                  toonamp_skeleton** out);
// Frees the handle (NULL: nothing); characters made from it keep their skeleton. O(1), or
// O(joints) when it was the last user.
TOONAMP_API void toonamp_skeleton_destroy(toonamp_skeleton* skeleton);
// Joints (End Sites included). O(1).
TOONAMP_API toonamp_result toonamp_skeleton_joint_count(const toonamp_skeleton* skeleton, size_t* count);
// Joint `joint` as it was made; out->name points to the skeleton's copy ("" for none), valid
// while the handle lives. O(1).
TOONAMP_API toonamp_result toonamp_skeleton_get_joint(const toonamp_skeleton* skeleton, size_t joint,
                                                     toonamp_joint_desc* out);
// The index of the first joint named `name`; TOONAMP_ERROR_NOT_FOUND when none is. O(joints).
TOONAMP_API toonamp_result toonamp_skeleton_find_joint(const toonamp_skeleton* skeleton, const char* name,
                                                      int32_t* index);

// --- the clip ---------------------------------------------------------------------------------

// Makes a clip of `skeleton` from `desc` (every key checked: finite, in range, unit rotations;
// desc->joint_count must be the skeleton's) and writes it to *out. Allocates; O(keys).
TOONAMP_API toonamp_result toonamp_clip_create(const toonamp_skeleton* skeleton, const toonamp_clip_desc* desc,
                                              toonamp_clip** out);
// Frees the handle (NULL: nothing); characters playing it keep their clip. O(1) or O(keys).
TOONAMP_API void toonamp_clip_destroy(toonamp_clip* clip);
TOONAMP_API toonamp_result toonamp_clip_get_info(const toonamp_clip* clip, toonamp_clip_info* out);

// --- the style --------------------------------------------------------------------------------
// A stylised walk (a swagger, a bounce, a tired shuffle), learned from two clips of one skeleton:
// a neutral walk and the same walk stylised. Given to a character (settings->style), it moves
// that character's clip by the learned difference, scaled by the live settings->style_amount,
// whatever clip it plays. What the handle holds is the library's: only the calls below read it.

// Learns the style that turns `neutral` into `stylised`, both clips of `skeleton` (`settings`
// NULL: the defaults), and writes it to *out. The two clips' cycles are lined up (settings) and
// each rotation's swing and mean over a cycle compared. Fails with TOONAMP_ERROR_INVALID_ARGUMENT,
// naming the argument, for a NULL pointer, a clip that does not fit the skeleton, cycles out of
// order or out of the clip, a leg that is not one, or a clip whose foot lands fewer than twice
// when no cycles are given; nothing is written then. Allocates; O(frames · joints).
TOONAMP_API toonamp_result toonamp_style_learn(const toonamp_skeleton* skeleton, const toonamp_clip* neutral,
                                              const toonamp_clip* stylised,
                                              const toonamp_style_learn_settings* settings, toonamp_style** out);
// Frees the handle (NULL: nothing); characters given it keep the style. O(1), or O(channels) when
// it was the last user.
TOONAMP_API void toonamp_style_destroy(toonamp_style* style);
// The channels the style moves (each joint's rotation angles it learned a change for). O(1).
TOONAMP_API toonamp_result toonamp_style_channel_count(const toonamp_style* style, size_t* count);
// Joints of the skeleton it was learned on: a character's skeleton must have as many, with the
// same parents and End Sites, to take it. O(1).
TOONAMP_API toonamp_result toonamp_style_joint_count(const toonamp_style* style, size_t* count);

// --- the character ----------------------------------------------------------------------------

// Makes a character playing `clip` on `skeleton` (`settings` NULL: the defaults) and writes it,
// posed at time 0, to *out. Prepares every stage once (both exaggeration modes, jump, cartoon
// filter, foot lock, time shift, style, springs). Fails for a clip that does not fit the skeleton
// (its joint count), a setting out of range, a joint index that is not the skeleton's or does not
// suit its use (a spring base that is a root, a tip not below its base, a squash joint with no
// bone), or a style learned on a skeleton of another shape. Allocates; O(keys · joints) plus a
// median per channel.
TOONAMP_API toonamp_result toonamp_character_create(const toonamp_skeleton* skeleton, const toonamp_clip* clip,
                                                   const toonamp_character_settings* settings,
                                                   toonamp_character** out);
// Frees the character (NULL: nothing). O(joints + keys).
TOONAMP_API void toonamp_character_destroy(toonamp_character* character);

// Takes new settings at any moment; the clip keeps playing from where it is and they show at the
// next step. Changing C, mode, jump, the style's amount (with the same style), A, the foot lock,
// feet_together, wrap or speed costs nothing (see Costs above);
// new spring or squash numbers on the same joints are taken as they are, the swing going on, and
// cost nothing either; a new time shift rebuilds its table (O(frames · extremes)), a new style its
// curves (O(frames · joints)), new legs re-find the contacts, new spring chains or squash joints
// rebuild those and start them at rest. Fails as create does, changing nothing.
TOONAMP_API toonamp_result toonamp_character_set_settings(toonamp_character* character,
                                                         const toonamp_character_settings* settings);
// Writes the settings, as last set, to *out. Its arrays and its style handle point to storage the
// character owns, valid until the next get_settings or set_settings of this character or its
// destruction (never pass that style to toonamp_style_destroy); *out may be passed back to
// set_settings as it is. Allocates only to grow that storage.
TOONAMP_API toonamp_result toonamp_character_get_settings(toonamp_character* character,
                                                         toonamp_character_settings* out);

// Plays another clip of the character's skeleton from its start, with the same settings: every
// stage is prepared for it again as create does (legs not named in the settings are found again),
// the outputs show its first pose at once (time 0), and the placement and the springs' motion go
// on (a tail swinging as a walk turns into a run swings on). The character shares the clip, as
// create does. Fails with TOONAMP_ERROR_INVALID_ARGUMENT for a NULL pointer or a clip that does
// not fit the skeleton, changing nothing. Allocates; O(keys · joints) plus a median per channel.
TOONAMP_API toonamp_result toonamp_character_set_clip(toonamp_character* character, const toonamp_clip* clip);

// Where the game puts the character this frame: the springs feel the movement (a running
// character's tail streams behind it), spread over the next step's internal steps; a jump
// farther than a chain's teleport distance restarts that chain at rest. O(1).
TOONAMP_API toonamp_result toonamp_character_set_placement(toonamp_character* character,
                                                          toonamp_placement placement);
// Moves the character to a new place with the springs' whole state, so nothing swings because
// of the jump and a swing in progress goes on. A game that also moves the character this frame
// sets that placement first, then teleports. O(spring bones).
TOONAMP_API toonamp_result toonamp_character_teleport(toonamp_character* character, toonamp_placement placement);
// The placement, as last set or teleported to. O(1).
TOONAMP_API toonamp_result toonamp_character_get_placement(const toonamp_character* character,
                                                          toonamp_placement* out);
// Puts the clip at time 0 and the springs and bone squash at rest (the placement is kept).
// O(joints); no allocation.
TOONAMP_API toonamp_result toonamp_character_reset(toonamp_character* character);

// THE per-frame call: advances the clip by dt · speed seconds (dt finite and >= 0), looping or
// holding (wrap); runs the springs' and bone squash's internal steps up to the new time, then
// writes the amplified pose and its model matrices. Deterministic: the same settings and dt
// sequence give bit-identical outputs. No allocation. O(joints · (1 + internal steps)).
TOONAMP_API toonamp_result toonamp_character_step(toonamp_character* character, float dt);
// Seconds into the (time-shifted) clip now, in [0, duration]. O(1).
TOONAMP_API toonamp_result toonamp_character_time(const toonamp_character* character, double* out);
// Seconds of the amplified clip (a time shift may change it). O(1).
TOONAMP_API toonamp_result toonamp_character_duration(const toonamp_character* character, double* out);

// --- the character's outputs (after a step; after create, reset or set_settings, the pose of the
// clip's current time). Each reader copies into the caller's array as the 2-D readers do. No
// allocation; O(joints). -------------------------------------------------------------------------

// Joints of the character's skeleton (the size of every per-joint output). O(1).
TOONAMP_API toonamp_result toonamp_character_joint_count(const toonamp_character* character, size_t* count);
// Each joint's parent (-1 for a root), to map the joints onto the caller's own.
TOONAMP_API toonamp_result toonamp_character_read_parents(const toonamp_character* character, int32_t* parents,
                                                         size_t capacity, size_t* count);
// Joint `joint`'s name ("" for none), pointing into the character, valid while it lives. O(1).
TOONAMP_API toonamp_result toonamp_character_joint_name(const toonamp_character* character, size_t joint,
                                                       const char** name);
// The index of the first joint named `name`; TOONAMP_ERROR_NOT_FOUND when none is. O(joints).
TOONAMP_API toonamp_result toonamp_character_find_joint(const toonamp_character* character, const char* name,
                                                       int32_t* index);
// The legs the foot lock holds: those named in the settings, else those found from the skeleton
// and clip (none when nothing was found: the lock then does nothing).
TOONAMP_API toonamp_result toonamp_character_read_legs(const toonamp_character* character, toonamp_leg* legs,
                                                      size_t capacity, size_t* count);
// The amplified local pose now (parent-relative; scales are 1, or the clip's, where no bone
// squashes).
TOONAMP_API toonamp_result toonamp_character_read_local_pose(const toonamp_character* character,
                                                            toonamp_joint_transform* pose, size_t capacity,
                                                            size_t* count);
// Each joint's model-space matrix now (the placement is not in them).
TOONAMP_API toonamp_result toonamp_character_read_model_matrices(const toonamp_character* character,
                                                                toonamp_mat4* matrices, size_t capacity,
                                                                size_t* count);
// The skinning palette against the rest pose: per joint, its model matrix now times the inverse
// of its rest-pose model matrix (for a mesh bound in the skeleton's rest pose).
TOONAMP_API toonamp_result toonamp_character_read_skinning_palette(const toonamp_character* character,
                                                                  toonamp_mat4* palette, size_t capacity,
                                                                  size_t* count);
// The skinning palette of a binding (as a glTF skin): entry k is the model matrix of joint
// joints[k] times inverse_bind[k] (binding_count of each; finite). The size written back is
// binding_count. O(binding_count).
TOONAMP_API toonamp_result toonamp_character_read_bound_palette(const toonamp_character* character,
                                                               const int32_t* joints,
                                                               const toonamp_mat4* inverse_bind,
                                                               size_t binding_count, toonamp_mat4* palette,
                                                               size_t capacity, size_t* count);


#ifdef __cplusplus
}  // extern "C"
#endif

#endif  // TOONAMP_TOONAMP_C_H
