// The stylised walk: per-channel moves of the maxima and minima, learned on aligned foot cycles
// (paper §3.3.3) and applied by the exaggeration's extreme-and-cubic rebuild.

#include "toonamp/skeleton/style.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "toonamp/character.h"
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
  if (style.maximum_shift.size() != n || style.minimum_shift.size() != n || style.learned.size() != n)
    return invalid(std::string(call) + ": the coefficients have " + std::to_string(style.maximum_shift.size()) +
                   " channels; the clip has " + std::to_string(n) + " (learned for another channel layout)");
  return {};
}

// The channel's curve, unwrapped if it is a rotation.
std::vector<float> channel_curve(const ChannelCurves& c, int channel, bool rotation) {
  std::vector<float> x(static_cast<size_t>(c.frame_count));
  for (int f = 0; f < c.frame_count; ++f) x[f] = c.value(f, channel);
  if (rotation) unwrap_degrees(x);
  return x;
}

// The mean over whole cycles [b_i, b_i+1] of the curve's highest and lowest value in each.
struct CycleExtremes {
  double maximum = 0.0, minimum = 0.0;
};
CycleExtremes cycle_extremes(const std::vector<float>& x, std::span<const int> bounds) {
  CycleExtremes sum;
  int cycles = 0;
  for (size_t i = 0; i + 1 < bounds.size(); ++i) {
    const int a = bounds[i], b = bounds[i + 1];
    if (b <= a || a < 0 || b >= static_cast<int>(x.size())) continue;
    const auto [lo, hi] = std::minmax_element(x.begin() + a, x.begin() + b + 1);
    sum.maximum += *hi;
    sum.minimum += *lo;
    ++cycles;
  }
  if (cycles > 0) {
    sum.maximum /= cycles;
    sum.minimum /= cycles;
  }
  return sum;
}

double middle(const CycleExtremes& e) { return 0.5 * (e.maximum + e.minimum); }

// How far apart two joints' swings sit: the sum over channels of the squared distance of their
// middles, each on the nearest whole turn (degrees squared).
double middle_distance(const CycleExtremes* a, const CycleExtremes* b, int count) {
  double sum = 0.0;
  for (int r = 0; r < count; ++r) {
    const double d = middle(b[r]) - middle(a[r]);
    const double near = d - 360.0 * std::round(d / 360.0);
    sum += near * near;
  }
  return sum;
}

// How many of the boundaries' cycles [b_i, b_i+1] are whole cycles inside a clip of `frames`.
int whole_cycles(std::span<const int> bounds, int frames) {
  int n = 0;
  for (size_t i = 0; i + 1 < bounds.size(); ++i) n += bounds[i] >= 0 && bounds[i] < bounds[i + 1] && bounds[i + 1] < frames;
  return n;
}

// Whether extreme k of `extrema` (alternating, time order) is a peak: higher than a
// neighbouring extreme, or, alone, higher than the mean of the end frames.
bool is_peak(std::span<const float> x, const std::vector<int>& extrema, size_t k) {
  const float v = x[static_cast<size_t>(extrema[k])];
  if (extrema.size() > 1) return v > x[static_cast<size_t>(extrema[k == 0 ? 1 : k - 1])];
  return v > 0.5f * (x.front() + x.back());
}

