/// \file
/// Internal to the mesh and io modules (namespace detail): allocation helpers for big buffers that are
/// filled right after allocation, with transparent huge pages.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace reebshape::detail {

/// Asks Linux for transparent huge pages on the 2 MiB-aligned interior of a fresh allocation,
/// before it is first touched. Page faults dominate building big buffers on virtual machines
/// (measured on the development VM: ~3-4 ms per MB with 4 KiB pages, ~0.13-0.3 ms with 2 MiB
/// pages). Only advice: a no-op where THP is "never" or off Linux.
inline void advise_huge_pages([[maybe_unused]] const void* p, [[maybe_unused]] std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  if (bytes < 2 * kHuge) return;
  const std::uintptr_t begin = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t first = (begin + kHuge - 1) & ~(kHuge - 1), last = (begin + bytes) & ~(kHuge - 1);
  if (last > first) ::madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
#endif
}

/// Reserves room for n elements (never shrinks), with huge pages for big buffers.
template <class T>
void reserve_huge(std::vector<T>& v, std::size_t n) {
  if (n <= v.capacity()) return;
  v.reserve(n);
  advise_huge_pages(v.data(), v.capacity() * sizeof(T));
}

/// A vector of n copies of value, allocated with reserve_huge.
template <class T>
std::vector<T> huge_vector(std::size_t n, const T& value) {
  std::vector<T> v;
  reserve_huge(v, n);
  v.assign(n, value);
  return v;
}

inline void reserve_string_huge(std::string& s, std::size_t n) {
  if (n <= s.capacity()) return;
  s.reserve(n);
  advise_huge_pages(s.data(), s.capacity());
}

inline void resize_huge(std::string& s, std::size_t n) {
  reserve_string_huge(s, n);
  s.resize(n);
}

}  // namespace reebshape::detail
