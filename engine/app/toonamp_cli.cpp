// toonamp: render scenes offscreen (lavapipe when there is no GPU).
//
// Exit codes: 0 done; 2 bad input (usage, unreadable or malformed file, bad size);
// 1 anything else (no Vulkan device, a failed write).

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

#include "cli_args.h"
#include "toonamp/io/scene.h"
#include "toonamp/render/device.h"
#include "toonamp/render/image.h"
#include "toonamp/render/stroke_renderer.h"
#include "toonamp/version.h"

namespace toonamp::cli {
namespace {

constexpr const char* kUsage = R"(usage: toonamp <command> [options]

commands:
  render SCENE.json --out FILE.png [--size WxH]
      Render a scene offscreen to a PNG. --size fits the scene's canvas into WxH
      (default: the canvas size).
  version
      Print the version.

environment:
  TOONAMP_DEVICE=<substring>  use the Vulkan device whose name contains it
  TOONAMP_VALIDATION=1        enable the Khronos validation layer; messages go to stderr

exit codes: 0 done, 2 bad input, 1 other failure
)";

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

int render_command(Args& args) {
  std::string scene_path, out_path;
  std::optional<Size> size;
  while (!args.done()) {
    const std::string a = args.next();
    if (a == "--out" || a == "-o") {
      out_path = args.value_of(a);
    } else if (a == "--size") {
      size = parse_size(args.value_of(a), a);
    } else if (a.rfind("-", 0) == 0 && a.size() > 1) {
      throw UsageError("render: unknown option " + a);
    } else if (scene_path.empty()) {
      scene_path = a;
    } else {
      throw UsageError("render: more than one scene given (" + scene_path + ", " + a + ")");
    }
  }
  if (scene_path.empty()) throw UsageError("render: no scene given");
  if (out_path.empty()) throw UsageError("render: --out FILE.png is required");
  check_output_path(out_path, ".png");

  const io::Scene scene = io::load_scene(scene_path);
  const Size target = size.value_or(Size{scene.canvas.width, scene.canvas.height});
  if (std::uint64_t(target.width) * target.height > kMaxPixels)
    throw UsageError(scene_path + ": the canvas is larger than " + std::to_string(kMaxPixels) +
                     " pixels; pass --size to render it smaller");

  auto device = render::Device::create();
  render::StrokeRenderer renderer(*device);
  render::Frame frame;
  frame.width = target.width;
  frame.height = target.height;
  frame.background = scene.canvas.background;
  frame.view = fit_view(scene.canvas, target);
  const render::Image image = renderer.render(frame, scene.strokes);
  render::write_png(out_path, image);
  std::printf("%s\n", out_path.c_str());
  return device->validation_messages() == 0 ? 0 : 1;
}

int run(int argc, char** argv) {
  if (argc < 2) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  const std::string command = argv[1];
  Args args(argc, argv, 2);
  if (command == "render") return render_command(args);
  if (command == "version" || command == "--version") {
    std::printf("toonamp %s\n", toonamp::version());
    return 0;
  }
  if (command == "help" || command == "--help" || command == "-h") {
    std::fputs(kUsage, stdout);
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
  } catch (const toonamp::io::ParseError& e) {
    std::fprintf(stderr, "toonamp: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "toonamp: %s\n", e.what());
    return 1;
  }
}