// The rotation channels' offsets per unit of amount (degrees), channel-major [ch * frames + f];
// zeros for channels that were not learned.
std::vector<float> style_offsets(const ChannelCurves& curves, const StyleCoefficients& style) {
  const size_t frames = static_cast<size_t>(curves.frame_count);
  std::vector<float> offsets(static_cast<size_t>(curves.channel_count) * frames, 0.f);
  for (int ch = 0; ch < curves.channel_count; ++ch) {
    if (!style.learned[ch]) continue;
    const std::vector<float> x = channel_curve(curves, ch, true);
    style_offset(x, style.maximum_shift[ch], style.minimum_shift[ch],
                 std::span<float>(offsets).subspan(ch * frames, frames), ExtremaSettings{}, curves.frame_time);
  }
  return offsets;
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
                   const ChannelCurves& stylised, std::span<const int> stylised_cycles, StyleCoefficients& out) {
  if (neutral.layout != stylised.layout)
    return invalid("learn_style: the neutral and stylised clips have different channel layouts");
  for (const auto& [name, cycles] : {std::pair{"neutral", neutral_cycles}, std::pair{"stylised", stylised_cycles}})
    if (cycles.size() < 2)
      return invalid(std::string("learn_style: the ") + name + " clip has " + std::to_string(cycles.size()) +
                     " cycle boundaries; it needs at least two (one whole foot cycle)");
  if (Status st = fits(neutral, "learn_style: the neutral clip"); !st) return st;
  if (Status st = fits(stylised, "learn_style: the stylised clip"); !st) return st;
  if (whole_cycles(neutral_cycles, neutral.frame_count) == 0 || whole_cycles(stylised_cycles, stylised.frame_count) == 0)
    return invalid(std::string("learn_style: the ") +
                   (whole_cycles(neutral_cycles, neutral.frame_count) == 0 ? "neutral" : "stylised") +
                   " clip's cycle boundaries make no whole cycle inside it (they must rise, within its frames)");
  StyleCoefficients s;
  const int n = neutral.channel_count;
  s.maximum_shift.assign(static_cast<size_t>(n), 0.f);
  s.minimum_shift.assign(static_cast<size_t>(n), 0.f);
  s.learned.assign(static_cast<size_t>(n), 0);
  for (size_t j = 0; j < neutral.layout.size(); ++j) {
    const JointChannels& jc = neutral.layout[j];
    int channels[3], count = 0;
    for (int k = 0; k < jc.count; ++k)
      if (is_rotation(jc.channels[k]) && count < 3) channels[count++] = neutral.first_channel[j] + k;
    if (jc.rotation_count() != count) continue;
    CycleExtremes a[3], b[3], other[3];
    for (int r = 0; r < count; ++r) {
      a[r] = cycle_extremes(channel_curve(neutral, channels[r], true), neutral_cycles);
      b[r] = cycle_extremes(channel_curve(stylised, channels[r], true), stylised_cycles);
    }
    // Three Euler angles name every rotation twice, (x, y, z) and (x + 180, 180 - y, z + 180):
    // two walks read on different solutions would learn a half turn of every channel. The
    // stylised walk is read on the solution whose swings' middles lie nearest the neutral's.
    if (count == 3) {
      other[0] = {b[0].maximum + 180.0, b[0].minimum + 180.0};
      other[1] = {180.0 - b[1].minimum, 180.0 - b[1].maximum};
      other[2] = {b[2].maximum + 180.0, b[2].minimum + 180.0};
      if (middle_distance(a, other, 3) < middle_distance(a, b, 3))
        for (int r = 0; r < 3; ++r) b[r] = other[r];
    }
    for (int r = 0; r < count; ++r) {
      const int ch = channels[r];
      // Each curve is unwrapped from its own first frame: the shifts are taken on the branch
      // that moves the middle of the swing least, so a style never turns a joint a whole turn.
      const double turns = std::round((middle(b[r]) - middle(a[r])) / 360.0);
      s.maximum_shift[ch] = static_cast<float>(b[r].maximum - a[r].maximum - 360.0 * turns);
      s.minimum_shift[ch] = static_cast<float>(b[r].minimum - a[r].minimum - 360.0 * turns);
      s.learned[ch] = 1;
    }
  }
  out = std::move(s);
  return {};
}

Status learn_style(const Skeleton& skeleton, const Clip& neutral, const Clip& stylised,
                   const std::vector<JointChannels>& layout, StyleCoefficients& out) {
  if (layout.size() != skeleton.joints.size())
    return invalid("learn_style: the layout has " + std::to_string(layout.size()) + " joints; the skeleton has " +
                   std::to_string(skeleton.joints.size()));
  std::vector<Limb> legs = find_legs_from_topology(skeleton, &neutral);  // as the foot lock finds them
  if (legs.empty()) legs = find_legs(skeleton);
  if (legs.empty()) return invalid("learn_style: no leg was found in the skeleton to mark the walk cycles");
  const Limb& leg = legs.front();
  std::vector<int> cycles[2];
  const Clip* clips[2] = {&neutral, &stylised};
  for (int i = 0; i < 2; ++i) {
    cycles[i] = foot_cycles(skeleton, *clips[i], leg);
    if (cycles[i].size() < 2)
      return invalid(std::string("learn_style: the ") + (i == 0 ? "neutral" : "stylised") + " walk's foot (joint '" +
                     skeleton.joints[static_cast<size_t>(leg.end)].name + "') lands " +
                     std::to_string(cycles[i].size()) + " times; cutting it into cycles needs two landings");
  }
  return learn_style(to_channel_curves(skeleton, neutral, layout), cycles[0],
                     to_channel_curves(skeleton, stylised, layout), cycles[1], out);
}

