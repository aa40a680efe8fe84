// Where the plugin's bytes come from (memory.h): arrays on cache lines whatever the pool does,
// objects made in a resource and given back to it.
#include <gtest/gtest.h>

#include <cstdint>
#include <memory_resource>
#include <stdexcept>
#include <vector>

#include "memory.h"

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

}  // namespace
}  // namespace toonamp
