#pragma once
// Internal: where the plugin's bytes come from. Every object of a world, its node block and its
// amplifiers' arrays are allocated from one pool per world (WorldMemory), over chunks the kernel
// may back with huge pages. This is the one place a host allocator would plug in: under `chunks_`,
// in place of HugeChunks.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <memory_resource>
#include <new>
#include <utility>
#include <vector>

namespace toonamp::detail {

// Memory in 2 MB chunks that the kernel may back with huge pages (a hint; without it, plain
// pages): a world of a thousand small objects otherwise spreads their state over thousands of
// 4 KB pages, and most first touches in a step are TLB misses.
class HugeChunks final : public std::pmr::memory_resource {
 public:
  static constexpr std::size_t kChunk = std::size_t(2) << 20;

 private:
  void* do_allocate(std::size_t bytes, std::size_t align) override;
  void do_deallocate(void* p, std::size_t bytes, std::size_t align) override;
  bool do_is_equal(const std::pmr::memory_resource& o) const noexcept override { return this == &o; }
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

// One world's memory: a pool (sizes up to 64 KB) over a monotonic buffer of HugeChunks. Freed
// blocks go back to the pool for the next object; chunks are returned when the world goes.
// Not thread-safe (a World is not).
class WorldMemory {
 public:
  std::pmr::memory_resource* resource() { return &pool_; }

 private:
  HugeChunks huge_;
  std::pmr::monotonic_buffer_resource chunks_{HugeChunks::kChunk, &huge_};
  std::pmr::unsynchronized_pool_resource pool_{{0, 64 * 1024}, &chunks_};
};

// --- arrays on cache lines -------------------------------------------------------------------
// The hot arrays start on a cache line (full vector loads from one line). A pool resource may hand
// back a block less aligned than asked (libstdc++ 12's pools do, for some 72-96 byte requests at
// 64), so the arrays live in a plain float vector a line longer, from the first float on a line.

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
