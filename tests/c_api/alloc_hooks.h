#pragma once
// Global operator new, watched: a scoped window that counts the allocations made inside it, and
// one that makes every allocation inside it fail with std::bad_alloc (the replacement operators
// live in alloc_hooks.cpp; they are global to the test binary that links it).

#include <cstddef>

namespace toonamp::c_test {

class CountAllocations {
 public:
  CountAllocations();   // starts counting (windows do not nest)
  ~CountAllocations();  // stops
  std::size_t count() const;  // operator new calls since the window opened
  CountAllocations(const CountAllocations&) = delete;
  CountAllocations& operator=(const CountAllocations&) = delete;
};

class FailAllocations {
 public:
  FailAllocations();   // from now on operator new throws std::bad_alloc
  ~FailAllocations();  // allocations work again
  std::size_t refused() const;  // allocations refused so far
  FailAllocations(const FailAllocations&) = delete;
  FailAllocations& operator=(const FailAllocations&) = delete;
};

}  // namespace toonamp::c_test
