// Global operator new/delete (the over-aligned forms too) replaced by malloc/free pass-throughs
// that count calls while an AllocationWindow is open and refuse them while a FailAllocations
// window is (and only then).
#include "counting_allocator.h"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<bool> g_counting{false}, g_failing{false};
std::atomic<std::size_t> g_count{0}, g_refused{0};

void* watched(std::size_t n, std::size_t align = 0) {
  if (g_failing.load(std::memory_order_relaxed)) {
    g_refused.fetch_add(1, std::memory_order_relaxed);
    throw std::bad_alloc();
  }
  if (g_counting.load(std::memory_order_relaxed)) g_count.fetch_add(1, std::memory_order_relaxed);
  n = n ? n : 1;
  void* p = align ? std::aligned_alloc(align, (n + align - 1) / align * align) : std::malloc(n);
  if (p) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t n) { return watched(n); }
void* operator new[](std::size_t n) { return watched(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return watched(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
// The over-aligned forms too (std::pmr::new_delete_resource and aligned containers use them).
void* operator new(std::size_t n, std::align_val_t a) { return watched(n, std::size_t(a)); }
void* operator new[](std::size_t n, std::align_val_t a) { return watched(n, std::size_t(a)); }
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  try {
    return watched(n, std::size_t(a));
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t& t) noexcept { return operator new(n, a, t); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }

namespace toonamp::test {

AllocationWindow::AllocationWindow() {
  g_count.store(0);
  g_counting.store(true);
}
AllocationWindow::~AllocationWindow() { g_counting.store(false); }
std::size_t AllocationWindow::allocations() const { return g_count.load(); }

FailAllocations::FailAllocations() {
  g_refused.store(0);
  g_failing.store(true);
}
FailAllocations::~FailAllocations() { g_failing.store(false); }
std::size_t FailAllocations::refused() const { return g_refused.load(); }

}  // namespace toonamp::test
