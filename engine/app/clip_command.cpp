// `toonamp clip` and `toonamp bake`: joint-curve amplification of a BVH or glTF clip (DESIGN.md
// §4), rendered as original | amplified side by side, or baked to BVH.
//
// Amplified pose at output time t:  s = time shift's source time of t (or t);
//   pose = exaggerated (then cartoon-filtered) clip at s;  foot lock at s on the original timeline.

#include "clip_command.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "toonamp/io/bvh.h"
#include "toonamp/io/gltf.h"
#include "toonamp/render/device.h"
#include "toonamp/render/gif.h"
#include "toonamp/render/skinned_character.h"
#include "toonamp/render/stroke_renderer.h"
#include "toonamp/skeleton/cartoon_filter.h"
#include "toonamp/skeleton/channels.h"
#include "toonamp/skeleton/exaggerate.h"
#include "toonamp/skeleton/foot_lock.h"
#include "toonamp/skeleton/time_shift.h"

namespace toonamp::cli {
namespace {

struct ClipOptions {
  std::string input, gif, out, png;
  float phase = 0.f;  // --phase, for --out FRAME.png
  float exaggerate = 15.f;  // C, degrees
  ExaggerateMode mode = ExaggerateMode::detail_preserving;
  bool foot_lock = false;
  std::optional<float> time_shift;      // amount
  std::optional<float> cartoon_filter;  // A
  std::string clip_name;
  Size size{640, 300};
};

float number_of(const std::string& text, const std::string& flag, float lo, float hi) {
  char* end = nullptr;
  const float v = std::strtof(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !std::isfinite(v) || v < lo || v > hi) {
    char range[64];
    std::snprintf(range, sizeof range, "%g to %g", double(lo), double(hi));
    throw UsageError(flag + " " + text + ": expected a number from " + range);
  }
  return v;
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

ClipOptions parse(Args& args, const std::string& command) {
  ClipOptions o;
  while (!args.done()) {
    const std::string a = args.next();
    if (a == "--gif" && command == "clip") {
      o.gif = args.value_of(a);
    } else if ((a == "-o" || a == "--out") && command == "bake") {
      o.out = args.value_of(a);
    } else if ((a == "-o" || a == "--out") && command == "clip") {
      o.png = args.value_of(a);
    } else if (a == "--phase" && command == "clip") {
      o.phase = number_of(args.value_of(a), a, 0.f, 1.f);
    } else if (a == "--exaggerate") {
      o.exaggerate = number_of(args.value_of(a), a, -360.f, 360.f);
    } else if (a == "--mode") {
      const std::string m = args.value_of(a);
      if (m == "paper") o.mode = ExaggerateMode::paper;
      else if (m == "detail") o.mode = ExaggerateMode::detail_preserving;
      else throw UsageError("--mode " + m + ": expected paper or detail");
    } else if (a == "--foot-lock") {
      o.foot_lock = true;
    } else if (a == "--time-shift") {
      o.time_shift = number_of(args.value_of(a), a, -0.9f, 0.9f);
    } else if (a == "--cartoon-filter") {
      o.cartoon_filter = number_of(args.value_of(a), a, -10.f, 10.f);
    } else if (a == "--clip") {
      o.clip_name = args.value_of(a);
    } else if (a == "--size" && command == "clip") {
      o.size = parse_size(args.value_of(a), a);
      if (o.size.width < 2) throw UsageError("--size: at least 2 pixels wide (two halves)");
    } else if (a.rfind("-", 0) == 0 && a.size() > 1) {
      throw UsageError(command + ": unknown option " + a);
    } else if (o.input.empty()) {
      o.input = a;
    } else {
      throw UsageError(command + ": more than one input given (" + o.input + ", " + a + ")");
    }
  }
  if (o.input.empty()) throw UsageError(command + ": no input clip given");
  const std::string ext = lower_extension(o.input);
  if (command == "bake") {
    if (ext != ".bvh") throw UsageError(o.input + ": bake reads a .bvh file");
    if (o.out.empty()) throw UsageError("bake: -o OUT.bvh is required");
    check_output_path(o.out, ".bvh");
  } else {
    if (ext != ".bvh" && ext != ".gltf" && ext != ".glb")
      throw UsageError(o.input + ": expected a .bvh, .gltf or .glb file");
    if (o.gif.empty() && o.png.empty()) throw UsageError("clip: --gif OUT.gif is required (or --out FRAME.png)");
    if (!o.gif.empty()) check_output_path(o.gif, ".gif");
    if (!o.png.empty()) check_output_path(o.png, ".png");
    // Drawn at twice the size (see kSupersample): each half at most 4096 x 4096 before that.
    if (o.size.width > 8192 || o.size.height > 4096)
      throw UsageError("--size " + std::to_string(o.size.width) + "x" + std::to_string(o.size.height) +
                       ": at most 8192x4096 for a clip");
  }
  if (!o.clip_name.empty() && ext == ".bvh") throw UsageError("--clip names a glTF animation; a BVH has one clip");
  return o;
}

// What a file gives: a skeleton, its clip, channel curves (BVH) and the models to draw.
struct Loaded {
  Skeleton skeleton;
  Clip clip;
  std::optional<ChannelCurves> curves;
  std::vector<render::SkinnedModel> models;
  bool generated_body = false;
};

Loaded load(const ClipOptions& o, bool with_models) {
  Loaded l;
  if (lower_extension(o.input) == ".bvh") {
    io::Bvh bvh = io::read_bvh(o.input);
    if (bvh.curves.frame_count < 2) throw UsageError(o.input + ": the clip has fewer than 2 frames");
    l.skeleton = std::move(bvh.skeleton);
    l.clip = to_clip(l.skeleton, bvh.curves);
    l.curves = std::move(bvh.curves);
  } else {
    io::Gltf gltf = io::read_gltf(o.input);
    if (gltf.animations.empty()) throw UsageError(o.input + ": the file has no animation");
    const io::GltfAnimation* anim = &gltf.animations.front();
    if (!o.clip_name.empty()) {
      anim = nullptr;
      std::string names;
      for (const io::GltfAnimation& a : gltf.animations) {
        if (a.name == o.clip_name) anim = &a;
        names += (names.empty() ? "" : ", ") + (a.name.empty() ? std::string("(unnamed)") : a.name);
      }
      if (!anim) throw UsageError("--clip " + o.clip_name + ": " + o.input + " has no such animation (it has: " + names + ")");
    }
    if (anim->clip.frame_count < 2) throw UsageError(o.input + ": the animation has fewer than 2 keys");
    l.skeleton = gltf.skeleton;
    l.clip = anim->clip;
    if (with_models) {
      std::vector<std::string> notes;
      l.models = render::read_gltf_models(o.input, gltf, &notes);
      for (const std::string& n : notes) std::fprintf(stderr, "toonamp: note: %s\n", n.c_str());
    }
  }
  if (const std::string bad = validate(l.skeleton, l.clip); !bad.empty()) throw UsageError(o.input + ": " + bad);
  if (with_models && l.models.empty()) {
    l.models.push_back(render::cartoon_body(l.skeleton, moving_root(l.skeleton, l.clip)));
    l.generated_body = true;
  }
  return l;
}

// The amplified clip as a function of output time.
class Amplified {
 public:
  Amplified(const Loaded& l, const ClipOptions& o) : skeleton_(l.skeleton) {
    ExaggerateSettings settings;
    settings.mode = o.mode;
    clip_ = bake(prepare_exaggeration(l.skeleton, l.clip, l.curves ? &*l.curves : nullptr, settings), o.exaggerate);
    if (o.cartoon_filter) clip_ = bake(prepare_cartoon_filter(l.skeleton, clip_), *o.cartoon_filter);
    if (o.time_shift) {
      TimeShiftSettings ts;
      ts.amount = *o.time_shift;
      shift_ = prepare_time_shift(l.skeleton, clip_, ts);
    }
    if (o.foot_lock) {
      const std::vector<Limb> legs = find_legs(l.skeleton);
      if (legs.empty())
        std::fprintf(stderr, "toonamp: note: %s: no joint named foot or ankle; --foot-lock does nothing\n",
                     o.input.c_str());
      lock_ = prepare_foot_lock(l.skeleton, l.clip, legs);
      state_ = make_foot_lock_state(l.skeleton);
    }
  }
  double duration() const { return shift_ ? shift_->duration : clip_.duration(); }
  void pose_at(double t, Pose& pose) {
    const double s = shift_ ? source_time(*shift_, t) : t;
    sample(clip_, s, pose);
    if (lock_) apply_foot_lock(skeleton_, *lock_, s, pose, state_);
  }

 private:
  const Skeleton& skeleton_;
  Clip clip_;
  std::optional<TimeShift> shift_;
  std::optional<FootLock> lock_;
  FootLockState state_;
};

// "rendering [=====     ]  45%" on stderr, only when stderr is a terminal and the work takes
// longer than 0.4 s (TOONAMP_PROGRESS=1: however short, for tests).
class Progress {
 public:
  Progress(const char* what, int total)
      : what_(what), total_(total), tty_(isatty(STDERR_FILENO) != 0), always_(std::getenv("TOONAMP_PROGRESS") &&
                                                                           std::string(std::getenv("TOONAMP_PROGRESS")) == "1") {}
  void step(int done) {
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
  int total_;
  bool tty_, always_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_;
};

// Box filter: each k x k block of an opaque image becomes one pixel.
render::Image downsample(const render::Image& big, std::uint32_t k) {
  render::Image out{big.width / k, big.height / k, {}};
  out.rgba.resize(std::size_t(out.width) * out.height * 4);
  for (std::uint32_t y = 0; y < out.height; ++y)
    for (std::uint32_t x = 0; x < out.width; ++x)
      for (int c = 0; c < 4; ++c) {
        unsigned sum = 0;
        for (std::uint32_t dy = 0; dy < k; ++dy)
          for (std::uint32_t dx = 0; dx < k; ++dx)
            sum += big.rgba[((std::size_t(y) * k + dy) * big.width + x * k + dx) * 4 + c];
        out.rgba[(std::size_t(y) * out.width + x) * 4 + c] = std::uint8_t((sum + k * k / 2) / (k * k));
      }
  return out;
}

}  // namespace

int clip_command(Args& args) {
  const ClipOptions o = parse(args, "clip");
  Loaded l = load(o, true);
  Amplified amplified(l, o);

  // Two characters (the same models), posed by the original and by the amplified clip.
  std::vector<render::SkinnedModel> second = l.models;
  if (l.generated_body) second.front().base_color = {0.42f, 0.66f, 0.96f, 1.f};
  render::SkinnedCharacter original(l.skeleton, std::move(l.models)), amplified_character(l.skeleton, std::move(second));

  const double fps = std::min(25.0, 1.0 / l.clip.frame_time);
  const double duration = std::max(l.clip.duration(), amplified.duration());
  const int frames = std::clamp(static_cast<int>(std::lround(duration * fps)) + 1, 2, 1500);
  const double step = duration / (frames - 1);

  // One camera for both halves, framing both over the whole clip.
  const std::uint32_t half = o.size.width / 2;
  Pose pose = rest_pose(l.skeleton);
  render::Bounds bounds;
  for (int i = 0; i < 64; ++i) {
    const double t = duration * i / 63.0;
    sample(l.clip, std::min(t, l.clip.duration()), pose);
    original.set_pose(pose);
    original.add_to(bounds);
    amplified.pose_at(std::min(t, amplified.duration()), pose);
    amplified_character.set_pose(pose);
    amplified_character.add_to(bounds);
  }
  // Look across the way the character travels (its root from the first frame to the last),
  // when it travels at all; else across the longer side of the box.
  render::SideViewSettings view;
  const int root = std::max(0, moving_root(l.skeleton, l.clip));
  std::vector<glm::mat4> world(static_cast<std::size_t>(l.skeleton.size()));
  sample(l.clip, 0.0, pose);
  forward_kinematics(l.skeleton, pose, world);
  const glm::vec3 start = position_of(world[root]);
  sample(l.clip, l.clip.duration(), pose);
  forward_kinematics(l.skeleton, pose, world);
  glm::vec3 travel = position_of(world[root]) - start;
  travel.y = 0.f;
  if (glm::length(travel) > 0.25f * std::max(bounds.size().y, 1e-6f)) view.travel = travel;
  // Meshes have no anti-aliasing of their own: each half is drawn at kSupersample times the
  // size and box-filtered down.
  constexpr std::uint32_t kSupersample = 2;
  const std::uint32_t big_w = half * kSupersample, big_h = o.size.height * kSupersample;
  render::MeshScene scene;
  scene.camera = render::side_view(bounds, big_w, big_h, view);

  auto device = render::Device::create();
  render::StrokeRenderer renderer(*device);
  render::Frame frame;
  frame.width = big_w;
  frame.height = big_h;
  frame.background = {0.97f, 0.95f, 0.9f, 1.f};
  std::vector<render::Image> images;
  images.reserve(static_cast<std::size_t>(frames));
  std::vector<Stroke> strokes;
  Progress progress("rendering", o.gif.empty() ? 1 : frames);
  auto draw = [&](render::SkinnedCharacter& c) {
    scene.meshes = c.draws();
    strokes = {render::ground_line(scene.camera, bounds.min, float(big_w), 3.f * kSupersample)};
    if (l.generated_body)
      render::bone_strokes(c.skeleton(), c.world(), scene.camera,
                           {.min_width = 2.f * kSupersample, .max_width = 26.f * kSupersample, .motion_root = root},
                           strokes);
    return downsample(renderer.render(frame, {}, scene, strokes), kSupersample);
  };
  // --out: one frame, at --phase of the clip.
  const int first = o.gif.empty() ? static_cast<int>(std::lround(o.phase * (frames - 1))) : 0;
  const int last = o.gif.empty() ? first + 1 : frames;
  for (int i = first; i < last; ++i) {
    const double t = i * step;
    sample(l.clip, std::min(t, l.clip.duration()), pose);
    original.set_pose(pose);
    amplified.pose_at(std::min(t, amplified.duration()), pose);
    amplified_character.set_pose(pose);
    const render::Image left = draw(original), right = draw(amplified_character);
    render::Image both{half * 2, o.size.height, std::vector<std::uint8_t>(std::size_t(half) * 2 * o.size.height * 4)};
    for (std::uint32_t y = 0; y < o.size.height; ++y) {
      std::copy_n(&left.rgba[std::size_t(y) * half * 4], half * 4, &both.rgba[std::size_t(y) * half * 8]);
      std::copy_n(&right.rgba[std::size_t(y) * half * 4], half * 4, &both.rgba[std::size_t(y) * half * 8 + half * 4]);
      // A thin divider between the halves.
      for (int c = 0; c < 3; ++c) both.rgba[std::size_t(y) * half * 8 + half * 4 + c] = 150;
    }
    images.push_back(std::move(both));
    progress.step(i - first + 1);
  }
  progress.finish();
  if (!o.gif.empty()) {
    render::write_gif(o.gif, images, {.frame_seconds = step});
    std::printf("%s\n", o.gif.c_str());
  } else {
    render::write_png(o.png, images.front());
    std::printf("%s\n", o.png.c_str());
  }
  return device->validation_messages() == 0 ? 0 : 1;
}

int bake_command(Args& args) {
  const ClipOptions o = parse(args, "bake");
  Loaded l = load(o, false);
  Amplified amplified(l, o);
  // One key per original frame time over the amplified duration.
  Clip out;
  out.frame_time = l.clip.frame_time;
  out.joint_count = l.clip.joint_count;
  out.frame_count = std::max(2, static_cast<int>(std::lround(amplified.duration() / out.frame_time)) + 1);
  out.rotations.resize(static_cast<std::size_t>(out.frame_count) * out.joint_count);
  out.translations.resize(out.rotations.size());
  Pose pose = rest_pose(l.skeleton);
  Progress progress("baking", out.frame_count);
  for (int f = 0; f < out.frame_count; ++f) {
    amplified.pose_at(std::min(f * out.frame_time, amplified.duration()), pose);
    for (int j = 0; j < out.joint_count; ++j) {
      out.rotation(f, j) = pose.rotations[j];
      out.translation(f, j) = pose.translations[j];
    }
    progress.step(f + 1);
  }
  progress.finish();
  io::write_bvh(o.out, l.skeleton, to_channel_curves(l.skeleton, out, l.curves->layout));
  std::printf("%s\n", o.out.c_str());
  return 0;
}

}  // namespace toonamp::cli
