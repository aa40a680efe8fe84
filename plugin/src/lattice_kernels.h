#pragma once
// Internal: flat-loop lattice checks the step runs every internal step.

#include "toonamp/lattice.h"

namespace toonamp::detail {

// Number of cells whose signed area is not above min_ratio · rest area (NaN counts).
// `valid` is 1 for a node that is a cell's top-left corner, 0 otherwise (nx·ny floats). O(nodes).
int count_thin_cells(const LatticeGrid& g, const float* x, const float* y, const float* valid,
                     float min_ratio);

}  // namespace toonamp::detail
