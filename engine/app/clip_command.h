#pragma once
// The CLI's clip commands (clip_command.cpp):
//   toonamp clip IN.(bvh|gltf|glb) --gif OUT.gif [options]   original | amplified, side by side
//   toonamp bake IN.bvh [options] -o OUT.bvh                  the amplified clip as BVH
// options: the AMPLIFY table (clip_options.h), --clip NAME (glTF animation), --size WxH and --phase P
// (clip only); the help (cli_help.h) lists them with their ranges. Bad input throws UsageError or
// scene::InputError ("file:line:col: what"): exit 2, nothing written; so does a bake onto its own
// input. The reader's warnings and options that do nothing alone are said on stderr.

#include "cli_args.h"

namespace toonamp::cli {

int clip_command(Args& args);
int bake_command(Args& args);

}  // namespace toonamp::cli
