// The C structs' defaults and their conversions to and from the C++ settings: field for field,
// with no arithmetic, so a scene set up through C steps to the same bits as through C++.
#include <cmath>
#include <cstddef>

#include "c_api.h"

namespace toonamp::capi {
namespace {

// The limits and enumerators the header promises are the C++ API's.
static_assert(sizeof(toonamp_vec2) == sizeof(glm::vec2));
static_assert(TOONAMP_MAX_LATTICE_SIDE == kMaxLatticeSide);
static_assert(TOONAMP_MAX_REGION_HALF_WIDTH == kMaxRegionHalfWidth);
static_assert(TOONAMP_MAX_TRAILS == kMaxTrails);
static_assert(TOONAMP_MAX_TRAIL_LENGTH == kMaxTrailLength);
static_assert(int(TOONAMP_MOTION_NONE) == int(MotionKind::kNone) &&
              int(TOONAMP_MOTION_TRANSLATION) == int(MotionKind::kTranslation) &&
              int(TOONAMP_MOTION_ROTATION) == int(MotionKind::kRotation) &&
              int(TOONAMP_MOTION_DRIVEN) == int(MotionKind::kDriven));
static_assert(int(TOONAMP_NODE_PASSIVE) == int(NodeRole::kPassive) && int(TOONAMP_NODE_RIGID) == int(NodeRole::kRigid) &&
              int(TOONAMP_NODE_STATIONARY) == int(NodeRole::kStationary));

// Profile::bell()'s knots, by the same expression (a test holds them equal to it bit for bit),
// in static storage so the defaults need no allocation.
constexpr std::size_t kBellKnots = 9;
struct Bell {
  toonamp_profile_knot knots[kBellKnots];
  Bell() {
    constexpr int n = int(kBellKnots);
    for (int i = 0; i < n; ++i) {
      const float u = float(i) / float(n - 1);
      const float s = std::sin(3.14159265358979f * u);
      knots[i] = {u, i == 0 || i == n - 1 ? 0.f : s * s};
    }
  }
};

Profile to_cpp(const toonamp_profile& p) {
  Profile out;
  out.knots.reserve(p.knot_count);
  for (std::size_t k = 0; k < p.knot_count; ++k) out.knots.push_back({p.knots[k].u, p.knots[k].value});
  return out;
}

toonamp_profile to_c(const Profile& p, std::pmr::vector<toonamp_profile_knot>& storage) {
  storage.clear();
  for (const ProfileKnot& k : p.knots) storage.push_back({k.u, k.value});
  return {storage.data(), storage.size()};
}

}  // namespace

// --- C to C++ -----------------------------------------------------------------------------------

WorldSettings to_cpp(const toonamp_world_settings& s) {
  return {s.fixed_dt, s.max_substeps, s.teleport_distance, nullptr};
}

LatticeSettings to_cpp(const toonamp_lattice_settings& s) { return {s.resolution, s.cell_size, s.margin}; }

SolverSettings to_cpp(const toonamp_solver_settings& s) {
  return {s.region_half_width, s.damping, s.inversion_guard, s.max_speed};
}

Rigid2 to_cpp(const toonamp_rigid2& t) { return {t.angle, to_cpp(t.translation)}; }

Motion to_cpp(const toonamp_motion& m) {
  Motion out;
  out.kind = MotionKind(m.kind);
  if (m.kind == TOONAMP_MOTION_TRANSLATION) {
    out.translation.reserve(m.translation_count);
    for (std::size_t i = 0; i < m.translation_count; ++i)
      out.translation.push_back({m.translation[i].t, to_cpp(m.translation[i].position)});
  }
  if (m.kind == TOONAMP_MOTION_ROTATION) {
    out.rotation.reserve(m.rotation_count);
    for (std::size_t i = 0; i < m.rotation_count; ++i) out.rotation.push_back({m.rotation[i].t, m.rotation[i].angle});
    out.pivot = to_cpp(m.pivot);
  }
  out.period = m.period;
  return out;
}

AmplifierSettings to_cpp(const toonamp_amplifier_settings& a) {
  AmplifierSettings out;
  SlowInOutSettings& sio = out.slow_in_out;
  sio.enabled = a.slow_in_out.enabled;
  sio.profile = to_cpp(a.slow_in_out.profile);
  sio.min_speed = a.slow_in_out.min_speed;
  sio.slow_points.reserve(a.slow_in_out.slow_point_count);
  for (std::size_t k = 0; k < a.slow_in_out.slow_point_count; ++k) {
    const toonamp_slow_point& p = a.slow_in_out.slow_points[k];
    sio.slow_points.push_back({p.u, p.depth, p.width});
  }
  sio.control_point = a.slow_in_out.control_point;

  SquashStretchSettings& ss = out.squash_stretch;
  ss.enabled = a.squash_stretch.enabled;
  ss.strength = a.squash_stretch.strength;
  ss.profile = to_cpp(a.squash_stretch.profile);
  ss.driven_full_speed = a.squash_stretch.driven_full_speed;

  out.follow_through = {a.follow_through.enabled, a.follow_through.strength};
  out.arcs = {a.arcs.enabled, a.arcs.strength};
  out.secondary_motion = {a.secondary_motion.enabled};

  AnticipationSettings& an = out.anticipation;
  an.enabled = a.anticipation.enabled;
  an.strength = a.anticipation.strength;
  an.distance = a.anticipation.distance;
  an.angle = a.anticipation.angle;
  an.lead = a.anticipation.lead;
  an.pose.reserve(a.anticipation.pose_count);
  for (std::size_t k = 0; k < a.anticipation.pose_count; ++k) an.pose.push_back(to_cpp(a.anticipation.pose[k]));

  const toonamp_staging_settings& st = a.staging;
  out.staging = {st.enabled, st.threshold, st.density, st.length, st.width, st.jitter, st.seed};
  out.time_warp = {a.time_warp.enabled, a.time_warp.lag};
  const toonamp_impact_settings& im = a.impact;
  out.impact = {im.enabled, im.strength, im.full_speed, im.max_squash, im.recovery, im.wobble};
  return out;
}

ObjectDesc to_cpp(const toonamp_object_desc& d) {
  ObjectDesc out;
  out.strokes.resize(d.stroke_count);
  for (std::size_t s = 0; s < d.stroke_count; ++s) {
    const toonamp_stroke& in = d.strokes[s];
    Stroke& stroke = out.strokes[s];
    stroke.points.reserve(in.point_count);
    for (std::size_t i = 0; i < in.point_count; ++i)
      stroke.points.push_back({to_cpp(in.points[i].position), in.points[i].width});
    stroke.color = {in.color.r, in.color.g, in.color.b, in.color.a};
  }
  if (d.has_sprite)
    out.sprite = SpriteDesc{to_cpp(d.sprite.min), to_cpp(d.sprite.max), d.sprite.columns, d.sprite.rows};
  out.lattice = to_cpp(d.lattice);
  out.solver = to_cpp(d.solver);
  out.motion = to_cpp(d.motion);
  out.amplifiers = to_cpp(d.amplifiers);
  return out;
}

// --- C++ to C -----------------------------------------------------------------------------------

toonamp_world_settings to_c(const WorldSettings& s) {
  return {s.fixed_dt, s.max_substeps, s.teleport_distance, nullptr, nullptr, nullptr};
}

toonamp_lattice_settings to_c(const LatticeSettings& s) { return {s.resolution, s.cell_size, s.margin}; }

toonamp_solver_settings to_c(const SolverSettings& s) {
  return {s.region_half_width, s.damping, s.inversion_guard, s.max_speed};
}

namespace {
toonamp_follow_through_settings to_c(const FollowThroughSettings& s) { return {s.enabled, s.strength}; }
toonamp_arcs_settings to_c(const ArcsSettings& s) { return {s.enabled, s.strength}; }
toonamp_secondary_motion_settings to_c(const SecondaryMotionSettings& s) { return {s.enabled}; }
// The scalars; the pose is set by the caller.
toonamp_anticipation_settings to_c(const AnticipationSettings& s) {
  return {s.enabled, s.strength, s.distance, s.angle, s.lead, nullptr, 0};
}
toonamp_staging_settings to_c(const StagingSettings& s) {
  return {s.enabled, s.threshold, s.density, s.length, s.width, s.jitter, s.seed};
}
toonamp_time_warp_settings to_c(const TimeWarpSettings& s) { return {s.enabled, s.lag}; }
toonamp_impact_settings to_c(const ImpactSettings& s) {
  return {s.enabled, s.strength, s.full_speed, s.max_squash, s.recovery, s.wobble};
}
}  // namespace

void to_c(const AmplifierSettings& a, AmplifierArrays& arrays, toonamp_amplifier_settings& out) {
  // Fill the arrays first: if one allocation fails, `out` is left as it was. (In the arrays' own
  // memory, so the move below hands the buffers over.)
  AmplifierArrays fresh(arrays.get_allocator());
  const toonamp_profile slow_profile = to_c(a.slow_in_out.profile, fresh.slow_profile);
  const toonamp_profile squash_profile = to_c(a.squash_stretch.profile, fresh.squash_profile);
  for (const SlowPoint& p : a.slow_in_out.slow_points) fresh.slow_points.push_back({p.u, p.depth, p.width});
  for (glm::vec2 p : a.anticipation.pose) fresh.pose.push_back(to_c(p));
  arrays = std::move(fresh);  // a move: the pointers above stay valid

  toonamp_amplifier_settings c{};
  c.slow_in_out = {a.slow_in_out.enabled,
                   slow_profile,
                   a.slow_in_out.min_speed,
                   arrays.slow_points.data(),
                   arrays.slow_points.size(),
                   a.slow_in_out.control_point};
  c.squash_stretch = {a.squash_stretch.enabled, a.squash_stretch.strength, squash_profile,
                      a.squash_stretch.driven_full_speed};
  c.follow_through = to_c(a.follow_through);
  c.arcs = to_c(a.arcs);
  c.secondary_motion = to_c(a.secondary_motion);
  c.anticipation = to_c(a.anticipation);
  c.anticipation.pose = arrays.pose.data();
  c.anticipation.pose_count = arrays.pose.size();
  c.staging = to_c(a.staging);
  c.time_warp = to_c(a.time_warp);
  c.impact = to_c(a.impact);
  out = c;
}

}  // namespace toonamp::capi

