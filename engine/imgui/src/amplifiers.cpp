// One widget per amplifier's settings, and all eight under collapsing headers (widgets.h).
// Labels carry a "##" suffix per amplifier so every control has its own ID (and callers can find
// one by label) even when the sections share a window.

#include <cstdio>

#include <imgui.h>

#include "controls.h"
#include "toonamp/imgui/widgets.h"

namespace toonamp::imgui {

using detail::Controls;

bool edit(SquashStretchSettings& s, Tracking* tracking, bool profile) {
  Controls c(tracking);
  c.checkbox("on##ss", s.enabled, "Squash & stretch on or off: the object stretches along its motion and squashes across it, keeping its area");
  c.slider("strength##ss", s.strength, 0.f, 1.f, "%.3f",
           "How much it stretches: the profile's value times this, at most 50 % longer (and thinner)");
  c.slider("full stretch at##ss", s.driven_full_speed, 50.f, 3000.f, "%.0f px/s",
           "For an object the game moves itself: the speed at which it stretches by the full strength");
  if (profile) {
    ImGui::TextUnformatted("profile: above the grey line stretches, below squashes");
    ProfileOptions o;
    o.id = "profile##ss";
    o.lowest = -1.f;
    o.tracking = tracking;
    c.add(edit(s.profile, o));
  }
  return c.changed();
}

bool edit(SlowInOutSettings& s, Tracking* tracking, bool profile) {
  Controls c(tracking);
  c.checkbox("on##sio", s.enabled, "Slow-in / slow-out on or off: the object eases out of the start of its path and into the end");
  c.slider("min speed##sio", s.min_speed, 0.01f, 1.f, "%.3f",
           "The slowest it gets at the ends, as a part of its top speed: slow, but never stuck");
  c.slider("control point##sio", s.control_point, 0.f, 1.f, "%.3f",
           "Where the yellow control point sits on the path (0 the start, 1 the end)");
  if (profile) {
    ImGui::TextUnformatted("velocity along the path");
    ProfileOptions o;
    o.id = "profile##sio";
    o.lowest = 0.f;
    o.control_point = &s.control_point;
    o.slow_points = s.slow_points;
    o.tracking = tracking;
    c.add(edit(s.profile, o));
  }
  if (s.slow_points.empty()) {
    ImGui::TextUnformatted("no break-points");
    return c.changed();
  }
  char title[64];  // "###": the node keeps its ID (and its open state) as the count changes
  std::snprintf(title, sizeof title, "%zu break-point(s)###break-points##sio", s.slow_points.size());
  const bool open = ImGui::TreeNode(title);
  c.report("break-points##sio");
  ImGui::SameLine();
  if (c.button("clear##sio", "Remove every break-point")) {
    s.slow_points.clear();
    if (open) ImGui::TreePop();
    return c.add(true);
  }
  if (open) {
    for (std::size_t i = 0; i < s.slow_points.size(); ++i) {
      SlowPoint& p = s.slow_points[i];
      ImGui::PushID(int(i));
      ImGui::Text("break-point %zu", i + 1);
      ImGui::SameLine();
      const bool remove = c.button("remove##sp", "Remove this break-point");
      c.slider("where##sp", p.u, 0.f, 1.f, "%.3f", "Where on the path it slows down (0 the start, 1 the end)");
      c.slider("depth##sp", p.depth, 0.f, 1.f, "%.2f", "How much speed it loses there (1: it nearly stops)");
      c.slider("width##sp", p.width, 0.005f, 0.25f, "%.3f", "How long the slow stretch lasts, as a part of the path (each side)");
      ImGui::PopID();
      if (remove) {
        s.slow_points.erase(s.slow_points.begin() + std::ptrdiff_t(i));
        c.add(true);
        break;
      }
    }
    ImGui::TreePop();
  }
  return c.changed();
}

bool edit(FollowThroughSettings& s, Tracking* tracking) {
  Controls c(tracking);
  c.checkbox("on##ft", s.enabled, "Follow-through on or off: loose parts lag when the motion starts, overshoot when it stops, then settle");
  c.slider("stiffness##ft", s.strength, 0.01f, 1.f, "%.3f",
           "How quickly the loose parts catch up: low lags and wobbles more, 1 follows at once");
  return c.changed();
}

bool edit(ArcsSettings& s, Tracking* tracking) {
  Controls c(tracking);
  c.checkbox("on##arcs", s.enabled, "Arcs on or off: the line of action bends along the motion path");
  c.slider("strength##arcs", s.strength, 0.f, 1.f, "%.3f", "How closely it bends along the path: 0 straight, 1 exactly on the path");
  return c.changed();
}

bool edit(SecondaryMotionSettings& s, Tracking* tracking) {
  Controls c(tracking);
  c.checkbox("on##sec", s.enabled, "Secondary motion on or off: this object rides on the part of its parent nearest to it (link a parent first)");
  return c.changed();
}

bool edit(AnticipationSettings& s, Tracking* tracking) {
  Controls c(tracking);
  c.checkbox("on##ant", s.enabled, "Anticipation on or off: before the main action the object winds up against it");
  c.slider("strength##ant", s.strength, 0.f, 1.f, "%.3f", "How closely it takes the anticipation pose while it winds up");
  c.slider("distance##ant", s.distance, 0.f, 0.6f, "%.3f", "How far it pulls back before moving, in object sizes");
  c.slider("angle##ant", s.angle, 0.f, 1.2f, "%.2f rad", "How far it turns back before turning");
  c.slider("lead##ant", s.lead, 0.02f, 0.6f, "%.3f", "The part of each loop spent winding up (a recorded motion)");
  if (s.pose.empty()) {
    ImGui::TextUnformatted("pose: default (the line of action squashed to 80 %)");
  } else {
    ImGui::Text("pose: sketched (%zu points)", s.pose.size());
    ImGui::SameLine();
    if (c.button("use the default##ant", "Forget the sketched pose: wind up into the default one")) {
      s.pose.clear();
      c.add(true);
    }
  }
  return c.changed();
}

bool edit(StagingSettings& s, Tracking* tracking) {
  Controls c(tracking);
  c.checkbox("on##stg", s.enabled, "Staging on or off: motion trails behind the object while it moves fast");
  c.slider("threshold##stg", s.threshold, 0.f, 2000.f, "%.0f px/s", "Trails show while the object moves faster than this");
  c.slider("density##stg", s.density, 1, kMaxTrails, "How many trails");
  c.slider("length##stg", s.length, 2, kMaxTrailLength, "How long each trail is, in internal steps (1/120 s each by default)");
  c.slider("width##stg", s.width, 0.5f, 20.f, "%.1f px", "The trails' mean thickness");
  c.slider("jitter##stg", s.jitter, 0.f, 1.f, "%.3f", "How much thickness, place and length vary from trail to trail");
  c.slider("seed##stg", s.seed, 1u, 9999u, "Another seed, another random pattern of trails (the same seed, the same trails)");
  return c.changed();
}

bool edit(TimeWarpSettings& s, Tracking* tracking) {
  Controls c(tracking);
  c.checkbox("on##tw", s.enabled, "Time warp on or off: the back of the object reaches each point of the path later than its front");
  c.slider("lag##tw", s.lag, 0.f, 1.f, "%.2f s", "How far behind its front the back trails: a stretch that grows where the motion speeds up");
  ImGui::TextWrapped("acts when arcs, slow-in/out and squash & stretch are all on");
  return c.changed();
}

const char* section_name(Section section) {
  switch (section) {
    case Section::squash_stretch: return "Squash & stretch";
    case Section::slow_in_out: return "Slow-in / slow-out";
    case Section::follow_through: return "Follow-through";
    case Section::arcs: return "Arcs";
    case Section::secondary_motion: return "Secondary motion";
    case Section::anticipation: return "Anticipation";
    case Section::staging: return "Staging";
    case Section::time_warp: return "Time warp";
  }
  return "?";
}

bool edit(AmplifierSettings& a, const AmplifierPanel& panel) {
  Controls c(panel.tracking);
  Tracking* t = panel.tracking;
  // A collapsing header; when open, its widgets (which add their changes to c) and the caller's
  // extra controls for it.
  auto section = [&](Section which, bool open_at_first, auto&& widgets) {
    const bool open = ImGui::CollapsingHeader(section_name(which), open_at_first ? ImGuiTreeNodeFlags_DefaultOpen : 0);
    c.report(section_name(which));
    if (!open) return;
    widgets();
    if (panel.more) panel.more(which);
  };
  section(Section::squash_stretch, true, [&] { c.add(edit(a.squash_stretch, t, panel.profiles)); });
  section(Section::slow_in_out, true, [&] { c.add(edit(a.slow_in_out, t, panel.profiles)); });
  section(Section::follow_through, a.follow_through.enabled, [&] {
    c.add(edit(a.follow_through, t));
    if (panel.solver) c.add(edit(*panel.solver, t));
  });
  section(Section::arcs, a.arcs.enabled, [&] { c.add(edit(a.arcs, t)); });
  section(Section::secondary_motion, a.secondary_motion.enabled, [&] { c.add(edit(a.secondary_motion, t)); });
  section(Section::anticipation, a.anticipation.enabled, [&] { c.add(edit(a.anticipation, t)); });
  section(Section::staging, a.staging.enabled, [&] { c.add(edit(a.staging, t)); });
  section(Section::time_warp, false, [&] { c.add(edit(a.time_warp, t)); });
  return c.changed();
}

}  // namespace toonamp::imgui
