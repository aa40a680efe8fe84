#pragma once
// The CLI's stylised walk (style_options.cpp): the options `clip` and `bake` share, and the
// `style` command that saves a learned style as a table.
//   --style REF.bvh --style-neutral NEUTRAL.bvh [--style-amount A]   learn, then apply
//   --style-table FILE.json [--style-amount A]                       apply a saved table
//   toonamp style REF.bvh NEUTRAL.bvh -o TABLE.json                  learn and save
// Bad input throws UsageError or scene::InputError ("file:line:col: what"): exit 2.

#include <string>

#include "cli_args.h"
#include "toonamp/scene/clip.h"

namespace toonamp::cli {

// The help lines of the style options (indented as the AMPLIFY list) and of the command.
extern const char* const kStyleOptionsHelp;
extern const char* const kStyleCommandHelp;

// Takes the flag just read; when it is a style option, reads its value into `settings` and
// returns true; otherwise returns false and reads nothing. Throws UsageError for a bad value.
bool parse_style_option(Args& args, const std::string& flag, scene::ClipSettings& settings);

// After all options: throws UsageError when half of the pair is given, when a table and a pair
// are both given, or when --style-amount is given with no style (it would do nothing).
void check_style_options(const scene::ClipSettings& settings, bool amount_given);

// `toonamp style REF.bvh NEUTRAL.bvh -o TABLE.json`: learns the style and writes its table.
int style_command(Args& args);

}  // namespace toonamp::cli
