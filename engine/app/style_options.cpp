// The stylised walk's CLI options and the `style` command (style_options.h).

#include "style_options.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace toonamp::cli {

const char* const kStyleOptionsHelp =
    R"(      --style REF.bvh         the stylised walk (paper 3.3.3): each joint's peaks and troughs move
                              as far as they lie from the neutral walk's in REF; needs
                              --style-neutral (the same skeleton walking plainly)
      --style-neutral N.bvh   the neutral walk --style is measured against; only with --style
      --style-table T.json    a saved style (toonamp style ... -o T.json), by joint name, instead of
                              --style/--style-neutral
      --style-amount A        how much of the style, -3 to 3 (default 1; 0 = none); only with
                              --style or --style-table
)";

const char* const kStyleCommandHelp =
    R"(  style REF.bvh NEUTRAL.bvh -o TABLE.json
      Learns the stylised walk from REF against NEUTRAL (one skeleton; cycles found where a
      foot lands) and writes it as a JSON table by joint name and channel: each channel's
      "maximum" and "minimum" shift in degrees. Edit it by hand, and apply it to any skeleton
      with those joint names with --style-table.
)";

namespace {

float amount_of(const std::string& text, const std::string& flag) {
  char* end = nullptr;
  const float v = std::strtof(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !std::isfinite(v) || std::fabs(v) > scene::kMaxStyleAmount)
    throw UsageError(flag + " " + text + ": expected a number from -3 to 3");
  return v;
}

std::string bvh_path(const std::string& text, const std::string& flag) {
  std::string ext = std::filesystem::path(text).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".bvh") throw UsageError(flag + " " + text + ": expected a .bvh walk");
  return text;
}

}  // namespace

bool parse_style_option(Args& args, const std::string& flag, scene::ClipSettings& settings) {
  if (flag == "--style") settings.style_reference = bvh_path(args.value_of(flag), flag);
  else if (flag == "--style-neutral") settings.style_neutral = bvh_path(args.value_of(flag), flag);
  else if (flag == "--style-table") settings.style_table = args.value_of(flag);
  else if (flag == "--style-amount") settings.style_amount = amount_of(args.value_of(flag), flag);
  else return false;
  return true;
}

void check_style_options(const scene::ClipSettings& s, bool amount_given) {
  if (!s.style_reference.empty() && s.style_neutral.empty())
    throw UsageError("--style " + s.style_reference +
                     " needs --style-neutral NEUTRAL.bvh: the style is how the reference differs from a neutral walk");
  if (s.style_reference.empty() && !s.style_neutral.empty())
    throw UsageError("--style-neutral " + s.style_neutral + " needs --style REF.bvh: the stylised walk to learn from");
  if (!s.style_table.empty() && !s.style_reference.empty())
    throw UsageError("--style-table and --style both give a style: pick one");
  if (amount_given && !s.has_style())
    throw UsageError("--style-amount does nothing without --style (and --style-neutral) or --style-table");
}

int style_command(Args& args) {
  scene::ClipSettings s;
  std::string out;
  while (!args.done()) {
    const std::string a = args.next();
    if (a == "-o" || a == "--out") out = args.value_of(a);
    else if (a.rfind("-", 0) == 0 && a.size() > 1) throw UsageError("style: unknown option " + a);
    else if (s.style_reference.empty()) s.style_reference = bvh_path(a, "style");
    else if (s.style_neutral.empty()) s.style_neutral = bvh_path(a, "style");
    else throw UsageError("style: more than two walks given (REF.bvh NEUTRAL.bvh)");
  }
  if (s.style_neutral.empty()) throw UsageError("style: usage: style REF.bvh NEUTRAL.bvh -o TABLE.json");
  if (out.empty()) throw UsageError("style: -o TABLE.json is required");
  const std::filesystem::path p(out);
  if (p.extension() != ".json") throw UsageError(out + ": the table must end in .json");
  const auto dir = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(dir)) throw UsageError(out + ": the folder " + dir.string() + " does not exist");
  try {
    scene::save_clip_style(s, out);
  } catch (const scene::ClipError& e) {
    throw UsageError(e.what());
  }
  std::printf("%s\n", out.c_str());
  return 0;
}

}  // namespace toonamp::cli
