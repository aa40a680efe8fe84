// Where the plugin's bytes come from (memory.h): arrays on cache lines whatever the pool does,
// objects made in a resource and given back to it, a world's memory and the huge-page resource.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <memory_resource>
#include <stdexcept>
#include <vector>

#include "memory.h"
#include "toonamp/memory.h"

namespace toonamp {
namespace {

// The hot arrays must start on a cache line: libstdc++ 12's pool resource hands back 16-aligned
// blocks for some 72-96 byte requests at 64 (UBSan caught a broken alignment promise in the
// scene fuzzer when the world trusted it).
TEST(Memory, ArraysStartOnACacheLineWhateverThePoolDoes) {
  std::pmr::monotonic_buffer_resource chunks{std::size_t(1) << 20};
  std::pmr::unsynchronized_pool_resource pool{{0, 64 * 1024}, &chunks};
  std::vector<std::pmr::vector<float>> blocks;
  for (std::size_t n = 1; n <= 3000; n += (n < 200 ? 1 : 37)) {
    blocks.emplace_back(&pool);
    float* p = detail::assign_on_lines(blocks.back(), n);
    ASSERT_EQ(reinterpret_cast<std::uintptr_t>(p) % detail::kCacheLine, 0u) << n << " floats";
    ASSERT_LE(p + n, blocks.back().data() + blocks.back().size()) << n << " floats";
    for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(p[i], 0.f);
    ASSERT_EQ(detail::cache_line_start(blocks.back()), p) << "the same start when asked again";
  }
  for (std::size_t k = 0; k < blocks.size(); k += 2) blocks[k] = std::pmr::vector<float>(&pool);
  for (std::size_t n = 1; n <= 300; ++n) {  // reusing freed blocks, and growing
    std::pmr::vector<float> v(&pool);
    detail::assign_on_lines(v, n)[n - 1] = 2.f;
    float* p = detail::assign_on_lines(v, 3 * n);
    ASSERT_EQ(reinterpret_cast<std::uintptr_t>(p) % detail::kCacheLine, 0u) << n << " floats";
    EXPECT_EQ(p[n - 1], 0.f) << "assign starts from zeros";
  }
  EXPECT_EQ(detail::whole_lines(1), detail::kLineFloats);
  EXPECT_EQ(detail::whole_lines(detail::kLineFloats), detail::kLineFloats);
  EXPECT_EQ(detail::whole_lines(detail::kLineFloats + 1), 2 * detail::kLineFloats);
}

// Counts the bytes a resource has out.
class Counting final : public std::pmr::memory_resource {
 public:
  std::size_t out = 0, calls = 0;

