// The C API's styles: a stylised walk learned from a neutral and a stylised clip of one skeleton
// (toonamp/skeleton/style.h's learn_style, in the layout style_layout gives), held behind an opaque
// handle so that the C ABI does not depend on how the learning is represented.
#include <string>

#include "skeletal_c.h"
#include "toonamp/skeleton/foot_lock.h"
#include "toonamp/skeleton/style.h"

using namespace toonamp;
using namespace toonamp::capi;

namespace {

bool below(const Skeleton& skeleton, int joint, int ancestor) {
  for (int j = skeleton.joints[std::size_t(joint)].parent; j >= 0; j = skeleton.joints[std::size_t(j)].parent)
    if (j == ancestor) return true;
  return false;
}

// A leg of the skeleton: all three joints -1 (to be found), or hip, knee and ankle each below the
// one before.
void check_leg(Check& c, const toonamp_leg& leg, const Skeleton& skeleton) {
  if (leg.hip == -1 && leg.knee == -1 && leg.ankle == -1) return;
  const long long last = static_cast<long long>(skeleton.joints.size()) - 1;
  c.integer(leg.hip, 0, last, "settings->leg.hip");
  c.integer(leg.knee, 0, last, "settings->leg.knee");
  c.integer(leg.ankle, 0, last, "settings->leg.ankle");
  if (!c.ok()) return;
  c.that(below(skeleton, leg.knee, leg.hip), TOONAMP_ERROR_INVALID_ARGUMENT,
         "settings->leg.knee = %d is not below settings->leg.hip = %d", int(leg.knee), int(leg.hip));
  c.that(below(skeleton, leg.ankle, leg.knee), TOONAMP_ERROR_INVALID_ARGUMENT,
         "settings->leg.ankle = %d is not below settings->leg.knee = %d", int(leg.ankle), int(leg.knee));
}

// Cycle starts given for a clip (`name`: "neutral" or "stylised"): none, or at least two frames of
// the clip in ascending order.
void check_cycles(Check& c, const char* name, const int32_t* cycles, std::size_t count, const Clip& clip) {
  if (!c.array(cycles, count, "settings->%s_cycles", name) || count == 0) return;
  c.that(count >= 2, TOONAMP_ERROR_INVALID_ARGUMENT,
         "settings->%s_cycle_count = %zu: give at least two cycle starts (one whole cycle), or none", name, count);
  for (std::size_t k = 0; k < count && c.ok(); ++k) {
    c.integer(cycles[k], 0, clip.frame_count - 1, "settings->%s_cycles[%zu]", name, k);
    if (k > 0)
      c.that(cycles[k] > cycles[k - 1], TOONAMP_ERROR_INVALID_ARGUMENT,
             "settings->%s_cycles[%zu] = %d does not come after settings->%s_cycles[%zu] = %d", name, k,
             int(cycles[k]), name, k - 1, int(cycles[k - 1]));
  }
}

// The frames where a clip's cycles start: those given, else where the leg's foot lands.
bool cycles_of(Check& c, const char* name, const int32_t* given, std::size_t count, const Skeleton& skeleton,
               const Clip& clip, const Limb& leg, std::vector<int>& out) {
  if (count > 0) {
    out.assign(given, given + count);
    return true;
  }
  out = foot_cycles(skeleton, clip, leg);
  return c.that(out.size() >= 2, TOONAMP_ERROR_INVALID_ARGUMENT,
                "the %s clip's foot (joint %d '%s') lands %zu times: finding its cycles needs two landings; "
                "give settings->%s_cycles",
                name, leg.end, skeleton.joints[std::size_t(leg.end)].name.c_str(), out.size(), name);
}

}  // namespace

extern "C" {

toonamp_result toonamp_style_learn(const toonamp_skeleton* skeleton, const toonamp_clip* neutral,
                                   const toonamp_clip* stylised, const toonamp_style_learn_settings* settings,
                                   toonamp_style** out) {
  static constexpr const char* fn = "toonamp_style_learn";
  return guarded(fn, [&] {
    Check c(fn);
    c.pointer(skeleton, "skeleton");
    c.pointer(neutral, "neutral");
    c.pointer(stylised, "stylised");
    c.pointer(out, "out");
    if (!c.ok()) return c.result();
    const Skeleton& sk = *skeleton->skeleton;
    const Clip& n = *neutral->clip;
    const Clip& s = *stylised->clip;
    const toonamp_style_learn_settings ls = settings ? *settings : toonamp_default_style_learn_settings();
    check_clip_fits(c, "neutral clip", sk, n);
    check_clip_fits(c, "stylised clip", sk, s);
    check_leg(c, ls.leg, sk);
    check_cycles(c, "neutral", ls.neutral_cycles, ls.neutral_cycle_count, n);
    check_cycles(c, "stylised", ls.stylised_cycles, ls.stylised_cycle_count, s);
    if (!c.ok()) return c.result();

    Limb leg{ls.leg.hip, ls.leg.knee, ls.leg.ankle};
    if ((ls.neutral_cycle_count == 0 || ls.stylised_cycle_count == 0) && leg.end < 0) {
      std::vector<Limb> legs = find_legs_from_topology(sk, &n);  // as the foot lock finds its legs
      if (legs.empty()) legs = find_legs(sk);
      if (!c.that(!legs.empty(), TOONAMP_ERROR_INVALID_ARGUMENT,
                  "no leg was found in the skeleton to mark the walk cycles: give settings->leg or the cycles"))
        return c.result();
      leg = legs.front();
    }
    std::vector<int> neutral_cycles, stylised_cycles;
    if (!cycles_of(c, "neutral", ls.neutral_cycles, ls.neutral_cycle_count, sk, n, leg, neutral_cycles) ||
        !cycles_of(c, "stylised", ls.stylised_cycles, ls.stylised_cycle_count, sk, s, leg, stylised_cycles))
      return c.result();

    auto learned = std::make_shared<LearnedStyle>();
    learned->style.layout = style_layout(sk);
    const ChannelCurves neutral_curves = to_channel_curves(sk, n, learned->style.layout);
    const ChannelCurves stylised_curves = to_channel_curves(sk, s, learned->style.layout);
    if (Status st = learn_style(neutral_curves, neutral_cycles, stylised_curves, stylised_cycles,
                                learned->style.coefficients);
        !st)
      return from_status(fn, st);
    learned->parents.reserve(sk.joints.size());
    for (const Joint& j : sk.joints) learned->parents.push_back(j.parent);
    *out = new toonamp_style{std::move(learned)};
    return TOONAMP_OK;
  });
}

void toonamp_style_destroy(toonamp_style* style) { delete style; }

toonamp_result toonamp_style_channel_count(const toonamp_style* style, size_t* count) {
  return value_out(__func__, style, "style", count, "count", [&] {
    std::size_t n = 0;
    for (char learned : style->learned->style.coefficients.learned) n += learned != 0;
    return n;
  });
}

toonamp_result toonamp_style_joint_count(const toonamp_style* style, size_t* count) {
  return value_out(__func__, style, "style", count, "count", [&] { return style->learned->parents.size(); });
}

}  // extern "C"
