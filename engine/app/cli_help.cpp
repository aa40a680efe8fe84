// The toonamp CLI's help (cli_help.h).

#include "cli_help.h"

#include <cstdio>

#include "cli_args.h"
#include "clip_options.h"
#include "style_options.h"

namespace toonamp::cli {

namespace {

constexpr std::size_t kFlagColumn = 30;  // where an option's description starts
constexpr std::size_t kLineWidth = 104;

// `first`, then the words of `text` after it, wrapped at kLineWidth; later lines are indented
// by `indent`.
std::string wrapped(const std::string& first, const std::string& text, std::size_t indent) {
  std::string out = first;
  std::size_t column = first.size(), start = 0;
  bool line_start = false;
  while (start < text.size()) {
    std::size_t end = text.find(' ', start);
    if (end == std::string::npos) end = text.size();
    const std::string word = text.substr(start, end - start);
    start = end + 1;
    if (word.empty()) continue;
    if (!line_start && column + 1 + word.size() > kLineWidth && column > indent) {
      out += '\n';
      out.append(indent, ' ');
      column = indent;
      line_start = true;
    }
    if (!line_start) out += ' ', ++column;
    out += word;
    column += word.size();
    line_start = false;
  }
  return out + "\n";
}

// One option: the flag and its value's name, then what it does from kFlagColumn on.
std::string option_line(const std::string& flag, const std::string& what) {
  std::string first = "      " + flag;
  if (first.size() + 1 < kFlagColumn) first.resize(kFlagColumn - 1, ' ');
  return wrapped(first, what, kFlagColumn);
}

std::string number_text(float v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", double(v));
  return text;
}

std::string amplify_help() {
  std::string out = "  AMPLIFY (clip and bake) is any of:\n";
  const scene::ClipSettings defaults;
  for (const AmplifyOption& o : kAmplifyOptions) {
    std::string what = o.text;
    if (o.number)
      what += "; " + range_text(o.lo, o.hi) + o.unit + " (default " + number_text(defaults.*o.number) + o.unit + ")";
    if (o.needs) what += "; only with " + std::string(o.needs) + " (alone it does nothing)";
    out += option_line(std::string(o.flag) + (*o.value ? std::string(" ") + o.value : ""), what);
  }
  out += kStyleOptionsHelp;
  out += "      An unknown joint name is bad input (exit 2); the message lists the close names.\n";
  return out;
}

std::string render_help() {
  return "  render SCENE.json --out FILE.png [--size WxH] [--phase P] [--overlay LIST]\n"
         "  render SCENE.json --gif FILE.gif [--frames N] [--size WxH] [--overlay LIST]\n" +
         wrapped("     ",
                 "Render a scene offscreen: a PNG of one moment of its loop, or a looping GIF of one whole loop.", 6) +
         option_line("--out FILE.png", "a PNG of one moment (-o for short)") +
         option_line("--gif FILE.gif", "a looping GIF of one loop") +
         option_line("--phase P", "with --out: the moment, in [0, 1) of the loop (default 0)") +
         option_line("--frames N", "with --gif: the GIF's frames, 1 to 1000 (default: the scene's fps times its loop length)") +
         option_line("--size WxH", "fit the canvas into WxH, each side 1 to " + std::to_string(kMaxSide) +
                                       ", at most 8192x8192 pixels (default: the canvas size)") +
         option_line("--overlay LIST", "any of lattice,path,line_of_action,control_point or all, separated by commas");
}

std::string sheet_help() {
  return "  sheet OUT.png SCENE.json... [--columns N] [--cell WxH] [--overlay LIST]\n" +
         wrapped("     ", "A contact sheet: one row per scene, N moments of its loop side by side.", 6) +
         option_line("--columns N", "moments per row, 1 to 32 (default 5)") +
         option_line("--cell WxH", "the size of one moment (default 240x180)") +
         option_line("--overlay LIST", "as for render");
}

std::string clip_help() {
  const std::string most = std::to_string(kMaxClipWidth) + "x" + std::to_string(kMaxClipHeight);
  return "  clip CLIP.(bvh|gltf|glb) --gif OUT.gif [AMPLIFY] [--clip NAME] [--size WxH]\n"
         "  clip CLIP.(bvh|gltf|glb) --out FRAME.png [--phase P] [AMPLIFY] [--clip NAME] [--size WxH]\n" +
         wrapped("     ",
                 "The clip and its amplified version side by side (left original, right amplified), seen from the "
                 "side by a camera whose scale is set from the whole clip; a character that travels is followed. "
                 "A glTF file's meshes are drawn skinned with their textures; a BVH gets a generated cartoon body "
                 "and its bones. The GIF is written frame by frame: its memory grows with --size, not with the "
                 "clip's length.",
                 6) +
         option_line("--gif OUT.gif", "the whole clip as a looping GIF, at min(25, the clip's fps) frames a second") +
         option_line("--out FRAME.png", "one frame (-o for short)") +
         option_line("--phase P", "the frame --out draws, 0 to 1 of the clip (default 0); only with --out (alone it "
                                  "does nothing)") +
         option_line("--clip NAME", "a glTF file's animation by name (default: the first); a BVH has one clip") +
         option_line("--size WxH", "the whole picture, both halves: 2x1 to " + most + " (default 640x300)") +
         "      AMPLIFY: as for bake, below.\n";
}

std::string bake_help() {
  return "  bake CLIP.bvh -o OUT.bvh [AMPLIFY]\n" +
         wrapped("     ",
                 "Writes the amplified clip as BVH (same skeleton and channels, one key per frame). OUT must not be "
                 "the input file (under any name or link).",
                 6) +
         option_line("-o OUT.bvh", "the file to write (--out too)") + amplify_help();
}

std::string version_help() { return "  version\n      Print the version.\n"; }

}  // namespace

std::string command_help(const std::string& command) {
  const std::string head = "usage: toonamp " + command + " [options]\n\n";
  if (command == "render") return head + render_help();
  if (command == "sheet") return head + sheet_help();
  if (command == "clip") return head + clip_help() + amplify_help();
  if (command == "bake") return head + bake_help();
  if (command == "version") return head + version_help();
  if (command == "style") return head + kStyleCommandHelp;
  return "";
}

std::string full_help() {
  return "usage: toonamp <command> [options]   (toonamp <command> --help: that command alone)\n\n"
         "commands:\n" +
         render_help() + sheet_help() + clip_help() + bake_help() + kStyleCommandHelp + version_help() +
         "\n"
         "environment:\n"
         "  TOONAMP_DEVICE=<substring>  use the Vulkan device whose name contains it\n"
         "  TOONAMP_VALIDATION=1        enable the Khronos validation layer; messages go to stderr\n"
         "  TOONAMP_PROGRESS=1          clip/bake: show the progress bar (on a terminal) however short\n"
         "\n"
         "exit codes: 0 done, 2 bad input, 1 other failure\n";
}

}  // namespace toonamp::cli
