#pragma once
// The parts of a Character (toonamp/character.h), each built once and owned by Character::Impl:
// the prepared clip (its amplifiers, live settings), the resolved joints of the settings, and
// the springs' rig with its own fixed-step clock.

#include <memory>
#include <optional>
#include <vector>

#include "toonamp/character.h"
#include "toonamp/skeleton/foot_lock.h"
#include "toonamp/skeleton/jump.h"
#include "toonamp/skeleton/time_shift.h"

namespace toonamp::detail {

// A rigid transform x -> rotation * x + position (a placement, or a jump between two).
struct Rigid3 {
  glm::quat rotation{1.f, 0.f, 0.f, 0.f};
  glm::vec3 position{0.f};
};
inline glm::vec3 apply(const Rigid3& t, const glm::vec3& x) { return t.rotation * x + t.position; }
// a ∘ b: first b, then a.
inline Rigid3 compose(const Rigid3& a, const Rigid3& b) {
  return {glm::normalize(a.rotation * b.rotation), a.rotation * b.position + a.position};
}
inline Rigid3 inverse(const Rigid3& t) {
  const glm::quat r = glm::conjugate(t.rotation);
  return {r, -(r * t.position)};
}
// The rigid part of a joint's model matrix (its scale is dropped).
Rigid3 rigid_of(const glm::mat4& m);

// The settings' joints, resolved against the skeleton.
struct ResolvedJoints {
  std::vector<std::vector<int>> chains;  // per SpringChain: base .. tip
  std::vector<int> squash;               // bone-squash joints
  std::vector<Limb> legs;                // named legs (empty: find them)
};

// Takes the skeleton and settings; checks every number and resolves every joint (into
// `joints` when it is not null). Returns a kInvalidArgument status naming the field at fault.
Status check_settings(const Skeleton& skeleton, const CharacterSettings& settings, ResolvedJoints* joints);
// Only the numbers (C, A, time shift, feet together, speed, the springs' and squash's
// parameters): what set_settings checks when the joints are the same. No allocation on success.
Status check_numbers(const CharacterSettings& settings);
// Whether two settings name the same spring chains, squash joints and legs with the same spring
// and squash parameters (then nothing needs rebuilding but their live numbers).
bool same_chains(const CharacterSettings& a, const CharacterSettings& b);
bool same_squash(const CharacterSettings& a, const CharacterSettings& b);
bool same_spring_parameters(const CharacterSettings& a, const CharacterSettings& b);
// The style's coefficients and layout fit the skeleton (its amount is one of the numbers).
Status check_style(const Skeleton& skeleton, const CharacterStyle& style);
// Whether two styles have the same coefficients and layout (their amounts may differ).
bool same_style(const CharacterStyle& a, const CharacterStyle& b);

// The clip prepared for live amplification: time shift -> exaggeration -> jump -> cartoon
// filter -> foot lock (the order of toonamp/character.h).
struct AmplifiedClip {
  std::shared_ptr<const Skeleton> skeleton;
  std::shared_ptr<const Clip> clip;
  // The clip's own channel curves (a BVH's), which paper mode reads; null = the clip read in
  // the usual layout (to_channel_curves).
  std::shared_ptr<const ChannelCurves> curves;
  ExaggeratedClip exaggerated[2];  // paper (Euler channels), detail_preserving (rotation vectors)
  ExaggeratedClip cartoon;
  JumpExaggeration jump[2];        // paper, detail_preserving
  float jump_units_per_degree = 0.f;
  std::vector<Limb> legs;
  FootLock lock;
  FootLockState lock_state;
  std::optional<TimeShift> shift;
  float shift_amount = 0.f;  // the clamped amount `shift` was built with (0: none)
  std::vector<int> extremes;
  // The clip in the style's Euler channels with its offset per unit of amount (prepare_style);
  // empty without a style.
  std::optional<ExaggeratedClip> style;
  std::vector<glm::vec3> rest_scales;  // per joint: the pose's scales where the clip has none
  Pose original, filtered;  // scratch of the style's and the cartoon filter's layers
};

// Takes a skeleton and clip that fit (validated), the legs (empty: find them) and checked
// settings, and the clip's channel curves (may be null, or not fit the clip: then it is read in
// the usual layout); prepares every stage into `out`. Fails only as prepare_character_style
// does. Allocates.
Status prepare_amplified_clip(std::shared_ptr<const Skeleton> skeleton, std::shared_ptr<const Clip> clip,
                              std::shared_ptr<const ChannelCurves> curves, std::vector<Limb> legs, const CharacterSettings& settings, AmplifiedClip& out);
// Takes a time-shift amount; returns the table for it (empty for 0). Allocates.
std::optional<TimeShift> prepare_shift(const AmplifiedClip& clip, float amount);
// Takes the skeleton, clip and a style that fits them (check_style); writes its prepared curves
// to `out` (empty for no style). Fails as prepare_style does (not after check_style).
// Allocates; O(frames · channels).
Status prepare_character_style(const Skeleton& skeleton, const Clip& clip, const CharacterStyle& style,
                               std::optional<ExaggeratedClip>& out);
// The legs for the foot lock when none are named: from the skeleton's shape, else by joint name.
std::vector<Limb> find_character_legs(const Skeleton& skeleton, const Clip& clip);
double amplified_duration(const AmplifiedClip& clip);
// Takes a time in [0, duration] (clamped) and the live settings; writes the amplified pose. No
// allocation.
void amplified_pose(AmplifiedClip& clip, const CharacterSettings& settings, double time, Pose& pose);

// Spring chains and bone squash on one skeleton, stepped at a fixed internal step on the
// amplified pose of each step's own time, in the world (the placement premultiplied into the
// roots) so the game's movement of the character swings them too. Each internal step records the
// springs' effect as a change per joint (a turn on the animated rotation, a stretch factor), so
// the frame's output is the pose at the frame's time with the change interpolated between the
// last two internal steps.
struct SpringRig {
  std::vector<FollowThrough> chains;  // one per distinct spring setting
  std::vector<int> group_first;       // per state in `chains`: the first SpringChain it runs
  BoneSquash squash;
  std::vector<int> turned;            // joints the springs turn (every chain but its tip)
  std::vector<glm::quat> animated;    // scratch: their rotation before the springs
  std::vector<glm::quat> turn_before, turn_after;  // the turns at the last two internal steps
  std::vector<float> stretch_before, stretch_after;
  Pose pose;                          // scratch: the pose of an internal step
  Pose seam_pose;                     // scratch: the clip's ends, for the loop seam
  std::vector<glm::mat4> seam_world;
  int seam_joint = 0;                 // the joint whose jump at the loop seam the springs carry
  long long steps = 0;                // internal steps since reset; step k is at clock k * step
  double cycle = 0.0;                 // the loop the last internal step was in
  bool active() const { return !turned.empty() || !squash.bones.empty(); }
};

// Takes the skeleton, the resolved chains and squash joints and the settings; builds the rig
// (at rest, not started). Allocates.
SpringRig make_spring_rig(const Skeleton& skeleton, const Clip& clip, const ResolvedJoints& joints,
                          const CharacterSettings& settings);
// Whether two settings group their chains the same way (chains with equal spring parameters
// share a state), so new parameters can be copied into the rig's states. No allocation.
bool same_spring_groups(const CharacterSettings& a, const CharacterSettings& b);
// Copies the spring and squash parameters of the settings into the rig's states (same chains,
// same groups). No allocation.
void set_spring_parameters(SpringRig& rig, const CharacterSettings& settings);
// Forgets the springs' motion: the next internal step starts them at rest.
void reset_springs(SpringRig& rig);
// Moves every spring's state by a rigid transform (a teleport, or the loop seam's jump).
void carry_springs(SpringRig& rig, const Rigid3& move);
// Takes the rig, the pose of an internal step's time (the placement in its roots) and the step
// in seconds (0 starts the springs at rest on the pose); runs the springs and records their
// change. No allocation.
void spring_step(const Skeleton& skeleton, SpringRig& rig, float step, Pose& pose);
// Takes an amplified pose (model space) and the fraction of the way from the second-last
// internal step to the last; applies the springs' interpolated change. No allocation.
void apply_springs(SpringRig& rig, float alpha, Pose& pose);

}  // namespace toonamp::detail

