// The Cartoon Animation Filter (Wang et al. 2006), prepared for a live amount A.

#include "toonamp/skeleton/cartoon_filter.h"

#include <algorithm>
#include <cmath>

namespace toonamp {

void cartoon_offset(std::span<const float> x, double frame_time, float sigma,
                    std::span<float> offset) {
  const int n = static_cast<int>(x.size());
  const double s = std::max(1e-6, sigma / frame_time);  // sigma in frames
  const int radius = static_cast<int>(std::ceil(4.0 * s));
  // Scale-normalised second derivative of a Gaussian, sigma² G''(t) = (t²/σ² − 1) G(t), with
  // the mean removed so a constant curve gets no offset (the discrete kernel sums to zero).
  std::vector<double> kernel(static_cast<size_t>(2 * radius + 1));
  double g_sum = 0.0, k_sum = 0.0;
  for (int k = -radius; k <= radius; ++k) g_sum += std::exp(-0.5 * k * k / (s * s));
  for (int k = -radius; k <= radius; ++k) {
    const double g = std::exp(-0.5 * k * k / (s * s)) / g_sum;
    kernel[k + radius] = (k * k / (s * s) - 1.0) * g;
    k_sum += kernel[k + radius];
  }
  for (int k = -radius; k <= radius; ++k)
    kernel[k + radius] -= k_sum * std::exp(-0.5 * k * k / (s * s)) / g_sum;
  for (int i = 0; i < n; ++i) {
    double acc = 0.0;
    for (int k = -radius; k <= radius; ++k) {
      const int j = std::clamp(i + k, 0, n - 1);  // ends held
      acc += kernel[k + radius] * x[j];
    }
    offset[i] = static_cast<float>(-acc);
  }
}

ExaggeratedClip prepare_cartoon_filter(const Skeleton& skeleton, const Clip& clip,
                                       const CartoonFilterSettings& settings) {
  // The exaggeration's preparation gives the rotation vectors about each median (base); the
  // offsets are then replaced by the filter's.
  ExaggerateSettings es;
  es.mode = ExaggerateMode::detail_preserving;
  es.space = RotationSpace::rotation_vectors;
  es.root_translation = settings.root_translation;
  ExaggeratedClip e = prepare_exaggeration(skeleton, clip, nullptr, es);
  e.channels.clear();
  e.limit.clear();  // A is the filter's own amount: no joint limits it
  const int nf = e.frame_count, nj = e.joint_count;
  std::vector<float> curve(nf), offset(nf);
  for (int j = 0; j < nj; ++j) {
    const bool moves = !skeleton.joints[j].end_site;
    for (int c = 0; c < 3; ++c) {
      for (int f = 0; f < nf; ++f) curve[f] = e.base[(static_cast<size_t>(f) * 3 + c) * nj + j];
      if (moves) cartoon_offset(curve, clip.frame_time, settings.sigma, offset);
      for (int f = 0; f < nf; ++f)
        e.offset[(static_cast<size_t>(f) * 3 + c) * nj + j] = moves ? offset[f] : 0.f;
    }
  }
  if (settings.root_translation)
    if (const int j = moving_root(skeleton, clip); j >= 0) {
      for (int c = 0; c < 3; ++c) {
        for (int f = 0; f < nf; ++f) curve[f] = e.translation_base[static_cast<size_t>(f) * nj + j][c];
        cartoon_offset(curve, clip.frame_time, settings.sigma, offset);
        for (int f = 0; f < nf; ++f) e.translation_offset[static_cast<size_t>(f) * nj + j][c] = offset[f];
      }
    }
  return e;
}

}  // namespace toonamp