 private:
  void* do_allocate(std::size_t bytes, std::size_t align) override {
    out += bytes, ++calls;
    return std::pmr::new_delete_resource()->allocate(bytes, align);
  }
  void do_deallocate(void* p, std::size_t bytes, std::size_t align) override {
    out -= bytes;
    std::pmr::new_delete_resource()->deallocate(p, bytes, align);
  }
  bool do_is_equal(const std::pmr::memory_resource& o) const noexcept override { return this == &o; }
};

struct Refuses {
  explicit Refuses(int) { throw std::runtime_error("no"); }
};

TEST(Memory, MadeObjectsGoBackToTheirResource) {
  Counting counting;
  {
    auto v = detail::make_in<std::pmr::vector<int>>(&counting, 100, 7, &counting);
    EXPECT_EQ((*v)[99], 7);
    EXPECT_GE(counting.out, sizeof(std::pmr::vector<int>) + 100 * sizeof(int));
  }
  EXPECT_EQ(counting.out, 0u) << "the object and what it held, given back";
  EXPECT_THROW(detail::make_in<Refuses>(&counting, 1), std::runtime_error);
  EXPECT_EQ(counting.out, 0u) << "a constructor that throws leaves nothing behind";
  EXPECT_EQ(counting.calls, 3u);
}

// Every request gets a block as large and as aligned as asked; a freed block goes to the next
// request of its size class; blocks over kLargest go to the upstream and back one by one; the
// chunks grow from kFirstChunk and all return when the memory goes.
TEST(Memory, WorldMemoryCarvesReusesAndGivesBack) {
  using detail::WorldMemory;
  Counting upstream;
  {
    WorldMemory memory(&upstream);
    std::vector<std::pair<void*, std::size_t>> blocks;
    for (std::size_t bytes = 1; bytes <= WorldMemory::kLargest; bytes += 1 + bytes / 7) {
      const WorldMemory::SizeClass c = WorldMemory::size_class(bytes);
      ASSERT_GE(c.bytes, bytes);
      ASSERT_LE(c.bytes, std::max<std::size_t>(16, bytes + bytes / 32 + 15)) << "at most a thirty-second lost";
      ASSERT_LT(c.index, WorldMemory::kClasses);
      ASSERT_EQ(WorldMemory::class_bytes(c.index), c.bytes) << bytes;
      for (std::size_t align : {std::size_t(4), std::size_t(16), std::size_t(64)}) {
        void* p = memory.allocate(bytes, align);
        ASSERT_EQ(reinterpret_cast<std::uintptr_t>(p) % align, 0u) << bytes << " bytes at " << align;
        std::memset(p, 0xab, bytes);
        blocks.push_back({p, bytes * 100 + align});
      }
    }
    for (std::size_t k = 0; k + 1 < blocks.size(); ++k)
      ASSERT_NE(blocks[k].first, blocks[k + 1].first);
    const std::size_t held = memory.chunk_bytes();
    EXPECT_GE(held, WorldMemory::kFirstChunk);
    // Freed and asked for again: the same blocks, no new chunk.
    for (auto [p, key] : blocks) memory.deallocate(p, key / 100, key % 100);
    for (auto [p, key] : blocks) EXPECT_NE(memory.allocate(key / 100, key % 100), nullptr);
    EXPECT_EQ(memory.chunk_bytes(), held);
    const std::size_t calls = upstream.calls;
    void* big = memory.allocate(WorldMemory::kLargest + 1, 16);
    EXPECT_EQ(upstream.calls, calls + 1) << "a large block is the upstream's";
    memory.deallocate(big, WorldMemory::kLargest + 1, 16);
    EXPECT_EQ(upstream.out, held);
  }
  EXPECT_EQ(upstream.out, 0u) << "every chunk given back";
}

// The chunks grow with the world, from 16 KB toward 2 MB: one small request takes one small
// chunk, 20 MB of them no more than the last chunk or two beyond what they use.
TEST(Memory, WorldMemoryChunksGrowFromSmall) {
  Counting upstream;
  detail::WorldMemory memory(&upstream);
  EXPECT_NE(memory.allocate(100, 16), nullptr);
  EXPECT_EQ(memory.chunk_bytes(), detail::WorldMemory::kFirstChunk);
  for (int k = 0; k < 20000; ++k) ASSERT_NE(memory.allocate(1000, 16), nullptr);
  EXPECT_GT(memory.chunk_bytes(), std::size_t(20000 * 1000));
  EXPECT_LT(memory.chunk_bytes(), std::size_t(20000 * 1000) + 2 * detail::WorldMemory::kMaxChunk);
}

// What is left at a chunk's end when a new one starts serves later requests: with 1 984 bytes
// left in the first chunk, a 3 KB block takes a new one, and fifteen blocks of 128 after it come
// from the first chunk's end.
TEST(Memory, WorldMemoryUsesWhatIsLeftAtAChunksEnd) {
  Counting upstream;
  detail::WorldMemory memory(&upstream);
  std::byte* start = static_cast<std::byte*>(memory.allocate(1024, 16));
  for (int k = 1; k < 14; ++k) ASSERT_EQ(memory.allocate(1024, 16), start + 1024 * k);
  ASSERT_EQ(memory.chunk_bytes(), detail::WorldMemory::kFirstChunk);
  std::byte* b = static_cast<std::byte*>(memory.allocate(3072, 16));
  EXPECT_EQ(memory.chunk_bytes(), 2 * detail::WorldMemory::kFirstChunk);
  EXPECT_TRUE(b < start || b >= start + detail::WorldMemory::kFirstChunk) << "the 3 KB block is in the new chunk";
  for (int k = 0; k < 15; ++k)
    EXPECT_EQ(memory.allocate(128, 16), start + 14 * 1024 + 128 * k) << "block " << k << " from the first chunk's end";
  EXPECT_EQ(memory.chunk_bytes(), 2 * detail::WorldMemory::kFirstChunk);
}

// huge_page_memory(): 2 MB and more on 2 MB boundaries (huge pages fit under them), less from
// the heap, aligned as asked.
TEST(Memory, HugePageMemoryAlignsLargeBlocksToHugePages) {
  std::pmr::memory_resource* huge = huge_page_memory();
  EXPECT_EQ(huge, huge_page_memory());
  for (std::size_t bytes : {std::size_t(2) << 20, (std::size_t(5) << 20) + 3}) {
    auto* p = static_cast<unsigned char*>(huge->allocate(bytes, 64));
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(p) % (std::size_t(2) << 20), 0u);
    p[0] = 1, p[bytes - 1] = 2;
    huge->deallocate(p, bytes, 64);
  }
  void* small = huge->allocate(1000, 64);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(small) % 64, 0u);
  huge->deallocate(small, 1000, 64);
}

}  // namespace
}  // namespace toonamp
