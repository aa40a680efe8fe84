#ifndef TOONAMP_TOONAMP_IO_C_H
#define TOONAMP_TOONAMP_IO_C_H
// The C API of libtoonamp_io: motion-capture clips and glTF skins read from files (BVH, .gltf with
// its .bin files or embedded data, .glb) into the handles of toonamp_c.h. Link toonamp_io (it
// links toonamp). Valid C99; under C++ every declaration is extern "C".
//
//   toonamp_skeleton* skeleton;  toonamp_clip* clip;
//   if (toonamp_clip_load("walk.bvh", NULL, NULL, &skeleton, &clip) != TOONAMP_OK)
//     puts(toonamp_last_error());   // e.g. "toonamp_clip_load: walk.bvh:12:5: expected '{'"
//
// Everything in toonamp_c.h's conventions holds. A file that cannot be read, or is malformed,
// fails with TOONAMP_ERROR_FILE and a message naming the file, line and column (for the binary
// parts of a .glb: the byte); no file crashes the reader. Loading allocates and costs O(bytes +
// keys · joints); the handles it gives are the same as those made from plain data.
//
// What is carried: every joint (End Sites and glTF nodes without a skin included, as joints),
// the clip's rotations, translations and scales. glTF animations are resampled at a fixed
// frame rate; their morph-target weights are not carried (the C API has no morph output).

#include "toonamp/toonamp_c.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct toonamp_clip_load_settings {
  double gltf_frame_rate;  // keys per second a glTF animation is resampled at, [1, 1000]; 60
} toonamp_clip_load_settings;

// The defaults. No allocation; O(1).
TOONAMP_API toonamp_clip_load_settings toonamp_default_clip_load_settings(void);

// Reads the file at `path` (.bvh, .gltf or .glb, by its extension in any case) and writes its
// skeleton and one clip of it to *skeleton and *clip (both handles are the caller's to destroy).
// `animation`: for a glTF file the name of the animation to take (NULL or "": the first); a BVH
// has one clip, so it must be NULL or "". `settings` NULL: the defaults.
// Fails with TOONAMP_ERROR_FILE for a file that cannot be read or parsed, has no animation, or
// whose clip has fewer than 2 keys; TOONAMP_ERROR_NOT_FOUND for an animation the file does not
// have (the message lists those it has); TOONAMP_ERROR_INVALID_ARGUMENT for NULL pointers or an
// unknown extension. On failure nothing is written.
TOONAMP_API toonamp_result toonamp_clip_load(const char* path, const char* animation,
                                            const toonamp_clip_load_settings* settings,
                                            toonamp_skeleton** skeleton, toonamp_clip** clip);

// toonamp_clip_load, then toonamp_character_create with `character_settings` (NULL: the
// defaults): a character playing the file's clip. Fails as either does.
TOONAMP_API toonamp_result toonamp_character_load(const char* path, const char* animation,
                                                 const toonamp_clip_load_settings* settings,
                                                 const toonamp_character_settings* character_settings,
                                                 toonamp_character** out);

// The skins of a glTF file (.gltf or .glb), for a mesh the game loads itself: how many.
TOONAMP_API toonamp_result toonamp_gltf_skin_count(const char* path, size_t* count);

// Skin `skin` of a glTF file: its joints, as indices into the skeleton toonamp_clip_load gives
// for the same file, and their inverse bind matrices; pass both to
// toonamp_character_read_bound_palette. `joints` and `inverse_bind` each hold `capacity`
// entries (NULL with capacity 0: a size query); the skin's joint count is written to *count.
TOONAMP_API toonamp_result toonamp_gltf_read_skin(const char* path, size_t skin, int32_t* joints,
                                                 toonamp_mat4* inverse_bind, size_t capacity, size_t* count);

#ifdef __cplusplus
}  // extern "C"
#endif

#endif  // TOONAMP_TOONAMP_IO_C_H
