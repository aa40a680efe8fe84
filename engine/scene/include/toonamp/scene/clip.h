#pragma once
// The clip pipeline the CLI (`toonamp clip`, `toonamp bake`) and the editor's Clip panel share
// (docs/ARCHITECTURE.md, Skeletons): load a BVH or glTF clip -> prepare it once -> pose it at any
// time with the settings live (C, mode, foot lock, time shift, cartoon filter), no re-bake when
// they change, or play it frame by frame with spring chains and bone squash on chosen joints.
// The preparing, posing and playing is the plugin's toonamp::Character (toonamp/character.h),
// the runtime a game steps:
//
// Amplified pose at output time t:  s = the time shift's source time of t (or t);
//   pose = exaggerated clip at s (live C, paper or detail-preserving); jump: the root's height
//          exaggerated by the same C;
//   cartoon filter: the filter's change of the original pose at s, layered on top (live A);
//   foot lock at s, on the original timeline;
// then, played (play_to), the springs and bone squash at the Character's fixed internal step.

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "toonamp/character.h"
#include "toonamp/io/gltf.h"
#include "toonamp/scene/file_error.h"
#include "toonamp/skeleton/channels.h"
#include "toonamp/skeleton/clip.h"
#include "toonamp/skeleton/exaggerate.h"
#include "toonamp/skeleton/foot_lock.h"
#include "toonamp/skeleton/jump.h"
#include "toonamp/skeleton/pose.h"
#include "toonamp/skeleton/skeleton.h"
#include "toonamp/skeleton/time_shift.h"

