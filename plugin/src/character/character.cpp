// Character: the API, the clocks and the per-frame flow (toonamp/character.h). The per-frame
// flow reads: internal steps of the springs (each: the amplified pose of its time, in the world)
// -> the amplified pose at the frame's time -> the springs' change interpolated onto it ->
// forward kinematics.

#include "toonamp/character.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "character/character_impl.h"

namespace toonamp {

namespace {

Status invalid(const std::string& what) { return {StatusCode::kInvalidArgument, what}; }

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool finite(const glm::quat& q) { return std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z); }

Status check_placement(const char* call, const CharacterPlacement& p, detail::Rigid3& out) {
  if (!finite(p.position)) return invalid(std::string(call) + ": the position is not finite");
  if (!finite(p.rotation)) return invalid(std::string(call) + ": the rotation is not finite");
  const float length = glm::length(p.rotation);
  if (!(length > 1e-6f)) return invalid(std::string(call) + ": the rotation is zero (not a rotation)");
  out = {p.rotation / length, p.position};
  return {};
}

Status check_skeleton_and_clip(const std::string& call, const Skeleton& skeleton, const Clip& clip) {
  if (skeleton.size() == 0) return invalid(call + ": the skeleton has no joints");
  if (const Status st = validate(skeleton); !st) return invalid(call + ": skeleton: " + st.message());
  for (const Joint& j : skeleton.joints)
    if (!finite(j.rest_offset) || !finite(j.rest_rotation) || !finite(j.rest_scale))
      return invalid(call + ": skeleton: joint '" + j.name + "' has a rest transform that is not finite");
  if (const Status st = validate(skeleton, clip); !st)
    return invalid(call + ": the clip does not fit the skeleton: " + st.message());
  if (clip.frame_count < 2)
    return invalid(call + ": the clip has " + std::to_string(clip.frame_count) + " keys; it needs at least 2");
  if (!(clip.frame_time > 0.0) || !std::isfinite(clip.frame_time))
    return invalid(call + ": the clip's frame_time is " + std::to_string(clip.frame_time) +
                   "; it must be a positive number of seconds");
  return {};
}

// Takes an unwrapped clip time; returns the time in [0, duration] and (looping) which loop it is.
double wrap_time(double unwrapped, double duration, Wrap wrap, double& cycle) {
  if (wrap == Wrap::clamp || !(duration > 0.0)) {
    cycle = 0.0;
    return std::clamp(unwrapped, 0.0, std::max(duration, 0.0));
  }
  cycle = std::floor(unwrapped / duration);
  return std::clamp(unwrapped - cycle * duration, 0.0, duration);
}

detail::Rigid3 blend(const detail::Rigid3& a, const detail::Rigid3& b, float t) {
  return {glm::slerp(a.rotation, b.rotation, t), a.position + (b.position - a.position) * t};
}

// The game's placement in the roots' local transforms: the springs then simulate in the world.
void place_roots(const Skeleton& skeleton, const detail::Rigid3& placement, Pose& pose) {
  for (int j = 0; j < skeleton.size(); ++j)
    if (skeleton.joints[j].parent < 0) {
      pose.rotations[j] = glm::normalize(placement.rotation * pose.rotations[j]);
      pose.translations[j] = detail::apply(placement, pose.translations[j]);
    }
}

}  // namespace

