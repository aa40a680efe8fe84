#pragma once
// Foot lock: while a foot bears weight it stays where it landed; two-bone IK on the leg keeps
// it there and the lock blends in and out (paper §3.5). Contacts come from the
// original clip (the joint near its local height minimum and moving with the ground), so they
// do not depend on how strongly the clip is exaggerated, and the lock can follow a live C. The
// ankle and the toe (the joint below it) have contacts of their own: a heel that lifts while
// the toe stays down (the roll of a step) keeps the toe planted.
//
// The lock does what an animator's foot lock does and nothing more: a held foot stays at its
// footprint across the ground and at the source's own height over it (the heel lifts as it did),
// the knee bends in the source knee's plane (its pole comes from the source pose) and only
// about its own hinge, the leg never straightens beyond half the source's bend, and the lock
// blends in and out over blend_time. Where the source does not skate, the lock hardly moves it.
//
// The ground is still for a clip that travels. A clip that walks in place (the body stays while
// the planted feet slide back, as on a treadmill: game clips, a fox's walk) has a moving ground
// under each contact, the planted foot's own mean velocity; the lock then holds the foot on that
// moving ground instead of at one spot.

#include <glm/mat4x4.hpp>
#include <span>
#include <vector>

#include "toonamp/export.h"
#include "toonamp/skeleton/clip.h"
#include "toonamp/skeleton/pose.h"
#include "toonamp/skeleton/two_bone_ik.h"

