#pragma once
// Anticipation (docs/ARCHITECTURE.md, Anticipation; paper "Anticipation", Fig. 13, 17): before the
// main action the object is pulled back against the motion direction, and its line of action is
// interpolated from rest toward the sketched anticipation pose (resampled to the row's nodes), with
// strength = adherence. Volume preserving: a longer pose stretches, a shorter one squashes. Works
// for rotation too (pulled back against the turn), which the paper did not do.
//
// Recorded motion: the first `lead` of every loop is the anticipation; the action plays in the
// rest of the period. Driven motion: World::anticipate(direction, duration) starts one.

#include <memory_resource>
#include <span>
#include <vector>

#include <glm/vec2.hpp>

#include "toonamp/export.h"
#include "toonamp/lattice.h"
#include "toonamp/motion.h"

namespace toonamp TOONAMP_VISIBLE {

struct AnticipationSettings {
  bool enabled = false;
  float strength = 0.7f;        // adherence of the line of action to the pose, [0,1]
  float distance = 0.15f;       // translation pull-back, in object sizes (longer box side)
  float angle = 0.35f;          // rotation pull-back, radians
  float lead = 0.2f;            // recorded motion: fraction of the loop spent anticipating
  std::pmr::vector<glm::vec2> pose;  // the anticipation pose, canvas pixels at rest (empty: the
                                     // default pose, the line of action squashed to 80 %)
  friend bool operator==(const AnticipationSettings&, const AnticipationSettings&) = default;
};

// Per-object state: the pose resampled to the row's nodes, and a driven trigger in flight. Its
// array (and prepare()'s scratch) comes from `memory` (a world keeps its objects' state in its own
// memory).
struct AnticipationContext {
  AnticipationContext() = default;
  explicit AnticipationContext(std::pmr::memory_resource* memory) : pose(memory) {}
  std::pmr::vector<glm::vec2> pose;  // nx points, rest frame
  float pose_length = 0.f, rest_length = 0.f;
  glm::vec2 trigger_direction{1.f, 0.f};
  float trigger_turn = 0.f;  // driven rotation: +1 / −1 direction of the coming turn, 0 none
  float trigger_duration = 0.f, trigger_elapsed = 0.f;
  bool trigger_active = false;
};

namespace anticipation {

// Timing of a recorded loop: the action's own phase and the pull-back amount at loop phase tau.
struct Phase {
  float tau_action = 0.f;  // phase the rest of the timing stage sees, [0,1]
  float pull = 0.f;        // 0 (none) .. 1 (fully pulled back)
};

// The pull-back curve over an anticipation's progress p ∈ [0,1]: a slow wind-up to 1 at 75 %,
// a quick release back to 0 at the end. O(1).
float pull_curve(float p);

// Splits loop phase tau into the anticipation window and the action. O(1).
Phase timing(const AnticipationSettings& settings, float tau);

// Resamples the pose (or the default one) to the lattice's line-of-action row. Allocates
// context.pose (nx points) if its size changes, and scratch for the pose, both from context.pose's
// resource; call when settings change. O(nx + pose points).
void prepare(const AnticipationSettings& settings, const LatticeGrid& grid,
             AnticipationContext& context);

// Starts a driven anticipation toward `direction` (normalised here; zero keeps the last one)
// lasting `duration` seconds (clamped to [1/120, 10]). O(1).
void trigger(AnticipationContext& context, glm::vec2 direction, float turn, float duration);

// Advances a driven trigger by h seconds and returns its pull now. O(1).
float advance(AnticipationContext& context, float h);

// Drops a driven anticipation in flight (the object was reset): the next advance() pulls 0. O(1).
void cancel(AnticipationContext& context);

// The pull-back as a rigid transform to put before the object's frame: a translation of
// −distance·object_size·pull along unit `direction`, or, if `turn` ≠ 0, a rotation of
// −sign(turn)·angle·pull about `pivot`. O(1).
Rigid2 pullback(const AnticipationSettings& settings, float pull, float object_size,
                glm::vec2 direction, float turn, glm::vec2 pivot);

// Bends the targets toward the pose: line-of-action node c moves from rest toward pose point c by
// strength·pull, the rest of its column keeps its distance along the pose's normal, scaled by
// rest length / pose length (area kept). `frame` maps rest to the current place. The world adds
// the same displacement to its goal shape, column by column. O(nodes), no allocation.
void shape(const AnticipationSettings& settings, const AnticipationContext& context,
           const LatticeGrid& grid, const Rigid2& frame, float pull, std::span<float> tx,
           std::span<float> ty);

}  // namespace anticipation
}  // namespace toonamp
