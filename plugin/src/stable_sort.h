#pragma once
// Internal: a stable sort whose scratch comes from the sorted vector's own memory. std::stable_sort
// takes its buffer from the global heap, which a World given a host resource must not touch.

#include <algorithm>
#include <cstddef>
#include <memory_resource>
#include <numeric>
#include <vector>

namespace toonamp::detail {

// Sorts `v` by key(element) ascending, equal keys keeping their order: the same result as
// std::stable_sort. Keys must be ordered by < (no NaN). Sorted input costs O(n) and nothing else;
// otherwise O(n log n), allocating 2n elements' room from v's resource.
template <class T, class Key>
void stable_sort_by(std::pmr::vector<T>& v, Key key) {
  const auto before = [&](const T& a, const T& b) { return key(a) < key(b); };
  if (std::is_sorted(v.begin(), v.end(), before)) return;
  std::pmr::vector<std::size_t> order(v.size(), v.get_allocator());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return before(v[a], v[b]) || (!before(v[b], v[a]) && a < b);
  });
  std::pmr::vector<T> sorted(v.get_allocator());
  sorted.reserve(v.size());
  for (const std::size_t i : order) sorted.push_back(v[i]);
  v = std::move(sorted);  // the same resource: the buffer moves
}

}  // namespace toonamp::detail
