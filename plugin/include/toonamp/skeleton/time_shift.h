#pragma once
// Time shift: the clip slows down near the root's extremes so the poses read (paper §3.4) — or
// speeds up there, which the paper could not do (§6.2). The duration is kept (the rest of the
// clip runs faster / slower to pay for it) or reported.

#include <vector>

#include "toonamp/export.h"
#include "toonamp/skeleton/clip.h"
#include "toonamp/skeleton/extrema.h"

namespace toonamp TOONAMP_VISIBLE {

struct TimeShiftSettings {
  // > 0 slows down near the extremes (0.5: half speed at an extreme), < 0 speeds up there
  // (-0.5: 1.5x). Clamped to [-0.9, 0.9].
  float amount = 0.4f;
  float width = 0.12f;  // seconds: sigma of the slowed region around each extreme
  bool keep_duration = true;
  ExtremaSettings extrema{};
};

// A retiming table: for each output frame, the source time to sample.
struct TimeShift {
  double frame_time = 1.0 / 30.0;
  double duration = 0.0;          // output duration (== source duration when kept)
  double source_duration = 0.0;
  std::vector<double> source_time;  // per output frame
  std::vector<int> extremes;        // source frames the shift is centred on
};

// Takes a skeleton, its clip and settings; returns the table, built from the extremes of the
// moving root's height and rotation (rotation vectors). Costs O(frames * extremes).
TimeShift prepare_time_shift(const Skeleton& skeleton, const Clip& clip,
                             const TimeShiftSettings& settings = {});

// Takes the table and an output time; returns the source time (linear between output frames,
// clamped to the ends). Costs O(1).
double source_time(const TimeShift& shift, double output_time);

// Takes a clip and its time shift; returns the retimed clip (one key per output frame).
Clip apply_time_shift(const Clip& clip, const TimeShift& shift);

}  // namespace toonamp
