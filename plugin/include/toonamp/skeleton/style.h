#pragma once
// Style: the stylised walk (paper §3.3.3, "exaggerated feminine walk"). The exaggeration's
// minima and maxima modification, with the moves learned: a neutral and a stylised walk of the
// same skeleton are cut into foot cycles, and each rotation channel learns how far the stylised
// walk's cycle maximum lies from the neutral one's and how far its cycle minimum does. Applied
// to a clip, every peak of that channel moves by the first amount and every trough by the
// second, and the change between them is the monotone cubic through those moves (added to the
// curve, so in-between detail is kept and amount 0 gives the clip back exactly).

#include <span>
#include <vector>

#include "toonamp/export.h"
#include "toonamp/skeleton/channels.h"
#include "toonamp/skeleton/exaggerate.h"
#include "toonamp/skeleton/foot_lock.h"
#include "toonamp/status.h"

namespace toonamp TOONAMP_VISIBLE {

struct StyleCoefficients {
  // Per channel of the layout, in channel units (degrees): how far each peak (maximum) and
  // each trough (minimum) moves. A channel with no peaks or troughs in the clip it is applied
  // to moves by their mean, (maximum_shift + minimum_shift) / 2, at every frame.
  std::vector<float> maximum_shift;
  std::vector<float> minimum_shift;
  std::vector<char> learned;  // per channel: 1 for rotation channels that were learned
};

// Takes a skeleton, its clip and one leg; returns the frames where that foot lands (the first
// frame of each of its contacts): the boundaries of its walk cycles. Costs a foot-lock
// preparation.
std::vector<int> foot_cycles(const Skeleton& skeleton, const Clip& clip, const Limb& leg,
                             const FootLockSettings& settings = {});

// Takes the neutral and stylised channel curves (same layout) and the cycle boundaries of each
// (at least two boundaries: one whole cycle); writes the coefficients to `out`. For every
// rotation channel (unwrapped across ±180°) each whole cycle [b_i, b_i+1] gives its highest and
// lowest value; maximum_shift = mean cycle maximum(stylised) - mean cycle maximum(neutral), and
// minimum_shift likewise with the minima, both less the whole turns (360°) that bring the middles
// of the two swings closest. A joint with three rotation channels has its stylised walk read on
// whichever of its two Euler solutions, (x, y, z) or (x + 180, 180 - y, z + 180), lies nearest
// the neutral's (the walks' curves may sit on different Euler branches). Fails with kInvalidArgument when the layouts differ or
// a clip has no whole cycle; `out` is then unchanged. Costs O(frames * channels).
Status learn_style(const ChannelCurves& neutral, std::span<const int> neutral_cycles,
                   const ChannelCurves& stylised, std::span<const int> stylised_cycles,
                   StyleCoefficients& out);

// Takes a skeleton, a neutral and a stylised clip of it and the channel layout to learn in (one
// per joint); finds a leg (from the skeleton's shape, else by name), cuts both clips into
// cycles where that foot lands (foot_cycles) and learns the coefficients as above. Fails with
// kInvalidArgument, naming the clip and foot, when no leg is found or a foot lands fewer than
// twice; `out` is then unchanged. Costs two foot-lock preparations plus O(frames * channels).
Status learn_style(const Skeleton& skeleton, const Clip& neutral, const Clip& stylised,
                   const std::vector<JointChannels>& layout, StyleCoefficients& out);

// Takes one curve (degrees, unwrapped), a channel's two shifts, the extrema settings and the
// seconds between frames; writes to `offset` (the curve's length) the style's change per unit
// of amount: maximum_shift at each peak find_extrema gives, minimum_shift at each trough, the
// monotone cubic (interpolate_knots) between them; the end frames are knots too, their shift
// placed between the two by where their value lies between the mean trough and the mean peak.
// With no extreme the offset is the mean shift at every frame. Costs O(n); allocates the extrema.
void style_offset(std::span<const float> curve, float maximum_shift, float minimum_shift,
                  std::span<float> offset, const ExtremaSettings& extrema = {}, double frame_time = 1.0 / 30.0);

// Takes channel curves (same layout as the learning pair), the coefficients and an amount
// (0 = unchanged, 1 = the learned style); writes to `out` curves where every learned channel is
// x + amount * style_offset(x), written on the source's Euler branch (the offset is found on
// the unwrapped curve and added to the value as stored). Fails with kInvalidArgument when the
// coefficients were learned for another channel count; `out` is then unchanged. Costs
// O(frames * channels).
Status apply_style(const ChannelCurves& curves, const StyleCoefficients& style, ChannelCurves& out,
                   float amount = 1.f);

// The style with a live amount: takes the skeleton, the channel curves of the clip to style
// (same layout as the learning pair) and the coefficients; returns the clip prepared in its
// Euler channels with the style's offset per unit of amount, so that
// sample(prepared, amount, time, pose) gives apply_style(curves, style, amount)'s poses at any
// amount, changing every frame if wanted, without re-baking (as the exaggeration's C).
// bake(prepared, amount) gives the plain clip. Writes it to `out`; fails with kInvalidArgument
// when the coefficients or the curves' layout do not fit (then `out` is unchanged). Costs
// O(frames * channels); allocates.
Status prepare_style(const Skeleton& skeleton, const ChannelCurves& curves, const StyleCoefficients& style,
                     ExaggeratedClip& out);

}  // namespace toonamp