void Character::Impl::advance(double frame_start) {
  if (rig.active()) {
    const double h = settings.step;
    const double duration = detail::amplified_duration(amplified);
    const Skeleton& skeleton = *amplified.skeleton;
    // The internal steps up to the clock (none ahead of it: the game's next placement is not
    // known yet); a longer hitch than max_substeps restarts the springs instead of replaying it.
    const long long target = static_cast<long long>(std::floor(clock / h));
    if (target - rig.steps > settings.max_substeps) {
      restart_springs();
      return;
    }
    const double frame = clock - frame_start;
    while (rig.steps < target) {
      ++rig.steps;
      const double at = static_cast<double>(rig.steps) * h;
      const float across = frame > 0.0 ? static_cast<float>(std::clamp((at - frame_start) / frame, 0.0, 1.0)) : 1.f;
      const detail::Rigid3 where = blend(previous_placement, placement, across);
      double cycle = 0.0;
      const double t = wrap_time(unwrapped_time(at), duration, settings.wrap, cycle);
      if (cycle != rig.cycle) {
        // Looping, the body jumps back from the clip's last pose to its first: move the springs
        // with it so they do not swing across the seam (a big jump of cycles restarts them).
        const double loops = cycle - rig.cycle;
        if (std::fabs(loops) <= 2.0) {
          amplified_pose(amplified, settings, duration, rig.seam_pose);
          forward_kinematics(skeleton, rig.seam_pose, rig.seam_world);
          const detail::Rigid3 end = detail::rigid_of(rig.seam_world[rig.seam_joint]);
          amplified_pose(amplified, settings, 0.0, rig.seam_pose);
          forward_kinematics(skeleton, rig.seam_pose, rig.seam_world);
          const detail::Rigid3 start = detail::rigid_of(rig.seam_world[rig.seam_joint]);
          const detail::Rigid3 forward = detail::compose(start, detail::inverse(end));  // model space, end -> start
          const detail::Rigid3 jump = loops > 0.0 ? forward : detail::inverse(forward);
          const detail::Rigid3 world = detail::compose(where, detail::compose(jump, detail::inverse(where)));
          for (double k = 0.0; k < std::fabs(loops); k += 1.0) detail::carry_springs(rig, world);
        } else {
          for (FollowThrough& ft : rig.chains) toonamp::reset(ft);
          toonamp::reset(rig.squash);
        }
        rig.cycle = cycle;
      }
      detail::amplified_pose(amplified, settings, t, rig.pose);
      place_roots(skeleton, where, rig.pose);
      detail::spring_step(skeleton, rig, static_cast<float>(h), rig.pose);
    }
  }
  write_outputs();
}

void Character::Impl::restart_springs() {
  detail::reset_springs(rig);
  if (rig.active()) {
    const double h = settings.step;
    rig.steps = static_cast<long long>(std::floor(clock / h));
    const double at = static_cast<double>(rig.steps) * h;
    const double t = wrap_time(unwrapped_time(at), detail::amplified_duration(amplified), settings.wrap, rig.cycle);
    detail::amplified_pose(amplified, settings, t, rig.pose);
    place_roots(*amplified.skeleton, placement, rig.pose);
    detail::spring_step(*amplified.skeleton, rig, 0.f, rig.pose);
  }
  write_outputs();
}

void Character::Impl::write_outputs() {
  double cycle = 0.0;
  time = wrap_time(unwrapped_time(clock), detail::amplified_duration(amplified), settings.wrap, cycle);
  detail::amplified_pose(amplified, settings, time, pose);
  if (rig.active()) {
    // Between the last two internal steps, as far as the clock is past the last: the springs
    // trail the frame by one internal step, the same at every frame rate.
    const double h = settings.step;
    const double last = static_cast<double>(rig.steps) * h;
    const float alpha = static_cast<float>(std::clamp((clock - last) / h, 0.0, 1.0));
    detail::apply_springs(rig, alpha, pose);
  }
  forward_kinematics(*amplified.skeleton, pose, model);
}

Character::Character() = default;
Character::~Character() = default;
Character::Character(Character&&) noexcept = default;
Character& Character::operator=(Character&&) noexcept = default;

Status Character::create(const Skeleton& skeleton, const Clip& clip, const CharacterSettings& settings, Character& out) {
  // Checked before copying: a failure costs no copy of the clip.
  if (Status st = check_skeleton_and_clip("Character::create", skeleton, clip); !st) return st;
  if (Status st = detail::check_settings(skeleton, settings, nullptr); !st) return st;
  return create(std::make_shared<const Skeleton>(skeleton), std::make_shared<const Clip>(clip), settings, out);
}

