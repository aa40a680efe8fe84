// `toonamp clip` and `toonamp bake`: joint-curve amplification of a BVH or glTF clip
// (docs/ARCHITECTURE.md, Skeletons), rendered as original | amplified side by side, or baked to
// BVH. The pipeline itself (load, amplify, pose per frame, bake) is scene/clip.h, shared with the
// editor's Clip panel; the drawing is clip_render.h.

#include "clip_command.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>

#include "clip_options.h"
#include "clip_render.h"
#include "style_options.h"
#include "toonamp/render/device.h"
#include "toonamp/render/image.h"
#include "toonamp/scene/clip.h"

namespace toonamp::cli {
namespace {

using app::ClipCharacters;

struct ClipOptions {
  std::string input, gif, out, png;
  float phase = 0.f;  // --phase, for --out FRAME.png
  // C (--exaggerate), mode, foot lock, time shift, cartoon filter, springs, bone squash
  scene::ClipSettings settings;
  std::string clip_name;
  Size size{640, 300};
  std::set<std::string> given;  // every option given, for the ones that need another
};

float number_of(const std::string& text, const std::string& flag, float lo, float hi) {
  char* end = nullptr;
  const float v = std::strtof(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !std::isfinite(v) || v < lo || v > hi)
    throw UsageError(flag + " " + text + ": expected a number from " + range_text(lo, hi));
  return v;
}

// JOINTS of --springs / --bone-squash: names separated by commas (spaces around them dropped);
// NAME:TIP only where `tips` (a spring chain's end).
std::vector<std::string> joint_list(const std::string& text, const std::string& flag, bool tips) {
  std::vector<std::string> names;
  std::size_t from = 0;
  while (true) {
    const std::size_t comma = text.find(',', from);
    std::string name = text.substr(from, comma == std::string::npos ? std::string::npos : comma - from);
    name.erase(0, name.find_first_not_of(" \t"));
    name.erase(name.find_last_not_of(" \t") + 1);
    const std::size_t colon = name.find(':');
    if (name.empty() || colon == 0 || (colon != std::string::npos && colon + 1 == name.size()))
      throw UsageError(flag + " " + text + ": expected joint names separated by commas" +
                       (tips ? " (NAME or NAME:TIP)" : ""));
    if (colon != std::string::npos && !tips) throw UsageError(flag + " " + name + ": a joint name, without :TIP");
    names.push_back(std::move(name));
    if (comma == std::string::npos) return names;
    from = comma + 1;
  }
}

// Bad input found before any work: the output file must not exist afterwards either.
void check_output_path(const std::string& path, const std::string& extension) {
  const std::filesystem::path p(path);
  if (p.extension() != extension) throw UsageError(path + ": the output file must end in " + extension);
  const auto dir = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(dir)) throw UsageError(path + ": the folder " + dir.string() + " does not exist");
}

std::string lower_extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return e;
}

const AmplifyOption* amplify_option(const std::string& flag) {
  for (const AmplifyOption& o : kAmplifyOptions)
    if (flag == o.flag) return &o;
  return nullptr;
}

// True when `a` and `b` name the same file (the same inode, through any path, link or hard
// link); false when either does not exist.
bool same_file(const std::string& a, const std::string& b) {
  std::error_code error;
  return std::filesystem::equivalent(a, b, error) && !error;
}

