// Where the plugin's bytes come from: huge-page chunks (memory.h).
#include "memory.h"

#include <algorithm>
#include <cstdlib>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace toonamp::detail {

void* HugeChunks::do_allocate(std::size_t bytes, std::size_t align) {
  const std::size_t size = (bytes + kChunk - 1) / kChunk * kChunk;
  void* p = std::aligned_alloc(std::max(align, kChunk), size);
  if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  madvise(p, size, MADV_HUGEPAGE);
#endif
  return p;
}

void HugeChunks::do_deallocate(void* p, std::size_t, std::size_t) { std::free(p); }

}  // namespace toonamp::detail