using namespace toonamp;
using namespace toonamp::capi;

extern "C" {

toonamp_profile toonamp_profile_bell(void) {
  static const Bell bell;
  return {bell.knots, kBellKnots};
}

toonamp_world_settings toonamp_default_world_settings(void) { return to_c(WorldSettings{}); }

toonamp_stroke_point toonamp_default_stroke_point(void) {
  const StrokePoint p{};
  return {to_c(p.position), p.width};
}

toonamp_stroke toonamp_default_stroke(void) {
  const Color c{};
  return {nullptr, 0, {c.r, c.g, c.b, c.a}};
}

toonamp_sprite_desc toonamp_default_sprite_desc(void) {
  const SpriteDesc s{};
  return {to_c(s.min), to_c(s.max), s.columns, s.rows};
}

toonamp_lattice_settings toonamp_default_lattice_settings(void) { return to_c(LatticeSettings{}); }

toonamp_solver_settings toonamp_default_solver_settings(void) { return to_c(SolverSettings{}); }

toonamp_motion toonamp_default_motion(void) {
  const Motion m{};  // empty vectors: no allocation
  return {toonamp_motion_kind(m.kind), nullptr, 0, nullptr, 0, to_c(m.pivot), m.period};
}

// The two settings with a profile: the C++ structs would allocate their bell to be read, so
// their scalars are written out here (a test holds them equal to the C++ defaults).
toonamp_slow_in_out_settings toonamp_default_slow_in_out_settings(void) {
  return {false, toonamp_profile_bell(), 0.08f, nullptr, 0, 0.5f};
}

toonamp_squash_stretch_settings toonamp_default_squash_stretch_settings(void) {
  return {false, 0.35f, toonamp_profile_bell(), 900.f};
}

toonamp_follow_through_settings toonamp_default_follow_through_settings(void) {
  return to_c(FollowThroughSettings{});
}
toonamp_arcs_settings toonamp_default_arcs_settings(void) { return to_c(ArcsSettings{}); }
toonamp_secondary_motion_settings toonamp_default_secondary_motion_settings(void) {
  return to_c(SecondaryMotionSettings{});
}
toonamp_anticipation_settings toonamp_default_anticipation_settings(void) { return to_c(AnticipationSettings{}); }
toonamp_staging_settings toonamp_default_staging_settings(void) { return to_c(StagingSettings{}); }
toonamp_time_warp_settings toonamp_default_time_warp_settings(void) { return to_c(TimeWarpSettings{}); }
toonamp_impact_settings toonamp_default_impact_settings(void) { return to_c(ImpactSettings{}); }

toonamp_amplifier_settings toonamp_default_amplifier_settings(void) {
  return {toonamp_default_slow_in_out_settings(),  toonamp_default_squash_stretch_settings(),
          toonamp_default_follow_through_settings(), toonamp_default_arcs_settings(),
          toonamp_default_secondary_motion_settings(), toonamp_default_anticipation_settings(),
          toonamp_default_staging_settings(),       toonamp_default_time_warp_settings(),
          toonamp_default_impact_settings()};
}

toonamp_object_desc toonamp_default_object_desc(void) {
  return {nullptr,
          0,
          false,
          toonamp_default_sprite_desc(),
          toonamp_default_lattice_settings(),
          toonamp_default_solver_settings(),
          toonamp_default_motion(),
          toonamp_default_amplifier_settings()};
}

}  // extern "C"