ClipOptions parse(Args& args, const std::string& command) {
  ClipOptions o;
  bool style_amount = false;
  while (!args.done()) {
    const std::string a = args.next();
    const AmplifyOption* amplify = amplify_option(a);
    if (a.rfind("-", 0) == 0 && a.size() > 1) o.given.insert(a == "-o" ? "--out" : a);
    if (amplify && amplify->number) {
      o.settings.*amplify->number = number_of(args.value_of(a), a, amplify->lo, amplify->hi);
    } else if (a == "--gif" && command == "clip") {
      o.gif = args.value_of(a);
    } else if ((a == "-o" || a == "--out") && command == "bake") {
      o.out = args.value_of(a);
    } else if ((a == "-o" || a == "--out") && command == "clip") {
      o.png = args.value_of(a);
    } else if (a == "--phase" && command == "clip") {
      o.phase = number_of(args.value_of(a), a, 0.f, 1.f);
    } else if (a == "--mode") {
      const std::string m = args.value_of(a);
      if (m == "paper") o.settings.mode = ExaggerateMode::paper;
      else if (m == "detail") o.settings.mode = ExaggerateMode::detail_preserving;
      else throw UsageError("--mode " + m + ": expected paper or detail");
    } else if (a == "--foot-lock") {
      o.settings.foot_lock = true;
    } else if (a == "--jump") {
      o.settings.jump = true;
    } else if (a == "--springs") {
      o.settings.springs = joint_list(args.value_of(a), a, true);
    } else if (a == "--bone-squash") {
      o.settings.bone_squash = joint_list(args.value_of(a), a, false);
    } else if (a == "--clip") {
      o.clip_name = args.value_of(a);
    } else if (a == "--size" && command == "clip") {
      o.size = parse_size(args.value_of(a), a);
      if (o.size.width < 2) throw UsageError("--size: at least 2 pixels wide (two halves)");
    } else if (parse_style_option(args, a, o.settings)) {
      style_amount = style_amount || a == "--style-amount";
    } else if (a.rfind("-", 0) == 0 && a.size() > 1) {
      throw UsageError(command + ": unknown option " + a + " (toonamp " + command + " --help lists them)");
    } else if (o.input.empty()) {
      o.input = a;
    } else {
      throw UsageError(command + ": more than one input given (" + o.input + ", " + a + ")");
    }
  }
  if (o.input.empty()) throw UsageError(command + ": no input clip given");
  check_style_options(o.settings, style_amount);
  const std::string ext = lower_extension(o.input);
  if (command == "bake") {
    if (ext != ".bvh") throw UsageError(o.input + ": bake reads a .bvh file");
    if (o.out.empty()) throw UsageError("bake: -o OUT.bvh is required");
    check_output_path(o.out, ".bvh");
    if (same_file(o.input, o.out))
      throw UsageError(o.out + ": that is the input file " + o.input + "; bake will not overwrite its input (write "
                       "to another file)");
  } else {
    if (ext != ".bvh" && ext != ".gltf" && ext != ".glb")
      throw UsageError(o.input + ": expected a .bvh, .gltf or .glb file");
    if (o.gif.empty() && o.png.empty()) throw UsageError("clip: --gif OUT.gif is required (or --out FRAME.png)");
    if (!o.gif.empty()) check_output_path(o.gif, ".gif");
    if (!o.png.empty()) check_output_path(o.png, ".png");
    // Each half is drawn at twice its size (see clip_render.h): the limit keeps a frame's
    // targets and copies within what any machine this runs on can give.
    if (o.size.width > kMaxClipWidth || o.size.height > kMaxClipHeight)
      throw UsageError("--size " + std::to_string(o.size.width) + "x" + std::to_string(o.size.height) +
                       ": a clip is at most " + std::to_string(kMaxClipWidth) + "x" + std::to_string(kMaxClipHeight) +
                       " (each frame is drawn at twice that size)");
  }
  if (!o.clip_name.empty() && ext == ".bvh") throw UsageError("--clip names a glTF animation; a BVH has one clip");
  return o;
}

// Options given without the one they need do nothing: say so (the run goes on).
void warn_alone(const ClipOptions& o) {
  for (const AmplifyOption& a : kAmplifyOptions)
    if (a.needs && o.given.count(a.flag) && !o.given.count(a.needs))
      std::fprintf(stderr, "toonamp: warning: %s does nothing without %s\n", a.flag, a.needs);
  if (o.given.count("--phase") && o.png.empty())
    std::fprintf(stderr, "toonamp: warning: --phase does nothing without --out FRAME.png (a GIF has every frame)\n");
  if (o.settings.jump && o.settings.exaggerate == 0.f)
    std::fprintf(stderr, "toonamp: warning: --jump does nothing at --exaggerate 0\n");
}

// Loads the clip through the shared pipeline (scene/clip.h); what cannot play is a usage error
// (exit 2), malformed files stay scene::InputError (file:line:column).
scene::ClipSource load(const ClipOptions& o) {
  try {
    scene::ClipSource source = scene::load_clip(o.input, o.clip_name);
    for (const std::string& w : source.warnings) std::fprintf(stderr, "toonamp: %s\n", w.c_str());
    return source;
  } catch (const scene::ClipError& e) {
    if (e.kind == scene::ClipError::Kind::no_such_animation) throw UsageError("--clip " + o.clip_name + ": " + e.what());
    throw UsageError(e.what());
  }
}

// The joints --springs and --bone-squash name, checked against the clip's skeleton: a name it
// lacks (listing the close ones), a root, a joint with no bone is bad input (exit 2).
void check_joints(const scene::ClipSource& source, const ClipOptions& o) {
  std::string bad = scene::check_clip_joints(source.skeleton, o.settings);
  if (bad.empty()) return;
  for (const auto& [field, flag] : {std::pair{"springs: ", "--springs: "}, std::pair{"bone_squash: ", "--bone-squash: "}})
    if (bad.rfind(field, 0) == 0) bad = flag + bad.substr(std::string(field).size());
  throw UsageError(o.input + ": " + bad);
}

// Prepares the clip; what the Character refuses in the settings is bad input too.
std::unique_ptr<scene::AmplifiedClip> amplify(const scene::ClipSource& source, const ClipOptions& o) {
  check_joints(source, o);
  try {
    return std::make_unique<scene::AmplifiedClip>(source, o.settings);
  } catch (const scene::ClipError& e) {
    throw UsageError(e.what());
  }
}