namespace toonamp::scene {

// A clip file that reads but cannot be used (a file that cannot be read is InputError): "path: what".
struct ClipError : std::runtime_error {
  enum class Kind { unusable, no_such_animation };
  explicit ClipError(const std::string& what, Kind k = Kind::unusable) : std::runtime_error(what), kind(k) {}
  Kind kind;
};

// What a clip file gives.
struct ClipSource {
  std::string path;
  Skeleton skeleton;
  Clip clip;
  std::optional<ChannelCurves> curves;      // BVH: the file's channels (bake writes this layout)
  std::optional<io::Gltf> gltf;             // glTF: the whole file (its meshes are drawn)
  std::vector<std::string> animation_names; // glTF: every animation, in file order ("" unnamed)
  std::string animation;                    // glTF: the one loaded
  std::vector<std::string> warnings;        // what the reader accepted but the user should hear
  bool is_bvh() const { return curves.has_value(); }
};

// True for a path ending in .bvh, .gltf or .glb (any case).
bool is_clip_path(const std::string& path);

// Takes a .bvh, .gltf or .glb path and, for glTF, the animation's name ("" = the first); returns
// the clip. Throws InputError (file:line:column) for a malformed or unreadable file and ClipError
// for one that parses but cannot play: no animation, no such animation (naming those there are),
// fewer than two frames, a skeleton and clip that disagree.
ClipSource load_clip(const std::string& path, const std::string& animation = "");

// Every handle and switch of the Clip panel (and the CLI's options).
struct ClipSettings {
  float exaggerate = 15.f;  // C, degrees (paper eq. 1)
  ExaggerateMode mode = ExaggerateMode::detail_preserving;
  bool foot_lock = false;
  // With the foot lock: how far the planted feet move towards the walk's centre line (0..1;
  // the paper's stylised walk, §3.3.3, "bring them closer together").
  float feet_together = 0.f;
  float time_shift = 0.f;      // > 0 slows down near the root's extremes, < 0 speeds up; 0 off
  float cartoon_filter = 0.f;  // A of the cartoon animation filter; 0 off
  // Jump (paper §3.3.2): C also raises the root's apexes and deepens its landings, with a
  // rebound; the highest apex rises by C / 90 deg of the root's median height.
  bool jump = false;
  // Spring chains (follow-through): each entry names the joint a chain starts at; the chain runs
  // down its first children to the end, or to joint TIP when written "NAME:TIP". Every chain
  // shares the spring's stiffness (Hz: how quickly it catches up) and damping ratio (below 1 it
  // overshoots).
  std::vector<std::string> springs;
  float spring_stiffness = 2.5f;
  float spring_damping = 0.35f;
  // Bone squash & stretch by velocity on these joints' bones (each to its first child), by
  // `squash_strength` of stretch per bone length per second of speed.
  std::vector<std::string> bone_squash;
  float squash_strength = 0.04f;
  // The stylised walk (paper §3.3.3): each joint's peaks and troughs moved as far as they lie
  // apart in a neutral and a stylised (reference) walk of one skeleton, both BVH; or as a saved
  // coefficient table (toonamp/io/style_table.h) says. Off when all three paths are empty;
  // a table wins over a pair. `style_amount` scales the moves, live (0 = the clip, 1 = the style).
  std::string style_reference, style_neutral, style_table;
  float style_amount = 1.f;
  bool has_style() const { return !style_table.empty() || !style_reference.empty(); }
  friend bool operator==(const ClipSettings&, const ClipSettings&) = default;
};

// Ranges the CLI and the panel accept.
inline constexpr float kMaxExaggerate = 360.f;
inline constexpr float kMaxTimeShift = 0.9f;
inline constexpr float kMaxCartoonFilter = 10.f;
// The springs step at the Character's 1/120 s: up to 8 Hz they stay stable at every damping
// here (semi-implicit Euler needs (h w)^2 + 4 zeta h w < 4: at damping 2, below 9 Hz).
inline constexpr float kMinSpringStiffness = 0.1f, kMaxSpringStiffness = 8.f;  // Hz
inline constexpr float kMaxSpringDamping = 2.f;
inline constexpr float kMaxSquashStrength = 1.f;
inline constexpr float kMaxStyleAmount = 3.f;  // past three times the learned moves, walks fall apart

// Takes a skeleton and settings; returns what is wrong with the joints the springs and bone
// squash name ("" when nothing is): a name the skeleton lacks (with the joints of close names),
// a root as a chain's start, a tip not below its start, a joint with no bone. The message starts
// with the setting ("springs: ", "bone_squash: ").
std::string check_clip_joints(const Skeleton& skeleton, const ClipSettings& settings);
// Takes a skeleton and a name; returns up to `most` joint names that look like it (any case:
// one contains the other, or a few letters differ), closest first.
std::vector<std::string> close_joint_names(const Skeleton& skeleton, const std::string& name, int most = 5);

// Takes the clip to style and the settings' style paths; returns the style fitted to the clip's
// skeleton and channels (CharacterSettings::style, amount 1), empty coefficients when the
// settings have no style. A pair is learned (learn_style: cycles from a foot's landings) then
// matched to the clip by joint name; a table is matched by name. Throws InputError for a file
// that cannot be read or is malformed (file:line:column) and ClipError when only one of the pair
// is given, the pair's skeletons differ, or the clip lacks a joint or channel the style moves
// (naming the joint). Costs two BVH reads and learn_style, or a table read; allocates.
CharacterStyle load_clip_style(const ClipSource& source, const ClipSettings& settings);

// Takes the style source (a table, else the pair) and a path; learns or reads it, then writes
// it as a table by joint name (atomically). Throws as load_clip_style, and std::runtime_error
// for a failed write (the previous file is untouched).
void save_clip_style(const ClipSettings& settings, const std::string& path);

// A source prepared for live amplification: a thin user of the plugin's toonamp::Character, so
// the CLI and the editor pose a clip with the very code a game steps. Keeps a reference to the
// source: it must outlive this.
class AmplifiedClip {
 public:
  // Prepares both exaggeration modes, the cartoon filter, the foot lock and the springs once
  // (allocates). Throws ClipError (naming the source's path) when the clip does not fit its
  // skeleton, a setting is not finite or a joint cannot carry what the settings put on it
  // (check_clip_joints).
  explicit AmplifiedClip(const ClipSource& source, const ClipSettings& settings = {});
  AmplifiedClip(const AmplifiedClip&) = delete;
  AmplifiedClip& operator=(const AmplifiedClip&) = delete;

