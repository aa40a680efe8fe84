// Spring follow-through on joint chains and bone squash & stretch (pose amplifiers).

#include "toonamp/skeleton/follow_through.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include "toonamp/skeleton/two_bone_ik.h"

#if defined(__SSE2__)
#include <immintrin.h>
#endif

namespace toonamp {

namespace {
glm::quat rotation_between(const glm::vec3& a, const glm::vec3& b) {
  // q = (|a||b| + a.b, a x b), normalised: the half-way quaternion, two square roots.
  const float ab = std::sqrt(glm::dot(a, a) * glm::dot(b, b));
  const float d = glm::dot(a, b);
  if (!(ab > 1e-24f)) return glm::quat(1.f, 0.f, 0.f, 0.f);
  if (d < -0.999999f * ab) {
    const glm::vec3 u = a * (1.f / std::sqrt(glm::dot(a, a)));
    glm::vec3 axis = glm::cross(glm::vec3(1.f, 0.f, 0.f), u);
    if (glm::dot(axis, axis) < 1e-6f) axis = glm::cross(glm::vec3(0.f, 1.f, 0.f), u);
    return glm::angleAxis(std::numbers::pi_v<float>, glm::normalize(axis));
  }
  const glm::vec3 c = glm::cross(a, b);
  const float w = ab + d;
  const float inv = 1.f / std::sqrt(w * w + glm::dot(c, c));
  return glm::quat(w * inv, c.x * inv, c.y * inv, c.z * inv);
}
}  // namespace

namespace {
// Four chains at a time: GCC vector extensions (SSE on x86-64, plain code elsewhere). Every
// operation is an element-wise IEEE operation without FMA, so a lane gives the same bits as the
// same arithmetic on scalars.
constexpr int kLanes = 4;
typedef float F4 __attribute__((vector_size(16)));
typedef int I4 __attribute__((vector_size(16)));
inline F4 load(const float* p) {
  F4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void store(float* p, F4 v) { std::memcpy(p, &v, sizeof v); }
inline F4 splat(float x) { return F4{x, x, x, x}; }
inline F4 vsqrt(F4 x) {
#if defined(__SSE2__)
  return _mm_sqrt_ps(x);
#else
  return F4{std::sqrt(x[0]), std::sqrt(x[1]), std::sqrt(x[2]), std::sqrt(x[3])};
#endif
}
struct V4 {
  F4 x, y, z;
};
struct Q4 {
  F4 w, x, y, z;
};
// A vector or quaternion of four lanes from planes `plane` floats apart.
inline V4 load_v(const float* p, size_t plane) { return {load(p), load(p + plane), load(p + 2 * plane)}; }
inline void store_v(float* p, size_t plane, const V4& v) {
  store(p, v.x);
  store(p + plane, v.y);
  store(p + 2 * plane, v.z);
}
inline Q4 load_q(const float* p, size_t plane) {
  return {load(p), load(p + plane), load(p + 2 * plane), load(p + 3 * plane)};
}
inline void store_q(float* p, size_t plane, const Q4& q) {
  store(p, q.w);
  store(p + plane, q.x);
  store(p + 2 * plane, q.y);
  store(p + 3 * plane, q.z);
}
inline V4 add(const V4& a, const V4& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V4 sub(const V4& a, const V4& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V4 scale(const V4& a, F4 s) { return {a.x * s, a.y * s, a.z * s}; }
inline F4 dot(const V4& a, const V4& b) { return (a.x * b.x + a.y * b.y) + a.z * b.z; }
inline V4 cross(const V4& a, const V4& b) {
  return {a.y * b.z - b.y * a.z, a.z * b.x - b.z * a.x, a.x * b.y - b.x * a.y};
}
inline Q4 conjugate(const Q4& q) { return {q.w, -q.x, -q.y, -q.z}; }
inline Q4 mul(const Q4& p, const Q4& q) {
  return {p.w * q.w - p.x * q.x - p.y * q.y - p.z * q.z, p.w * q.x + p.x * q.w + p.y * q.z - p.z * q.y,
          p.w * q.y + p.y * q.w + p.z * q.x - p.x * q.z, p.w * q.z + p.z * q.w + p.x * q.y - p.y * q.x};
}
// q v q*, as v + 2 (w (u x v) + u x (u x v)) with u the vector part.
inline V4 rotate(const Q4& q, const V4& v) {
  const V4 u{q.x, q.y, q.z};
  const V4 uv = cross(u, v), uuv = cross(u, uv);
  return add(v, scale(add(scale(uv, q.w), uuv), splat(2.f)));
}
inline glm::quat lane(const Q4& q, int i) { return glm::quat(q.w[i], q.x[i], q.y[i], q.z[i]); }
inline void set_lane(Q4& q, int i, const glm::quat& r) {
  q.w[i] = r.w;
  q.x[i] = r.x;
  q.y[i] = r.y;
  q.z[i] = r.z;
}
// rotation_between for four lanes; the rare opposite directions are solved per lane.
Q4 rotation_between(const V4& a, const V4& b) {
  const F4 ab = vsqrt(dot(a, a) * dot(b, b));
  const F4 d = dot(a, b);
  const V4 c = cross(a, b);
  const F4 w = ab + d;
  const F4 inv = splat(1.f) / vsqrt(w * w + dot(c, c));
  const I4 ok = ab > splat(1e-24f);
  const F4 one = splat(1.f), zero = splat(0.f);
  Q4 q{ok ? w * inv : one, ok ? c.x * inv : zero, ok ? c.y * inv : zero, ok ? c.z * inv : zero};
  const I4 opposite = ok & (d < splat(-0.999999f) * ab);
  if (opposite[0] | opposite[1] | opposite[2] | opposite[3])
    for (int i = 0; i < kLanes; ++i)
      if (opposite[i])
        set_lane(q, i, rotation_between(glm::vec3(a.x[i], a.y[i], a.z[i]), glm::vec3(b.x[i], b.y[i], b.z[i])));
  return q;
}
// A fraction of each lane's turn (strength below 1).
Q4 partial(Q4 turn, float strength) {
  for (int i = 0; i < kLanes; ++i) set_lane(turn, i, glm::slerp(glm::quat(1, 0, 0, 0), lane(turn, i), strength));
  return turn;
}
}  // namespace

// Both springs step by semi-implicit Euler: v += h (k (target − x) − c v), then x += h v, with
// k = ω², c = 2ζω. On a still target the error e = x − target and v obey
//   (e, v) ← ((1 − h²k) e + h (1 − hc) v,  −hk e + (1 − hc) v),
// a matrix of trace 2 − h²k − hc and determinant 1 − hc. Both eigenvalues lie inside the unit
// circle (Jury's test) exactly when 1 − trace + det = h²k > 0, det < 1 and
// 1 + trace + det = 4 − h²k − 2hc > 0, i.e. (hω)² + 4ζhω < 4, which also gives det > −1. At
// equality an eigenvalue is −1: the spring flips about its target every step, and above it that
// flip grows. The chain's length fit projects the tip back onto its sphere but leaves the
// velocity, so it does not stop the growth.
double max_stable_frequency(double damping, double step) {
  return (std::sqrt(damping * damping + 1.0) - damping) / (std::numbers::pi * step);
}

bool stable_spring(double frequency, double damping, double step) {
  const double hw = step * 2.0 * std::numbers::pi * frequency;
  return hw * hw + 4.0 * damping * hw < 4.0;
}

std::vector<int> chain_between(const Skeleton& skeleton, int base, int tip) {
  std::vector<int> chain;
  for (int j = tip; j >= 0; j = skeleton.joints[j].parent) {
    chain.push_back(j);
    if (j == base) {
      std::reverse(chain.begin(), chain.end());
      return chain;
    }
  }
  return {};
}

FollowThrough make_follow_through(const Skeleton& skeleton,
                                  const std::vector<std::vector<int>>& chains,
                                  const ChainFollowThroughSettings& settings) {
  FollowThrough s;
  s.settings = settings;
  // Longest chain first, so the chains that still have a bone at a level are a prefix of lanes.
  std::vector<const std::vector<int>*> order;
  for (const std::vector<int>& chain : chains)
    if (chain.size() >= 2) order.push_back(&chain);
  std::stable_sort(order.begin(), order.end(),
                   [](const auto* a, const auto* b) { return a->size() > b->size(); });
  for (const std::vector<int>* chain : order) {
    s.start.push_back(static_cast<int>(s.joints.size()));
    for (int j : *chain) s.joints.push_back(j);
  }
  s.start.push_back(static_cast<int>(s.joints.size()));
  const int chain_count = static_cast<int>(order.size());
  s.longest = chain_count > 0 ? static_cast<int>(order[0]->size()) - 1 : 0;
  s.lanes = (chain_count + kLanes - 1) / kLanes * kLanes;
  const size_t slots = static_cast<size_t>(s.longest) * s.lanes;
  s.active.assign(static_cast<size_t>(s.longest), 0);
  s.length.assign(slots, 0.f);
  s.total.assign(static_cast<size_t>(chain_count), 0.f);
  for (int c = 0; c < chain_count; ++c)
    for (int i = s.start[c]; i + 1 < s.start[c + 1]; ++i) {
      const int level = i - s.start[c];
      ++s.active[level];
      const float len = glm::length(skeleton.joints[s.joints[i + 1]].rest_offset);
      s.length[static_cast<size_t>(level) * s.lanes + c] = len;
      s.total[c] += len;
    }
  s.tip.assign(3 * slots, 0.f);
  s.tip_velocity.assign(3 * slots, 0.f);
  s.previous_tip.assign(3 * slots, 0.f);
  s.root.assign(static_cast<size_t>(chain_count), glm::vec3(0.f));
  s.world.resize(skeleton.joints.size());
  s.world_rotations.resize(skeleton.joints.size());
  std::vector<char> needed(skeleton.joints.size(), 0);
  for (int c = 0; c < chain_count; ++c)
    for (int j = s.joints[s.start[c]]; j >= 0 && !needed[j]; j = skeleton.joints[j].parent) needed[j] = 1;
  for (int j = 0; j < skeleton.size(); ++j)
    if (needed[j]) s.fk_joints.push_back(j);
  s.bone.assign(3 * slots, 0.f);
  s.offset.assign(3 * slots, 0.f);
  s.rotation.assign(4 * slots, 0.f);
  s.parent_frame.assign(4 * static_cast<size_t>(s.lanes), 0.f);
  s.base.assign(3 * static_cast<size_t>(s.lanes), 0.f);
  // Unused lanes compute on identity rotations and zero vectors: finite, and never written back.
  std::fill(s.rotation.begin(), s.rotation.begin() + static_cast<std::ptrdiff_t>(slots), 1.f);
  std::fill(s.parent_frame.begin(), s.parent_frame.begin() + s.lanes, 1.f);
  return s;
}

void reset(FollowThrough& s) {
  s.started = false;
  s.accumulator = 0.f;
}

void carry(FollowThrough& s, const glm::quat& rotation, const glm::vec3& translation) {
  const size_t lanes = static_cast<size_t>(s.lanes), S = static_cast<size_t>(s.longest) * lanes;
  // Bone `level` of chain `ch` is slot level * lanes + ch; each vector is three planes S apart.
  for (int level = 0; level < s.longest; ++level)
    for (int ch = 0; ch < s.active[level]; ++ch) {
      const size_t slot = static_cast<size_t>(level) * lanes + static_cast<size_t>(ch);
      for (float* p : {s.tip.data(), s.previous_tip.data()}) {
        const glm::vec3 x = rotation * glm::vec3(p[slot], p[S + slot], p[2 * S + slot]) + translation;
        p[slot] = x.x, p[S + slot] = x.y, p[2 * S + slot] = x.z;
      }
      float* v = s.tip_velocity.data();
      const glm::vec3 w = rotation * glm::vec3(v[slot], v[S + slot], v[2 * S + slot]);
      v[slot] = w.x, v[S + slot] = w.y, v[2 * S + slot] = w.z;
    }
  for (glm::vec3& r : s.root) r = rotation * r + translation;
}

void apply_follow_through(const Skeleton& skeleton, FollowThrough& s, float dt, Pose& pose) {
  const int chains = static_cast<int>(s.start.size()) - 1;
  if (chains <= 0) return;
  const int lanes = s.lanes, levels = s.longest;
  const size_t S = static_cast<size_t>(levels) * lanes;  // plane size of the per-slot arrays
  // World transforms of the chain bases (and their ancestors) only; down the chains the
  // animated bones are walked in world space directly. World rotations are composed as
  // quaternions (scales on the ancestors do not turn anything).
  for (int j : s.fk_joints) {
    const int p = skeleton.joints[j].parent;
    s.world[j] = p >= 0 ? s.world[p] * local_matrix(pose, j) : local_matrix(pose, j);
    s.world_rotations[j] = p >= 0 ? s.world_rotations[p] * pose.rotations[j] : pose.rotations[j];
  }
  // Gather the chains into lanes: the base's parent frame and position, then per slot the
  // joint's local rotation and the local offset of the bone's tip.
  for (int ch = 0; ch < chains; ++ch) {
    const int b = s.joints[s.start[ch]];
    const int parent = skeleton.joints[b].parent;
    const glm::quat f = parent >= 0 ? s.world_rotations[parent] : glm::quat(1.f, 0.f, 0.f, 0.f);
    const glm::vec3 at = position_of(s.world[b]);
    for (int c = 0; c < 4; ++c) s.parent_frame[static_cast<size_t>(c) * lanes + ch] = c == 0 ? f.w : f[c - 1];
    for (int c = 0; c < 3; ++c) s.base[static_cast<size_t>(c) * lanes + ch] = at[c];
  }
  for (int level = 0; level < levels; ++level)
    for (int ch = 0; ch < s.active[level]; ++ch) {
      const int i = s.start[ch] + level;
      const size_t slot = static_cast<size_t>(level) * lanes + ch;
      const glm::quat& q = pose.rotations[s.joints[i]];
      const glm::vec3& t = pose.translations[s.joints[i + 1]];
      s.rotation[slot] = q.w;
      s.rotation[S + slot] = q.x;
      s.rotation[2 * S + slot] = q.y;
      s.rotation[3 * S + slot] = q.z;
      s.offset[slot] = t.x;
      s.offset[S + slot] = t.y;
      s.offset[2 * S + slot] = t.z;
    }
  // The animated bones in world space, lane blocks level by level (a chain is a serial
  // dependency, so interleaving the chains keeps the CPU busy).
  const int blocks = lanes / kLanes;
  for (int k = 0; k < blocks; ++k) {
    const size_t l = static_cast<size_t>(k) * kLanes;
    Q4 frame = load_q(s.parent_frame.data() + l, lanes);
    for (int level = 0; level < levels && static_cast<int>(l) < s.active[level]; ++level) {
      const size_t slot = static_cast<size_t>(level) * lanes + l;
      frame = mul(frame, load_q(s.rotation.data() + slot, S));
      store_v(s.bone.data() + slot, S, rotate(frame, load_v(s.offset.data() + slot, S)));
    }
  }

  const float h = s.settings.step;
  const float omega = 2.f * std::numbers::pi_v<float> * s.settings.frequency;
  const float k = omega * omega, c = 2.f * s.settings.damping * omega;
  bool restart = !s.started;
  for (int ch = 0; ch < chains && !restart; ++ch) {
    const glm::vec3 at = position_of(s.world[s.joints[s.start[ch]]]);
    if (glm::length(at - s.root[ch]) > s.settings.teleport_distance * s.total[ch]) restart = true;
  }
  if (restart) {
    for (int b = 0; b < blocks; ++b) {
      const size_t l = static_cast<size_t>(b) * kLanes;
      V4 at = load_v(s.base.data() + l, lanes);
      for (int level = 0; level < levels; ++level) {
        const size_t slot = static_cast<size_t>(level) * lanes + l;
        at = add(at, load_v(s.bone.data() + slot, S));
        store_v(s.tip.data() + slot, S, at);
        store_v(s.previous_tip.data() + slot, S, at);
        store_v(s.tip_velocity.data() + slot, S, V4{});
      }
    }
    s.accumulator = 0.f;
    s.started = true;
  } else {
    s.accumulator += std::max(0.f, dt);
  }
  int steps = 0;
  const F4 vk = splat(k), vc = splat(c), vh = splat(h), tiny = splat(1e-24f);
  while (s.accumulator >= h && steps < s.settings.max_steps) {
    s.accumulator -= h;
    ++steps;
    for (int b = 0; b < blocks; ++b) {
      const size_t l = static_cast<size_t>(b) * kLanes;
      V4 joint = load_v(s.base.data() + l, lanes);  // the base follows the animation exactly
      for (int level = 0; level < levels && static_cast<int>(l) < s.active[level]; ++level) {
        const size_t slot = static_cast<size_t>(level) * lanes + l;
        const V4 tip = load_v(s.tip.data() + slot, S);
        V4 velocity = load_v(s.tip_velocity.data() + slot, S);
        store_v(s.previous_tip.data() + slot, S, tip);
        // Semi-implicit Euler on a damped spring towards the animated tip, then the bone's
        // length is restored (the tip stays on a sphere about its joint) and so is its velocity
        // (none along the bone, which cannot stretch). Velocity left along the bone would pile
        // up unseen and, lightly damped, feed back into the swing: at damping 0.02 and 18 Hz a
        // 1/120 s step flailed at 8 times the animation's speed where 1/960 s did not.
        const V4 pull = sub(add(joint, load_v(s.bone.data() + slot, S)), tip);
        velocity = add(velocity, scale(sub(scale(pull, vk), scale(velocity, vc)), vh));
        V4 p = add(tip, scale(velocity, vh));
        const V4 d = sub(p, joint);
        const F4 len2 = dot(d, d);
        const F4 inv_len = splat(1.f) / vsqrt(len2);
        const I4 ok = len2 > tiny;
        const V4 fitted = add(joint, scale(d, load(s.length.data() + slot) * inv_len));
        const V4 along = scale(d, dot(velocity, d) * (inv_len * inv_len));
        p = {ok ? fitted.x : p.x, ok ? fitted.y : p.y, ok ? fitted.z : p.z};
        velocity = {ok ? velocity.x - along.x : velocity.x, ok ? velocity.y - along.y : velocity.y,
                    ok ? velocity.z - along.z : velocity.z};
        store_v(s.tip_velocity.data() + slot, S, velocity);
        store_v(s.tip.data() + slot, S, p);
        joint = p;
      }
    }
  }
  if (steps == s.settings.max_steps) s.accumulator = std::min(s.accumulator, h);
  const float alpha = std::clamp(s.accumulator / h, 0.f, 1.f);
  const float strength = std::clamp(s.settings.strength, 0.f, 1.f);

  // Turn each joint so its bone points at the simulated tip, walking down with the new frames.
  const F4 va = splat(alpha);
  for (int b = 0; b < blocks; ++b) {
    const size_t l = static_cast<size_t>(b) * kLanes;
    Q4 frame = load_q(s.parent_frame.data() + l, lanes);  // the current joint's parent, new
    V4 joint = load_v(s.base.data() + l, lanes);
    for (int level = 0; level < levels && static_cast<int>(l) < s.active[level]; ++level) {
      const size_t slot = static_cast<size_t>(level) * lanes + l;
      const V4 before = load_v(s.previous_tip.data() + slot, S);
      const V4 tip = add(before, scale(sub(load_v(s.tip.data() + slot, S), before), va));
      const Q4 local = load_q(s.rotation.data() + slot, S);
      const V4 offset = load_v(s.offset.data() + slot, S);
      // Both directions in the parent's (new) frame: the animated bone and the simulated one.
      const V4 animated = rotate(local, offset);
      const V4 simulated = rotate(conjugate(frame), sub(tip, joint));
      Q4 turn = rotation_between(animated, simulated);
      if (strength < 1.f) turn = partial(turn, strength);
      const Q4 turned = mul(turn, local);  // unit times unit: no renormalising
      store_q(s.rotation.data() + slot, S, turned);
      frame = mul(frame, turned);
      joint = add(joint, rotate(frame, offset));
    }
  }
  for (int level = 0; level < levels; ++level)
    for (int ch = 0; ch < s.active[level]; ++ch) {
      const size_t slot = static_cast<size_t>(level) * lanes + ch;
      pose.rotations[s.joints[s.start[ch] + level]] =
          glm::quat(s.rotation[slot], s.rotation[S + slot], s.rotation[2 * S + slot], s.rotation[3 * S + slot]);
    }
  for (int ch = 0; ch < chains; ++ch) s.root[ch] = position_of(s.world[s.joints[s.start[ch]]]);
}

BoneSquash make_bone_squash(const Skeleton& skeleton, std::span<const int> joints,
                            const BoneSquashSettings& settings) {
  BoneSquash s;
  s.settings = settings;
  for (int j : joints) {
    int child = -1;
    for (int k = j + 1; k < skeleton.size(); ++k)
      if (skeleton.joints[k].parent == j) {
        child = k;
        break;
      }
    if (child < 0) continue;
    const glm::vec3 o = skeleton.joints[child].rest_offset;
    const float len = glm::length(o);
    if (len < 1e-9f) continue;
    int axis = -1;
    for (int a = 0; a < 3; ++a)
      if (std::fabs(o[a]) > 0.99f * len) axis = a;
    s.bones.push_back(j);
    s.child.push_back(child);
    s.axis.push_back(axis);
    s.length.push_back(len);
  }
  const size_t n = s.bones.size();
  s.previous.assign(n, glm::vec3(0.f));
  s.stretch.assign(n, 1.f);
  s.stretch_velocity.assign(n, 0.f);
  s.world.resize(skeleton.joints.size());
  return s;
}

void reset(BoneSquash& s) {
  s.started = false;
  s.accumulator = 0.f;
}

void carry(BoneSquash& s, const glm::quat& rotation, const glm::vec3& translation) {
  for (glm::vec3& p : s.previous) p = rotation * p + translation;
}

void apply_bone_squash(const Skeleton& skeleton, BoneSquash& s, float dt, Pose& pose) {
  if (s.bones.empty()) return;
  forward_kinematics(skeleton, pose, s.world);
  const BoneSquashSettings& set = s.settings;
  const float omega = 2.f * std::numbers::pi_v<float> * set.frequency;
  const float k = omega * omega, c = 2.f * set.damping * omega;
  const bool first = !s.started || !(dt > 0.f);
  if (!first) s.accumulator += dt;
  int steps = 0;
  const float h = set.step;
  while (!first && s.accumulator >= h && steps < 16) {
    s.accumulator -= h;
    ++steps;
  }
  for (size_t b = 0; b < s.bones.size(); ++b) {
    const glm::vec3 tip = position_of(s.world[s.child[b]]);
    float speed = first ? 0.f : glm::length(tip - s.previous[b]) / dt / s.length[b];
    s.previous[b] = tip;
    if (first || speed > set.teleport_speed) {
      s.stretch[b] = 1.f;
      s.stretch_velocity[b] = 0.f;
      speed = 0.f;
      if (!first) continue;
    }
    const float target = std::min(1.f + set.strength * speed, set.max_stretch);
    for (int i = 0; i < steps; ++i) {
      s.stretch_velocity[b] += (k * (target - s.stretch[b]) - c * s.stretch_velocity[b]) * h;
      s.stretch[b] += s.stretch_velocity[b] * h;
    }
    s.stretch[b] = std::clamp(s.stretch[b], 1.f / set.max_stretch, set.max_stretch);
    const float st = s.stretch[b];
    if (s.axis[b] >= 0 && !pose.scales.empty()) {
      glm::vec3 scale(1.f / std::sqrt(st));
      scale[s.axis[b]] = st;
      pose.scales[s.bones[b]] = scale;
    } else {
      pose.translations[s.child[b]] *= st;
    }
  }
  s.started = true;
}

}  // namespace toonamp
