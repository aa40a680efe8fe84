// Where a world's bytes come from (memory.h): the plugin's huge-page resource and the per-world
// memory over the host's resource.
#include "memory.h"

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdlib>
#include <new>

#include "toonamp/memory.h"

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace toonamp {

std::pmr::memory_resource* huge_page_memory() {
  // Never destroyed (a World of static storage duration may outlive this file's statics), and not
  // from the heap: a world over a host's resource asks for it, and must take nothing from the heap.
  alignas(detail::HugePages) static std::byte storage[sizeof(detail::HugePages)];
  static detail::HugePages* const memory = ::new (storage) detail::HugePages;
  return memory;
}

namespace detail {

namespace {

constexpr std::size_t round_up(std::size_t n, std::size_t to) { return (n + to - 1) / to * to; }

std::byte* align_up(std::byte* p, std::size_t align) {
  const std::uintptr_t at = reinterpret_cast<std::uintptr_t>(p);
  return p + (align - at % align) % align;
}

// What new and delete are asked for a small block (the default new alignment at least).
std::align_val_t heap_alignment(std::size_t align) {
  return std::align_val_t(std::max(align, std::size_t(__STDCPP_DEFAULT_NEW_ALIGNMENT__)));
}

}  // namespace

// --- HugePages -------------------------------------------------------------------------------

void* HugePages::do_allocate(std::size_t bytes, std::size_t align) {
  if (bytes < kPage || align > kPage) return ::operator new(bytes, heap_alignment(align));
  const std::size_t size = round_up(bytes, kPage);
#if defined(__linux__)
  // Map a page more than asked and cut the ends off, so the block starts on a 2 MB boundary and
  // the kernel can put a huge page under every 2 MB of it.
  void* raw = mmap(nullptr, size + kPage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) throw std::bad_alloc();
  std::byte* base = static_cast<std::byte*>(raw);
  std::byte* p = align_up(base, kPage);
  if (p > base) munmap(base, std::size_t(p - base));
  if (std::size_t tail = kPage - std::size_t(p - base)) munmap(p + size, tail);
#if defined(MADV_HUGEPAGE)
  madvise(p, size, MADV_HUGEPAGE);
#endif
  return p;
#else
  void* p = std::aligned_alloc(kPage, size);
  if (!p) throw std::bad_alloc();
  return p;
#endif
}

void HugePages::do_deallocate(void* p, std::size_t bytes, std::size_t align) {
  if (bytes < kPage || align > kPage) return ::operator delete(p, heap_alignment(align));  // unsized: clang needs -fsized-deallocation for the sized form
#if defined(__linux__)
  munmap(p, round_up(bytes, kPage));
#else
  std::free(p);
#endif
}

// --- WorldMemory -----------------------------------------------------------------------------

WorldMemory::SizeClass WorldMemory::size_class(std::size_t bytes) {
  constexpr std::size_t kStep = 16, kSmall = kSmallSteps * kStep;
  if (bytes <= kSmall) {
    const std::size_t rounded = round_up(std::max<std::size_t>(bytes, 1), kStep);
    return {rounded / kStep - 1, rounded};
  }
  // 2^e < bytes ≤ 2^(e+1), in classes of 2^e/32.
  const std::size_t e = std::size_t(std::bit_width(bytes - 1)) - 1;
  const std::size_t step = (std::size_t(1) << e) / kClassesPerDoubling;
  const std::size_t rounded = round_up(bytes, step);
  const std::size_t k = rounded / step - kClassesPerDoubling;  // 1..32
  return {kSmallSteps + (e - std::size_t(std::countr_zero(kSmall))) * kClassesPerDoubling + (k - 1), rounded};
}

std::size_t WorldMemory::class_bytes(std::size_t index) {
  constexpr std::size_t kStep = 16, kSmall = kSmallSteps * kStep;
  if (index < kSmallSteps) return (index + 1) * kStep;
  const std::size_t d = (index - kSmallSteps) / kClassesPerDoubling, k = (index - kSmallSteps) % kClassesPerDoubling + 1;
  const std::size_t low = kSmall << d;
  return low + k * (low / kClassesPerDoubling);
}

void* WorldMemory::take(Region& r, std::size_t bytes, std::size_t align) {
  if (!r.cursor) return nullptr;
  std::byte* p = align_up(r.cursor, align);
  if (p > r.end || std::size_t(r.end - p) < bytes) return nullptr;
  r.cursor = p + bytes;
  return p;
}

void WorldMemory::retire(Region& r) {
  std::byte* p = r.cursor ? align_up(r.cursor, 16) : nullptr;
  while (p && p < r.end && std::size_t(r.end - p) >= 16) {
    const std::size_t left = std::min<std::size_t>(std::size_t(r.end - p) / 16 * 16, kLargest);
    SizeClass c = size_class(left);
    if (c.bytes > left) c = {c.index - 1, class_bytes(c.index - 1)};
    free_[c.index][0] = ::new (p) FreeBlock{free_[c.index][0]};
    p += c.bytes;
  }
  r = {};
}

WorldMemory::~WorldMemory() {
  for (Chunk* c = chunks_; c;) {
    Chunk* next = c->next;
    upstream_->deallocate(c, c->bytes, kCacheLine);
    c = next;
  }
}

void* WorldMemory::do_allocate(std::size_t bytes, std::size_t align) {
  if (bytes > kLargest || align > kCacheLine) return upstream_->allocate(bytes, align);
  const SizeClass c = size_class(bytes);
  const bool line = align > 16;
  if (FreeBlock* b = free_[c.index][line]) {
    free_[c.index][line] = b->next;
    return b;
  }
  return carve(c.bytes, line ? kCacheLine : 16);
}

void WorldMemory::do_deallocate(void* p, std::size_t bytes, std::size_t align) {
  if (bytes > kLargest || align > kCacheLine) return upstream_->deallocate(p, bytes, align);
  const SizeClass c = size_class(bytes);
  const bool line = align > 16;
  FreeBlock* b = ::new (p) FreeBlock{free_[c.index][line]};
  free_[c.index][line] = b;
}

void* WorldMemory::carve(std::size_t bytes, std::size_t align) {
  if (void* p = take(spare_, bytes, align)) return p;
  if (void* p = take(current_, bytes, align)) return p;
  // A new chunk: a sixteenth of what the world holds (so little of it waits unused at the end of
  // the last chunk), or over the huge pages half of it (so a world of 4 MB and more gets whole
  // 2 MB chunks, the ones huge pages back), within bounds. A block too big for a quarter of that
  // gets a chunk of its own and the current one stays.
  const std::size_t header = round_up(sizeof(Chunk), kCacheLine);
  const std::size_t share = held_ / (upstream_ == huge_page_memory() ? 2 : 16);
  const std::size_t next = std::clamp(round_up(share, std::size_t(4) << 10), kFirstChunk, kMaxChunk);
  const bool own = header + bytes + align > next / 4;
  const std::size_t size = own ? round_up(header + bytes, kCacheLine) : next;
  std::byte* base = static_cast<std::byte*>(upstream_->allocate(size, kCacheLine));
  chunks_ = ::new (base) Chunk{chunks_, size};
  held_ += size;
  std::byte* p = align_up(base + header, align);
  if (!own) {
    if (current_.left() > spare_.left()) std::swap(current_, spare_);
    retire(current_);
    current_ = {p + bytes, base + size};
  }
  return p;
}

}  // namespace detail
}  // namespace toonamp
