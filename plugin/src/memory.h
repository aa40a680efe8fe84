#pragma once
// Internal: where a world's bytes come from. Every object of a world, its node block, its
// amplifiers' arrays, the shared tables and the world's own lists are allocated from one
// WorldMemory per world, which takes its chunks from the host's resource (WorldSettings::memory)
// or the plugin's (huge_page_memory(), memory.cpp).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <memory_resource>
#include <new>
#include <utility>
#include <vector>

namespace toonamp::detail {

// The plugin's default resource (toonamp::huge_page_memory()): 2 MB pages, hinted huge, for
// requests of 2 MB and more; aligned operator new below. Stateless, so thread-safe.
class HugePages final : public std::pmr::memory_resource {
 public:
  static constexpr std::size_t kPage = std::size_t(2) << 20;

 private:
  void* do_allocate(std::size_t bytes, std::size_t align) override;
  void do_deallocate(void* p, std::size_t bytes, std::size_t align) override;
  bool do_is_equal(const std::pmr::memory_resource& o) const noexcept override { return this == &o; }
};

// One world's memory. Blocks up to kLargest bytes are carved one after another from chunks, so
// what one object asks for at creation lies together; a freed block waits in its size class's
// list for the next request of that class (an object made after one destroyed reuses its
// blocks), and what is left at a chunk's end when a new one starts serves the requests that fit
// it. Chunks grow with the world: kFirstChunk, then a sixteenth of what it holds (half, over
// huge_page_memory(), so that worlds of 4 MB and more get whole 2 MB chunks, the size huge pages
// come in), up to kMaxChunk: a world of one small object takes tens of kilobytes, one of a hundred
// objects wastes little at its last chunk's end. Larger blocks go straight to the upstream and
// back. Everything returns to the upstream when the WorldMemory goes. Not thread-safe (a World is
// not).
class WorldMemory final : public std::pmr::memory_resource {
 public:
  static constexpr std::size_t kFirstChunk = std::size_t(16) << 10;
  static constexpr std::size_t kMaxChunk = std::size_t(2) << 20;
  static constexpr std::size_t kLargest = std::size_t(64) << 10;

  // Chunks and large blocks from `upstream`, which must outlive this. No allocation.
  explicit WorldMemory(std::pmr::memory_resource* upstream) : upstream_(upstream) {}
  ~WorldMemory() override;
  WorldMemory(const WorldMemory&) = delete;
  WorldMemory& operator=(const WorldMemory&) = delete;

  std::pmr::memory_resource* resource() { return this; }
  std::pmr::memory_resource* upstream() const { return upstream_; }
  // Bytes taken from the upstream in chunks (not the large blocks). O(1).
  std::size_t chunk_bytes() const { return held_; }

  // Size classes: 16-byte steps to 1 KB, then thirty-two to each doubling (at most 1/32 lost to
  // rounding); blocks at 16-byte alignment, or 64 where asked for more.
  static constexpr std::size_t kSmallSteps = 64, kClassesPerDoubling = 32, kDoublings = 6;
  static constexpr std::size_t kClasses = kSmallSteps + kClassesPerDoubling * kDoublings;
  struct SizeClass {
    std::size_t index, bytes;
  };
  // The class of a request of `bytes` (1..kLargest). O(1).
  static SizeClass size_class(std::size_t bytes);
  // The bytes of class `index` (< kClasses). O(1).
  static std::size_t class_bytes(std::size_t index);

 private:
  void* do_allocate(std::size_t bytes, std::size_t align) override;
  void do_deallocate(void* p, std::size_t bytes, std::size_t align) override;
  bool do_is_equal(const std::pmr::memory_resource& o) const noexcept override { return this == &o; }
  // A fresh block of `bytes` at `align` from the current chunk, or from a new one.
  void* carve(std::size_t bytes, std::size_t align);
  struct Region {
    std::byte* cursor = nullptr;
    std::byte* end = nullptr;
    std::size_t left() const { return std::size_t(end - cursor); }
  };
  // A block of `bytes` at `align` from `r`, or nullptr if it does not fit.
  static void* take(Region& r, std::size_t bytes, std::size_t align);
  // What is left of `r` goes to the free lists, in the largest blocks that fit.
  void retire(Region& r);

  struct Chunk {
    Chunk* next;
    std::size_t bytes;
  };
  struct FreeBlock {
    FreeBlock* next;
  };
  std::pmr::memory_resource* upstream_;
  Chunk* chunks_ = nullptr;
  // Blocks are carved from the newest chunk and from what was left at the end of the one before
  // (the larger of two ends is kept, the other goes to the free lists), that one first.
  Region current_, spare_;
  std::size_t held_ = 0;
  FreeBlock* free_[kClasses][2] = {};  // [class][aligned to 64]
};

// Deletes a T made by make_in() from the resource it came from.
template <class T>
struct PoolDelete {
  std::pmr::memory_resource* from = nullptr;
  void operator()(T* p) const {
    p->~T();
    from->deallocate(p, sizeof(T), alignof(T));
  }
};
template <class T>
using PoolPtr = std::unique_ptr<T, PoolDelete<T>>;

// A T constructed from `args` in memory from `from`. Allocates; throws what the resource or T's
// constructor throws (and then gives the memory back).
template <class T, class... Args>
PoolPtr<T> make_in(std::pmr::memory_resource* from, Args&&... args) {
  void* p = from->allocate(sizeof(T), alignof(T));
  try {
    return PoolPtr<T>(new (p) T(std::forward<Args>(args)...), PoolDelete<T>{from});
  } catch (...) {
    from->deallocate(p, sizeof(T), alignof(T));
    throw;
  }
}

// --- arrays on cache lines -------------------------------------------------------------------
// The hot arrays start on a cache line (full vector loads from one line). A resource may hand back
// a block less aligned than asked (libstdc++ 12's pools do, for some 72-96 byte requests at 64)
// and a float vector asks for 4, so the arrays live in a plain float vector a line longer, from
// the first float on a line.

inline constexpr std::size_t kCacheLine = 64;
inline constexpr std::size_t kLineFloats = kCacheLine / sizeof(float);

// `count` rounded up to whole cache lines of floats. O(1).
constexpr std::size_t whole_lines(std::size_t count) { return (count + kLineFloats - 1) / kLineFloats * kLineFloats; }

// The first float of `block` on a cache line. The same pointer until the block is resized. O(1).
inline float* cache_line_start(std::pmr::vector<float>& block) {
  const std::uintptr_t at = reinterpret_cast<std::uintptr_t>(block.data());
  return block.data() + (kCacheLine - at % kCacheLine) % kCacheLine / sizeof(float);
}
inline const float* cache_line_start(const std::pmr::vector<float>& block) {
  return cache_line_start(const_cast<std::pmr::vector<float>&>(block));
}

// Sizes `block` (from its own resource) to hold `count` zeros from a cache line on, and returns
// where they start. Allocates; O(count).
inline float* assign_on_lines(std::pmr::vector<float>& block, std::size_t count) {
  block.assign(count + kLineFloats - 1, 0.f);
  return cache_line_start(block);
}

}  // namespace toonamp::detail
