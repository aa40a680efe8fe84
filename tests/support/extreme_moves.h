#pragma once
// The paper mode's promise on Euler channels, measured (the tests decide what they assert): every
// local extreme of every rotation channel of a source, unwrapped, against the same frame of an
// exaggerated bake written on the source's branch; and the angle between two rotations.

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <glm/gtc/quaternion.hpp>

#include "toonamp/skeleton/channels.h"
#include "toonamp/skeleton/extrema.h"

namespace toonamp::test {

// The angle between two rotations, degrees (the shorter way; either may be unnormalised).
inline double degrees_between(const glm::quat& a, const glm::quat& b) {
  const double d = std::min(1.0, std::fabs(double(glm::dot(glm::normalize(a), glm::normalize(b)))));
  return glm::degrees(2.0 * std::acos(d));
}

// v moved by whole turns to lie within half a turn of `near` (degrees).
inline float near_copy(float v, float near) { return v - 360.f * std::round((v - near) / 360.f); }

// One local extreme of a source channel and where the exaggeration took it.
struct ExtremeMove {
  int joint = 0, channel = 0;  // channel: index into the joint's layout
  int frame = 0;
  float before = 0.f, after = 0.f, median = 0.f;  // degrees, unwrapped
  double move() const { return std::fabs(after - before); }
  // On the same side of the channel's median (or within half a degree of it), and of zero
  // unless it was within C of it: the paper's "no extreme changes sign".
  bool kept_side(float C) const {
    const bool side = (before - median) * (after - median) >= 0.f || std::fabs(before - median) < 0.5f;
    const bool sign = std::fabs(before) <= C || before * after > 0.f;
    return side && sign;
  }
};

// "JOINT CHANNEL frame F: before -> after (median M)", for a failure message.
inline std::string where(const ExtremeMove& m, const std::string& joint, std::string_view channel) {
  std::ostringstream o;
  o << joint << " " << channel << " frame " << m.frame << ": " << m.before << " -> " << m.after << " (median "
    << m.median << ")";
  return o.str();
}

// Every local extreme of every rotation channel of `source`, with `out` (the same layout) at it.
inline std::vector<ExtremeMove> extreme_moves(const ChannelCurves& source, const ChannelCurves& out) {
  std::vector<ExtremeMove> moves;
  std::vector<float> x(static_cast<size_t>(source.frame_count));
  for (int j = 0; j < static_cast<int>(source.layout.size()); ++j)
    for (int c = 0; c < source.layout[j].count; ++c) {
      if (!is_rotation(source.layout[j].channels[c])) continue;
      const int ch = source.first_channel[j] + c;
      for (int f = 0; f < source.frame_count; ++f) x[f] = source.value(f, ch);
      unwrap_degrees(x);
      std::vector<float> sorted = x;
      std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
      const float median = sorted[sorted.size() / 2];
      for (int e : find_extrema(x, {}, source.frame_time))
        moves.push_back({j, c, e, x[e], near_copy(out.value(e, ch), x[e]), median});
    }
  return moves;
}

}  // namespace toonamp::test