void note_legs(const scene::AmplifiedClip& clip, const ClipOptions& o) {
  if (o.settings.foot_lock && !clip.has_legs())
    std::fprintf(stderr,
                 "toonamp: note: %s: no legs found, by joint name (foot, ankle) or by the skeleton's shape (two end "
                 "chains that reach the floor); --foot-lock does nothing\n",
                 o.input.c_str());
}

// A BVH stores no scales, and positions only where a joint has position channels: the bake
// loses the squash of a bone drawn by scale (one along a local axis) or whose tip has none.
void note_squash_in_bake(const scene::ClipSource& source, const ClipOptions& o) {
  std::string lost;
  for (const std::string& name : o.settings.bone_squash) {
    const int j = source.skeleton.find(name);
    int child = -1;
    for (int k = j + 1; k < source.skeleton.size() && child < 0; ++k)
      if (source.skeleton.joints[k].parent == j) child = k;
    if (j < 0 || child < 0) continue;
    const glm::vec3 offset = source.skeleton.joints[child].rest_offset;
    bool along_axis = false;
    for (int a = 0; a < 3; ++a) along_axis = along_axis || std::fabs(offset[a]) > 0.99f * glm::length(offset);
    if (along_axis || !source.curves->layout[child].has_position()) lost += (lost.empty() ? "" : ", ") + name;
  }
  if (!lost.empty())
    std::fprintf(stderr, "toonamp: note: --bone-squash: a BVH has no scale channels; the bake leaves out the squash of %s\n",
                 lost.c_str());
}

// "rendering [=====     ]  45%" on stderr, only when stderr is a terminal and the work takes
// longer than 0.4 s (TOONAMP_PROGRESS=1: however short, for tests).
class Progress {
 public:
  explicit Progress(const char* what)
      : what_(what), tty_(isatty(STDERR_FILENO) != 0), always_(std::getenv("TOONAMP_PROGRESS") &&
                                                                           std::string(std::getenv("TOONAMP_PROGRESS")) == "1") {}
  void step(int done, int total) {
    total_ = total;
    if (!tty_) return;
    const auto now = std::chrono::steady_clock::now();
    if (!shown_ && !always_ && now - start_ < std::chrono::milliseconds(400)) return;  // short work: no bar
    if (shown_ && now - last_ < std::chrono::milliseconds(100) && done < total_) return;
    shown_ = true;
    last_ = now;
    const int width = 30, filled = total_ > 0 ? done * width / total_ : width;
    std::fprintf(stderr, "\r%s [%.*s%*s] %3d%%", what_, filled, "==============================", width - filled, "",
                 total_ > 0 ? done * 100 / total_ : 100);
    std::fflush(stderr);
  }
  // Ends the bar's line (before anything else is printed).
  void finish() {
    if (shown_) std::fprintf(stderr, "\n");
    shown_ = false;
  }
  ~Progress() { finish(); }

 private:
  const char* what_;
  int total_ = 0;
  bool tty_, always_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_;
};

}  // namespace

int clip_command(Args& args) {
  const ClipOptions o = parse(args, "clip");
  warn_alone(o);
  const scene::ClipSource source = load(o);
  const std::unique_ptr<scene::AmplifiedClip> clip = amplify(source, o);
  scene::AmplifiedClip& amplified = *clip;
  note_legs(amplified, o);
  std::vector<std::string> notes;
  ClipCharacters characters = app::make_clip_characters(source, &notes);
  for (const std::string& n : notes) std::fprintf(stderr, "toonamp: note: %s\n", n.c_str());

  auto device = render::Device::create();
  render::StrokeRenderer renderer(*device);
  app::ClipReel reel(renderer, amplified, characters, o.size.width, o.size.height);
  if (!o.gif.empty()) {
    Progress progress("rendering");
    app::write_clip_gif(reel, o.gif, [&](int done, int total) { progress.step(done, total); });
    progress.finish();
    std::printf("%s\n", o.gif.c_str());
  } else {
    render::write_png(o.png, reel.frame(static_cast<int>(std::lround(o.phase * (reel.frame_count() - 1)))));
    std::printf("%s\n", o.png.c_str());
  }
  return device->validation_messages() == 0 ? 0 : 1;
}

int bake_command(Args& args) {
  const ClipOptions o = parse(args, "bake");
  warn_alone(o);
  const scene::ClipSource source = load(o);
  const std::unique_ptr<scene::AmplifiedClip> clip = amplify(source, o);
  scene::AmplifiedClip& amplified = *clip;
  note_legs(amplified, o);
  note_squash_in_bake(source, o);
  Progress progress("baking");
  scene::bake_to_bvh(amplified, o.out, [&](int done, int total) { progress.step(done, total); });
  progress.finish();
  std::printf("%s\n", o.out.c_str());
  return 0;
}

}  // namespace toonamp::cli
