#pragma once
// Character: a skeleton playing a motion-capture clip, amplified every frame — the skeletal
// counterpart of World. It holds the skeleton, the clip and every live setting; step(dt) plays
// the clip and writes the amplified local pose, model-space matrices and skinning palettes into
// buffers it allocated once.
//
// The amplified pose at clip time t (the order of the second paper's pipeline):
//   time shift (s = the source time of t) -> exaggerated clip at s (live C, paper or
//   detail-preserving) -> jump (the root's height exaggerated by the same C) -> style (the
//   stylised walk's change of the original pose at s, layered on top, live amount) -> cartoon
//   filter (its change of the original pose at s, layered on top, live A) -> foot lock at s;
// then the pose amplifiers at a fixed internal timestep: spring chains (follow-through on tails,
// ears, hair) and bone squash & stretch by velocity, so their motion does not depend on the
// frame rate.

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "toonamp/export.h"
#include "toonamp/skeleton/clip.h"
#include "toonamp/skeleton/exaggerate.h"
#include "toonamp/skeleton/follow_through.h"
#include "toonamp/skeleton/pose.h"
#include "toonamp/skeleton/skeleton.h"
#include "toonamp/skeleton/skinning.h"
#include "toonamp/skeleton/style.h"
#include "toonamp/skeleton/two_bone_ik.h"
#include "toonamp/status.h"

namespace toonamp {

// A joint of the character's skeleton, by name (when `name` is not empty) or by index.
struct JointRef {
  std::string name;
  int index = -1;

  JointRef() = default;
  JointRef(const char* joint_name) : name(joint_name) {}
  JointRef(std::string joint_name) : name(std::move(joint_name)) {}
  JointRef(int joint_index) : index(joint_index) {}
  // True when it names no joint (no name, negative index).
  bool empty() const { return name.empty() && index < 0; }
  friend bool operator==(const JointRef&, const JointRef&) = default;
};

// A chain of bones that swings behind the animation (follow-through): a tail, an ear, a braid.
struct SpringChain {
  JointRef base;  // the first joint that turns; it must have a parent (a root follows the clip)
  JointRef tip;   // the chain's last joint; empty = down the first children to a joint with none
  // Stiffness (frequency), damping, strength and the teleport distance (a chain base moving
  // farther than that many chain lengths in one internal step restarts the chain at rest). Its
  // `step` and `max_steps` are not read: the Character's own fixed step drives every spring, and
  // the frequency must be stable at that step (below max_stable_frequency(damping, step): 27.10 Hz
  // at the default damping and step, 9.01 Hz at damping 2).
  ChainFollowThroughSettings spring{};
};

// A leg for the foot lock, named explicitly: hip (upper), knee (middle), ankle (end), each below
// the one before.
struct LegJoints {
  JointRef hip, knee, ankle;
  friend bool operator==(const LegJoints&, const LegJoints&) = default;
};

// The stylised walk (paper §3.3.3): per-channel coefficients learned (learn_style) from a
// neutral and a stylised walk, applied to the Character's clip with a live amount. The clip is
// read in `layout`'s Euler channels (to_channel_curves), each learned channel's peaks and
// troughs moved by amount times their learned shifts (cubic in between, style_offset), and the
// change of each joint's rotation layered on the exaggerated pose.
struct CharacterStyle {
  StyleCoefficients coefficients;     // empty (no channels) = no style
  std::vector<JointChannels> layout;  // the channels they were learned in, one per joint
  float amount = 1.f;                 // 0 = the clip as it is, 1 = the learned style (live)
};

// Where the game puts the character: its model space, rotated then moved into the world.
struct CharacterPlacement {
  glm::vec3 position{0.f};
  glm::quat rotation{1.f, 0.f, 0.f, 0.f};
};

// Every setting of a Character. The defaults play the clip looping at normal speed with the
// command line's default exaggeration (C = 15) and nothing else; springs and bone squash need
// joints to act on.
struct CharacterSettings {
  // --- the clip's amplifiers (live: changing them costs nothing, except the time shift) ---
  float exaggerate = 15.f;  // C, degrees (paper eq. 1); 0 = the clip as it is
  // Detail mode works on rotation vectors; paper mode on the clip's Euler channels (the file's
  // own when create() is given them), as the paper did in Maya.
  ExaggerateMode mode = ExaggerateMode::detail_preserving;
  // Jump (paper §3.3.2): C also raises the root's apexes and deepens its landings, with a
  // rebound; the highest apex rises by C / 90 deg of the root's median height.
  bool jump = false;
  float time_shift = 0.f;      // > 0 slows down near the root's extremes, < 0 speeds up; 0 off
                               // (clamped to [-0.9, 0.9]; a new amount rebuilds a table)
  float cartoon_filter = 0.f;  // A of the cartoon animation filter; 0 off
  bool foot_lock = false;
  // With the foot lock: how far the planted feet move towards the walk's centre line (clamped
  // to 0..1; the paper's stylised walk, §3.3.3, "bring them closer together").
  float feet_together = 0.f;
  // The legs the foot lock holds. Empty = found from the skeleton and clip: the end chains that
  // reach the floor (find_legs_from_topology), else the joints named foot or ankle (find_legs).
  std::vector<LegJoints> legs;
  // The stylised walk; its amount is live, new coefficients or layout rebuild its curves
  // (O(frames · channels)).
  CharacterStyle style;