Status Character::create(std::shared_ptr<const Skeleton> skeleton, std::shared_ptr<const Clip> clip,
                         const CharacterSettings& settings, Character& out) {
  return create(std::move(skeleton), std::move(clip), nullptr, settings, out);
}

Status Character::create(std::shared_ptr<const Skeleton> skeleton, std::shared_ptr<const Clip> clip,
                         std::shared_ptr<const ChannelCurves> curves, const CharacterSettings& settings,
                         Character& out) {
  if (!skeleton) return invalid("Character::create: the skeleton is null");
  if (!clip) return invalid("Character::create: the clip is null");
  if (Status st = check_skeleton_and_clip("Character::create", *skeleton, *clip); !st) return st;
  detail::ResolvedJoints joints;
  if (Status st = detail::check_settings(*skeleton, settings, &joints); !st) return st;

  auto m = std::make_unique<Impl>();
  m->settings = settings;
  m->rig = detail::make_spring_rig(*skeleton, *clip, joints, settings);
  m->pose = rest_pose(*skeleton);
  size_weights(*clip, m->pose);
  m->model.resize(static_cast<size_t>(skeleton->size()));
  forward_kinematics(*skeleton, m->pose, m->model);
  m->inverse_rest.resize(m->model.size());
  for (size_t j = 0; j < m->model.size(); ++j) m->inverse_rest[j] = glm::inverse(m->model[j]);
  if (Status st = detail::prepare_amplified_clip(std::move(skeleton), std::move(clip), std::move(curves),
                                                std::move(joints.legs), settings,
                                                m->amplified);
      !st)
    return st;
  m->restart_springs();
  out.impl_ = std::move(m);
  return {};
}

Status Character::set_settings(const CharacterSettings& settings) {
  if (!impl_) return invalid("Character::set_settings: the character is empty (create it first)");
  Impl& m = *impl_;
  const Skeleton& skeleton = *m.amplified.skeleton;
  const bool same_chains = detail::same_chains(m.settings, settings);
  const bool same_squash = detail::same_squash(m.settings, settings);
  const bool same_legs = m.settings.legs == settings.legs;
  // Everything new is built first and committed only when all of it succeeded.
  detail::ResolvedJoints joints;
  bool resolved = false;
  if (same_chains && same_squash && same_legs) {
    if (Status st = detail::check_numbers(settings); !st) return st;
  } else {
    if (Status st = detail::check_settings(skeleton, settings, &joints); !st) return st;
    resolved = true;
  }
  const bool new_style = !detail::same_style(m.settings.style, settings.style);
  std::optional<ExaggeratedClip> style;
  if (new_style) {
    if (!resolved)
      if (Status st = detail::check_style(skeleton, settings.style); !st) return st;
    if (Status st = detail::prepare_character_style(skeleton, *m.amplified.clip, settings.style, style); !st) return st;
  }
  std::optional<TimeShift> shift;
  const float amount = std::clamp(settings.time_shift, -0.9f, 0.9f);
  const bool new_shift = amount != m.amplified.shift_amount;
  if (new_shift) shift = detail::prepare_shift(m.amplified, amount);
  std::optional<std::vector<Limb>> legs;
  std::optional<FootLock> lock;
  if (!same_legs) {
    legs = joints.legs.empty() ? detail::find_character_legs(skeleton, *m.amplified.clip) : joints.legs;
    lock = prepare_foot_lock(skeleton, *m.amplified.clip, *legs);
  }
  const bool new_parameters = !detail::same_spring_parameters(m.settings, settings);
  std::optional<detail::SpringRig> rig;
  if (!same_chains || !same_squash || (new_parameters && !detail::same_spring_groups(m.settings, settings))) {
    if (!resolved)
      if (Status st = detail::check_settings(skeleton, settings, &joints); !st) return st;
    rig = detail::make_spring_rig(skeleton, *m.amplified.clip, joints, settings);
  }

  // Commit. The clip's time stays where it is: a new speed, wrap or time shift re-anchors the
  // clip's time line there.
  if (settings.speed != m.settings.speed) {
    m.origin_time = m.unwrapped_time(m.clock);
    m.origin_clock = m.clock;
  }
  if (settings.wrap != m.settings.wrap || new_shift) {
    m.origin_time = m.time;
    m.origin_clock = m.clock;
    m.rig.cycle = 0.0;
  }
  m.settings = settings;
  if (new_shift) {
    m.amplified.shift = std::move(shift);
    m.amplified.shift_amount = m.amplified.shift ? amount : 0.f;
  }
  if (new_style) m.amplified.style = std::move(style);
  if (legs) {
    m.amplified.legs = std::move(*legs);
    m.amplified.lock = std::move(*lock);
  }
  m.amplified.lock.settings.feet_together = std::clamp(settings.feet_together, 0.f, 1.f);  // read at apply time
  if (rig) {
    m.rig = std::move(*rig);
    m.restart_springs();
  } else if (new_parameters) {
    detail::set_spring_parameters(m.rig, settings);
  }
  return {};
}

