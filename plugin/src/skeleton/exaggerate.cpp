// Exaggeration (paper §3.3.1, eq. 1), prepared as offset curves so C stays live.

#include "toonamp/skeleton/exaggerate.h"

#include <algorithm>
#include <cmath>
#include <glm/matrix.hpp>
#include <limits>
#include <numbers>

#include "toonamp/skeleton/rotation.h"

namespace toonamp {

namespace {
constexpr float kDegToRad = std::numbers::pi_v<float> / 180.f;

float median_of(std::span<const float> x) {
  std::vector<float> v(x.begin(), x.end());
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  if (v.size() % 2 == 1) return v[mid];
  const float upper = v[mid];
  const float lower = *std::max_element(v.begin(), v.begin() + mid);
  return 0.5f * (lower + upper);
}

// Eq. (1)'s factor: x' = x + C * factor. Away from the median, scaled by how far x is
// towards the global maximum (above m) or minimum (below m).
float factor(float x, const ChannelExaggeration& c) {
  if (x >= c.median) return c.maximum > c.median ? (x - c.median) / (c.maximum - c.median) : 0.f;
  return c.minimum < c.median ? -(x - c.median) / (c.minimum - c.median) : 0.f;
}

// Rotation vector of q relative to `median`, in degrees, the 2π copy nearest `previous` so a
// joint turning past 180° from its median keeps a continuous curve.
glm::vec3 unwrapped_rotation_vector(const glm::quat& median, const glm::quat& q,
                                    const glm::vec3& previous) {
  const glm::vec3 v = rotation_vector(glm::conjugate(median) * q);
  const float len = glm::length(v);
  glm::vec3 best = v;
  if (len > 1e-6f) {
    const glm::vec3 axis = v / len;
    const float two_pi = 2.f * std::numbers::pi_v<float>;
    for (int k = -2; k <= 2; ++k) {
      const glm::vec3 c = v + axis * (two_pi * float(k));
      if (glm::dot(c - previous, c - previous) < glm::dot(best - previous, best - previous))
        best = c;
    }
  }
  return best;
}

// How close to an end of the clip an extreme makes that end hold its offset.
constexpr double kEndHold = 0.25;  // seconds

// How close (degrees) a curve's first and last frames must be for its ends to meet: a loop.
constexpr float kEndsMeet = 0.5f;

// The frames eq. (1)'s offsets are keyed at: the extremes (sorted), and each end frame unless an
// extreme lies within kEndHold of it; that end then holds the extreme's offset. Many exports
// start on a reference pose (a T-pose a frame before the take): keyed itself, it would be pushed
// one way and the next beat the other within a frame, a pop on top of the source's own jump.
// Where the ends meet (a loop: no reference pose there) both are keyed, as themselves, so the
// exaggerated loop meets itself too.
std::vector<int> offset_knots(std::span<const int> extremes, int n, double frame_time, bool ends_meet) {
  std::vector<int> knots;
  knots.reserve(extremes.size() + 2);
  const int hold = frame_time > 0.0 && !ends_meet ? static_cast<int>(kEndHold / frame_time) : 0;
  if (n > 0 && (extremes.empty() || extremes.front() > hold)) knots.push_back(0);
  knots.insert(knots.end(), extremes.begin(), extremes.end());
  if (n > 1 && (extremes.empty() || extremes.back() < n - 1 - hold)) knots.push_back(n - 1);
  return knots;
}

// Gaussian smoothing (sigma in frames, edges renormalised) of a joint's motion; a copy when
// sigma is under half a frame. Costs O(n * sigma).
std::vector<glm::vec3> smoothed(std::span<const glm::vec3> r, float sigma) {
  std::vector<glm::vec3> out(r.begin(), r.end());
  if (!(sigma >= 0.5f)) return out;
  const int n = static_cast<int>(r.size()), radius = static_cast<int>(std::ceil(3.f * sigma));
  std::vector<float> kernel(static_cast<size_t>(radius) + 1);
  for (int k = 0; k <= radius; ++k) kernel[k] = std::exp(-0.5f * float(k * k) / (sigma * sigma));
  for (int i = 0; i < n; ++i) {
    glm::vec3 sum(0.f);
    float weight = 0.f;
    for (int j = std::max(0, i - radius); j <= std::min(n - 1, i + radius); ++j) {
      sum += kernel[std::abs(j - i)] * r[j];
      weight += kernel[std::abs(j - i)];
    }
    out[i] = sum / weight;
  }
  return out;
}

glm::quat euler_to_quat_f(const std::array<int, 3>& axes, float a0, float a1, float a2) {
  const float a[3] = {a0, a1, a2};
  glm::quat q(1.f, 0.f, 0.f, 0.f);
  for (int i = 0; i < 3; ++i) {
    const float s = std::sin(0.5f * a[i]), c = std::cos(0.5f * a[i]);
    glm::quat r(c, 0.f, 0.f, 0.f);
    r[axes[i]] = s;  // glm::quat indexes x, y, z, w
    q = q * r;
  }
  return q;
}
}  // namespace

ChannelExaggeration exaggerate_curve(std::span<const float> x, ExaggerateMode mode,
                                     const ExtremaSettings& extrema, std::span<float> base,
                                     std::span<float> offset, double frame_time, float rebuild_tolerance) {
  ChannelExaggeration c;
  const int n = static_cast<int>(x.size());
  if (n == 0) return c;
  c.median = median_of(x);
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  c.minimum = *lo;
  c.maximum = *hi;
  c.extrema = find_extrema(x, extrema, frame_time);
  const std::vector<int> knots = offset_knots(c.extrema, n, frame_time, std::fabs(x[n - 1] - x[0]) <= kEndsMeet);
  std::vector<float> knot_offset(knots.size());
  for (size_t k = 0; k < knots.size(); ++k) knot_offset[k] = factor(x[knots[k]], c);
  interpolate_knots(knots, knot_offset, offset);
  if (mode == ExaggerateMode::paper)
    rebuild_curve(x, c.extrema, rebuild_tolerance, base);
  else
    std::copy(x.begin(), x.end(), base.begin());
  return c;
}

namespace {
// The axis a joint's motion (rotation vectors about its median, degrees) turns about when it is
// a hinge: every frame within `tolerance` of the line through the median along it, and the
// angle along it spanning at least 5 tolerances (a joint that barely moves is no hinge: its
// jitter is within 2 degrees of every axis). Zero otherwise. The axis is the direction of
// largest spread (power iteration on the 3x3 second moment), its largest component positive.
glm::vec3 hinge_axis_of(std::span<const glm::vec3> r, float tolerance) {
  if (!(tolerance > 0.f) || r.empty()) return glm::vec3(0.f);
  glm::dmat3 moment(0.0);
  for (const glm::vec3& v : r) moment += glm::outerProduct(glm::dvec3(v), glm::dvec3(v));
  glm::dvec3 a = moment[0];
  for (int c = 1; c < 3; ++c)
    if (glm::length(moment[c]) > glm::length(a)) a = moment[c];
  if (!(glm::length(a) > 0.0)) return glm::vec3(0.f);
  for (int step = 0; step < 64; ++step) {
    const glm::dvec3 next = moment * a;
    if (!(glm::length(next) > 0.0)) return glm::vec3(0.f);
    a = glm::normalize(next);
  }
  int big = 0;
  for (int c = 1; c < 3; ++c)
    if (std::fabs(a[c]) > std::fabs(a[big])) big = c;
  if (a[big] < 0.0) a = -a;
  double off = 0.0, lo = 0.0, hi = 0.0;
  for (const glm::vec3& v : r) {
    const double t = glm::dot(glm::dvec3(v), a);
    off = std::max(off, glm::length(glm::dvec3(v) - t * a));
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  return off <= tolerance && hi - lo >= 5.0 * tolerance ? glm::vec3(a) : glm::vec3(0.f);
}

// Eq. (1) on a joint as a whole (rotation vectors r about its median, degrees; the median is 0):
// at every knot, the extremes of each component and of |r| (and the end frames, offset_knots),
// the offset is r / max|r|, so the knot turns further along its own axis by C·|r|/max|r| — C
// at the joint's farthest pose, never more — and a component that barely moves is moved as
// little (per-component eq. 1 pushes a 1-degree jitter by C, flipping sign from one extreme to
// the next: a pop). r there is taken lightly smoothed (the extremes' own smoothing), so a
// one-frame spike in the capture, which the hysteresis keys as two extremes, is not amplified
// into a bigger one. Writes base and offset per component; returns |r|'s summary.
ChannelExaggeration exaggerate_joint(std::span<const glm::vec3> r, const ExaggerateSettings& settings,
                                     double frame_time, std::array<std::vector<float>, 3>& base,
                                     std::array<std::vector<float>, 3>& offset) {
  const int n = static_cast<int>(r.size());
  ChannelExaggeration summary;
  std::vector<float> curve(n);
  for (int f = 0; f < n; ++f) curve[f] = glm::length(r[f]);
  summary.maximum = n > 0 ? *std::max_element(curve.begin(), curve.end()) : 0.f;
  std::vector<int> knots = find_extrema(curve, settings.extrema, frame_time);
  std::array<std::vector<float>, 3> component;
  for (int c = 0; c < 3; ++c) {
    component[c].resize(n);
    for (int f = 0; f < n; ++f) component[c][f] = r[f][c];
    const std::vector<int> e = find_extrema(component[c], settings.extrema, frame_time);
    knots.insert(knots.end(), e.begin(), e.end());
  }
  std::sort(knots.begin(), knots.end());
  knots.erase(std::unique(knots.begin(), knots.end()), knots.end());
  summary.extrema = knots;  // interior frames only (find_extrema never gives the ends)
  const bool ends_meet = n > 1 && glm::length(r[n - 1] - r[0]) <= kEndsMeet;
  knots = offset_knots(summary.extrema, n, frame_time, ends_meet);
  const float scale = summary.maximum > 1e-3f ? 1.f / summary.maximum : 0.f;
  std::vector<glm::vec3> soft =
      smoothed(r, frame_time > 0.0 ? static_cast<float>(settings.extrema.smoothing / frame_time) : 0.f);
  // (The smoothing renormalises at each end on its own side: a loop's ends share one value.)
  if (ends_meet) soft[0] = soft[n - 1] = 0.5f * (soft[0] + soft[n - 1]);
  std::vector<float> knot_offset(knots.size());
  for (int c = 0; c < 3; ++c) {
    base[c].resize(n);
    offset[c].resize(n);
    for (size_t k = 0; k < knots.size(); ++k) knot_offset[k] = soft[knots[k]][c] * scale;
    interpolate_knots(knots, knot_offset, offset[c]);
    if (settings.mode == ExaggerateMode::paper)
      rebuild_curve(component[c], summary.extrema, settings.rebuild_tolerance, base[c]);
    else
      base[c] = component[c];
  }
  // Between knots of different components the interpolated offset can leave the unit ball by
  // a little; bring it back along itself so no frame turns by more than C.
  for (int f = 0; f < n; ++f) {
    const float length = std::sqrt(offset[0][f] * offset[0][f] + offset[1][f] * offset[1][f] +
                                   offset[2][f] * offset[2][f]);
    if (length > 1.f)
      for (int c = 0; c < 3; ++c) offset[c][f] /= length;
  }
  return summary;
}
// Euler channels: eq. (1) moves each channel by up to C, so a joint could turn by up to C·√3
// (more near gimbal lock, where a small turn is a large change of two angles). Scales each
// frame's offset so that the joint's turn away from its base is at most C at every C the
// scale is checked at (their largest, 90 degrees, and below); the direction of each channel's
// move, and so every extreme's side, is kept. O(frames · checks).
void limit_total_turn(ExaggeratedClip& e, int j) {
  constexpr float kChecks[] = {1.f, 2.f, 5.f, 10.f, 15.f, 20.f, 30.f, 45.f, 60.f, 90.f};
  const int nj = e.joint_count;
  auto at = [&](int f, int c) { return (static_cast<size_t>(f) * 3 + c) * nj + j; };
  for (int f = 0; f < e.frame_count; ++f) {
    const float b0 = e.base[at(f, 0)], b1 = e.base[at(f, 1)], b2 = e.base[at(f, 2)];
    const float o0 = e.offset[at(f, 0)], o1 = e.offset[at(f, 1)], o2 = e.offset[at(f, 2)];
    if (o0 == 0.f && o1 == 0.f && o2 == 0.f) continue;
    const glm::quat q = euler_to_quat_f(e.axes[j], b0, b1, b2);
    float scale = 1.f;
    for (float C : kChecks) {
      // The turn at this C with the scale so far; shrink until it is at most C (a few rounds).
      for (int round = 0; round < 8; ++round) {
        const float k = C * scale;
        const glm::quat p = euler_to_quat_f(e.axes[j], b0 + k * o0, b1 + k * o1, b2 + k * o2);
        const float d = std::min(1.f, std::fabs(glm::dot(q, p)));
        const float turn = 2.f * std::acos(d) / kDegToRad;
        if (turn <= C * 1.0005f) break;
        scale *= C / turn;
      }
    }
    for (int c = 0; c < 3; ++c) e.offset[at(f, c)] *= scale;
  }
}
}  // namespace

ExaggeratedClip prepare_exaggeration(const Skeleton& skeleton, const Clip& clip,
                                     const ChannelCurves* curves,
                                     const ExaggerateSettings& settings) {
  ExaggeratedClip e;
  e.space = settings.space;
  e.frame_time = clip.frame_time;
  e.frame_count = clip.frame_count;
  e.joint_count = clip.joint_count;
  const int nf = clip.frame_count, nj = clip.joint_count;
  const bool euler = settings.space == RotationSpace::euler_channels && curves != nullptr &&
                     static_cast<int>(curves->layout.size()) == nj;
  if (settings.space == RotationSpace::euler_channels && !euler) e.space = RotationSpace::rotation_vectors;
  e.base.assign(static_cast<size_t>(nf) * 3 * nj, 0.f);
  e.offset.assign(static_cast<size_t>(nf) * 3 * nj, 0.f);
  e.median.assign(static_cast<size_t>(nj), glm::quat(1.f, 0.f, 0.f, 0.f));
  e.axes.assign(static_cast<size_t>(nj), {2, 0, 1});
  e.channels.resize(static_cast<size_t>(nj) * 3);
  auto at = [&](int f, int c, int j) { return (static_cast<size_t>(f) * 3 + c) * nj + j; };

  std::vector<float> curve(nf), base(nf), offset(nf);
  std::vector<glm::quat> rotations(nf);
  std::vector<glm::vec3> motion(nf), line(nf);
  std::array<std::vector<float>, 3> joint_base, joint_offset;
  e.hinge_axis.assign(static_cast<size_t>(nj), glm::vec3(0.f));
  e.limit.assign(static_cast<size_t>(nj), std::numeric_limits<float>::infinity());
  for (int j = 0; j < nj; ++j) {
    const float weight = j < static_cast<int>(settings.joint_weights.size())
                             ? settings.joint_weights[j]
                             : 1.f;
    const bool moves = !skeleton.joints[j].end_site && weight != 0.f;
    auto store = [&](int c, std::span<const float> b, std::span<const float> o) {
      for (int f = 0; f < nf; ++f) {
        e.base[at(f, c, j)] = b[f] * kDegToRad;
        e.offset[at(f, c, j)] = o.empty() ? 0.f : o[f] * weight * kDegToRad;
      }
    };
    // The joint's motion about its median as rotation vectors (a hinge is found from it).
    for (int f = 0; f < nf; ++f) rotations[f] = clip.rotation(f, j);
    e.median[j] = median_rotation(rotations);
    glm::vec3 previous(0.f);
    for (int f = 0; f < nf; ++f) {
      previous = unwrapped_rotation_vector(e.median[j], rotations[f], previous);
      motion[f] = previous / kDegToRad;
    }
    const glm::vec3 axis = moves ? hinge_axis_of(motion, settings.hinge_tolerance) : glm::vec3(0.f);
    // Rotation vectors only: in Euler channels a turn about a hinge's axis (rarely an Euler
    // axis) moves extremes of its channels towards their median, which the paper's reading keeps.
    const bool hinge = glm::length(axis) > 0.5f && !euler;
    if (hinge) {
      // A hinge (in Euler channels too: it is sampled about its median, so it turns about its
      // axis alone): its angle about the axis exaggerated as a whole joint's turn (one scale for
      // both sides, the larger: a knee's short side towards straight is pushed as little as it
      // moves, not by C); what little it turns off the axis is kept as it is.
      e.hinge_axis[j] = axis;
      for (int f = 0; f < nf; ++f) line[f] = glm::dot(motion[f], axis) * axis;
      e.channels[j * 3] = exaggerate_joint(line, settings, clip.frame_time, joint_base, joint_offset);
      e.limit[j] = std::max(e.channels[j * 3].maximum, 1e-3f);
      for (int c = 0; c < 3; ++c) {
        for (int f = 0; f < nf; ++f) joint_base[c][f] += motion[f][c] - line[f][c];
        store(c, joint_base[c], joint_offset[c]);
      }
      continue;
    }
    if (e.space == RotationSpace::rotation_vectors) {
      if (!moves) {
        for (int c = 0; c < 3; ++c) {
          for (int f = 0; f < nf; ++f) curve[f] = motion[f][c];
          store(c, curve, {});
        }
      } else {
        e.channels[j * 3] = exaggerate_joint(motion, settings, clip.frame_time, joint_base, joint_offset);
        e.limit[j] = std::max(e.channels[j * 3].maximum, 1e-3f);
        for (int c = 0; c < 3; ++c) store(c, joint_base[c], joint_offset[c]);
      }
      continue;
    }
    // Euler channels: the joint's three curves, in degrees, eq. (1) on each.
    std::vector<std::array<float, 3>> param(nf);
    bool listed[3] = {true, true, true};
    {
      const JointChannels& jc = curves->layout[j];
      int axes[3] = {-1, -1, -1}, slot[3] = {-1, -1, -1}, n = 0;
      bool used[3] = {};
      for (int c = 0; c < jc.count; ++c)
        if (is_rotation(jc.channels[c])) {
          axes[n] = channel_axis(jc.channels[c]);
          used[axes[n]] = true;
          slot[n++] = c;
        }
      const int listed_count = n;
      for (int a = 0; a < 3 && n < 3; ++a)
        if (!used[a]) axes[n++] = a;
      e.axes[j] = {axes[0], axes[1], axes[2]};
      for (int r = 0; r < 3; ++r) listed[r] = r < listed_count;
      if (listed_count == 0) {
        // No rotation channels: the rest rotation, held, as Euler angles in the default order.
        const glm::dvec3 a =
            quat_to_euler(glm::dquat(skeleton.joints[j].rest_rotation), axes, glm::dvec3(0.0));
        for (int f = 0; f < nf; ++f)
          param[f] = {float(a.x) / kDegToRad, float(a.y) / kDegToRad, float(a.z) / kDegToRad};
      } else {
        const int first = curves->first_channel[j];
        for (int f = 0; f < nf; ++f)
          for (int r = 0; r < 3; ++r)
            param[f][r] = r < listed_count ? curves->value(f, first + slot[r]) : 0.f;
      }
    }
    for (int c = 0; c < 3; ++c) {
      for (int f = 0; f < nf; ++f) curve[f] = param[f][c];
      unwrap_degrees(curve);
      if (moves && listed[c]) {
        e.channels[j * 3 + c] = exaggerate_curve(curve, settings.mode, settings.extrema, base, offset,
                                                 clip.frame_time, settings.rebuild_tolerance);
        store(c, base, offset);
      } else {
        store(c, curve, {});
      }
    }
    if (moves) limit_total_turn(e, j);
  }

  e.median_soa.resize(static_cast<size_t>(nj) * 4);
  for (int j = 0; j < nj; ++j)
    for (int c = 0; c < 4; ++c) e.median_soa[static_cast<size_t>(c) * nj + j] = e.median[j][c];

  e.translation_base = clip.translations;
  e.scales = clip.scales;
  e.weight_count = clip.weight_count;
  e.weights = clip.weights;
  e.morph_tracks = clip.morph_tracks;
  if (settings.root_translation) {
    e.translation_offset.assign(e.translation_base.size(), glm::vec3(0.f));
    for (int j = moving_root(skeleton, clip); j >= 0;) {
      const float weight = j < static_cast<int>(settings.joint_weights.size())
                               ? settings.joint_weights[j]
                               : 1.f;
      for (int c = 0; c < 3; ++c) {
        for (int f = 0; f < nf; ++f) curve[f] = clip.translation(f, j)[c];
        const auto [lo, hi] = std::minmax_element(curve.begin(), curve.end());
        const float tolerance = settings.rebuild_tolerance * 0.01f * std::max(*hi - *lo, 1e-6f);
        e.channels.push_back(exaggerate_curve(curve, settings.mode, settings.extrema, base, offset,
                                              clip.frame_time, tolerance));
        for (int f = 0; f < nf; ++f) {
          e.translation_base[static_cast<size_t>(f) * nj + j][c] = base[f];
          e.translation_offset[static_cast<size_t>(f) * nj + j][c] = offset[f] * weight;
        }
      }
      break;
    }
  }
  return e;
}

namespace {
// exp of a rotation vector as a quaternion, branch-free for |r| <= 2π: cos(θ/2) and
// sin(θ/2)/θ are even, entire functions of θ, so truncated Taylor series in s = θ² (to θ^16,
// error below 2e-7 up to θ = 2π) need neither sqrt nor sin / cos and vectorise.
constexpr float kExpLimit = 4.f * std::numbers::pi_v<float> * std::numbers::pi_v<float>;
inline void exp_series(float s, float& cos_half, float& sinc_half) {
  // cos(θ/2) = Σ (-1)^n s^n / (4^n (2n)!),  sin(θ/2)/θ = Σ (-1)^n s^n / (2·4^n (2n+1)!)
  cos_half = 1.f + s * (-1.f / 8 + s * (1.f / 384 + s * (-1.f / 46080 + s * (1.f / 10321920 +
             s * (-1.f / 3715891200.f + s * (1.f / 1961990553600.f + s * (-1.f / 1428329123020800.f +
             s * (1.f / 1371195958099968000.f))))))));
  sinc_half = 0.5f + s * (-1.f / 48 + s * (1.f / 3840 + s * (-1.f / 645120 + s * (1.f / 185794560 +
              s * (-1.f / 81749606400.f + s * (1.f / 51011754393600.f + s * (-1.f / 42849873690624000.f +
              s * (1.f / 46620662575398912000.f))))))));
}
}  // namespace

void sample(const ExaggeratedClip& e, float coefficient, double time, Pose& out, Wrap wrap) {
  if (e.frame_count == 0) return;
  const KeyPosition k = key_position(e.frame_time, e.frame_count, time, wrap);
  const int nj = e.joint_count;
  const float a = k.alpha, C = coefficient;
  const float* b0 = &e.base[static_cast<size_t>(k.key) * 3 * nj];
  const float* b1 = &e.base[static_cast<size_t>(k.next) * 3 * nj];
  const float* o0 = &e.offset[static_cast<size_t>(k.key) * 3 * nj];
  const float* o1 = &e.offset[static_cast<size_t>(k.next) * 3 * nj];
  if (e.space == RotationSpace::rotation_vectors) {
    // Blocks of joints through stack scratch: straight-line loops over plain arrays that the
    // compiler turns into SIMD; then one interleaving pass into the quaternions.
    constexpr int kBlock = 64;
    const float* mx = e.median_soa.data();
    const float* my = mx + nj;
    const float* mz = my + nj;
    const float* mw = mz + nj;
    const float* limit = e.limit.size() == static_cast<size_t>(nj) ? e.limit.data() : nullptr;
    for (int start = 0; start < nj; start += kBlock) {
      const int n = std::min(kBlock, nj - start);
      alignas(64) float qx[kBlock], qy[kBlock], qz[kBlock], qw[kBlock], ss[kBlock];
      for (int i = 0; i < n; ++i) {
        const int j = start + i;
        const float Cj = limit ? std::clamp(coefficient, -limit[j], limit[j]) : coefficient;
        const float rx0 = b0[j] + Cj * o0[j], rx1 = b1[j] + Cj * o1[j];
        const float ry0 = b0[nj + j] + Cj * o0[nj + j], ry1 = b1[nj + j] + Cj * o1[nj + j];
        const float rz0 = b0[2 * nj + j] + Cj * o0[2 * nj + j], rz1 = b1[2 * nj + j] + Cj * o1[2 * nj + j];
        const float rx = rx0 + (rx1 - rx0) * a, ry = ry0 + (ry1 - ry0) * a, rz = rz0 + (rz1 - rz0) * a;
        const float s = rx * rx + ry * ry + rz * rz;
        float ch, sh;
        exp_series(s, ch, sh);
        const float ex = rx * sh, ey = ry * sh, ez = rz * sh, ew = ch;
        // median * exp(r)
        qw[i] = mw[j] * ew - mx[j] * ex - my[j] * ey - mz[j] * ez;
        qx[i] = mw[j] * ex + mx[j] * ew + my[j] * ez - mz[j] * ey;
        qy[i] = mw[j] * ey - mx[j] * ez + my[j] * ew + mz[j] * ex;
        qz[i] = mw[j] * ez + mx[j] * ey - my[j] * ex + mz[j] * ew;
        ss[i] = s;
      }
      for (int i = 0; i < n; ++i) {
        const int j = start + i;
        if (ss[i] > kExpLimit) {  // rare: beyond a full turn, take the exact path
          const float Cj = limit ? std::clamp(coefficient, -limit[j], limit[j]) : coefficient;
          const glm::vec3 r(b0[j] + Cj * o0[j] + ((b1[j] + Cj * o1[j]) - (b0[j] + Cj * o0[j])) * a,
                            b0[nj + j] + Cj * o0[nj + j] + ((b1[nj + j] + Cj * o1[nj + j]) - (b0[nj + j] + Cj * o0[nj + j])) * a,
                            b0[2 * nj + j] + Cj * o0[2 * nj + j] + ((b1[2 * nj + j] + Cj * o1[2 * nj + j]) - (b0[2 * nj + j] + Cj * o0[2 * nj + j])) * a);
          out.rotations[j] = e.median[j] * from_rotation_vector(r);
        } else {
          out.rotations[j] = glm::quat(qw[i], qx[i], qy[i], qz[i]);
        }
      }
    }
  } else {
    for (int j = 0; j < nj; ++j) {
      const float Cj = j < static_cast<int>(e.limit.size()) ? std::clamp(coefficient, -e.limit[j], e.limit[j]) : coefficient;
      float r[3];
      for (int c = 0; c < 3; ++c) {
        const size_t i = static_cast<size_t>(c) * nj + j;
        const float v0 = b0[i] + Cj * o0[i], v1 = b1[i] + Cj * o1[i];
        r[c] = v0 + (v1 - v0) * a;
      }
      out.rotations[j] = euler_to_quat_f(e.axes[j], r[0], r[1], r[2]);
    }
  }
  // Translations as flat float arrays (vec3 is three packed floats).
  const float* t0 = &e.translation_base[static_cast<size_t>(k.key) * nj].x;
  const float* t1 = &e.translation_base[static_cast<size_t>(k.next) * nj].x;
  float* t = &out.translations[0].x;
  const int n3 = 3 * nj;
  if (e.translation_offset.empty()) {
    for (int i = 0; i < n3; ++i) t[i] = t0[i] + (t1[i] - t0[i]) * a;
  } else {
    const float* u0 = &e.translation_offset[static_cast<size_t>(k.key) * nj].x;
    const float* u1 = &e.translation_offset[static_cast<size_t>(k.next) * nj].x;
    for (int i = 0; i < n3; ++i) {
      const float v0 = t0[i] + C * u0[i], v1 = t1[i] + C * u1[i];
      t[i] = v0 + (v1 - v0) * a;
    }
  }
  sample_scales_and_weights(e.scales, nj, e.weights, e.weight_count, k, out);
}

Clip bake(const ExaggeratedClip& e, float coefficient) {
  Clip clip;
  clip.frame_time = e.frame_time;
  clip.frame_count = e.frame_count;
  clip.joint_count = e.joint_count;
  clip.rotations.resize(static_cast<size_t>(e.frame_count) * e.joint_count);
  clip.translations.resize(clip.rotations.size());
  clip.scales = e.scales;  // one key per original frame, as they were
  clip.weight_count = e.weight_count;
  clip.weights = e.weights;
  clip.morph_tracks = e.morph_tracks;
  Pose pose;
  pose.rotations.resize(e.joint_count);
  pose.translations.resize(e.joint_count);
  for (int f = 0; f < e.frame_count; ++f) {
    sample(e, coefficient, f * e.frame_time, pose);
    std::copy(pose.rotations.begin(), pose.rotations.end(),
              clip.rotations.begin() + static_cast<std::ptrdiff_t>(f) * e.joint_count);
    std::copy(pose.translations.begin(), pose.translations.end(),
              clip.translations.begin() + static_cast<std::ptrdiff_t>(f) * e.joint_count);
  }
  return clip;
}

}  // namespace toonamp
