#pragma once
// toonamp::imgui: Dear ImGui widgets over toonamp's plain settings structs, so a game with its own
// Dear ImGui debug overlay can tweak any object live, and the toonamp editor draws the very same
// controls. Depends on Dear ImGui (1.86 or later) and libtoonamp only: no renderer, no window.
//
//   // inside the game's overlay, between ImGui::NewFrame() and ImGui::Render():
//   ImGui::Begin("juice");
//   if (const toonamp::Status s = toonamp::imgui::edit_object(world, ball); !s) log(s.message());
//   ImGui::End();
//
// Every edit() works like an ImGui widget: it draws its controls where the cursor is (in the
// current item width), and returns true in a frame where the user changed the struct. A frame
// without input changes nothing and returns false: drawing never normalises or clamps a value
// (a value outside a slider's range is shown and kept until the user moves that slider). Sliders
// clamp what the user sets to the ranges below. ImGui IDs come from the labels under the current
// ID stack: edit two structs of one kind in one window under ImGui::PushID.
//
// Costs: each call is a few dozen ImGui items. Nothing allocates beyond ImGui's own except a
// profile being sketched (its points), a finished gesture (Tracking::what) and edit_object (a
// copy of the object's settings each frame).
// Not thread-safe, like Dear ImGui itself: call from the thread that owns the ImGui context.

#include <functional>
#include <span>
#include <string>

#include <imgui.h>

#include "toonamp/export.h"
#include "toonamp/toonamp.h"

namespace toonamp {
namespace imgui TOONAMP_VISIBLE {

// What the edit() calls of one frame did beyond "changed", for a caller that keeps an undo
// history (one step per finished gesture) or looks for a control on screen (tests, scripts).
// Optional everywhere. Reset `finished` (or use a fresh Tracking) before a frame's calls: they
// only ever set it.
struct Tracking {
  // Set in the frame a gesture that changed something ends: a slider let go after moving, a box
  // ticked, a shape button pressed, a knot or control point released, a sketch fitted.
  bool finished = false;
  // The last finished gesture in words ("strength##ss", "knot moved", "profile sketched"...).
  std::string what;
  // Called right after each control is drawn with its label (as given to ImGui, "##" suffix
  // included; a section's header with its heading, the break-point list as
  // "break-points##sio"), while that control is ImGui's last item: ImGui::GetItemRectMin/Max,
  // IsItemHovered and IsItemDeactivatedAfterEdit refer to it.
  std::function<void(const char* label)> on_control;
};

// --- motion profiles ---------------------------------------------------------------------------

// How edit(Profile&) draws and what it also edits.
struct ProfileOptions {
  const char* id = "profile";  // the widget's ImGui ID (and its plot's label for on_control)
  float lowest = -1.f;         // the value at the plot's bottom, in [-1, 0]: -1 for squash &
                               // stretch (below the grey neutral line squashes), 0 for a speed
  ImVec2 size{0.f, 0.f};       // the plot in pixels; 0: the available width (at least 120), 100 high
  float* control_point = nullptr;        // if set: the yellow control point at this u, which a drag moves along the curve
  std::span<const SlowPoint> slow_points;  // drawn as red lines at their u (slow-in / slow-out)
  bool shapes = true;          // the bell / flat / ramp buttons under the plot
  ProfileFitOptions fit;       // how a sketch becomes knots
  Tracking* tracking = nullptr;
};

// The motion-profile widget: the curve over u in [0, 1] (left to right) against its value
// (options.lowest at the bottom, 1 at the top), its knots as white dots, the control point in
// yellow. A press on the control point drags it (its u, within [0, 1]); a press on a knot drags
// that knot (value within [lowest, 1]; the first and last knots keep their u, the others stay
// between their neighbours); a press anywhere else sketches a new curve, fitted with
// fit_profile when the button is released (values clamped to [lowest, 1]). The buttons set
// Profile::bell(), flat() or ramp(). Returns true in a frame where the profile or the control
// point changed. O(knots + 64) per frame.
bool edit(Profile& profile, const ProfileOptions& options = {});

// --- one amplifier each ------------------------------------------------------------------------
// Each draws the amplifier's "on" box and every setting it has, with the ranges the editor uses;
// hovering a control says what it does. Returns true in a frame where a setting changed.
// `profile`: also draw the amplifier's motion-profile widget (the editor draws its own at the
// bottom of the canvas).

bool edit(SquashStretchSettings& settings, Tracking* tracking = nullptr, bool profile = true);
bool edit(SlowInOutSettings& settings, Tracking* tracking = nullptr, bool profile = true);
bool edit(FollowThroughSettings& settings, Tracking* tracking = nullptr);
bool edit(ArcsSettings& settings, Tracking* tracking = nullptr);
bool edit(SecondaryMotionSettings& settings, Tracking* tracking = nullptr);
// The sketched pose itself is not edited here (a stroke): the widget says whether there is one
// and can drop it for the default pose.
bool edit(AnticipationSettings& settings, Tracking* tracking = nullptr);
bool edit(StagingSettings& settings, Tracking* tracking = nullptr);
bool edit(TimeWarpSettings& settings, Tracking* tracking = nullptr);

// --- the solver and the lattice ----------------------------------------------------------------

// Region width, damping, inversion guard and top speed of follow-through's solver. Returns true
// in a frame where a setting changed.
bool edit(SolverSettings& settings, Tracking* tracking = nullptr);
// Resolution, cell size and margin of an object's lattice. These shape an object when it is
// made (World::create_object): edit an ObjectDesc's lattice, then create the object again to see
// the change. Returns true in a frame where a setting changed.
bool edit(LatticeSettings& settings, Tracking* tracking = nullptr);

// --- every amplifier -----------------------------------------------------------------------

// The amplifier sections of edit(AmplifierSettings&), in the order it draws them.
enum class Section { squash_stretch, slow_in_out, follow_through, arcs, secondary_motion, anticipation, staging, time_warp };

// The section's heading ("Squash & stretch", "Slow-in / slow-out", ...). O(1).
const char* section_name(Section section);

// What edit(AmplifierSettings&) draws besides the amplifiers' own settings.
struct AmplifierPanel {
  SolverSettings* solver = nullptr;    // if set: its sliders under follow-through (they shape it)
  bool profiles = true;                // the profile widgets under squash & stretch and slow-in / slow-out
  std::function<void(Section)> more;   // called at the end of each open section: the caller's own lines
  Tracking* tracking = nullptr;
};

// All eight amplifiers, each under a collapsing header holding its "on" box and every setting:
// squash & stretch, slow-in / slow-out, follow-through, arcs, secondary motion, anticipation,
// staging, time warp. Squash & stretch and slow-in / slow-out start open, the others start open
// when they are on (time warp closed). Returns true in a frame where a setting (or the panel's
// solver) changed.
bool edit(AmplifierSettings& settings, const AmplifierPanel& panel = {});

// --- a live object -----------------------------------------------------------------------------

// edit(AmplifierSettings&) with the solver, over object `id` of `world`: reads its settings,
// and when the user changes one, hands them back with World::set_amplifiers / set_solver (the
// animation goes on where it is). Its ImGui IDs are pushed under the handle, so several objects
// can share a window. Returns the world's status: kNotFound (and draws a line saying so) for a
// handle that names no live object. `changed`, if given, says whether anything was set.
// Copies the object's settings each frame (a few small allocations).
Status edit_object(World& world, ObjectId id, bool* changed = nullptr, Tracking* tracking = nullptr);

}  // namespace imgui
}  // namespace toonamp
