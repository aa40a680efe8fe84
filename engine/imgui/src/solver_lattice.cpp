// The solver's and the lattice's settings (widgets.h).

#include "controls.h"
#include "toonamp/imgui/widgets.h"

namespace toonamp::imgui {

using detail::Controls;

bool edit(SolverSettings& s, Tracking* tracking) {
  Controls c(tracking);
  c.slider("region width##solver", s.region_half_width, 1, kMaxRegionHalfWidth,
           "How many neighbours each part of the object holds on to: wider is stiffer");
  c.slider("damping##solver", s.damping, 0.f, 0.9f, "%.3f", "How quickly the wobble calms down");
  c.slider("fold guard##solver", s.inversion_guard, 0.f, 0.9f, "%.2f",
           "How thin a cell may get (a part of its rest area) before it stiffens, so the shape never folds over");
  c.slider("top speed##solver", s.max_speed, 1.f, 200.f, "%.0f sizes/s", "The fastest the loose parts may move, in object sizes per second");
  return c.changed();
}

bool edit(LatticeSettings& s, Tracking* tracking) {
  Controls c(tracking);
  c.slider("resolution##lattice", s.resolution, 2, 64,
           "Cells along the longer side of the object's box: more follows finer detail and costs more");
  c.slider("cell size##lattice", s.cell_size, 0.f, 64.f, s.cell_size > 0.f ? "%.1f px" : "from the resolution",
           "A fixed cell edge in pixels instead of the resolution (0: use the resolution)");
  c.slider("margin##lattice", s.margin, 0.f, 3.f, "%.2f cells", "Extra border around the object's box");
  return c.changed();
}

}  // namespace toonamp::imgui
