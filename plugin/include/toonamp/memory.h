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
// (aligned operator new). A World over it grows its chunks from 16 KB to 2 MB by the time it
// holds 4 MB, so a small world stays small and a large one sits on huge pages. Thread-safe and
// stateless; lives as long as the program, so it may be the upstream of a host's own resource.
// O(1) a call, plus the system's.
TOONAMP_API std::pmr::memory_resource* huge_page_memory();

}  // namespace toonamp