namespace toonamp {

struct Character::Impl {
  CharacterSettings settings;
  detail::AmplifiedClip amplified;
  detail::SpringRig rig;
  detail::Rigid3 placement;           // where the game put the character for this frame
  detail::Rigid3 previous_placement;  // and at the last step
  CharacterPlacement placement_out;   // the same as the game gave it (normalised)
  // Clocks: game seconds since reset, and the clip's unwrapped time as a line through
  // (origin_clock, origin_time) of slope speed (re-anchored when the speed changes).
  double clock = 0.0;
  double origin_clock = 0.0, origin_time = 0.0;
  double time = 0.0;  // the clip time of the outputs
  Pose pose;
  std::vector<glm::mat4> model;
  std::vector<glm::mat4> inverse_rest;  // inverse rest-pose model matrices (palette without a skin)

  // The clip's unwrapped time at a game clock.
  double unwrapped_time(double at_clock) const {
    return origin_time + static_cast<double>(settings.speed) * (at_clock - origin_clock);
  }
  // Runs the internal steps up to or just past the clock (frame_start: the clock at the last
  // step, where previous_placement holds) and writes the outputs.
  void advance(double frame_start);
  // The springs at rest on the pose at the current clock, then the outputs.
  void restart_springs();
  void write_outputs();
};

}  // namespace toonamp
