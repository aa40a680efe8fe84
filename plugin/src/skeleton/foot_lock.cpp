// Foot lock (paper §3.5): contacts from the ankle's local height minima, held by two-bone IK.

#include "toonamp/skeleton/foot_lock.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

namespace toonamp {

namespace {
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

// One ankle over the clip: its height, horizontal velocity (central differences) and whether
// each frame is low: within the leg's height_tolerance, or height_range_tolerance of the
// window's range, of the lowest height over the window around it.
struct AnkleTrack {
  float length = 0.f;  // the leg's, hip to knee to ankle at frame 0
  std::vector<float> height;
  std::vector<glm::vec3> velocity;
  std::vector<char> low;
};

AnkleTrack track_ankle(const Positions& at, int frames, double dt, const Limb& leg, const glm::vec3& up,
                       const FootLockSettings& settings) {
  AnkleTrack t;
  t.length = glm::length(at(0, leg.middle) - at(0, leg.upper)) + glm::length(at(0, leg.end) - at(0, leg.middle));
  t.height.resize(static_cast<size_t>(frames));
  t.velocity.resize(t.height.size());
  t.low.resize(t.height.size());
  for (int f = 0; f < frames; ++f) {
    t.height[f] = glm::dot(at(f, leg.end), up);
    const int a = std::max(0, f - 1), b = std::min(frames - 1, f + 1);
    t.velocity[f] = b > a ? horizontal(at(b, leg.end) - at(a, leg.end), up) / static_cast<float>((b - a) * dt) : glm::vec3(0.f);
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
// frames slide (faster than speed_tolerance) and they slide one way (their summed velocity at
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
    if (glm::length(r.slide) > settings.speed_tolerance * tracks[r.leg].length) {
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
                  const glm::vec3& up, const FootLockSettings& settings, LockedFoot& foot) {
  const float tolerance = std::max(settings.speed_tolerance * t.length, glm::length(ground));
  const auto planted = [&](int f) { return glm::length(t.velocity[f] - ground) <= tolerance; };
  for (int f = run.first; f <= run.last;) {
    if (!planted(f)) {
      ++f;
      continue;
    }
    int g = f;
    while (g + 1 <= run.last && planted(g + 1)) ++g;
    if (g > f) {
      Contact c;
      c.first = f;
      c.last = g;
      c.lowest = f;
      for (int k = f; k <= g; ++k)
        if (t.height[k] < t.height[c.lowest]) c.lowest = k;
      c.anchor = at(c.lowest, foot.leg.end);
      // An animated belt is uneven: the fit keeps the held foot on the original's way.
      if (ground != glm::vec3(0.f)) c.ground_velocity = fitted_velocity(at, foot.leg.end, f, g, dt, up);
      foot.contacts.push_back(c);
    }
    f = g + 1;
  }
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
    tracks.push_back(track_ankle(at, nf, dt, legs[l], lock.up, settings));
    add_low_runs(tracks.back(), l, scratch, runs);
  }
  const glm::vec3 belt = belt_direction(at, nf, legs, tracks, runs, lock.up, settings);
  for (size_t l = 0; l < legs.size(); ++l) {
    LockedFoot foot;
    foot.leg = legs[l];
    for (const LowRun& r : runs) {
      if (r.leg != l) continue;
      const float slide = glm::length(r.slide);
      const bool on_belt = slide > settings.speed_tolerance * tracks[l].length && glm::dot(r.slide, belt) > 0.7f * slide;
      add_contacts(at, tracks[l], r, on_belt ? r.slide : glm::vec3(0.f), dt, lock.up, settings, foot);
    }
    lock.feet.push_back(std::move(foot));
  }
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
      for (Contact& c : foot.contacts) {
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

float lock_weight(const FootLock& lock, const LockedFoot& foot, double time, int* contact) {
  if (contact) *contact = -1;
  if (foot.contacts.empty() || !(lock.frame_time > 0.0)) return 0.f;
  const double t = time / lock.frame_time;
  const double blend = std::max(1e-6, lock.settings.blend_time / lock.frame_time);
  // First contact whose blend-out has not ended by t.
  const auto it = std::lower_bound(foot.contacts.begin(), foot.contacts.end(), t,
                                   [&](const Contact& c, double v) { return c.last + blend < v; });
  float best = 0.f;
  for (auto c = it; c != foot.contacts.end() && c->first - blend <= t; ++c) {
    float w;
    if (t >= c->first && t <= c->last) w = 1.f;
    else if (t < c->first) w = smooth(static_cast<float>(1.0 - (c->first - t) / blend));
    else w = smooth(static_cast<float>(1.0 - (t - c->last) / blend));
    if (w > best) {
      best = w;
      if (contact) *contact = static_cast<int>(c - foot.contacts.begin());
    }
  }
  return best;
}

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
    int contact = -1;
    const float w = lock_weight(lock, foot, time, &contact);
    if (w <= 0.f || contact < 0) continue;
    const glm::vec3 hip = position_of(state.world[foot.leg.upper]);
    const glm::vec3 knee = position_of(state.world[foot.leg.middle]);
    const glm::vec3 ankle = position_of(state.world[foot.leg.end]);
    // Bend the knee where it bent before: a pole in front of the knee, off the hip-ankle line.
    const glm::vec3 pole = knee + (knee - 0.5f * (hip + ankle));
    apply_two_bone_ik(skeleton, pose, state.world, foot.leg, locked_position(lock, foot.contacts[contact], time), pole, w);
  }
}

double foot_skate(const Skeleton& skeleton, const Clip& clip, const FootLock& lock) {
  const std::vector<glm::vec3> p = all_positions(skeleton, clip);
  const int nj = skeleton.size();
  double travel = 0.0;
  for (const LockedFoot& foot : lock.feet)
    for (const Contact& c : foot.contacts) {
      const glm::vec3 ground_step = c.ground_velocity * static_cast<float>(clip.frame_time);
      for (int f = c.first; f < c.last && f + 1 < clip.frame_count; ++f)
        travel += glm::length(horizontal(p[static_cast<size_t>(f + 1) * nj + foot.leg.end] -
                                             p[static_cast<size_t>(f) * nj + foot.leg.end] - ground_step,
                                         lock.up));
    }
  return travel;
}

}  // namespace toonamp
