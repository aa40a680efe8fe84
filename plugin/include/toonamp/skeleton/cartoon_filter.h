#pragma once
// The Cartoon Animation Filter (Wang, Drucker, Agrawala, Cohen 2006): x* = x − A·(LoG ⊗ x),
// which adds anticipation before and follow-through after every change of a curve — an
// alternative to eq. (1) for any motion. Prepared as an ExaggeratedClip whose
// offset is −σ²·(G'' ⊗ x), so the amount A stays live: sample(filtered, A, t, pose).

#include "toonamp/export.h"
#include "toonamp/skeleton/exaggerate.h"

namespace toonamp TOONAMP_VISIBLE {

struct CartoonFilterSettings {
  float sigma = 0.12f;  // seconds: the width of the Laplacian of Gaussian
  bool root_translation = true;
};

// Takes a curve, the seconds between its frames and sigma (seconds); writes the per-unit-A
// offset −σ²·(G'' ⊗ x) (scale-normalised, so A is dimensionless; curve ends held). Costs
// O(n * sigma / frame_time), no allocation beyond the kernel.
void cartoon_offset(std::span<const float> curve, double frame_time, float sigma,
                    std::span<float> offset);

// Takes a skeleton, its clip and settings; returns a clip prepared for live A. Rotations are
// filtered as rotation vectors about each joint's median rotation. Costs O(keys * kernel).
ExaggeratedClip prepare_cartoon_filter(const Skeleton& skeleton, const Clip& clip,
                                       const CartoonFilterSettings& settings = {});

}  // namespace toonamp
