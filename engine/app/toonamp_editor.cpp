// toonamp-editor: the editor (docs/ARCHITECTURE.md, Editor) in a GLFW window drawn with Vulkan.
//
// Exit codes: 0 done; 2 bad input (usage, a scene that does not open); 1 anything else (no
// display, no Vulkan device, validation messages with TOONAMP_VALIDATION=1).

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "editor_shell.h"
#include "toonamp/version.h"

namespace {

constexpr const char* kUsage = R"(usage: toonamp-editor [SCENE.json | CLIP.bvh | CLIP.gltf | CLIP.glb] [options]

Opens SCENE.json, or an empty canvas. A SCENE.json that does not exist yet is created empty
(so Ctrl+S saves there). A clip (BVH or glTF) opens in the Clip tab beside an empty canvas:
original and amplified side by side, the curve panel's three handles amplify it live.

options:
  --size WxH            window size (default 1280x720)
  --overlay LIST        debug overlays: lattice,path,line_of_action,control_point or all
  --bench-frames N      draw N frames without vsync, print frame-time percentiles, exit
  --no-vsync, --vsync   present without / with waiting for vsync (default: vsync, except
                        with --bench-frames)
  --present-mode M      fifo, mailbox or immediate (falls back to fifo when the surface lacks it)
  --present-inline      present on the main thread (default: a worker thread presents while
                        the next frame's UI runs)
  --frames N            quit after N frames
  --fixed-dt S          advance the animation S seconds per frame (deterministic captures)
  --screenshot OUT.png  F12 writes the window to OUT.png (and the last frame of --frames)
  --gif OUT.gif         record the window into a looping GIF ...
  --gif-frames N        ... of N frames (default 50), from the first frame
  --gif-on-key          ... from when F10 is pressed
  --blit-canvas         copy the canvas into the window with a converting blit (the default
                        draws it red/blue-swapped and copies the bytes; same pixels)
  --log-input           print how many input events arrived and went to the canvas
  --version             print the version and whether the editor core is built in

environment:
  TOONAMP_DEVICE=<substring>  use the Vulkan device whose name contains it
  TOONAMP_VALIDATION=1        Khronos validation; exit 1 if it reported anything
  DISPLAY                     the X server (without a screen: Xvfb :99 & DISPLAY=:99)
)";

struct Usage : std::exception {
  std::string message;
  explicit Usage(std::string m) : message(std::move(m)) {}
};

int whole(const std::string& flag, const std::string& text, int lo, int hi) {
  char* end = nullptr;
  const long n = std::strtol(text.c_str(), &end, 10);
  if (end == text.c_str() || *end != '\0' || n < lo || n > hi)
    throw Usage(flag + " " + text + ": expected a whole number from " + std::to_string(lo) + " to " + std::to_string(hi));
  return int(n);
}

toonamp::app::ShellOptions parse(int argc, char** argv, bool& version) {
  toonamp::app::ShellOptions o;
  bool vsync_set = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw Usage(a + ": needs a value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    } else if (a == "--version") {
      version = true;
    } else if (a == "--size") {
      const std::string v = value();
      const auto x = v.find('x');
      if (x == std::string::npos) throw Usage("--size " + v + ": expected WxH, e.g. 1280x720");
      o.width = whole("--size", v.substr(0, x), 64, 16384);
      o.height = whole("--size", v.substr(x + 1), 64, 16384);
    } else if (a == "--overlay") {
      o.overlays = value();
      try {
        toonamp::scene::parse_overlays(o.overlays);
      } catch (const std::invalid_argument& e) {
        throw Usage(std::string("--overlay: ") + e.what());
      }
    } else if (a == "--bench-frames") {
      o.bench_frames = whole(a, value(), 1, 1000000);
    } else if (a == "--no-vsync") {
      o.vsync = false;
      vsync_set = true;
    } else if (a == "--vsync") {
      o.vsync = true;
      vsync_set = true;
    } else if (a == "--present-mode") {
      o.present_mode = value();
      if (o.present_mode != "fifo" && o.present_mode != "mailbox" && o.present_mode != "immediate")
        throw Usage("--present-mode " + o.present_mode + ": expected fifo, mailbox or immediate");
    } else if (a == "--present-inline") {
      o.present_thread = false;
    } else if (a == "--frames") {
      o.frames = whole(a, value(), 1, 100000000);
    } else if (a == "--fixed-dt") {
      const std::string v = value();
      char* end = nullptr;
      o.fixed_dt = std::strtod(v.c_str(), &end);
      if (end == v.c_str() || *end != '\0' || !(o.fixed_dt >= 0.0 && o.fixed_dt <= 1.0))
        throw Usage("--fixed-dt " + v + ": expected seconds from 0 to 1");
    } else if (a == "--screenshot") {
      o.screenshot = value();
    } else if (a == "--gif") {
      o.gif = value();
      if (o.gif_frames == 0) o.gif_frames = 50;
    } else if (a == "--gif-on-key") {
      o.gif_on_key = true;
    } else if (a == "--gif-frames") {
      o.gif_frames = whole(a, value(), 1, 1000);
    } else if (a == "--blit-canvas") {
      o.blit_canvas = true;
    } else if (a == "--log-input") {
      o.log_input = true;
    } else if (!a.empty() && a[0] == '-') {
      throw Usage("unknown option " + a);
    } else if (o.scene.empty()) {
      o.scene = a;
    } else {
      throw Usage("one scene or clip at a time (got " + o.scene + " and " + a + ")");
    }
  }
  if (o.bench_frames > 0 && !vsync_set) o.vsync = false;
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  toonamp::app::ShellOptions options;
  bool version = false;
  try {
    options = parse(argc, argv, version);
  } catch (const Usage& u) {
    std::fprintf(stderr, "toonamp-editor: %s\n\n%s", u.message.c_str(), kUsage);
    return 2;
  }
  const bool core = toonamp::app::editor_core_built();
  if (version) {
    std::printf("toonamp-editor %s (%s)\n", toonamp::version(), core ? "editor" : "viewer: built without the editor core");
    return 0;
  }
  std::unique_ptr<toonamp::app::ShellContent> content;
  try {
    content = core ? toonamp::app::make_editor_content(options) : toonamp::app::make_viewer_content(options);
  } catch (const toonamp::app::OpenError& e) {
    std::fprintf(stderr, "toonamp-editor: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "toonamp-editor: %s: %s\n", options.scene.c_str(), e.what());
    return 2;
  }
  try {
    return toonamp::app::run_shell(options, *content);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "toonamp-editor: %s\n", e.what());
    return 1;
  }
}
