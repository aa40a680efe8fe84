#pragma once
// Follow-through on joint chains (tails, ears, hair, antennae): each bone's tip is a damped
// spring pulled towards where the animation puts it, so the chain lags when motion starts,
// overshoots when it stops, then settles (docs/ARCHITECTURE.md, Pose amplifiers). Fixed
// internal timestep with an accumulator: the result does not depend on the frame rate. A jump
// of the chain's root farther than `teleport_distance` resets the chain instead of whipping it.

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <span>
#include <vector>

#include "toonamp/export.h"
#include "toonamp/skeleton/pose.h"

namespace toonamp TOONAMP_VISIBLE {

struct ChainFollowThroughSettings {
  float frequency = 2.5f;   // Hz: how quickly a bone catches up with the animation
  float damping = 0.35f;    // damping ratio: below 1 the chain overshoots before it settles
  float strength = 1.f;     // 0 = the animation as is, 1 = the full spring
  float step = 1.f / 120.f; // seconds: the fixed internal timestep
  int max_steps = 8;        // per update; a longer stall drops the backlog instead of freezing
  // A chain root moving farther than this many chain lengths in one update is a teleport.
  float teleport_distance = 2.f;
};

// Takes a spring's damping ratio and the fixed step (seconds) it is integrated at; returns the
// largest frequency (Hz) at which follow-through's and bone squash's springs are stable there:
// (2 / h)(sqrt(damping² + 1) − damping) / 2π, the root of (hω)² + 4·damping·hω = 4. At that
// frequency or above, their motion grows every step without bound (the derivation is at the
// integrator). O(1).
double max_stable_frequency(double damping, double step);
// Whether a spring of that frequency and damping is stable at that step:
// (hω)² + 4·damping·hω < 4 with ω = 2π·frequency. O(1).
bool stable_spring(double frequency, double damping, double step);

// Runtime state of a set of chains on one skeleton, sized once at creation. The per-bone state
// is laid out for SIMD across chains: chains are sorted longest first and padded to a multiple
// of four lanes, and bone `level` of chain `lane` lives in slot level * lanes + lane; vectors
// are stored as planes (x of every slot, then y, then z; quaternions w, x, y, z).
struct FollowThrough {
  ChainFollowThroughSettings settings;
  std::vector<int> joints;        // all chains, each root first; chain c is [start[c], start[c+1])
  std::vector<int> start;         // (in lane order: longest chain first)
  int longest = 0;                // bones in the longest chain (the levels)
  int lanes = 0;                  // chains rounded up to the SIMD width
  std::vector<int> active;        // per level: how many chains have a bone there (a prefix)
  std::vector<float> length;      // per slot: length of the bone (0 in unused slots)
  std::vector<float> total;       // per chain: summed bone lengths (teleport test)
  std::vector<float> tip;         // 3 planes: simulated position of the bone's tip
  std::vector<float> tip_velocity;
  std::vector<float> previous_tip;  // state one internal step ago (for interpolation)
  std::vector<glm::vec3> root;    // per chain: last root position (teleport test)
  std::vector<glm::mat4> world;   // scratch for forward kinematics (of fk_joints only)
  std::vector<glm::quat> world_rotations;  // scratch: world rotations of fk_joints
  std::vector<int> fk_joints;     // the chain bases and their ancestors, parents first
  // Scratch, per slot: the animated bone in world space (3 planes), the local rotation of the
  // bone's joint (4 planes) and the local offset of its tip (3 planes); per lane: the base's
  // parent world rotation (4 planes), the base's world position (3 planes).
  std::vector<float> bone, rotation, offset, parent_frame, base;
  float accumulator = 0.f;
  bool started = false;
};

// Takes a skeleton, chains (each a list of joints from the chain's base to its tip, every joint
// the parent of the next; build them with chain_between) and settings; returns the state.
// Chains shorter than 2 joints are ignored. Allocates.
FollowThrough make_follow_through(const Skeleton& skeleton,
                                  const std::vector<std::vector<int>>& chains,
                                  const ChainFollowThroughSettings& settings = {});

// Takes a skeleton and two joints, `tip` below `base`; returns the joints from base to tip, or
// an empty list when tip is not below base. Allocates.
std::vector<int> chain_between(const Skeleton& skeleton, int base, int tip);

// Forgets the motion: the next update starts at rest on the animation (after a cut or a
// teleport the game knows about).
void reset(FollowThrough& state);

// Takes the state and a rigid move x -> rotation * x + translation (a teleport the game makes,
// or the jump of the body at a loop seam), `rotation` a unit quaternion; moves the chains'
// simulated state with it (the tips now and one internal step ago, and the roots the teleport
// test compares with) and turns the tips' velocities, so a swing in progress goes on where the
// chains are now and the teleport test sees no jump. O(chain bones); no allocation.
void carry(FollowThrough& state, const glm::quat& rotation, const glm::vec3& translation);

// Takes the skeleton, the state, the seconds since the last update and the animated local pose;
// replaces the rotations of the chain joints so each bone points at its spring-simulated tip.
// Costs forward kinematics of the chain bases' ancestors, O(chain bones) per internal step and
// one quaternion fix-up per bone; no allocation. Scales on chain joints are ignored.
void apply_follow_through(const Skeleton& skeleton, FollowThrough& state, float dt, Pose& pose);

// Bone squash & stretch by velocity: a bone moving fast stretches along its length and thins
// across (volume kept), and squashes when it stops suddenly (its stretch is a damped spring
// towards 1 + strength * speed, so it undershoots after a stop). Frame-rate independent (fixed
// internal step); a speed above `teleport_speed` resets instead of stretching.
struct BoneSquashSettings {
  float strength = 0.04f;       // stretch per (bone lengths per second) of speed
  float max_stretch = 1.6f;     // and never squashed below 1 / max_stretch
  float frequency = 4.f;        // Hz of the stretch spring
  float damping = 0.4f;
  float step = 1.f / 120.f;
  float teleport_speed = 200.f; // bone lengths per second
};

struct BoneSquash {
  BoneSquashSettings settings;
  std::vector<int> bones;        // joints whose bone (to child[k]) squashes
  std::vector<int> child;
  std::vector<int> axis;         // local axis (0..2) the bone lies along, or -1 if it lies along none
  std::vector<float> length;
  std::vector<glm::vec3> previous; // world position of the bone's tip at the last update
  std::vector<float> stretch, stretch_velocity;
  std::vector<glm::mat4> world;  // scratch
  float accumulator = 0.f;
  bool started = false;
};

// Takes a skeleton, the joints whose bones should squash (each must have a child; its first
// child is the bone's tip) and settings; returns the state. Allocates.
BoneSquash make_bone_squash(const Skeleton& skeleton, std::span<const int> joints,
                            const BoneSquashSettings& settings = {});
void reset(BoneSquash& state);
// Takes the state and a rigid move as carry(FollowThrough&, ...) does; moves the bones' last tip
// positions with it, so the move reads as no speed (no stretch, no teleport reset) and the
// stretch in progress goes on. O(bones); no allocation.
void carry(BoneSquash& state, const glm::quat& rotation, const glm::vec3& translation);

// Takes the skeleton, the state, seconds since the last update and the local pose; writes the
// bones' stretch: into pose.scales (s along the bone, 1/sqrt(s) across) when the bone lies
// along a local axis, otherwise by lengthening the child's translation. Costs one forward
// kinematics pass plus O(bones); no allocation.
void apply_bone_squash(const Skeleton& skeleton, BoneSquash& state, float dt, Pose& pose);

}  // namespace toonamp
