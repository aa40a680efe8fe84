// toonamp: render scenes and clips offscreen (lavapipe when there is no GPU), bake clips.
//
// Exit codes: 0 done; 2 bad input (usage, unreadable or malformed file, bad size);
// 1 anything else (no Vulkan device, a failed write).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <new>
#include <optional>
#include <string>

#include "cli_args.h"
#include "cli_help.h"
#include "clip_command.h"
#include "style_options.h"
#include "toonamp/render/gif.h"
#include "toonamp/scene/file_error.h"
#include "toonamp/scene/player.h"
#include "toonamp/io/scene.h"
#include "toonamp/render/device.h"
#include "toonamp/render/error.h"
#include "toonamp/render/image.h"
#include "toonamp/render/stroke_renderer.h"
#include "toonamp/version.h"

namespace toonamp::cli {
namespace {

// Bad input found before any work: the output file must not exist afterwards either.
void check_output_path(const std::string& path, const std::string& extension) {
  const std::filesystem::path p(path);
  if (p.extension() != extension)
    throw UsageError(path + ": the output file must end in " + extension);
  const auto dir = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(dir))
    throw UsageError(path + ": the folder " + dir.string() + " does not exist");
}

// Uniform scale that fits the canvas into the target, centred.
render::View fit_view(const io::Canvas& canvas, Size size) {
  const float sx = static_cast<float>(size.width) / static_cast<float>(canvas.width);
  const float sy = static_cast<float>(size.height) / static_cast<float>(canvas.height);
  render::View view;
  view.scale = std::min(sx, sy);
  const float offset_x = (static_cast<float>(size.width) - canvas.width * view.scale) * 0.5f;
  const float offset_y = (static_cast<float>(size.height) - canvas.height * view.scale) * 0.5f;
  view.origin = {-offset_x / view.scale, -offset_y / view.scale};
  return view;
}

scene::Overlays overlays_of(const std::string& list) {
  try {
    return scene::parse_overlays(list);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--overlay: ") + e.what());
  }
}

float phase_of(const std::string& text) {
  char* end = nullptr;
  const float p = std::strtof(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !(p >= 0.f && p < 1.f))
    throw UsageError("--phase " + text + ": expected a number in [0, 1)");
  return p;
}

int frames_of(const std::string& text) {
  char* end = nullptr;
  const long n = std::strtol(text.c_str(), &end, 10);
  if (end == text.c_str() || *end != '\0' || n < 1 || n > 1000)
    throw UsageError("--frames " + text + ": expected a whole number from 1 to 1000");
  return static_cast<int>(n);
}

std::string folder_of(const std::string& path) {
  const auto parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? "." : parent.string();
}

// One loop of a scene, frame by frame: frame i shows time i·T/n once the animation has settled
// into its loop (Player::settle: follow-through and trails come back to where they were a loop
// before), so frame n would be frame 0 again and the GIF's seam is seamless.
class LoopRecorder {
 public:
  LoopRecorder(const io::Scene& scene, const std::string& scene_path, int frames)
      : player_(scene, folder_of(scene_path)),
        seconds_(io::loop_seconds(scene)),
        frames_(frames > 0 ? frames : scene::loop_frame_count(seconds_, scene.playback.fps)) {
    player_.settle(seconds_, static_cast<float>(frames_) / seconds_);
  }
  int frames() const { return frames_; }
  float frame_seconds() const { return seconds_ / static_cast<float>(frames_); }
  scene::Player& player() { return player_; }
  void advance() { player_.step(frame_seconds()); }

 private:
  scene::Player player_;
  float seconds_;
  int frames_;
};

// The sprite PNGs of the scenes being drawn, each read once (a GIF draws every frame with them).
class SpriteTextures {
 public:
  // Reads every sprite image `scene` names, before any output is written: a missing or bad PNG
  // is bad input (UsageError naming the file).
  void load(const io::Scene& scene, const std::string& scene_path) {
    for (const io::SceneObject& o : scene.objects) {
      if (!o.desc.sprite) continue;
      const std::filesystem::path p(o.sprite_image);
      get(p.is_absolute() ? p.string() : (std::filesystem::path(folder_of(scene_path)) / p).string());
    }
  }
  const render::Image& get(const std::string& path) {
    auto it = images_.find(path);
    if (it != images_.end()) return it->second;
    try {
      return images_.emplace(path, render::read_png(path)).first->second;
    } catch (const render::Error& e) {
      throw UsageError(e.what());
    }
  }

