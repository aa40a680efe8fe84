#pragma once
// A scoped window in which global operator new calls are counted (the replacement operators live
// in counting_allocator.cpp, their own translation unit, because the test binary links every
// plugin test file and a replaced operator new is global to it).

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

}  // namespace toonamp::test
