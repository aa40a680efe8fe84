// The stylised walk as the CLI and the editor's Clip panel load it: a neutral / reference BVH
// pair learned, or a saved table, matched to the clip by joint name.

#include <string>
#include <vector>

#include "toonamp/io/bvh.h"
#include "toonamp/io/style_table.h"
#include "toonamp/scene/clip.h"
#include "toonamp/skeleton/style.h"

namespace toonamp::scene {
namespace {

// The channels the style reads the clip in: the file's own for a BVH, else a BVH's usual ones.
std::vector<JointChannels> clip_layout(const ClipSource& source) {
  if (source.curves) return source.curves->layout;
  std::vector<JointChannels> layout;
  for (const Joint& j : source.skeleton.joints)
    layout.push_back(j.end_site ? JointChannels{} : j.parent < 0 ? root_channels() : joint_channels());
  return layout;
}

// The first joint where two skeletons differ in name, parent or channels; "" when they match.
std::string first_difference(const io::Bvh& a, const io::Bvh& b) {
  const std::size_t n = std::min(a.skeleton.joints.size(), b.skeleton.joints.size());
  for (std::size_t j = 0; j < n; ++j) {
    const Joint &x = a.skeleton.joints[j], &y = b.skeleton.joints[j];
    if (x.name != y.name) return "joint " + std::to_string(j) + " is '" + x.name + "' in one and '" + y.name + "' in the other";
    if (x.parent != y.parent || a.curves.layout[j] != b.curves.layout[j])
      return "joint '" + x.name + "' has another parent or other channels";
  }
  if (a.skeleton.joints.size() != b.skeleton.joints.size()) {
    const io::Bvh& longer = a.skeleton.joints.size() > n ? a : b;
    return "joint '" + longer.skeleton.joints[n].name + "' is in one only";
  }
  return {};
}

// The style by joint name: the table, else the pair learned.
io::NamedStyle named_style(const ClipSettings& s, const Skeleton* target) {
  io::NamedStyle named;
  if (!s.style_table.empty()) {
    check_read(io::read_style_table(s.style_table, named));
    return named;
  }
  if (s.style_reference.empty() != s.style_neutral.empty())
    throw ClipError(s.style_reference.empty() ? "a style needs the stylised walk too (--style REF.bvh)"
                                              : "a style needs the neutral walk too (--style-neutral NEUTRAL.bvh)");
  io::Bvh reference, neutral;
  check_read(io::read_bvh(s.style_reference, reference));
  check_read(io::read_bvh(s.style_neutral, neutral));
  if (const std::string d = first_difference(neutral, reference); !d.empty())
    throw ClipError(s.style_reference + " and " + s.style_neutral +
                    ": the stylised and neutral walks must share a skeleton, but " + d);
  // A learned pair is a whole skeleton's style: the clip must have every joint it has.
  if (target)
    for (const Joint& j : neutral.skeleton.joints)
      if (target->find(j.name) < 0)
        throw ClipError("the style was learned on a skeleton of another shape: it has joint '" + j.name +
                        "', which the clip does not (" + s.style_neutral + ")");
  StyleCoefficients learned;
  if (Status st = learn_style(neutral.skeleton, to_clip(neutral.skeleton, neutral.curves),
                              to_clip(reference.skeleton, reference.curves), neutral.curves.layout, learned);
      !st)
    throw ClipError(s.style_neutral + ": " + st.message());
  if (Status st = io::name_style(neutral.skeleton, neutral.curves.layout, learned, named); !st)
    throw ClipError(st.message());
  return named;
}

}  // namespace

CharacterStyle load_clip_style(const ClipSource& source, const ClipSettings& settings) {
  CharacterStyle style;
  if (!settings.has_style() && settings.style_neutral.empty()) return style;
  const io::NamedStyle named = named_style(settings, &source.skeleton);
  style.layout = clip_layout(source);
  if (Status st = io::resolve_style(named, source.skeleton, style.layout, style.coefficients); !st)
    throw ClipError(source.path + ": " + st.message());
  return style;
}

void save_clip_style(const ClipSettings& settings, const std::string& path) {
  if (!settings.has_style() && settings.style_neutral.empty()) throw ClipError("no style to save");
  check_written(io::write_style_table(path, named_style(settings, nullptr)));
}

}  // namespace toonamp::scene
