#pragma once
// Memory the host controls (docs/API.md, "Memory"): a World takes every byte it holds from the
// std::pmr::memory_resource in WorldSettings::memory, and the types that hold arrays
// (Embedding, the amplifiers' contexts, ShapeMatcher, the settings' lists) take one too. This
// header gives the plugin's own resource, the one a World uses when it is given none.

#include <memory_resource>

#include "toonamp/export.h"

namespace toonamp TOONAMP_VISIBLE {

// The plugin's default memory: a request of 2 MB or more gets whole 2 MB pages, aligned to 2 MB,
// and the kernel is asked to back them with huge pages (a hint: plain pages where it declines),
// so a large world's state costs few TLB entries; a smaller request comes from the global heap
// (aligned operator new). A World grows its chunks from small to 2 MB, so only a world of
// several megabytes reaches the huge pages. Thread-safe and stateless; lives as long as the
// program, so it may be the upstream of a host's own resource. O(1) a call, plus the system's.
TOONAMP_API std::pmr::memory_resource* huge_page_memory();

}  // namespace toonamp
