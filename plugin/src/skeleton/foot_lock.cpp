// Foot lock (paper §3.5): contacts from the ankle's local height minima, held by two-bone IK.

#include "toonamp/skeleton/foot_lock.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

namespace toonamp {

namespace {
constexpr float kDegrees = 57.2957795f;
constexpr float kSourcePlaneBend = 20.f;  // degrees: a source knee bent less has a loosely defined plane
constexpr float kMaxLift = 0.1f;  // of the leg: how far a footprint out of reach may lift the ankle
constexpr float kToeTurn = 0.05f;  // of the foot's length: the toe's own footprint turns the foot up to 4°

std::string lower(const std::string& s) {
  std::string out = s;
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}
glm::vec3 horizontal(const glm::vec3& v, const glm::vec3& up) { return v - up * glm::dot(v, up); }
float smooth(float x) {
  x = std::clamp(x, 0.f, 1.f);
  return x * x * (3.f - 2.f * x);
}

// World positions of every joint for every frame, frame-major.
std::vector<glm::vec3> all_positions(const Skeleton& skeleton, const Clip& clip) {
  std::vector<glm::vec3> out(static_cast<size_t>(clip.frame_count) * skeleton.size());
  Pose pose = rest_pose(skeleton);
  std::vector<glm::mat4> world(skeleton.joints.size());
  for (int f = 0; f < clip.frame_count; ++f) {
    for (int j = 0; j < skeleton.size(); ++j) {
      pose.rotations[j] = clip.rotation(f, j);
      pose.translations[j] = clip.translation(f, j);
      if (!clip.scales.empty()) pose.scales[j] = clip.scale(f, j);
    }
    forward_kinematics(skeleton, pose, world);
    for (int j = 0; j < skeleton.size(); ++j)
      out[static_cast<size_t>(f) * skeleton.size() + j] = position_of(world[j]);
  }
  return out;
}

// Every joint's position at every frame (all_positions), read by frame and joint.
struct Positions {
  std::vector<glm::vec3> p;
  int joints = 0;
  glm::vec3 operator()(int frame, int joint) const { return p[static_cast<size_t>(frame) * joints + joint]; }
};

// One ankle (or toe) over the clip: its height, horizontal velocity (central differences) and
// whether each frame is low: within the leg's height_tolerance, or height_range_tolerance of the
// window's range, of the lowest height over the window around it.
struct AnkleTrack {
  float length = 0.f;  // the leg's, hip to knee to ankle at frame 0
  std::vector<float> height;
  std::vector<glm::vec3> velocity;
  std::vector<char> low;
};

AnkleTrack track_ankle(const Positions& at, int frames, double dt, const Limb& leg, int joint, const glm::vec3& up,
                       const FootLockSettings& settings) {
  AnkleTrack t;
  t.length = glm::length(at(0, leg.middle) - at(0, leg.upper)) + glm::length(at(0, leg.end) - at(0, leg.middle));
  t.height.resize(static_cast<size_t>(frames));
  t.velocity.resize(t.height.size());
  t.low.resize(t.height.size());
  for (int f = 0; f < frames; ++f) {
    t.height[f] = glm::dot(at(f, joint), up);
    const int a = std::max(0, f - 1), b = std::min(frames - 1, f + 1);
    t.velocity[f] = b > a ? horizontal(at(b, joint) - at(a, joint), up) / static_cast<float>((b - a) * dt) : glm::vec3(0.f);
  }
  const int half_window = std::max(1, static_cast<int>(std::lround(0.5 * settings.window / dt)));
  for (int f = 0; f < frames; ++f) {
    float lowest = t.height[f], highest = t.height[f];
    for (int g = std::max(0, f - half_window); g <= std::min(frames - 1, f + half_window); ++g) {
      lowest = std::min(lowest, t.height[g]);
      highest = std::max(highest, t.height[g]);
    }
    const float tolerance =
        std::max(settings.height_tolerance * t.length, settings.height_range_tolerance * (highest - lowest));
    t.low[f] = t.height[f] <= lowest + tolerance;
  }
  return t;
}

// A run of low frames of one ankle, with its median horizontal velocity (what the ground under
// it does when the clip walks in place).
struct LowRun {
  size_t leg = 0;
  int first = 0, last = 0;
  glm::vec3 slide{0.f};
  int frames() const { return last - first + 1; }
};

void add_low_runs(const AnkleTrack& t, size_t leg, std::vector<float>& scratch, std::vector<LowRun>& out) {
  const int frames = static_cast<int>(t.low.size());
  for (int first = 0; first < frames;) {
    if (!t.low[first]) {
      ++first;
      continue;
    }
    int last = first;
    while (last + 1 < frames && t.low[last + 1]) ++last;
    LowRun run{leg, first, last, glm::vec3(0.f)};
    for (int c = 0; c < 3; ++c) {
      scratch.clear();
      for (int f = first; f <= last; ++f) scratch.push_back(t.velocity[f][c]);
      std::nth_element(scratch.begin(), scratch.begin() + scratch.size() / 2, scratch.end());
      run.slide[c] = scratch[scratch.size() / 2];
    }
    out.push_back(run);
    first = last + 1;
  }
}

// The way the ground slides when the clip walks in place, as on a treadmill (unit; zero when it
// does not): the body (the hips) travels less than a quarter of the feet's mean path, most low
// frames slide (faster than slide_speed) and they slide one way (their summed velocity at
// least 0.3 of their summed speed). A dance's few slides go every way; on still ground the feet
// travel with the body.
glm::vec3 belt_direction(const Positions& at, int frames, std::span<const Limb> legs, std::span<const AnkleTrack> tracks,
                         std::span<const LowRun> runs, const glm::vec3& up, const FootLockSettings& settings) {
  glm::vec3 travel(0.f);
  double path = 0.0;
  for (const Limb& leg : legs) {
    travel += horizontal(at(frames - 1, leg.upper) - at(0, leg.upper), up);
    for (int f = 0; f + 1 < frames; ++f) path += glm::length(horizontal(at(f + 1, leg.end) - at(f, leg.end), up));
  }
  glm::vec3 belt(0.f);
  double belt_speed = 0.0, sliding = 0.0, low = 0.0;
  for (const LowRun& r : runs) {
    low += r.frames();
    if (glm::length(r.slide) > settings.slide_speed * tracks[r.leg].length) {
      sliding += r.frames();
      belt += r.slide * static_cast<float>(r.frames());
      belt_speed += glm::length(r.slide) * r.frames();
    }
  }
  const bool in_place = glm::length(travel) < 0.25 * path && sliding >= 0.5 * low && belt_speed > 0.0 &&
                        glm::length(belt) >= 0.3 * belt_speed;
  return in_place ? glm::normalize(belt) : glm::vec3(0.f);
}

// The least-squares horizontal velocity of a joint over frames [first, last].
glm::vec3 fitted_velocity(const Positions& at, int joint, int first, int last, double dt, const glm::vec3& up) {
  const double mid = 0.5 * (first + last);
  glm::dvec3 mean(0.0), slope(0.0);
  for (int k = first; k <= last; ++k) mean += glm::dvec3(at(k, joint));
  mean /= static_cast<double>(last - first + 1);
  double spread = 0.0;
  for (int k = first; k <= last; ++k) {
    slope += (k - mid) * (glm::dvec3(at(k, joint)) - mean);
    spread += (k - mid) * (k - mid);
  }
  return horizontal(glm::vec3(slope / (spread * dt)), up);
}

// The contacts in a run of low frames: its stretches of at least two frames that move with the
// ground under it (`ground`: zero, or the run's slide on a treadmill), each on the ground's
// fitted velocity over it.
void add_contacts(const Positions& at, const AnkleTrack& t, const LowRun& run, const glm::vec3& ground, double dt,
                  const glm::vec3& up, const FootLockSettings& settings, int joint, std::vector<Contact>& out) {
  const float tolerance = std::max(settings.speed_tolerance * t.length, glm::length(ground));
  const auto planted = [&](int f) { return glm::length(t.velocity[f] - ground) <= tolerance; };
  for (int f = run.first; f <= run.last;) {
    if (!planted(f)) {
      ++f;
      continue;
    }
    int g = f;
    while (g + 1 <= run.last && planted(g + 1)) ++g;
    // A stretch that follows one of this run after a gap of one or two frames (one bad sample
    // spoils the two central differences around it), the joint moved less than the hold radius
    // across the gap, is the same plant: two footprints would walk the held foot from one to
    // the other.
    Contact* same = nullptr;
    if (!out.empty() && out.back().last >= run.first && f - out.back().last <= 3 &&
        glm::length(horizontal(at(f, joint) - at(out.back().last, joint), up) -
                    ground * static_cast<float>((f - out.back().last) * dt)) <= settings.hold_radius * t.length)
      same = &out.back();
    if (g > f || same) {
      Contact fresh;
      Contact& c = same ? *same : fresh;
      if (!same) c.first = f;
      c.last = g;
      c.lowest = c.first;
      for (int k = c.first; k <= g; ++k)
        if (t.height[k] < t.height[c.lowest]) c.lowest = k;
      c.anchor = at(c.lowest, joint);
      // An animated belt is uneven: the fit keeps the held foot on the original's way.
      if (ground != glm::vec3(0.f)) c.ground_velocity = fitted_velocity(at, joint, c.first, g, dt, up);
      if (!same) out.push_back(c);
    }
    f = g + 1;
  }
}

// The toe of a leg: the ankle's child farthest from it, a joint before an end site; -1 for none.
int find_toe(const Skeleton& skeleton, int ankle) {
  int toe = -1;
  float best = 0.f;
  bool best_is_joint = false;
  for (int j = ankle + 1; j < skeleton.size(); ++j) {
    const Joint& child = skeleton.joints[j];
    if (child.parent != ankle) continue;
    const float length = glm::length(child.rest_offset);
    const bool is_joint = !child.end_site;
    if (!(length > 0.f) || (best_is_joint && !is_joint)) continue;
    if (toe < 0 || (is_joint && !best_is_joint) || length > best) toe = j, best = length, best_is_joint = is_joint;
  }
  return toe;
}

// Each foot's source leg at every frame (SourceLeg): its ankle and toe, and its knee's signed
// bend and bend direction in the hip's parent's frame; and the knee's hinge (LockedFoot::hinge).
void add_source_legs(const Skeleton& skeleton, const Clip& clip, const Positions& at, std::vector<LockedFoot>& feet) {
  Pose pose = rest_pose(skeleton);
  std::vector<glm::mat4> world(skeleton.joints.size());
  // The rotation of each knee's parent at every frame, foot-major: the hinge is in its frame.
  std::vector<glm::quat> thigh_frames(feet.size() * static_cast<size_t>(clip.frame_count));
  std::vector<glm::vec3> hinge_sums(feet.size(), glm::vec3(0.f));
  for (LockedFoot& foot : feet) foot.source.resize(static_cast<size_t>(clip.frame_count));
  for (int f = 0; f < clip.frame_count; ++f) {
    for (int j = 0; j < skeleton.size(); ++j) {
      pose.rotations[j] = clip.rotation(f, j);
      pose.translations[j] = clip.translation(f, j);
      if (!clip.scales.empty()) pose.scales[j] = clip.scale(f, j);
    }
    forward_kinematics(skeleton, pose, world);
    for (size_t i = 0; i < feet.size(); ++i) {
      LockedFoot& foot = feet[i];
      const Limb& leg = foot.leg;
      SourceLeg& s = foot.source[f];
      s.ankle = at(f, leg.end);
      s.toe = foot.toe >= 0 ? at(f, foot.toe) : s.ankle;
      const glm::quat thigh_frame = world_rotation(world[skeleton.joints[leg.middle].parent]);
      thigh_frames[i * clip.frame_count + f] = thigh_frame;
      const glm::vec3 hip = at(f, leg.upper), thigh = at(f, leg.middle) - hip, shin = s.ankle - at(f, leg.middle);
      const glm::vec3 line = s.ankle - hip;
      if (!(glm::dot(thigh, thigh) > 0.f) || !(glm::dot(shin, shin) > 0.f) || !(glm::dot(line, line) > 0.f)) continue;
      // |cross| / (l1 l2) is the sine of the bend: a straight knee's noisy axis counts for little.
      const glm::vec3 across_bones = glm::cross(glm::normalize(thigh), glm::normalize(shin));
      if (std::isfinite(glm::dot(across_bones, across_bones))) hinge_sums[i] += glm::conjugate(thigh_frame) * across_bones;
      s.bend = std::acos(std::clamp(glm::dot(glm::normalize(thigh), glm::normalize(shin)), -1.f, 1.f));
      const glm::vec3 across = thigh - line * (glm::dot(thigh, line) / glm::dot(line, line));
      if (!(glm::length(across) >= 1e-4f * glm::length(thigh))) continue;
      const int pelvis = skeleton.joints[leg.upper].parent;
      const glm::quat parent = pelvis >= 0 ? world_rotation(world[pelvis]) : glm::quat(1.f, 0.f, 0.f, 0.f);
      s.bend_direction = glm::conjugate(parent) * glm::normalize(across);
    }
  }
  // The bends' signs: about the hinge, a knee bent backwards is negative.
  for (size_t i = 0; i < feet.size(); ++i) {
    LockedFoot& foot = feet[i];
    const float len = glm::length(hinge_sums[i]);
    if (!(len > 1e-6f * static_cast<float>(clip.frame_count))) continue;
    foot.hinge = hinge_sums[i] / len;
    for (int f = 0; f < clip.frame_count; ++f) {
      SourceLeg& s = foot.source[f];
      const glm::vec3 hip = at(f, foot.leg.upper), knee = at(f, foot.leg.middle);
      s.bend = signed_bend(knee - hip, s.ankle - knee, thigh_frames[i * clip.frame_count + f] * foot.hinge, s.bend);
    }
  }
}

// The source leg at a time (seconds), between its frames.
SourceLeg source_at(const FootLock& lock, const LockedFoot& foot, double time) {
  const int n = static_cast<int>(foot.source.size());
  const double x = std::clamp(time / lock.frame_time, 0.0, static_cast<double>(n - 1));
  const int i = std::min(static_cast<int>(x), n - 1), k = std::min(i + 1, n - 1);
  const float u = static_cast<float>(x - i);
  const SourceLeg &p = foot.source[i], &q = foot.source[k];
  SourceLeg s;
  s.ankle = glm::mix(p.ankle, q.ankle, u);
  s.toe = glm::mix(p.toe, q.toe, u);
  s.bend = p.bend + (q.bend - p.bend) * u;
  const glm::vec3 d = glm::mix(p.bend_direction, q.bend_direction, u);
  s.bend_direction = glm::dot(d, d) > 1e-12f ? glm::normalize(d) : glm::vec3(0.f);
  return s;
}

}  // namespace

std::vector<Limb> find_legs(const Skeleton& skeleton) {
  std::vector<Limb> legs;
  for (int j = 0; j < skeleton.size(); ++j) {
    const Joint& joint = skeleton.joints[j];
    if (joint.end_site) continue;
    const std::string n = lower(joint.name);
    if ((n.find("foot") == std::string::npos && n.find("ankle") == std::string::npos) ||
        n.find("toe") != std::string::npos)
      continue;
    const int middle = joint.parent;
    if (middle < 0 || skeleton.joints[middle].parent < 0) continue;
    legs.push_back({skeleton.joints[middle].parent, middle, j});
  }
  return legs;
}

FootLock prepare_foot_lock(const Skeleton& skeleton, const Clip& clip, std::span<const Limb> legs,
                           const FootLockSettings& settings) {
  FootLock lock;
  lock.settings = settings;
  lock.frame_time = clip.frame_time;
  const int nf = clip.frame_count, nj = skeleton.size();
  if (nf == 0 || legs.empty()) return lock;
  const Positions at{all_positions(skeleton, clip), nj};

  if (glm::dot(settings.up, settings.up) > 0.f) {
    lock.up = glm::normalize(settings.up);
  } else {
    // The axis along which the hips sit above the feet, on average over the clip.
    glm::vec3 sum(0.f);
    for (int f = 0; f < nf; ++f)
      for (const Limb& leg : legs) sum += at(f, leg.upper) - at(f, leg.end);
    int axis = 0;
    for (int a = 1; a < 3; ++a)
      if (std::fabs(sum[a]) > std::fabs(sum[axis])) axis = a;
    lock.up = glm::vec3(0.f);
    lock.up[axis] = sum[axis] >= 0.f ? 1.f : -1.f;
  }

  // Contacts: the runs of low frames of each ankle, then in each the frames that move with the
  // ground, which slides under the runs that slide the treadmill's way when the clip walks in
  // place and stands still otherwise.
  const double dt = clip.frame_time;
  std::vector<AnkleTrack> tracks;
  std::vector<LowRun> runs;
  std::vector<float> scratch;
  for (size_t l = 0; l < legs.size(); ++l) {
    tracks.push_back(track_ankle(at, nf, dt, legs[l], legs[l].end, lock.up, settings));
    add_low_runs(tracks.back(), l, scratch, runs);
  }
  const glm::vec3 belt = belt_direction(at, nf, legs, tracks, runs, lock.up, settings);
  // Runs sliding the treadmill's way are on the moving ground.
  const auto add_all = [&](const AnkleTrack& t, std::span<const LowRun> low, int joint, std::vector<Contact>& out) {
    for (const LowRun& r : low) {
      const float slide = glm::length(r.slide);
      const bool on_belt = slide > settings.slide_speed * t.length && glm::dot(r.slide, belt) > 0.7f * slide;
      add_contacts(at, t, r, on_belt ? r.slide : glm::vec3(0.f), dt, lock.up, settings, joint, out);
    }
  };
  std::vector<LowRun> own;
  for (size_t l = 0; l < legs.size(); ++l) {
    LockedFoot foot;
    foot.leg = legs[l];
    own.clear();
    for (const LowRun& r : runs)
      if (r.leg == l) own.push_back(r);
    add_all(tracks[l], own, legs[l].end, foot.contacts);
    // The toe's own contacts, on the same ground: it stays down while the heel lifts.
    foot.toe = find_toe(skeleton, legs[l].end);
    if (foot.toe >= 0) {
      AnkleTrack toe = track_ankle(at, nf, dt, legs[l], foot.toe, lock.up, settings);
      own.clear();
      add_low_runs(toe, l, scratch, own);
      add_all(toe, own, foot.toe, foot.toe_contacts);
    }
    lock.feet.push_back(std::move(foot));
  }
  add_source_legs(skeleton, clip, at, lock.feet);
  // Bringing the feet together moves each footprint sideways towards the walk's centre line:
  // the midpoint of the hips averaged over a second around the contact (the hips' sway from
  // foot to foot averages out; the line follows turns). Sideways is along the axis from the
  // leg's hip to its partner's (the other leg whose hip is closest: left-right, front-front).
  if (legs.size() >= 2) {
    std::vector<glm::dvec3> prefix(static_cast<size_t>(nf) + 1, glm::dvec3(0.0));
    for (int f = 0; f < nf; ++f) {
      glm::vec3 hips(0.f);
      for (const Limb& leg : legs) hips += at(f, leg.upper);
      prefix[f + 1] = prefix[f] + glm::dvec3(hips / static_cast<float>(legs.size()));
    }
    const int reach = std::max(1, static_cast<int>(std::lround(0.5 / dt)));
    for (size_t a = 0; a < lock.feet.size(); ++a) {
      double best = 1e300;
      for (size_t b = 0; b < lock.feet.size(); ++b) {
        const double d = glm::length(at(0, legs[a].upper) - at(0, legs[b].upper));
        if (b != a && d < best) best = d, lock.feet[a].partner = static_cast<int>(b);
      }
    }
    for (LockedFoot& foot : lock.feet) {
      if (foot.partner < 0) continue;  // hips at non-finite places: nothing to pair
      const Limb& other = lock.feet[foot.partner].leg;
      for (std::vector<Contact>* list : {&foot.contacts, &foot.toe_contacts})
        for (Contact& c : *list) {
          glm::vec3 side(0.f);
          for (int f = c.first; f <= c.last; ++f) {
            const glm::vec3 across = horizontal(at(f, foot.leg.upper) - at(f, other.upper), lock.up);
            if (const float len = glm::length(across); len > 1e-9f) side += across / len;
          }
          const float len = glm::length(side);
          if (len < 1e-9f) continue;
          c.side = side / len;
          const int lo = std::max(0, c.first - reach), hi = std::min(nf - 1, c.last + reach);
          c.centre = glm::vec3((prefix[hi + 1] - prefix[lo]) / static_cast<double>(hi - lo + 1));
          c.inward = -c.side * glm::dot(c.anchor - c.centre, c.side);
        }
    }
  }
  return lock;
}

glm::vec3 locked_position(const FootLock& lock, const Contact& contact, double time) {
  const float since = static_cast<float>(time - contact.lowest * lock.frame_time);
  return contact.anchor + contact.inward * std::clamp(lock.settings.feet_together, 0.f, 1.f) +
         contact.ground_velocity * since;
}

double feet_lateral_separation(const Skeleton& skeleton, const Clip& clip, const FootLock& lock) {
  const std::vector<glm::vec3> p = all_positions(skeleton, clip);
  const int nj = skeleton.size();
  double sum = 0.0;
  int frames = 0;
  for (const LockedFoot& foot : lock.feet)
    for (const Contact& c : foot.contacts) {
      if (glm::dot(c.side, c.side) == 0.f) continue;
      for (int f = c.first; f <= c.last && f < clip.frame_count; ++f, ++frames)
        sum += std::fabs(glm::dot(p[static_cast<size_t>(f) * nj + foot.leg.end] - c.centre, c.side));
    }
  return frames > 0 ? 2.0 * sum / frames : 0.0;
}

float lock_weight(const FootLock& lock, std::span<const Contact> contacts, double time, int* contact) {
  if (contact) *contact = -1;
  if (contacts.empty() || !(lock.frame_time > 0.0)) return 0.f;
  const double t = time / lock.frame_time;
  const double blend = std::max(1e-6, lock.settings.blend_time / lock.frame_time);
  // First contact whose blend-out has not ended by t.
  const auto it = std::lower_bound(contacts.begin(), contacts.end(), t,
                                   [&](const Contact& c, double v) { return c.last + blend < v; });
  float best = 0.f;
  for (auto c = it; c != contacts.end() && c->first - blend <= t; ++c) {
    float w;
    if (t >= c->first && t <= c->last) w = 1.f;
    else if (t < c->first) w = smooth(static_cast<float>(1.0 - (c->first - t) / blend));
    else w = smooth(static_cast<float>(1.0 - (t - c->last) / blend));
    if (w > best) {
      best = w;
      if (contact) *contact = static_cast<int>(c - contacts.begin());
    }
  }
  return best;
}

float lock_weight(const FootLock& lock, const LockedFoot& foot, double time, int* contact) {
  return lock_weight(lock, foot.contacts, time, contact);
}

namespace {
// Where the lock holds a joint against the source: over the contacts whose blends reach `time`,
// their shifts across the ground from the source joint to the footprint (at most `radius` on
// still ground, where a source sliding farther is followed; in full on a moving ground, which
// is the clip's own estimate, so the lock evens out the belt's unevenness), each weighted by its
// own ramp (to the fourth), so the shift never jumps from one contact to the next; feet_together's move is
// added whole. Returns the lock weight (the largest ramp) and writes the shift.
float held_shift(const FootLock& lock, std::span<const Contact> contacts, double time, const glm::vec3& source_joint,
                 float radius, glm::vec3& shift) {
  shift = glm::vec3(0.f);
  if (contacts.empty() || !(lock.frame_time > 0.0)) return 0.f;
  const double t = time / lock.frame_time;
  const double blend = std::max(1e-6, lock.settings.blend_time / lock.frame_time);
  const auto it = std::lower_bound(contacts.begin(), contacts.end(), t,
                                   [&](const Contact& c, double v) { return c.last + blend < v; });
  float best = 0.f, total = 0.f;
  glm::vec3 sum(0.f);
  for (auto c = it; c != contacts.end() && c->first - blend <= t; ++c) {
    float w;
    if (t >= c->first && t <= c->last) w = 1.f;
    else if (t < c->first) w = smooth(static_cast<float>(1.0 - (c->first - t) / blend));
    else w = smooth(static_cast<float>(1.0 - (t - c->last) / blend));
    if (w <= 0.f) continue;
    const glm::vec3 together = c->inward * std::clamp(lock.settings.feet_together, 0.f, 1.f);
    glm::vec3 slip = horizontal(locked_position(lock, *c, time) - together - source_joint, lock.up);
    if (const float len = glm::length(slip); c->ground_velocity == glm::vec3(0.f) && len > radius) slip *= radius / len;
    // Weighted by the ramp's fourth power: inside a contact its own shift all but alone.
    const float weight = (w * w) * (w * w);
    sum += weight * (slip + together);
    total += weight;
    best = std::max(best, w);
  }
  if (total > 0.f) shift = sum / total;
  return best;
}
}  // namespace

FootLockState make_foot_lock_state(const Skeleton& skeleton) {
  FootLockState s;
  s.world.resize(skeleton.joints.size());
  return s;
}

void apply_foot_lock(const Skeleton& skeleton, const FootLock& lock, double time, Pose& pose,
                     FootLockState& state) {
  if (lock.feet.empty()) return;
  forward_kinematics(skeleton, pose, state.world);
  for (const LockedFoot& foot : lock.feet) {
    if (foot.source.empty()) continue;
    const SourceLeg source = source_at(lock, foot, time);
    const Limb& leg = foot.leg;
    const glm::vec3 hip = position_of(state.world[leg.upper]);
    const glm::vec3 knee = position_of(state.world[leg.middle]);
    const glm::vec3 ankle = position_of(state.world[leg.end]);
    // The foot is held as the source's foot (its height, its roll from heel to toe) moved across
    // the ground by `shift` onto the planted joint's footprint: the ankle's, or the toe's while
    // only the toe is down. The toe then turns onto its own footprint, by at most a few degrees
    // of the foot against the source's. A shift is at most hold_radius of the leg: where the
    // source does not skate the lock changes nothing, and where it slides on purpose the lock
    // follows it.
    // The radius grows by how far the given pose has already moved the joint from the source
    // across the ground: the lock may take the foot as far from the source's as the pose did
    // (an exaggeration's skate, which it is there to cancel, and with it the source's own creep
    // under it) but no farther than that plus hold_radius, so on the source itself it still
    // changes almost nothing.
    const float leg_length = glm::length(knee - hip) + glm::length(ankle - knee);
    const float radius = std::max(0.f, lock.settings.hold_radius) * leg_length;
    const float ankle_moved = glm::length(horizontal(ankle - source.ankle, lock.up));
    const float toe_moved =
        foot.toe >= 0 ? glm::length(horizontal(position_of(state.world[foot.toe]) - source.toe, lock.up)) : 0.f;
    glm::vec3 ankle_shift(0.f), toe_shift(0.f);
    const float wa = held_shift(lock, foot.contacts, time, source.ankle, radius + ankle_moved, ankle_shift);
    const float wt =
        foot.toe >= 0 ? held_shift(lock, foot.toe_contacts, time, source.toe, radius + toe_moved, toe_shift) : 0.f;
    if (wa <= 0.f && wt <= 0.f) continue;
    const glm::vec3 shift = wa > 0.f ? (wt > 0.f ? glm::mix(toe_shift, ankle_shift, wa) : ankle_shift) : toe_shift;
    glm::vec3 toe_turn = toe_shift - shift;
    const float foot_length = glm::length(source.toe - source.ankle);
    if (const float len = glm::length(toe_turn); len > kToeTurn * foot_length) toe_turn *= kToeTurn * foot_length / len;
    const glm::vec3 toe_goal = source.toe + shift + toe_turn;
    const float w = std::max(wa, wt);
    // The leg is solved onto the footprint in full and the solve's turns blended in by the
    // weight: a knee the pose has bent backwards past straight comes round to the source's
    // side smoothly as the lock blends in, where a goal blended in space would make it jump.
    const glm::vec3 goal = source.ankle + shift;
    // The knee bends in the source knee's plane, carried with the hips.
    const int pelvis = skeleton.joints[leg.upper].parent;
    const glm::quat hips = pelvis >= 0 ? world_rotation(state.world[pelvis]) : glm::quat(1.f, 0.f, 0.f, 0.f);
    const glm::vec3 pole = glm::dot(source.bend_direction, source.bend_direction) > 0.f
                               ? hip + hips * source.bend_direction * glm::length(knee - hip)
                               : knee;
    TwoBoneLimits limits;
    // The source's plane means something only where the source knee is bent.
    limits.pole_weight = std::min(1.f, std::fabs(source.bend) * kDegrees / kSourcePlaneBend);
    const glm::vec3 thigh = knee - hip, shin = ankle - knee;
    float bend_now = glm::dot(thigh, thigh) > 0.f && glm::dot(shin, shin) > 0.f
                         ? std::acos(std::clamp(glm::dot(glm::normalize(thigh), glm::normalize(shin)), -1.f, 1.f))
                         : 0.f;
    // The bends are signed about the knee's own hinge, carried with the thigh.
    if (glm::dot(foot.hinge, foot.hinge) > 0.f) {
      limits.hinge = world_rotation(state.world[skeleton.joints[leg.middle].parent]) * foot.hinge;
      bend_now = signed_bend(thigh, shin, limits.hinge, bend_now);
    }
    const float margin = std::max(0.f, lock.settings.bend_margin) / kDegrees;
    limits.min_bend = std::min(bend_now, source.bend) - margin;
    limits.max_bend = std::max(bend_now, source.bend) + margin;
    TwoBoneRotations r = solve_two_bone_ik(hip, knee, ankle, goal, pole, limits);
    if (!r.reached) {
      // A footprint beyond the leg's reach (the knee may straighten no further) is met over the
      // ground by lifting the ankle, as a heel comes up at the end of a step, by up to kMaxLift of
      // the leg: the lift grows from nothing as the footprint passes out of reach.
      const glm::vec3 got = hip + r.upper * (knee - hip) + r.middle * (r.upper * (ankle - knee));
      const glm::vec3 to = goal - hip;
      const float reach = glm::length(got - hip), below = -glm::dot(to, lock.up);
      const glm::vec3 across = to + lock.up * below;
      if (below > 0.f && reach < glm::length(to) && reach * reach > glm::dot(across, across)) {
        const float lift = std::min(below - std::sqrt(reach * reach - glm::dot(across, across)), kMaxLift * leg_length);
        r = solve_two_bone_ik(hip, knee, ankle, goal + lock.up * lift, pole, limits);
      }
    }
    r = blend(r, w);
    turn_limb(skeleton, pose, state.world, leg, r);
    if (foot.toe < 0 || w <= 0.f) continue;
    // The foot keeps its turn in the world and moves with the ankle; then it turns, by the
    // weight, to point from the ankle to the toe as the held source foot does (wherever the
    // ankle got to: a foot short of its footprint keeps its direction rather than swing round).
    const glm::quat turn = r.middle * r.upper;
    const glm::vec3 now_dir = position_of(state.world[foot.toe]) - ankle, want_dir = toe_goal - (source.ankle + shift);
    if (!(glm::dot(now_dir, now_dir) > 0.f) || !(glm::dot(want_dir, want_dir) > 0.f)) continue;
    const glm::quat roll = glm::slerp(glm::quat(1.f, 0.f, 0.f, 0.f), rotation_between(now_dir, want_dir), w);
    const glm::quat parent = turn * world_rotation(state.world[skeleton.joints[leg.end].parent]);
    pose.rotations[leg.end] = glm::normalize(glm::conjugate(parent) * roll * parent * pose.rotations[leg.end]);
  }
}

namespace {
// The horizontal travel of a joint over the ground between consecutive frames inside contacts.
double skate_of(const std::vector<glm::vec3>& p, int joints, int frames, double dt, int joint,
                std::span<const Contact> contacts, const glm::vec3& up) {
  double travel = 0.0;
  for (const Contact& c : contacts) {
    const glm::vec3 ground_step = c.ground_velocity * static_cast<float>(dt);
    for (int f = c.first; f < c.last && f + 1 < frames; ++f)
      travel += glm::length(horizontal(p[static_cast<size_t>(f + 1) * joints + joint] -
                                           p[static_cast<size_t>(f) * joints + joint] - ground_step,
                                       up));
  }
  return travel;
}
}  // namespace

double foot_skate(const Skeleton& skeleton, const Clip& clip, const FootLock& lock) {
  const std::vector<glm::vec3> p = all_positions(skeleton, clip);
  double travel = 0.0;
  for (const LockedFoot& foot : lock.feet)
    travel += skate_of(p, skeleton.size(), clip.frame_count, clip.frame_time, foot.leg.end, foot.contacts, lock.up);
  return travel;
}

double toe_skate(const Skeleton& skeleton, const Clip& clip, const FootLock& lock) {
  const std::vector<glm::vec3> p = all_positions(skeleton, clip);
  double travel = 0.0;
  for (const LockedFoot& foot : lock.feet)
    if (foot.toe >= 0)
      travel += skate_of(p, skeleton.size(), clip.frame_count, clip.frame_time, foot.toe, foot.toe_contacts, lock.up);
  return travel;
}

}  // namespace toonamp
