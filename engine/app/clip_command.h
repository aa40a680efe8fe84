#pragma once
// The CLI's clip commands (clip_command.cpp):
//   toonamp clip IN.(bvh|gltf|glb) --gif OUT.gif [options]   original | amplified, side by side
//   toonamp bake IN.bvh [options] -o OUT.bvh                  the amplified clip as BVH
// options: --exaggerate C  --mode paper|detail  --foot-lock  --feet-together F  --jump  --time-shift S
//          --cartoon-filter A
//          --clip NAME (glTF animation)  --size WxH (clip only)
// Bad input throws UsageError or scene::InputError ("file:line:col: what"): exit 2, nothing written.

#include "cli_args.h"

namespace toonamp::cli {

int clip_command(Args& args);
int bake_command(Args& args);

}  // namespace toonamp::cli