Status Character::set_clip(const Clip& clip) {
  if (!impl_) return invalid("Character::set_clip: the character is empty (create it first)");
  // Checked before copying: a failure costs no copy of the clip.
  if (Status st = check_skeleton_and_clip("Character::set_clip", *impl_->amplified.skeleton, clip); !st) return st;
  return set_clip(std::make_shared<const Clip>(clip));
}

Status Character::set_clip(std::shared_ptr<const Clip> clip) {
  if (!impl_) return invalid("Character::set_clip: the character is empty (create it first)");
  if (!clip) return invalid("Character::set_clip: the clip is null");
  Impl& m = *impl_;
  std::shared_ptr<const Skeleton> skeleton = m.amplified.skeleton;
  if (Status st = check_skeleton_and_clip("Character::set_clip", *skeleton, *clip); !st) return st;
  detail::ResolvedJoints joints;
  if (Status st = detail::check_settings(*skeleton, m.settings, &joints); !st) return st;
  // Everything new is built first and committed only when all of it succeeded.
  detail::AmplifiedClip amplified;
  if (Status st = detail::prepare_amplified_clip(skeleton, clip, nullptr, std::move(joints.legs), m.settings, amplified);
      !st)
    return st;
  Pose pose = rest_pose(*skeleton);
  size_weights(*clip, pose);
  const int moving = moving_root(*skeleton, *clip);

  m.amplified = std::move(amplified);
  m.pose = std::move(pose);
  m.rig.seam_joint = moving >= 0 ? moving : 0;
  // The new clip starts now: its time line goes through (clock, 0), in the first loop.
  m.origin_clock = m.clock;
  m.origin_time = 0.0;
  m.rig.cycle = 0.0;
  m.write_outputs();
  return {};
}

Status Character::set_placement(const CharacterPlacement& placement) {
  if (!impl_) return invalid("Character::set_placement: the character is empty (create it first)");
  detail::Rigid3 r;
  if (Status st = check_placement("Character::set_placement", placement, r); !st) return st;
  impl_->placement = r;
  impl_->placement_out = {r.position, r.rotation};
  return {};
}

Status Character::teleport(const CharacterPlacement& placement) {
  if (!impl_) return invalid("Character::teleport: the character is empty (create it first)");
  detail::Rigid3 r;
  if (Status st = check_placement("Character::teleport", placement, r); !st) return st;
  Impl& m = *impl_;
  // Everything moves by the jump from the current placement: the springs' state, and the
  // placement of the last step, so a movement set for this frame still swings them.
  const detail::Rigid3 jump = detail::compose(r, detail::inverse(m.placement));
  detail::carry_springs(m.rig, jump);
  m.previous_placement = detail::compose(jump, m.previous_placement);
  m.placement = r;
  m.placement_out = {r.position, r.rotation};
  return {};
}

