// edit_object: the amplifier panel over a live object of a World (widgets.h).

#include <imgui.h>

#include "toonamp/imgui/widgets.h"

namespace toonamp::imgui {

Status edit_object(World& world, ObjectId id, bool* changed, Tracking* tracking) {
  if (changed) *changed = false;
  const AmplifierSettings* now = world.amplifiers(id);
  const SolverSettings* solver_now = world.solver(id);
  if (!now || !solver_now) {
    ImGui::TextDisabled("(no such object: index %u, generation %u)", id.index, id.generation);
    return {StatusCode::kNotFound, "edit_object: the handle names no live object of this world"};
  }
  AmplifierSettings amplifiers = *now;
  SolverSettings solver = *solver_now;
  ImGui::PushID(int(id.index));
  ImGui::PushID(int(id.generation));
  AmplifierPanel panel;
  panel.solver = &solver;
  panel.tracking = tracking;
  const bool edited = edit(amplifiers, panel);
  ImGui::PopID();
  ImGui::PopID();
  if (!edited) return {};
  // Only what differs goes back: set_amplifiers re-bakes the profiles.
  const bool amplifiers_changed = !(amplifiers == *now), solver_changed = !(solver == *solver_now);
  if (amplifiers_changed)
    if (Status s = world.set_amplifiers(id, amplifiers); !s) return s;
  if (solver_changed)
    if (Status s = world.set_solver(id, solver); !s) return s;
  if (changed) *changed = amplifiers_changed || solver_changed;
  return {};
}

}  // namespace toonamp::imgui
