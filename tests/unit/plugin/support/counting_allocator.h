#pragma once
// Global operator new, watched: a scoped window that counts the allocations made inside it, and
// one that makes every allocation inside it fail with std::bad_alloc. The replacement operators
// live in counting_allocator.cpp, their own translation unit, because a test binary links many
// test files and a replaced operator new is global to it (link that file into exactly one).

#include <cstddef>

namespace toonamp::test {

class AllocationWindow {
 public:
  AllocationWindow();   // starts counting (windows do not nest)
  ~AllocationWindow();  // stops
  std::size_t allocations() const;  // operator new calls since the window opened
  AllocationWindow(const AllocationWindow&) = delete;
  AllocationWindow& operator=(const AllocationWindow&) = delete;
};

class FailAllocations {
 public:
  FailAllocations();   // from now on operator new throws std::bad_alloc (nothrow forms: nullptr)
  ~FailAllocations();  // allocations work again
  std::size_t refused() const;  // allocations refused since the window opened
  FailAllocations(const FailAllocations&) = delete;
  FailAllocations& operator=(const FailAllocations&) = delete;
};

}  // namespace toonamp::test