 private:
  std::map<std::string, render::Image> images_;
};

// Sprites first (under everything), then the strokes and overlays, in one frame.
render::Image draw(render::StrokeRenderer& renderer, const render::Frame& frame,
                   scene::Player& player, const scene::Overlays& overlays, SpriteTextures& textures) {
  std::vector<render::SpriteMesh> sprites;
  for (const scene::SpriteDraw& d : player.sprites())
    sprites.push_back({d.vertices, d.uvs, d.columns, d.rows, &textures.get(d.image)});
  return renderer.render(frame, sprites, player.strokes(overlays));
}

render::Frame frame_for(const io::Scene& scene, Size target) {
  render::Frame frame;
  frame.width = target.width;
  frame.height = target.height;
  frame.background = scene.canvas.background;
  frame.view = fit_view(scene.canvas, target);
  return frame;
}

int render_command(Args& args) {
  std::string scene_path, out_path, gif_path;
  std::optional<Size> size;
  std::optional<float> phase;
  int frames = 0;
  scene::Overlays overlays;
  while (!args.done()) {
    const std::string a = args.next();
    if (a == "--out" || a == "-o") {
      out_path = args.value_of(a);
    } else if (a == "--gif") {
      gif_path = args.value_of(a);
    } else if (a == "--size") {
      size = parse_size(args.value_of(a), a);
    } else if (a == "--phase") {
      phase = phase_of(args.value_of(a));
    } else if (a == "--frames") {
      frames = frames_of(args.value_of(a));
    } else if (a == "--overlay" || a == "--overlays") {
      overlays = overlays_of(args.value_of(a));
    } else if (a.rfind("-", 0) == 0 && a.size() > 1) {
      throw UsageError("render: unknown option " + a);
    } else if (scene_path.empty()) {
      scene_path = a;
    } else {
      throw UsageError("render: more than one scene given (" + scene_path + ", " + a + ")");
    }
  }
  if (scene_path.empty()) throw UsageError("render: no scene given");
  if (out_path.empty() && gif_path.empty())
    throw UsageError("render: --out FILE.png is required (or --gif FILE.gif)");
  if (!out_path.empty()) check_output_path(out_path, ".png");
  if (!gif_path.empty()) check_output_path(gif_path, ".gif");
  if (frames > 0 && gif_path.empty()) throw UsageError("render: --frames needs --gif");
  if (phase && out_path.empty()) throw UsageError("render: --phase needs --out FILE.png");

  io::Scene scene;
  scene::check_read(io::load_scene(scene_path, scene));
  const Size target = size.value_or(Size{scene.canvas.width, scene.canvas.height});
  if (std::uint64_t(target.width) * target.height > kMaxPixels)
    throw UsageError(scene_path + ": the canvas is larger than " + std::to_string(kMaxPixels) +
                     " pixels; pass --size to render it smaller");
  SpriteTextures textures;
  textures.load(scene, scene_path);

  auto device = render::Device::create();
  render::StrokeRenderer renderer(*device);
  const render::Frame frame = frame_for(scene, target);

  if (!out_path.empty()) {
    LoopRecorder loop(scene, scene_path, 0);
    const int at = static_cast<int>(std::lround(phase.value_or(0.f) * loop.frames())) % loop.frames();
    for (int i = 0; i < at; ++i) loop.advance();
    render::write_png(out_path, draw(renderer, frame, loop.player(), overlays, textures));
    std::printf("%s\n", out_path.c_str());
  }
  if (!gif_path.empty()) {
    LoopRecorder loop(scene, scene_path, frames);
    std::vector<render::Image> images;
    images.reserve(static_cast<std::size_t>(loop.frames()));
    for (int i = 0; i < loop.frames(); ++i) {
      images.push_back(draw(renderer, frame, loop.player(), overlays, textures));
      loop.advance();
    }
    render::write_gif(gif_path, images, {.frame_seconds = loop.frame_seconds()});
    std::printf("%s\n", gif_path.c_str());
  }
  return device->validation_messages() == 0 ? 0 : 1;
}

// Copies `src` into `dst` with its top-left corner at (x, y).
void blit(render::Image& dst, const render::Image& src, std::uint32_t x, std::uint32_t y) {
  for (std::uint32_t row = 0; row < src.height && y + row < dst.height; ++row) {
    const std::size_t n = std::min<std::size_t>(src.width, dst.width - x) * 4;
    std::copy_n(&src.rgba[std::size_t(row) * src.width * 4], n,
                &dst.rgba[(std::size_t(y + row) * dst.width + x) * 4]);
  }
}

int sheet_command(Args& args) {
  std::string out_path;
  std::vector<std::string> scenes;
  int columns = 5;
  Size cell{240, 180};
  scene::Overlays overlays;
  while (!args.done()) {
    const std::string a = args.next();
    if (a == "--columns") {
      columns = frames_of(args.value_of(a));
      if (columns > 32) throw UsageError("--columns: at most 32");
    } else if (a == "--cell") {
      cell = parse_size(args.value_of(a), a);
    } else if (a == "--overlay" || a == "--overlays") {
      overlays = overlays_of(args.value_of(a));
    } else if (a.rfind("-", 0) == 0 && a.size() > 1) {
      throw UsageError("sheet: unknown option " + a);
    } else if (out_path.empty()) {
      out_path = a;
    } else {
      scenes.push_back(a);
    }
  }
  if (out_path.empty() || scenes.empty()) throw UsageError("sheet: usage: sheet OUT.png SCENE.json...");
  check_output_path(out_path, ".png");
  const std::uint64_t w = std::uint64_t(cell.width) * columns, h = std::uint64_t(cell.height) * scenes.size();
  if (w > kMaxSide || h > kMaxSide || w * h > kMaxPixels) throw UsageError("sheet: the sheet would be too large");
  std::vector<io::Scene> loaded;
  SpriteTextures textures;
  for (const std::string& path : scenes) {  // all parse (and their sprites load) first
    scene::check_read(io::load_scene(path, loaded.emplace_back()));
    textures.load(loaded.back(), path);
  }

  auto device = render::Device::create();
  render::StrokeRenderer renderer(*device);
  render::Image sheet{static_cast<std::uint32_t>(w), static_cast<std::uint32_t>(h),
                      std::vector<std::uint8_t>(w * h * 4, 255)};
  for (std::size_t row = 0; row < loaded.size(); ++row) {
    LoopRecorder loop(loaded[row], scenes[row], 0);
    const render::Frame frame = frame_for(loaded[row], cell);
    int shown = 0;
    for (int i = 0; i < loop.frames() && shown < columns; ++i) {
      // Evenly spread moments of the loop.
      if (i * columns >= shown * loop.frames()) {
        blit(sheet, draw(renderer, frame, loop.player(), overlays, textures), cell.width * shown, cell.height * row);
        ++shown;
      }
      loop.advance();
    }
  }
  render::write_png(out_path, sheet);
  std::printf("%s\n", out_path.c_str());
  return device->validation_messages() == 0 ? 0 : 1;
}

int run(int argc, char** argv) {
  if (argc < 2) {
    std::fputs(full_help().c_str(), stderr);
    return 2;
  }
  const std::string command = argv[1];
  // `toonamp COMMAND ... --help` (anywhere after the command) and `toonamp help COMMAND`.
  const bool help_asked = std::any_of(argv + 2, argv + argc, [](const char* a) {
    return std::string(a) == "--help" || std::string(a) == "-h";
  });
  const std::string help_of = command == "help" && argc > 2 ? argv[2] : help_asked ? command : "";
  if (!help_of.empty()) {
    const std::string text = command_help(help_of);
    if (text.empty()) throw UsageError("unknown command '" + help_of + "' (try toonamp --help)");
    std::fputs(text.c_str(), stdout);
    return 0;
  }
  Args args(argc, argv, 2);
  if (command == "render") return render_command(args);
  if (command == "sheet") return sheet_command(args);
  if (command == "clip") return clip_command(args);
  if (command == "bake") return bake_command(args);
  if (command == "style") return style_command(args);
  if (command == "version" || command == "--version") {
    std::printf("toonamp %s\n", toonamp::version());
    return 0;
  }
  if (command == "help" || command == "--help" || command == "-h") {
    std::fputs(full_help().c_str(), stdout);
    return 0;
  }
  throw UsageError("unknown command '" + command + "' (try toonamp --help)");
}

}  // namespace
}  // namespace toonamp::cli

int main(int argc, char** argv) {
  try {
    return toonamp::cli::run(argc, argv);
  } catch (const toonamp::cli::UsageError& e) {
    std::fprintf(stderr, "toonamp: %s\n", e.what());
    return 2;
  } catch (const toonamp::scene::InputError& e) {  // file:line:column: what
    std::fprintf(stderr, "toonamp: %s\n", e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "toonamp: out of memory (a smaller --size, or a shorter clip, needs less)\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "toonamp: %s\n", e.what());
    return 1;
  }
}
