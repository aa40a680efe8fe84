#pragma once
// Style: per-joint coefficients learned from a neutral / stylised pair of the same skeleton,
// aligned on foot cycles, then applied to another clip (paper §3.3.3 "exaggerated feminine
// walk"). Each rotation channel gets a gain (how much bigger the stylised swing
// is about its mean over a cycle) and a bias (how far its mean moves).

#include <span>
#include <vector>

#include "toonamp/export.h"
#include "toonamp/skeleton/channels.h"
#include "toonamp/skeleton/exaggerate.h"
#include "toonamp/skeleton/foot_lock.h"
#include "toonamp/status.h"

namespace toonamp TOONAMP_VISIBLE {

struct StyleCoefficients {
  std::vector<float> gain;  // per channel of the layout; 1 = unchanged swing
  std::vector<float> bias;  // per channel, in channel units (degrees)
  std::vector<char> learned;  // per channel: 1 for rotation channels that were fitted
};

// Takes a skeleton, its clip and one leg; returns the frames where that foot lands (the first
// frame of each of its contacts): the boundaries of its walk cycles. Costs a foot-lock
// preparation.
std::vector<int> foot_cycles(const Skeleton& skeleton, const Clip& clip, const Limb& leg,
                             const FootLockSettings& settings = {});

// Takes the neutral and stylised channel curves (same layout) and the cycle boundaries of each
// (at least two boundaries: one whole cycle); writes the coefficients to `out`. Each cycle is
// resampled to `phase_samples` points of phase, the cycles of a clip averaged, and for every
// rotation channel gain = swing(s) / swing(n) (standard deviations over the mean cycles, clamped
// to [0.2, 5]) and bias = mean(s) - mean(n). Fails with kInvalidArgument when the layouts differ
// or a clip has no whole cycle; `out` is then unchanged. Costs O(frames * channels).
Status learn_style(const ChannelCurves& neutral, std::span<const int> neutral_cycles,
                   const ChannelCurves& stylised, std::span<const int> stylised_cycles,
                   StyleCoefficients& out, int phase_samples = 64);

// Takes channel curves (same layout as the learning pair), the coefficients and an amount
// (0 = unchanged, 1 = the learned style); writes to `out` curves where every learned channel is
// x + amount * ((gain - 1) * (x - mean(x)) + bias). Fails with kInvalidArgument when the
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
