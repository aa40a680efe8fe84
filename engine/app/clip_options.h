#pragma once
// The amplification options of `toonamp clip` and `toonamp bake` (AMPLIFY in the help): one table
// that the parser reads its ranges from and the help is written from, so the two cannot disagree.

#include <cstdint>
#include <cstdio>
#include <string>

#include "toonamp/scene/clip.h"

namespace toonamp::cli {

// The largest clip picture (--size). Each frame is drawn at twice the size before it is filtered
// down, so 3840x2160 already draws 7680x4320 pixels a frame (a GIF of it peaks at about 270 MB,
// 480x270 at about 110 MB); larger is refused up front rather than failing part way for want of
// memory.
inline constexpr std::uint32_t kMaxClipWidth = 3840, kMaxClipHeight = 2160;

struct AmplifyOption {
  const char* flag;
  const char* value;  // the value's name in the help; "" for a switch
  const char* text;   // what it does, in the help
  // A number's range and the setting it goes to (nullptr: not a plain number).
  float scene::ClipSettings::*number = nullptr;
  float lo = 0.f, hi = 0.f;
  const char* needs = nullptr;  // the option it does nothing without
  const char* unit = "";        // after the range's numbers in the help (" Hz")
};

inline constexpr AmplifyOption kAmplifyOptions[] = {
    {"--exaggerate", "C", "push the joint curves' extremes away from their median by C degrees (paper eq. 1)",
     &scene::ClipSettings::exaggerate, -scene::kMaxExaggerate, scene::kMaxExaggerate},
    {"--mode", "paper|detail",
     "rebuild the curves through the extremes (paper) or add the offset to the original, keeping its detail "
     "(default detail)"},
    {"--cartoon-filter", "A", "the cartoon animation filter x - A*LoG(x) after exaggeration; 0 is off",
     &scene::ClipSettings::cartoon_filter, -scene::kMaxCartoonFilter, scene::kMaxCartoonFilter},
    {"--time-shift", "S", "slow down (S > 0) or speed up (S < 0) near the root's extremes; 0 is off",
     &scene::ClipSettings::time_shift, -scene::kMaxTimeShift, scene::kMaxTimeShift},
    {"--foot-lock", "",
     "keep planted feet where they landed (two-bone IK); the legs are found by joint name or by the skeleton's "
     "shape"},
    {"--feet-together", "F", "move the planted feet F of the way to the walk's centre line",
     &scene::ClipSettings::feet_together, 0.f, 1.f, "--foot-lock"},
    {"--jump", "", "C also raises the root's apexes and deepens its landings (nothing at --exaggerate 0)"},
    {"--springs", "JOINTS",
     "spring chains (follow-through) starting at these joints, names separated by commas, each down to its "
     "chain's end (NAME:TIP: to joint TIP); they lag, overshoot and settle as the body moves"},
    {"--spring-stiffness", "HZ", "how quickly the springs catch up", &scene::ClipSettings::spring_stiffness,
     scene::kMinSpringStiffness, scene::kMaxSpringStiffness, "--springs", " Hz"},
    {"--spring-damping", "R", "the springs' damping ratio (below 1 they overshoot)",
     &scene::ClipSettings::spring_damping, 0.f, scene::kMaxSpringDamping, "--springs"},
    {"--bone-squash", "JOINTS",
     "these joints' bones (to their first child) stretch with their speed and squash when they stop, names "
     "separated by commas"},
    {"--squash-strength", "S", "stretch per bone length per second of speed", &scene::ClipSettings::squash_strength,
     0.f, scene::kMaxSquashStrength, "--bone-squash"},
};

// "LO to HI" as the help and the errors both write a range.
inline std::string range_text(float lo, float hi) {
  char text[64];
  std::snprintf(text, sizeof text, "%g to %g", double(lo), double(hi));
  return text;
}

}  // namespace toonamp::cli