  // New settings take effect at the next pose_at or play_to. C, mode, foot lock, A, the style's
  // amount and the springs' and squash's numbers cost nothing; new style paths load and learn
  // the style (load_clip_style) and rebuild its curves; a new time-shift amount rebuilds the retiming
  // table (O(frames * extremes), no clip is re-baked); new spring or squash joints rebuild those
  // and rewind the playing. Returns false, keeping the previous settings, for a setting that is
  // not finite, joints that cannot carry it or a style that does not load; then `error` (if
  // given) says why.
  bool set(const ClipSettings& settings, std::string* error = nullptr);
  const ClipSettings& settings() const { return settings_; }

  // Seconds of the amplified clip (a time shift may change it; kept by default).
  double duration() const { return character_.duration(); }
  // Takes an output time in [0, duration]; writes the amplified local pose (sized to the
  // skeleton). No allocation.
  void pose_at(double t, Pose& pose) { character_.amplified_pose_at(t, pose); }
  // The original clip's pose at t (clamped), for the side-by-side preview. No allocation.
  void original_at(double t, Pose& pose) const { character_.original_pose_at(t, pose); }

  // True when the settings put spring chains or bone squash on joints: a pose then depends on
  // the motion before it (play_to), not on its time alone (pose_at).
  bool has_springs() const { return !settings_.springs.empty() || !settings_.bone_squash.empty(); }
  // Takes an output time in [0, duration] (clamped) and the seconds between frames; writes the
  // amplified pose with the springs and bone squash, as a game stepping the Character
  // (Character::step) `frame_seconds` at a time shows it, the clip looping. After rewind() (and
  // at first) it starts at rest and plays whole loops, at least four seconds, to warm up, so a
  // loop's frames join without a jump and the same calls give the same poses; a later time steps on from the last call, an
  // earlier one wraps on through the loop seam when that is a few frames ahead, else rewinds.
  // Without springs it is pose_at(t), bit for bit. No allocation; O(joints) per internal step
  // played.
  void play_to(double t, double frame_seconds, Pose& pose);
  // Forgets the playing: the next play_to starts at rest with its warm-up loop.
  void rewind() { played_ = false; }

  // False when the skeleton has no legs, by joint name (foot, ankle) or by shape (the foot lock
  // does nothing).
  bool has_legs() const { return !character_.legs().empty(); }
  // False when no joint's translation moves (nothing for the jump to lift).
  bool can_jump() const { return character_.can_jump(); }
  // The extremes the time shift is centred on (source frames), for the panel's curve.
  const std::vector<int>& time_shift_extremes() const { return character_.time_shift_extremes(); }
  const ClipSource& source() const { return source_; }
  // The runtime underneath, for a caller that steps it as a game would.
  Character& character() { return character_; }

  // The amplified clip with one key per original frame time over duration() (what bake writes),
  // the springs played as play_to plays them (rewound first); `progress` (if set) hears (keys
  // done, keys) after each key.
  using Progress = std::function<void(int done, int total)>;
  Clip bake(const Progress& progress = {});

 private:
  const ClipSource& source_;
  ClipSettings settings_;
  CharacterSettings character_settings_;  // settings_ in the Character's terms (kept: no allocation)
  CharacterStyle style_;                  // settings_'s style, loaded (load_clip_style)
  Character character_;
  // play_to's state: whether it has played since rewind, the frame it steps by, the clip time
  // of its last pose.
  bool played_ = false;
  double played_frame_ = 0.0, played_time_ = 0.0;
};

// Writes the amplified clip as BVH, atomically (io::write_bvh), in the source's channel layout.
// Throws ClipError for a glTF source (bake reads a BVH) and std::runtime_error for a failed write
// (the previous file is untouched).
void bake_to_bvh(AmplifiedClip& clip, const std::string& out_path, const AmplifiedClip::Progress& progress = {});

}  // namespace toonamp::scene
