// A Character's settings checked and their joints resolved, every failure naming its field.

#include <cmath>
#include <string>

#include "character/character_impl.h"

namespace toonamp::detail {

namespace {

// Field names are built only on failure, so a check that passes allocates nothing.
using Field = std::string;

Status invalid(const Field& field, const std::string& what) {
  return {StatusCode::kInvalidArgument, "CharacterSettings." + field + " " + what};
}

std::string number(float v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::string s = std::to_string(v);
  while (s.size() > 1 && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

// The value is finite and in [lo, hi]; `name()` gives the field's name.
template <class Name>
Status in_range(const Name& name, float v, float lo, float hi) {
  if (!std::isfinite(v)) return invalid(name(), "is not finite (" + number(v) + ")");
  if (v < lo || v > hi) return invalid(name(), "is " + number(v) + ", outside [" + number(lo) + ", " + number(hi) + "]");
  return {};
}

Status finite(const char* field, float v) {
  if (!std::isfinite(v)) return invalid(field, "is not finite (" + number(v) + ")");
  return {};
}

std::string joint_name(const Skeleton& s, int j) { return "'" + s.joints[j].name + "'"; }

Status resolve(const Skeleton& s, const JointRef& ref, const Field& field, int& out) {
  if (!ref.name.empty()) {
    out = s.find(ref.name);
    if (out < 0) return invalid(field, "names no joint of the skeleton ('" + ref.name + "')");
    return {};
  }
  if (ref.index < 0) return invalid(field, "names no joint (no name, no index)");
  if (ref.index >= s.size())
    return invalid(field, "is joint " + std::to_string(ref.index) + ", but the skeleton has " + std::to_string(s.size()));
  out = ref.index;
  return {};
}

int first_child(const Skeleton& s, int j) {
  for (int k = j + 1; k < s.size(); ++k)
    if (s.joints[k].parent == j) return k;
  return -1;
}

// A spring that the Character's fixed step would integrate into growing motion is refused,
// naming the largest frequency that is stable there (follow_through.h, max_stable_frequency).
Status unstable(const Field& field, const std::string& whose, float frequency, float damping, float step) {
  // Rounded down, so the number given is itself accepted.
  const double largest = std::floor(max_stable_frequency(damping, step) * 1000.0) / 1000.0;
  return invalid(field, "is " + number(frequency) + " Hz" + whose + ": at damping " + number(damping) +
                            " and the Character's step of " + number(step) +
                            " s that spring is unstable (its motion grows every step); the largest stable frequency "
                            "there is " + number(static_cast<float>(largest)) + " Hz (a shorter step allows more)");
}

std::string joint_ref(const JointRef& ref) {
  return ref.name.empty() ? "joint " + std::to_string(ref.index) : "'" + ref.name + "'";
}

// Frequency, damping, strength and teleport distance of chain c's spring, stable at `step`.
Status check_spring(size_t c, const SpringChain& chain, float step) {
  const ChainFollowThroughSettings& spring = chain.spring;
  const auto name = [c](const char* what) {
    return [c, what] { return "springs[" + std::to_string(c) + "].spring." + what; };
  };
  if (Status st = in_range(name("frequency"), spring.frequency, 1e-3f, 1e3f); !st) return st;
  if (Status st = in_range(name("damping"), spring.damping, 0.f, 1e3f); !st) return st;
  if (Status st = in_range(name("strength"), spring.strength, 0.f, 1.f); !st) return st;
  if (Status st = in_range(name("teleport_distance"), spring.teleport_distance, 1e-3f, 1e9f); !st) return st;
  if (stable_spring(spring.frequency, spring.damping, step)) return {};
  return unstable(name("frequency")(), " (the chain from " + joint_ref(chain.base) + ")", spring.frequency,
                  spring.damping, step);
}

Status check_squash(const BoneSquashSettings& b, float step) {
  const auto name = [](const char* what) { return [what] { return std::string("squash.") + what; }; };
  if (Status st = in_range(name("strength"), b.strength, 0.f, 1e3f); !st) return st;
  if (Status st = in_range(name("max_stretch"), b.max_stretch, 1.f, 1e3f); !st) return st;
  if (Status st = in_range(name("frequency"), b.frequency, 1e-3f, 1e3f); !st) return st;
  if (Status st = in_range(name("damping"), b.damping, 0.f, 1e3f); !st) return st;
  if (Status st = in_range(name("teleport_speed"), b.teleport_speed, 1e-3f, 1e9f); !st) return st;
  if (stable_spring(b.frequency, b.damping, step)) return {};
  return unstable("squash.frequency", " (the bone squash)", b.frequency, b.damping, step);
}

bool same_spring(const ChainFollowThroughSettings& a, const ChainFollowThroughSettings& b) {
  return a.frequency == b.frequency && a.damping == b.damping && a.strength == b.strength &&
         a.teleport_distance == b.teleport_distance;
}

bool same_squash_parameters(const BoneSquashSettings& a, const BoneSquashSettings& b) {
  return a.strength == b.strength && a.max_stretch == b.max_stretch && a.frequency == b.frequency &&
         a.damping == b.damping && a.teleport_speed == b.teleport_speed;
}

}  // namespace

Status check_numbers(const CharacterSettings& s) {
  if (Status st = finite("exaggerate", s.exaggerate); !st) return st;
  if (s.mode != ExaggerateMode::paper && s.mode != ExaggerateMode::detail_preserving)
    return invalid("mode", "is not paper or detail_preserving");
  if (Status st = finite("time_shift", s.time_shift); !st) return st;
  if (Status st = finite("cartoon_filter", s.cartoon_filter); !st) return st;
  if (Status st = finite("feet_together", s.feet_together); !st) return st;
  if (Status st = finite("style.amount", s.style.amount); !st) return st;
  if (s.wrap != Wrap::loop && s.wrap != Wrap::clamp) return invalid("wrap", "is not loop or clamp");
  if (Status st = finite("speed", s.speed); !st) return st;
  if (Status st = in_range([] { return std::string("step"); }, s.step, 1e-4f, 0.1f); !st) return st;
  if (s.max_substeps < 1 || s.max_substeps > 100000)
    return invalid("max_substeps", "is " + std::to_string(s.max_substeps) + ", outside [1, 100000]");
  for (size_t c = 0; c < s.springs.size(); ++c)
    if (Status st = check_spring(c, s.springs[c], s.step); !st) return st;
  if (!s.bone_squash.empty())
    if (Status st = check_squash(s.squash, s.step); !st) return st;
  return {};
}

Status check_style(const Skeleton& skeleton, const CharacterStyle& style) {
  const StyleCoefficients& c = style.coefficients;
  if (c.maximum_shift.empty() && c.minimum_shift.empty() && c.learned.empty()) return {};
  if (style.layout.size() != static_cast<size_t>(skeleton.size()))
    return invalid("style.layout", "has " + std::to_string(style.layout.size()) + " joints; the skeleton has " +
                                       std::to_string(skeleton.size()));
  size_t channels = 0;
  for (size_t j = 0; j < style.layout.size(); ++j) {
    const JointChannels& jc = style.layout[j];
    if (jc.count > 6) return invalid("style.layout[" + std::to_string(j) + "]", "lists " + std::to_string(jc.count) + " channels; a joint has at most 6");
    for (int k = 0; k < jc.count; ++k)
      if (jc.channels[k] > Channel::z_rotation)
        return invalid("style.layout[" + std::to_string(j) + "]", "lists a channel that is not a position or rotation");
    channels += jc.count;
  }
  if (c.maximum_shift.size() != channels || c.minimum_shift.size() != channels || c.learned.size() != channels)
    return invalid("style.coefficients", "have " + std::to_string(c.maximum_shift.size()) + " maximum shifts, " +
                                             std::to_string(c.minimum_shift.size()) + " minimum shifts and " + std::to_string(c.learned.size()) +
                                             " learned flags; the layout has " + std::to_string(channels) +
                                             " channels (learned for another layout?)");
  for (size_t k = 0; k < channels; ++k)
    if (!std::isfinite(c.maximum_shift[k]) || !std::isfinite(c.minimum_shift[k]))
      return invalid("style.coefficients", "channel " + std::to_string(k) + " has maximum shift " + number(c.maximum_shift[k]) +
                                               " and minimum shift " + number(c.minimum_shift[k]) + "; both must be finite");
  return {};
}

bool same_style(const CharacterStyle& a, const CharacterStyle& b) {
  return a.layout == b.layout && a.coefficients.maximum_shift == b.coefficients.maximum_shift &&
         a.coefficients.minimum_shift == b.coefficients.minimum_shift &&
         a.coefficients.learned == b.coefficients.learned;
}

Status check_settings(const Skeleton& skeleton, const CharacterSettings& s, ResolvedJoints* out) {
  if (Status st = check_numbers(s); !st) return st;
  if (Status st = check_style(skeleton, s.style); !st) return st;

  ResolvedJoints r;
  std::vector<char> turned(static_cast<size_t>(skeleton.size()), 0);
  for (size_t c = 0; c < s.springs.size(); ++c) {
    const std::string field = "springs[" + std::to_string(c) + "]";
    const SpringChain& chain = s.springs[c];
    int base = -1;
    if (Status st = resolve(skeleton, chain.base, field + ".base", base); !st) return st;
    if (skeleton.joints[base].parent < 0)
      return invalid(field + ".base", "is the root " + joint_name(skeleton, base) + "; a chain starts below a root");
    std::vector<int> joints;
    if (chain.tip.empty()) {
      for (int j = base; j >= 0; j = first_child(skeleton, j)) joints.push_back(j);
    } else {
      int tip = -1;
      if (Status st = resolve(skeleton, chain.tip, field + ".tip", tip); !st) return st;
      joints = chain_between(skeleton, base, tip);
      if (joints.empty())
        return invalid(field + ".tip", joint_name(skeleton, tip) + " is not below the base " + joint_name(skeleton, base));
    }
    if (joints.size() < 2)
      return invalid(field, "has one joint (" + joint_name(skeleton, base) + " has no child): a chain needs a bone");
    for (size_t i = 0; i + 1 < joints.size(); ++i) {
      if (turned[joints[i]])
        return invalid(field, "turns " + joint_name(skeleton, joints[i]) + ", which an earlier chain turns too");
      turned[joints[i]] = 1;
    }
    r.chains.push_back(std::move(joints));
  }

  std::vector<char> squashed(static_cast<size_t>(skeleton.size()), 0);
  for (size_t b = 0; b < s.bone_squash.size(); ++b) {
    const std::string field = "bone_squash[" + std::to_string(b) + "]";
    int j = -1;
    if (Status st = resolve(skeleton, s.bone_squash[b], field, j); !st) return st;
    const int child = first_child(skeleton, j);
    if (child < 0 || !(glm::length(skeleton.joints[child].rest_offset) > 1e-9f))
      return invalid(field, "is " + joint_name(skeleton, j) + ", which has no bone to squash (no child at a distance)");
    if (squashed[j]) return invalid(field, "repeats " + joint_name(skeleton, j));
    squashed[j] = 1;
    r.squash.push_back(j);
  }

  for (size_t l = 0; l < s.legs.size(); ++l) {
    const std::string field = "legs[" + std::to_string(l) + "]";
    Limb leg;
    if (Status st = resolve(skeleton, s.legs[l].hip, field + ".hip", leg.upper); !st) return st;
    if (Status st = resolve(skeleton, s.legs[l].knee, field + ".knee", leg.middle); !st) return st;
    if (Status st = resolve(skeleton, s.legs[l].ankle, field + ".ankle", leg.end); !st) return st;
    if (leg.middle == leg.upper || chain_between(skeleton, leg.upper, leg.middle).empty())
      return invalid(field + ".knee", joint_name(skeleton, leg.middle) + " is not below the hip " + joint_name(skeleton, leg.upper));
    if (leg.end == leg.middle || chain_between(skeleton, leg.middle, leg.end).empty())
      return invalid(field + ".ankle", joint_name(skeleton, leg.end) + " is not below the knee " + joint_name(skeleton, leg.middle));
    r.legs.push_back(leg);
  }
  if (out) *out = std::move(r);
  return {};
}

bool same_chains(const CharacterSettings& a, const CharacterSettings& b) {
  if (a.springs.size() != b.springs.size() || a.step != b.step) return false;
  for (size_t c = 0; c < a.springs.size(); ++c)
    if (!(a.springs[c].base == b.springs[c].base) || !(a.springs[c].tip == b.springs[c].tip)) return false;
  return true;
}

bool same_squash(const CharacterSettings& a, const CharacterSettings& b) {
  return a.bone_squash == b.bone_squash && a.step == b.step;
}

bool same_spring_parameters(const CharacterSettings& a, const CharacterSettings& b) {
  if (a.springs.size() != b.springs.size()) return false;
  for (size_t c = 0; c < a.springs.size(); ++c)
    if (!same_spring(a.springs[c].spring, b.springs[c].spring)) return false;
  return same_squash_parameters(a.squash, b.squash);
}

}  // namespace toonamp::detail
