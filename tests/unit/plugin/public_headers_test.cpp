// Every public header of the plugin core in one translation unit: names must not clash and
// each header must compile on its own terms (a game includes them together).
#include "toonamp/amplifiers/anticipation.h"
#include "toonamp/amplifiers/arcs.h"
#include "toonamp/amplifiers/follow_through.h"
#include "toonamp/amplifiers/secondary_motion.h"
#include "toonamp/amplifiers/slow_in_out.h"
#include "toonamp/amplifiers/squash_stretch.h"
#include "toonamp/amplifiers/staging.h"
#include "toonamp/amplifiers/time_warp.h"
#include "toonamp/embedding.h"
#include "toonamp/lattice.h"
#include "toonamp/motion.h"
#include "toonamp/path.h"
#include "toonamp/profile.h"
#include "toonamp/skeleton/cartoon_filter.h"
#include "toonamp/skeleton/channels.h"
#include "toonamp/skeleton/clip.h"
#include "toonamp/skeleton/exaggerate.h"
#include "toonamp/skeleton/extrema.h"
#include "toonamp/skeleton/follow_through.h"
#include "toonamp/skeleton/foot_lock.h"
#include "toonamp/skeleton/jump.h"
#include "toonamp/skeleton/pose.h"
#include "toonamp/skeleton/rotation.h"
#include "toonamp/skeleton/skeleton.h"
#include "toonamp/skeleton/skinning.h"
#include "toonamp/skeleton/style.h"
#include "toonamp/skeleton/time_shift.h"
#include "toonamp/skeleton/two_bone_ik.h"
#include "toonamp/solver.h"
#include "toonamp/status.h"
#include "toonamp/stroke.h"
#include "toonamp/toonamp.h"
#include "toonamp/version.h"
#include "toonamp/world.h"

#include <gtest/gtest.h>

TEST(PublicHeaders, AllCompileTogether) {
  // The lattice runtime's and the skeleton's follow-through settings are different types.
  toonamp::FollowThroughSettings lattice;
  toonamp::ChainFollowThroughSettings chain;
  EXPECT_GT(lattice.strength, 0.f);
  EXPECT_GT(chain.frequency, 0.f);
}