void style_offset(std::span<const float> x, float maximum_shift, float minimum_shift, std::span<float> offset,
                  const ExtremaSettings& extrema_settings, double frame_time) {
  const float mean_shift = 0.5f * (maximum_shift + minimum_shift);
  const std::vector<int> extrema = x.size() > 2 ? find_extrema(x, extrema_settings, frame_time) : std::vector<int>{};
  if (extrema.empty()) {
    // Nothing to move: the gain-free fallback shifts the whole curve by the mean move.
    std::fill(offset.begin(), offset.end(), mean_shift);
    return;
  }
  std::vector<int> frames;
  std::vector<float> values;
  frames.reserve(extrema.size() + 2);
  values.reserve(extrema.size() + 2);
  double peaks = 0.0, troughs = 0.0;
  int peak_count = 0;
  std::vector<char> peak(extrema.size());
  for (size_t k = 0; k < extrema.size(); ++k) {
    peak[k] = is_peak(x, extrema, k);
    (peak[k] ? peaks : troughs) += x[static_cast<size_t>(extrema[k])];
    peak_count += peak[k];
  }
  const int trough_count = static_cast<int>(extrema.size()) - peak_count;
  const auto [lo_it, hi_it] = std::minmax_element(x.begin(), x.end());
  const double hi = peak_count ? peaks / peak_count : *hi_it, lo = trough_count ? troughs / trough_count : *lo_it;
  // An end frame moves as far between the two shifts as its value lies between trough and peak.
  const auto end_shift = [&](float v) {
    const double t = hi > lo ? std::clamp((v - lo) / (hi - lo), 0.0, 1.0) : 0.5;
    return static_cast<float>(minimum_shift + t * (maximum_shift - minimum_shift));
  };
  frames.push_back(0);
  values.push_back(end_shift(x.front()));
  for (size_t k = 0; k < extrema.size(); ++k) {
    frames.push_back(extrema[k]);
    values.push_back(peak[k] ? maximum_shift : minimum_shift);
  }
  frames.push_back(static_cast<int>(x.size()) - 1);
  values.push_back(end_shift(x.back()));
  interpolate_knots(frames, values, offset);
}

Status apply_style(const ChannelCurves& curves, const StyleCoefficients& style, ChannelCurves& styled, float amount) {
  if (Status st = fits(curves, style, "apply_style"); !st) return st;
  const std::vector<float> offsets = style_offsets(curves, style);
  const size_t frames = static_cast<size_t>(curves.frame_count);
  ChannelCurves out = curves;
  for (int ch = 0; ch < curves.channel_count; ++ch) {
    if (!style.learned[ch]) continue;
    for (int f = 0; f < curves.frame_count; ++f) out.value(f, ch) += amount * offsets[ch * frames + f];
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
  // The offset per unit of amount is apply_style's.
  const std::vector<float> offsets = style_offsets(curves, style);
  const size_t frames = static_cast<size_t>(curves.frame_count);
  for (int j = 0; j < nj; ++j) {
    const JointChannels& jc = curves.layout[j];
    int slot = 0;  // rotation channels in file order are the Euler order's components 0, 1, 2
    for (int k = 0; k < jc.count; ++k) {
      if (!is_rotation(jc.channels[k])) continue;
      const int ch = curves.first_channel[j] + k, c = slot++;
      if (!style.learned[ch]) continue;
      for (int f = 0; f < curves.frame_count; ++f)
        e.offset[(static_cast<size_t>(f) * 3 + c) * nj + j] = offsets[ch * frames + f] * kDegToRad;
    }
  }
  out = std::move(e);
  return {};
}

}  // namespace toonamp