  // --- the pose amplifiers (frame-rate independent) ---
  std::vector<SpringChain> springs;
  std::vector<JointRef> bone_squash;  // joints whose bone (to their first child) squashes
  BoneSquashSettings squash{};        // its `step` is not read (see `step` below)

  // --- playback ---
  Wrap wrap = Wrap::loop;  // loop, or hold the last pose
  float speed = 1.f;       // clip seconds per game second (negative plays backwards)
  // Seconds of the fixed internal step of the springs and bone squash, and the most internal
  // steps one step(dt) runs: a longer hitch restarts them at rest instead of replaying it. Every
  // spring's and the squash's frequency must be stable at this step (max_stable_frequency).
  float step = 1.f / 120.f;
  int max_substeps = 24;
};

// A skeleton playing an amplified clip. Move-only; a default-constructed Character is empty
// (step does nothing, the outputs are empty) until create() fills it.
class TOONAMP_API Character {
 public:
  Character();
  ~Character();
  Character(Character&&) noexcept;
  Character& operator=(Character&&) noexcept;
  Character(const Character&) = delete;
  Character& operator=(const Character&) = delete;

  // Takes a skeleton, a clip of it (copied: the caller's objects need not outlive the
  // Character) and settings; prepares every stage once (both exaggeration modes, the jump, the
  // cartoon filter, the foot lock's contacts, the time-shift table, the style's curves, the
  // springs) and writes the Character, posed at time 0, to `out`. Fails with kInvalidArgument,
  // naming what and where, for a skeleton whose parents are out of order, a clip that does not
  // fit it (validate) or has fewer than two keys, a non-finite or out-of-range setting, a spring
  // too stiff to be stable at `step` (naming the largest stable frequency), a joint name or index
  // that is not in the skeleton, or a style learned for another channel layout;
  // `out` is then unchanged. Allocates; O(keys · joints) plus the medians.
  static Status create(const Skeleton& skeleton, const Clip& clip, const CharacterSettings& settings,
                       Character& out);
  // The same sharing the skeleton and clip instead of copying them (they must not change while
  // any Character holds them). Fails with kInvalidArgument for a null pointer too.
  static Status create(std::shared_ptr<const Skeleton> skeleton, std::shared_ptr<const Clip> clip,
                       const CharacterSettings& settings, Character& out);
  // The same with the clip's own channel curves (a BVH's, of which `clip` is to_clip), which
  // paper mode reads: eq. (1) on the Euler channels the file stores, on its branch. Null, or
  // curves whose joints or frames differ from the clip's, = the clip read in three Z X Y
  // rotation channels per joint (what a clip without a file's channels, e.g. glTF, gets).
  static Status create(std::shared_ptr<const Skeleton> skeleton, std::shared_ptr<const Clip> clip,
                       std::shared_ptr<const ChannelCurves> curves, const CharacterSettings& settings,
                       Character& out);

  // True once create() succeeded.
  bool valid() const { return impl_ != nullptr; }

  // --- settings and inputs (any moment; the clip keeps playing) --------------------------------

  // Takes new settings; they take effect at the next step. C, mode, jump, A, the foot lock,
  // feet_together, the style's amount, wrap and speed cost nothing (no allocation); a new
  // time-shift amount rebuilds its table (O(frames · extremes)); a new style (coefficients or
  // layout) rebuilds its curves; new legs re-find the contacts; changed spring chains or
  // bone-squash joints rebuild those and start them at rest (new spring stiffness or damping on
  // the same chains does not). Fails as create() does and then changes nothing.
  Status set_settings(const CharacterSettings& settings);
  const CharacterSettings& settings() const;

  // Takes another clip of the same skeleton (copied; or shared, which must not change while any
  // Character holds it; paper mode reads it in the usual channels, create()'s curves are dropped) and plays it from its start with the same settings: every stage is
  // prepared again for it as create() does (legs not named are found again), the outputs show its
  // first pose at once (time() is 0), and the placement and the springs' motion go on (a tail swinging as a walk turns into a run
  // swings on; the body's jump between the two clips swings it as any movement would, reset()
  // restarts it at rest). Fails with kInvalidArgument as create() does for a clip that does not
  // fit the skeleton, has fewer than two keys or is null; the Character is then unchanged.
  // Allocates; O(keys · joints) plus the medians.
  Status set_clip(const Clip& clip);
  Status set_clip(std::shared_ptr<const Clip> clip);