void Character::reset() {
  if (!impl_) return;
  Impl& m = *impl_;
  m.clock = m.origin_clock = m.origin_time = 0.0;
  m.previous_placement = m.placement;
  m.restart_springs();
}

void Character::step(float dt) {
  if (!impl_) return;
  Impl& m = *impl_;
  const double frame_start = m.clock;
  if (dt > 0.f && std::isfinite(dt)) m.clock += dt;
  m.advance(frame_start);
  m.previous_placement = m.placement;
}

const Pose& Character::local_pose() const {
  static const Pose empty;
  return impl_ ? impl_->pose : empty;
}

std::span<const glm::mat4> Character::model_matrices() const {
  if (!impl_) return {};
  return impl_->model;
}

Status Character::skinning_palette(const SkinBinding& binding, std::span<glm::mat4> out) const {
  if (!impl_) return invalid("Character::skinning_palette: the character is empty (create it first)");
  if (binding.joints.size() != binding.inverse_bind.size())
    return invalid("Character::skinning_palette: the binding has " + std::to_string(binding.joints.size()) + " joints and " +
                   std::to_string(binding.inverse_bind.size()) + " inverse bind matrices");
  if (out.size() < binding.joints.size())
    return invalid("Character::skinning_palette: the output has room for " + std::to_string(out.size()) +
                   " matrices; the binding needs " + std::to_string(binding.joints.size()));
  const int joints = static_cast<int>(impl_->model.size());
  for (size_t k = 0; k < binding.joints.size(); ++k)
    if (binding.joints[k] < 0 || binding.joints[k] >= joints)
      return invalid("Character::skinning_palette: binding joint " + std::to_string(k) + " is " +
                     std::to_string(binding.joints[k]) + ", outside the skeleton's " + std::to_string(joints) + " joints");
  skin_matrices(impl_->model, binding, out.first(binding.joints.size()));
  return {};
}

Status Character::skinning_palette(std::span<glm::mat4> out) const {
  if (!impl_) return invalid("Character::skinning_palette: the character is empty (create it first)");
  const std::vector<glm::mat4>& model = impl_->model;
  if (out.size() < model.size())
    return invalid("Character::skinning_palette: the output has room for " + std::to_string(out.size()) +
                   " matrices; the skeleton has " + std::to_string(model.size()) + " joints");
  for (size_t j = 0; j < model.size(); ++j) out[j] = model[j] * impl_->inverse_rest[j];
  return {};
}

double Character::time() const { return impl_ ? impl_->time : 0.0; }
double Character::duration() const { return impl_ ? detail::amplified_duration(impl_->amplified) : 0.0; }

const CharacterPlacement& Character::placement() const {
  static const CharacterPlacement origin;
  return impl_ ? impl_->placement_out : origin;
}

const CharacterSettings& Character::settings() const {
  static const CharacterSettings defaults;
  return impl_ ? impl_->settings : defaults;
}

void Character::amplified_pose_at(double time, Pose& out) {
  if (impl_) detail::amplified_pose(impl_->amplified, impl_->settings, time, out);
}

void Character::original_pose_at(double time, Pose& out) const {
  if (impl_) sample(*impl_->amplified.clip, std::clamp(time, 0.0, impl_->amplified.clip->duration()), out);
}

std::span<const Limb> Character::legs() const {
  if (!impl_) return {};
  return impl_->amplified.legs;
}

bool Character::can_jump() const { return impl_ && impl_->amplified.jump[1].root >= 0; }

const std::vector<int>& Character::time_shift_extremes() const {
  static const std::vector<int> none;
  return impl_ ? impl_->amplified.extremes : none;
}

const Skeleton& Character::skeleton() const {
  static const Skeleton empty;
  return impl_ ? *impl_->amplified.skeleton : empty;
}

const Clip& Character::clip() const {
  static const Clip empty;
  return impl_ ? *impl_->amplified.clip : empty;
}

}  // namespace toonamp
