// Time warp: the back of the object lives a little in the past. This is the one place that looks
// at other amplifiers' switches, as the paper prescribes: it applies only when arcs, slow-in/out
// and squash & stretch are all on. It retimes the path arcs lays the line of action on
// (toonamp/amplifiers/time_warp.h).

#include "toonamp/amplifiers/time_warp.h"

#include <algorithm>
#include <cmath>

#include "../simd.h"

namespace toonamp::time_warp {

TOONAMP_HOT bool active(const TimeWarpSettings& settings, bool arcs, bool slow_in_out, bool squash_stretch) {
  return settings.enabled && arcs && slow_in_out && squash_stretch;
}

TOONAMP_HOT bool retime(const TimeWarpSettings& settings, float half_length, const CentrePath& path, Retiming& out) {
  const float lag = std::isfinite(settings.lag) ? std::clamp(settings.lag, 0.f, 1.f) : 0.f;
  if (lag == 0.f || !(half_length > 1e-6f) || !std::isfinite(half_length)) return false;
  // Δ(½) and Δ(1): how far back along the path the centre was half the lag and the whole lag ago.
  // A path only runs forward in time, so Δ(1) ≤ 0; Δ(½) is kept between a quarter and three
  // quarters of it, where the quadratic through them is monotone (a sudden stop keeps the warp
  // from bunching the front).
  float end = std::min(path.arc_at_time(-lag), 0.f);
  if (!std::isfinite(end)) return false;
  float mid = path.arc_at_time(-0.5f * lag);
  mid = std::isfinite(mid) ? std::clamp(mid, 0.75f * end, 0.25f * end) : 0.5f * end;
  // Around a sharp turn the object gathers itself: a line stretched back around a corner has too
  // few columns to turn smoothly (arcs would have to kink it or lay it wide of the path), so the
  // look back fades where the path bends within the object's reach: by the larger angle between
  // the path's direction at the centre and the chord from the centre to the front, or from the
  // warped back to the centre; in full up to 15°, none from 60° (paper Fig. 21b: sharp turns).
  const float straight = path.straightness(end - half_length, half_length);
  const float t = std::clamp((straight - 0.5f) / (0.9659258f - 0.5f), 0.f, 1.f);  // cos 60°, cos 15°
  const float keep = t * t * (3.f - 2.f * t);
  end *= keep, mid *= keep;
  out.front = half_length;
  out.inv_length = 0.5f / half_length;
  out.B = 4.f * mid - end;
  out.C = 2.f * end - 4.f * mid;
  return true;
}

TOONAMP_HOT void RetimedPath::along(int first, float step, std::span<glm::vec2> out) const {
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = path_.at_arc(retiming_(float(first + int(k)) * step));
}

}  // namespace toonamp::time_warp