  // Takes where the game puts the character this frame. The springs feel the movement (a
  // running character's tail streams behind it), spread over the frame's internal steps; a jump
  // farther than a chain's teleport distance restarts that chain at rest. The outputs stay in
  // model space. Fails with kInvalidArgument for a non-finite value or a zero rotation (a
  // rotation is normalised). O(1).
  Status set_placement(const CharacterPlacement& placement);
  // Takes a new place; moves the character there from its current placement (the last
  // set_placement or teleport) with the springs' whole state (positions and velocities), so
  // nothing swings because of the jump and a swing in progress goes on. A game that also moves
  // the character this frame sets that placement first, then teleports. Fails as
  // set_placement. O(spring bones).
  Status teleport(const CharacterPlacement& placement);
  // Puts the clip at time 0 and the springs and bone squash at rest on it (the placement is
  // kept). Recomputes the outputs. O(joints); no allocation.
  void reset();

  // --- the per-frame call ---------------------------------------------------------------------

  // Advances the clip by dt · speed seconds (negative or non-finite dt counts as 0), looping or
  // holding at the end (wrap); runs the springs' and bone squash's fixed internal steps up to
  // the new time (each on the amplified pose of its own time, the placement interpolated across
  // the frame), then writes the amplified pose at the new time with the springs' change
  // interpolated between their last two internal steps (so the springs trail the clip by one
  // internal step at every frame rate), and its model matrices. Deterministic: the same
  // settings and dt sequence give bit-identical outputs. No heap allocation.
  // O(joints · (1 + internal steps)).
  void step(float dt);

  // --- outputs (valid until the next step, set_settings, set_clip, teleport or reset) ---------

  // The local pose now (sized to the skeleton; morph weights when the clip has them).
  const Pose& local_pose() const;
  // Each joint's model-space matrix now (forward kinematics of local_pose(); the placement is
  // not in them). Empty for an empty Character.
  std::span<const glm::mat4> model_matrices() const;
  // Takes a binding (joints and inverse bind matrices, as a glTF skin) and a buffer with room
  // for one matrix per binding joint; writes model_matrices()[joint] · inverse_bind for each.
  // Fails with kInvalidArgument when `out` is too small, the binding's arrays differ in size or
  // name a joint the skeleton has not; then writes nothing. O(binding joints); no allocation.
  Status skinning_palette(const SkinBinding& binding, std::span<glm::mat4> out) const;
  // The palette against the rest pose: one matrix per joint, model_matrices()[j] times the
  // inverse of joint j's rest-pose model matrix (for a mesh bound in the skeleton's rest pose).
  // Fails with kInvalidArgument when `out` has fewer entries than joints. O(joints).
  Status skinning_palette(std::span<glm::mat4> out) const;
  // Seconds into the (time-shifted) clip now, in [0, duration()].
  double time() const;
  // Seconds of the amplified clip (a time shift may change it; kept by default).
  double duration() const;
  const CharacterPlacement& placement() const;

  // --- the prepared clip, for tools (previews, bakes) ------------------------------------------

  // Takes a time in [0, duration()] (clamped); writes the amplified pose there with the live
  // settings, before the springs and bone squash (`out` sized to the skeleton, e.g. rest_pose;
  // its scales are the rest scales where the clip animates none). Leaves step's outputs alone.
  // O(joints); no allocation.
  void amplified_pose_at(double time, Pose& out);
  // The original clip's pose at a time (clamped to the clip), for a side-by-side preview.
  void original_pose_at(double time, Pose& out) const;
  // The legs the foot lock holds (empty when none was named or found: the lock does nothing).
  std::span<const Limb> legs() const;
  // False when no joint's translation moves (nothing for the jump to lift).
  bool can_jump() const;
  // The source frames the time shift centres on (for a curve display).
  const std::vector<int>& time_shift_extremes() const;
  const Skeleton& skeleton() const;
  const Clip& clip() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Takes a skeleton and (optionally) its clip; returns its legs from the topology alone, for
// skeletons whose joint names do not say (no foot or ankle, or two "feet" in one leg). Heights
// are those of the mean pose over the clip (or the rest pose), relative to the body (the first
// joint down from the root where two branches that go on split: the hips). An end chain (from the joint below the last fork down to a leaf, End Sites dropped) is
// a leg when it starts in the upper half of the body's depth, is at least half as long as that
// depth and reaches the floor band, within 20 % of the depth of the floor: the lowest any of the body's joints lies below it along the up
// axis, which is the one of ±X, ±Y, ±Z (+Y first) along which at least two chains are legs and
// the floor lies deepest. The ankle is the first joint, from the chain's third on, below which
// the chain is short (under 35 % of its length above: a foot and toes, not a shin); the knee and
// hip are the two above it. Empty when no two chains are legs. Allocates;
// O(joints · min(keys, 240)).
TOONAMP_API std::vector<Limb> find_legs_from_topology(const Skeleton& skeleton, const Clip* clip = nullptr);

}  // namespace toonamp
