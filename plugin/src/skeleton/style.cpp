// Style transfer by per-channel gain and bias learned on aligned foot cycles (paper §3.3.3).

#include "toonamp/skeleton/style.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "toonamp/skeleton/extrema.h"

namespace toonamp {

namespace {

Status invalid(std::string what) { return {StatusCode::kInvalidArgument, std::move(what)}; }

// The curves' arrays agree with their layout (what the per-channel loops index).
Status fits(const ChannelCurves& c, const std::string& what) {
  int channels = 0;
  for (const JointChannels& jc : c.layout) channels += jc.count;
  if (c.first_channel.size() != c.layout.size() || c.channel_count != channels || c.frame_count < 0 ||
      c.values.size() != static_cast<size_t>(c.frame_count) * static_cast<size_t>(c.channel_count))
    return invalid(what + "'s channel curves do not match their layout (set_layout sizes them)");
  return {};
}

// The coefficients were learned for the curves' channels.
Status fits(const ChannelCurves& c, const StyleCoefficients& style, const char* call) {
  if (Status st = fits(c, std::string(call) + ": the clip"); !st) return st;
  const size_t n = static_cast<size_t>(c.channel_count);
  if (style.gain.size() != n || style.bias.size() != n || style.learned.size() != n)
    return invalid(std::string(call) + ": the coefficients have " + std::to_string(style.gain.size()) +
                   " channels; the clip has " + std::to_string(n) + " (learned for another channel layout)");
  return {};
}

double mean_of(const std::vector<float>& x) {
  double sum = 0.0;
  for (float v : x) sum += v;
  return sum / double(std::max<size_t>(1, x.size()));
}

// The channel's curve, unwrapped if it is a rotation.
std::vector<float> channel_curve(const ChannelCurves& c, int channel, bool rotation) {
  std::vector<float> x(static_cast<size_t>(c.frame_count));
  for (int f = 0; f < c.frame_count; ++f) x[f] = c.value(f, channel);
  if (rotation) unwrap_degrees(x);
  return x;
}

std::vector<bool> rotation_channels(const ChannelCurves& c) {
  std::vector<bool> r(static_cast<size_t>(c.channel_count), false);
  for (size_t j = 0; j < c.layout.size(); ++j)
    for (int k = 0; k < c.layout[j].count; ++k)
      r[c.first_channel[j] + k] = is_rotation(c.layout[j].channels[k]);
  return r;
}

// Mean cycle: every cycle [b_i, b_{i+1}] resampled to `samples` phases, then averaged.
std::vector<double> mean_cycle(const std::vector<float>& x, std::span<const int> bounds, int samples) {
  std::vector<double> out(static_cast<size_t>(samples), 0.0);
  int cycles = 0;
  for (size_t i = 0; i + 1 < bounds.size(); ++i) {
    const int a = bounds[i], b = bounds[i + 1];
    if (b <= a || a < 0 || b >= static_cast<int>(x.size())) continue;
    for (int s = 0; s < samples; ++s) {
      const double t = a + (b - a) * (s / static_cast<double>(samples));
      const int k = static_cast<int>(t);
      const double u = t - k;
      out[s] += x[k] * (1.0 - u) + x[std::min(k + 1, b)] * u;
    }
    ++cycles;
  }
  if (cycles > 0)
    for (double& v : out) v /= cycles;
  return out;
}
}  // namespace

std::vector<int> foot_cycles(const Skeleton& skeleton, const Clip& clip, const Limb& leg,
                             const FootLockSettings& settings) {
  const Limb legs[1] = {leg};
  const FootLock lock = prepare_foot_lock(skeleton, clip, legs, settings);
  std::vector<int> starts;
  if (!lock.feet.empty())
    for (const Contact& c : lock.feet[0].contacts) starts.push_back(c.first);
  return starts;
}

Status learn_style(const ChannelCurves& neutral, std::span<const int> neutral_cycles,
                   const ChannelCurves& stylised, std::span<const int> stylised_cycles, StyleCoefficients& out,
                   int phase_samples) {
  if (neutral.layout != stylised.layout)
    return invalid("learn_style: the neutral and stylised clips have different channel layouts");
  for (const auto& [name, cycles] : {std::pair{"neutral", neutral_cycles}, std::pair{"stylised", stylised_cycles}})
    if (cycles.size() < 2)
      return invalid(std::string("learn_style: the ") + name + " clip has " + std::to_string(cycles.size()) +
                     " cycle boundaries; it needs at least two (one whole foot cycle)");
  if (Status st = fits(neutral, "learn_style: the neutral clip"); !st) return st;
  if (Status st = fits(stylised, "learn_style: the stylised clip"); !st) return st;
  phase_samples = std::max(phase_samples, 8);
  StyleCoefficients s;
  const int n = neutral.channel_count;
  s.gain.assign(static_cast<size_t>(n), 1.f);
  s.bias.assign(static_cast<size_t>(n), 0.f);
  s.learned.assign(static_cast<size_t>(n), 0);
  const std::vector<bool> rotation = rotation_channels(neutral);
  for (int ch = 0; ch < n; ++ch) {
    if (!rotation[ch]) continue;
    const std::vector<double> a = mean_cycle(channel_curve(neutral, ch, true), neutral_cycles, phase_samples);
    const std::vector<double> b = mean_cycle(channel_curve(stylised, ch, true), stylised_cycles, phase_samples);
    double ma = 0.0, mb = 0.0;
    for (int i = 0; i < phase_samples; ++i) {
      ma += a[i];
      mb += b[i];
    }
    ma /= phase_samples;
    mb /= phase_samples;
    double va = 0.0, vb = 0.0;
    for (int i = 0; i < phase_samples; ++i) {
      va += (a[i] - ma) * (a[i] - ma);
      vb += (b[i] - mb) * (b[i] - mb);
    }
    // The gain is the ratio of the swings (the paper's "difference in amplitudes"), which does
    // not care if a joint peaks a little earlier or later in the stylised cycle. A channel that
    // does not swing in the neutral walk cannot be scaled: gain 1, bias only.
    const double gain = va > 1e-6 * phase_samples ? std::clamp(std::sqrt(vb / va), 0.2, 5.0) : 1.0;
    s.gain[ch] = static_cast<float>(gain);
    s.bias[ch] = static_cast<float>(mb - ma);
    s.learned[ch] = 1;
  }
  out = std::move(s);
  return {};
}

Status apply_style(const ChannelCurves& curves, const StyleCoefficients& style, ChannelCurves& styled, float amount) {
  if (Status st = fits(curves, style, "apply_style"); !st) return st;
  ChannelCurves out = curves;
  for (int ch = 0; ch < curves.channel_count; ++ch) {
    if (!style.learned[ch]) continue;
    const std::vector<float> x = channel_curve(curves, ch, true);
    const double mean = mean_of(x);
    for (int f = 0; f < curves.frame_count; ++f)
      out.value(f, ch) = static_cast<float>(
          x[f] + amount * ((style.gain[ch] - 1.0) * (x[f] - mean) + style.bias[ch]));
  }
  styled = std::move(out);
  return {};
}

Status prepare_style(const Skeleton& skeleton, const ChannelCurves& curves, const StyleCoefficients& style,
                     ExaggeratedClip& out) {
  if (curves.layout.size() != skeleton.joints.size())
    return invalid("prepare_style: the curves have " + std::to_string(curves.layout.size()) +
                   " joints' channels; the skeleton has " + std::to_string(skeleton.joints.size()) + " joints");
  if (Status st = fits(curves, style, "prepare_style"); !st) return st;
  // The clip in its own Euler channels with nothing exaggerated: base = the original angles.
  ExaggerateSettings settings;
  settings.space = RotationSpace::euler_channels;
  settings.joint_weights.assign(skeleton.joints.size(), 0.f);
  ExaggeratedClip e = prepare_exaggeration(skeleton, to_clip(skeleton, curves), &curves, settings);
  const int nj = e.joint_count;
  constexpr float kDegToRad = 3.14159265358979323846f / 180.f;
  // The offset per unit of amount is apply_style's: (gain - 1) (x - mean(x)) + bias.
  for (int j = 0; j < nj; ++j) {
    const JointChannels& jc = curves.layout[j];
    int slot = 0;  // rotation channels in file order are the Euler order's components 0, 1, 2
    for (int k = 0; k < jc.count; ++k) {
      if (!is_rotation(jc.channels[k])) continue;
      const int ch = curves.first_channel[j] + k, c = slot++;
      if (!style.learned[ch]) continue;
      const std::vector<float> x = channel_curve(curves, ch, true);
      const double mean = mean_of(x);
      for (int f = 0; f < curves.frame_count; ++f)
        e.offset[(static_cast<size_t>(f) * 3 + c) * nj + j] =
            static_cast<float>((style.gain[ch] - 1.0) * (x[f] - mean) + style.bias[ch]) * kDegToRad;
    }
  }
  out = std::move(e);
  return {};
}

}  // namespace toonamp