namespace toonamp TOONAMP_VISIBLE {

struct FootLockSettings {
  // Up direction; zero = detect from the clip (the axis from the feet to the hips).
  glm::vec3 up{0.f};
  // A frame is a contact when the ankle is within this fraction of the leg's length, or within
  // `height_range_tolerance` of the foot's own height range over the surrounding `window`
  // seconds (whichever is larger: a paw's stance is tall against its lift), of its lowest
  // height over that window...
  float height_tolerance = 0.06f;
  float height_range_tolerance = 0.15f;
  float window = 0.6f;
  // ...and moves horizontally, against the ground, slower than this many leg lengths per second
  // (or the ground's own speed under it, whichever is larger: an animated belt is uneven): a foot
  // that slides faster (a dancer's slide, a pivot) is not planted, and the lock leaves it be.
  float speed_tolerance = 0.2f;
  // Low frames that slide faster than this many leg lengths per second, most of them one way,
  // mean the clip walks in place on a moving ground (prepare_foot_lock).
  float slide_speed = 0.6f;
  // Seconds over which the lock blends in before a contact and out after it.
  float blend_time = 0.12f;
  // Degrees by which the lock may bend or straighten a knee beyond the bends of the pose it is
  // given and of the source at that time: the knee stays between those two, give or take this,
  // so it never straightens a leg the source has bent (a foot out of reach stays short) and a
  // lock on the source itself turns no knee by more than this.
  float bend_margin = 4.f;
  // How far, in leg lengths, the lock moves a held foot from where the source has it against
  // the source's own slide (its creep and jitter on a plant), beyond how far the pose it is
  // given has already moved the foot from the source's (an exaggeration's skate, cancelled with
  // the creep under it); a source foot that slides farther is followed, so on the source itself
  // a slide, a pivot or a shuffle stays in.
  float hold_radius = 0.02f;
  // Brings the planted feet closer together (the paper's stylised walk, §3.3.3: "anchor the
  // feet with IK handles and bring them closer together"): each footprint moves this fraction
  // of the way sideways towards the walk's centre line (0 = where the foot landed, 1 = on the
  // line, one foot in front of the other), so the feet's lateral separation during contacts
  // shrinks by this fraction. Read when the lock is applied (FootLock::settings), so it may
  // change every frame.
  float feet_together = 0.f;
};

// One contact: frames [first, last] of the original clip with the joint (ankle or toe) planted
// at `anchor` (the original joint position at its lowest frame of the contact, `lowest`) on a
// ground that moves at `ground_velocity` (units per second, horizontal; zero unless the clip
// walks in place).
struct Contact {
  int first = 0, last = 0;
  glm::vec3 anchor{0.f};
  int lowest = 0;
  glm::vec3 ground_velocity{0.f};
  // The walk's centre line at this contact (the hips' midpoint averaged over a second around
  // it), the sideways axis (from this leg's hip to its partner's, horizontal, unit; zero with
  // a single leg) and the sideways vector from the anchor to the line: feet_together moves the
  // anchor by inward times the amount.
  glm::vec3 centre{0.f};
  glm::vec3 side{0.f};
  glm::vec3 inward{0.f};
};

// The source clip's leg at one frame, what the lock keeps of it.
struct SourceLeg {
  glm::vec3 ankle{0.f}, toe{0.f};  // world positions
  // The knee's bend direction (from the hip-ankle line to the knee, unit; zero for a straight
  // leg) in the frame of the hip's parent, and the knee's bend in radians about its hinge
  // (LockedFoot::hinge): 0 straight, positive the usual way, negative bent backwards.
  glm::vec3 bend_direction{0.f};
  float bend = 0.f;
};

struct LockedFoot {
  Limb leg;
  // The toe: the joint below the ankle (its child farthest from it, a joint before an end site),
  // -1 for none.
  int toe = -1;
  std::vector<Contact> contacts;      // the ankle's, in time order, not overlapping
  std::vector<Contact> toe_contacts;  // the toe's, likewise
  int partner = -1;  // the foot it pairs with (the leg whose hip is closest), -1 for none
  // The knee's hinge (unit) in the frame of the knee's parent, found from the source: the mean
  // of the axis across thigh and shin, weighted by how bent the knee is, pointing the way the
  // knee usually bends. Zero when the source never bends it. The lock bends the knee about it
  // with signed bends, so an exaggerated knee that passes through straight keeps its hinge.
  glm::vec3 hinge{0.f};
  std::vector<SourceLeg> source;  // one per frame of the original clip
};

// Prepared data for one clip.
struct FootLock {
  FootLockSettings settings;
  glm::vec3 up{0.f, 1.f, 0.f};
  double frame_time = 1.0 / 30.0;
  std::vector<LockedFoot> feet;
};

// Takes a skeleton; returns its legs, found by name: each joint whose name contains "foot" or
// "ankle" (any case; not "toe") with a parent and grandparent becomes end / middle / upper.
// Empty when there are none. Allocates.
std::vector<Limb> find_legs(const Skeleton& skeleton);

// Takes a skeleton, its original (un-exaggerated) clip, the legs and settings; returns the
// contacts of every leg: the runs of frames where the ankle is near its local height minimum
// (relative to the leg's length and to the foot's own range) and moves with the ground. The
// ground moves when the clip walks in place: the body (the legs' hips) travels less than a
// quarter of the feet's mean path, most low frames slide (faster than slide_speed) and they
// slide one way. A run of low frames sliding that way then has a ground moving at its median
// velocity (for the test of which frames move with it), and each contact in it the least-squares
// velocity of the ankle over the contact. The toe of each leg (find its LockedFoot::toe) gets
// contacts of its own the same way, and each foot keeps its source leg at every frame
// (LockedFoot::source) and its knee's hinge. Costs forward kinematics on every frame twice plus O(frames · window)
// per leg and toe; allocates.
FootLock prepare_foot_lock(const Skeleton& skeleton, const Clip& clip, std::span<const Limb> legs,
                           const FootLockSettings& settings = {});

// Takes a foot and a time in seconds; returns the ankle's lock weight in [0, 1] (1 inside a
// contact, smooth ramps of blend_time around it) and the contact it belongs to (-1 for none).
float lock_weight(const FootLock& lock, const LockedFoot& foot, double time, int* contact);

// The same for any list of contacts (a foot's toe_contacts).
float lock_weight(const FootLock& lock, std::span<const Contact> contacts, double time, int* contact);

// Scratch for apply_foot_lock, sized once per skeleton so the per-frame call never allocates.
struct FootLockState {
  std::vector<glm::mat4> world;
};
FootLockState make_foot_lock_state(const Skeleton& skeleton);

// Takes the prepared lock, a time on the original clip's timeline and the local pose for that
// time (e.g. an exaggerated sample); moves each locked leg, by the lock weight, so the foot is
// the source's foot at that time moved across the ground onto its footprint (the ankle's, or
// while only the toe is down the toe's; at most hold_radius, plus how far the given pose has
// moved that joint across the ground, from the source; eased in and out at the contact's ends); then the foot turns so the toe reaches its footprint too. The knee turns
// about its hinge and stays within bend_margin of the bends of the given pose and the source;
// the leg swings into the source knee's plane. Costs one forward kinematics pass plus an IK
// solve per locked foot; no allocation.
void apply_foot_lock(const Skeleton& skeleton, const FootLock& lock, double time, Pose& pose,
                     FootLockState& state);

// Takes the lock, a contact and a time on the original clip's timeline; returns where the lock
// holds that foot then: the anchor moved by feet_together (clamped to [0, 1]) times the
// contact's inward vector, and with the ground since the anchor's frame.
glm::vec3 locked_position(const FootLock& lock, const Contact& contact, double time);

// Feet's lateral separation during contacts: twice the mean, over the frames inside contacts,
// of the ankle's sideways distance from the walk's centre line (Contact::centre and side, from
// the original clip, so the measure does not turn with exaggerated hips), for a clip. 0 with a
// single leg. The measure of feet_together. Costs forward kinematics on every frame.
double feet_lateral_separation(const Skeleton& skeleton, const Clip& clip, const FootLock& lock);

// Foot skate, the measure of the foot lock: for a clip, the horizontal travel of the ankle over
// the ground (the contact's ground_velocity taken off) from each frame to the next, summed over
// the pairs of consecutive frames that are both inside one of the ankle's contacts (found on the
// source clip, so the same frames count for the source, the exaggerated and the locked clip).
// Costs forward kinematics on every frame.
double foot_skate(const Skeleton& skeleton, const Clip& clip, const FootLock& lock);

// The same for the toes, over the toes' own contacts.
double toe_skate(const Skeleton& skeleton, const Clip& clip, const FootLock& lock);

}  // namespace toonamp
