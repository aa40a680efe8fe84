// The Character's prepared clip: every stage built once, posed at any time with live settings.

#include <algorithm>
#include <cmath>

#include "character/character_impl.h"
#include "toonamp/skeleton/cartoon_filter.h"

namespace toonamp::detail {

namespace {
int mode_index(ExaggerateMode mode) { return mode == ExaggerateMode::paper ? 0 : 1; }
constexpr float kMaxTimeShift = 0.9f;  // TimeShiftSettings' own clamp
}  // namespace

std::vector<Limb> find_character_legs(const Skeleton& skeleton, const Clip& clip) {
  // The shape first: names can count two joints of one leg as feet (a fox's two foot bones).
  std::vector<Limb> legs = find_legs_from_topology(skeleton, &clip);
  if (legs.empty()) legs = find_legs(skeleton);
  return legs;
}

namespace {
// The clip's Euler channels for paper mode: its own curves where they fit it, else the clip read
// in the usual layout (three Z X Y rotation channels on every joint but an End Site).
ChannelCurves paper_curves(const Skeleton& skeleton, const Clip& clip, const ChannelCurves* curves) {
  if (curves && static_cast<int>(curves->layout.size()) == skeleton.size() && curves->frame_count == clip.frame_count)
    return *curves;
  std::vector<JointChannels> layout;
  for (const Joint& j : skeleton.joints) layout.push_back(j.end_site ? JointChannels{} : joint_channels());
  return to_channel_curves(skeleton, clip, layout);
}
}  // namespace

Status prepare_amplified_clip(std::shared_ptr<const Skeleton> skeleton_ptr, std::shared_ptr<const Clip> clip_ptr,
                              std::shared_ptr<const ChannelCurves> curves, std::vector<Limb> legs, const CharacterSettings& settings, AmplifiedClip& out) {
  AmplifiedClip a;
  a.skeleton = std::move(skeleton_ptr);
  a.clip = std::move(clip_ptr);
  a.curves = std::move(curves);
  const Skeleton& skeleton = *a.skeleton;
  const Clip& clip = *a.clip;
  // Paper mode is the paper's reading, eq. (1) on the Euler channels an animator keys (the
  // source's own, so its branch and numbers); detail mode works on rotation vectors.
  const ChannelCurves channels = paper_curves(skeleton, clip, a.curves.get());
  for (ExaggerateMode mode : {ExaggerateMode::paper, ExaggerateMode::detail_preserving}) {
    ExaggerateSettings es;
    es.mode = mode;
    if (mode == ExaggerateMode::paper) es.space = RotationSpace::euler_channels;
    a.exaggerated[mode_index(mode)] = prepare_exaggeration(skeleton, clip, &channels, es);
    JumpSettings js;
    js.mode = mode;
    a.jump[mode_index(mode)] = prepare_jump(skeleton, clip, js);
  }
  a.cartoon = prepare_cartoon_filter(skeleton, clip);
  // C in degrees to apex lift in file units: C = 90 lifts the highest apex by the root's height.
  a.jump_units_per_degree = std::max(std::abs(a.jump[1].height.median), 1e-3f) / 90.f;
  a.legs = legs.empty() ? find_character_legs(skeleton, clip) : std::move(legs);
  a.lock = prepare_foot_lock(skeleton, clip, a.legs);
  a.lock.settings.feet_together = std::clamp(settings.feet_together, 0.f, 1.f);
  a.lock_state = make_foot_lock_state(skeleton);
  for (const Joint& j : skeleton.joints) a.rest_scales.push_back(j.rest_scale);
  a.original = rest_pose(skeleton);
  a.filtered = a.original;
  // The extremes the time shift centres on: from a table at any amount (they do not depend on it).
  a.extremes = prepare_time_shift(skeleton, clip, {}).extremes;
  if (Status st = prepare_character_style(skeleton, clip, settings.style, a.style); !st) return st;
  a.shift = prepare_shift(a, settings.time_shift);
  a.shift_amount = a.shift ? std::clamp(settings.time_shift, -kMaxTimeShift, kMaxTimeShift) : 0.f;
  out = std::move(a);
  return {};
}

std::optional<TimeShift> prepare_shift(const AmplifiedClip& a, float amount) {
  if (amount == 0.f) return std::nullopt;
  TimeShiftSettings ts;
  ts.amount = std::clamp(amount, -kMaxTimeShift, kMaxTimeShift);
  return prepare_time_shift(*a.skeleton, *a.clip, ts);
}

Status prepare_character_style(const Skeleton& skeleton, const Clip& clip, const CharacterStyle& style,
                               std::optional<ExaggeratedClip>& out) {
  if (style.coefficients.maximum_shift.empty()) {
    out.reset();
    return {};
  }
  ExaggeratedClip prepared;
  if (Status st = prepare_style(skeleton, to_channel_curves(skeleton, clip, style.layout), style.coefficients, prepared); !st)
    return st;
  out = std::move(prepared);
  return {};
}

double amplified_duration(const AmplifiedClip& a) { return a.shift ? a.shift->duration : a.clip->duration(); }

void amplified_pose(AmplifiedClip& a, const CharacterSettings& settings, double time, Pose& pose) {
  const double t = std::clamp(time, 0.0, amplified_duration(a));
  const double s = a.shift ? source_time(*a.shift, t) : t;
  const int mode = mode_index(settings.mode);
  // A clip without scales samples none: start from the rest scales, not from whatever an earlier
  // bone squash left in the pose.
  if (a.clip->scales.empty() && pose.scales.size() == a.rest_scales.size())
    std::copy(a.rest_scales.begin(), a.rest_scales.end(), pose.scales.begin());
  sample(a.exaggerated[mode], settings.exaggerate, s, pose);
  const JumpExaggeration& jump = a.jump[mode];
  if (settings.jump && jump.root >= 0) apply_jump(jump, settings.exaggerate * a.jump_units_per_degree, s, pose);
  if (a.style && settings.style.amount != 0.f) {
    // The style's turn of each joint from the clip, both read in the style's own channels (so
    // their rounding cancels), layered on the exaggerated pose: C and the amount stay separate.
    sample(*a.style, 0.f, s, a.original);
    sample(*a.style, settings.style.amount, s, a.filtered);
    for (int j = 0; j < pose.size(); ++j)
      pose.rotations[j] = glm::normalize(pose.rotations[j] * (glm::inverse(a.original.rotations[j]) * a.filtered.rotations[j]));
  }
  if (settings.cartoon_filter != 0.f) {
    // The filter's anticipation and follow-through of the original motion, layered on the
    // exaggerated pose as a change per joint: each handle keeps doing one thing.
    sample(a.cartoon, 0.f, s, a.original);
    sample(a.cartoon, settings.cartoon_filter, s, a.filtered);
    for (int j = 0; j < pose.size(); ++j) {
      pose.rotations[j] = glm::normalize(pose.rotations[j] * (glm::inverse(a.original.rotations[j]) * a.filtered.rotations[j]));
      pose.translations[j] += a.filtered.translations[j] - a.original.translations[j];
    }
  }
  if (settings.foot_lock && !a.legs.empty()) apply_foot_lock(*a.skeleton, a.lock, s, pose, a.lock_state);
}

}  // namespace toonamp::detail
