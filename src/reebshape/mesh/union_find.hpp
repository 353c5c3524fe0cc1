/// \file
/// Internal to the library (namespace detail): disjoint sets over 0..n-1 (Tarjan, 1975; path
/// halving: Tarjan and van Leeuwen, 1984), the one union-find of the library.
///
/// Two forms. The free functions work on a parent array the caller owns (parent[x] == x at a
/// root): for scratch buffers reused across many small problems (the faces around one vertex),
/// and for forests where the caller decides which root survives a merge (a region merged *into*
/// another). The class owns its arrays and unites by size. find is amortized O(α(n)) either way.
#pragma once

#include <cstdint>
#include <numeric>
#include <span>
#include <utility>
#include <vector>

#include "reebshape/mesh/memory.hpp"

namespace reebshape::detail {

/// Makes every element its own set.
inline void make_sets(std::span<std::uint32_t> parent) {
  std::iota(parent.begin(), parent.end(), std::uint32_t{0});
}

/// The root of x's set; halves the path on the way.
inline std::uint32_t find_root(std::span<std::uint32_t> parent, std::uint32_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

/// Joins the sets of a and b under the lower of the two roots, so that a set's root is always
/// its lowest element, whatever the order of the unions (labels by root are deterministic).
/// Returns true if a and b were in different sets.
inline bool unite_lowest(std::span<std::uint32_t> parent, std::uint32_t a, std::uint32_t b) {
  a = find_root(parent, a);
  b = find_root(parent, b);
  if (a == b) return false;
  if (a < b) std::swap(a, b);
  parent[a] = b;
  return true;
}

/// Owning disjoint sets, union by size (shallow trees; which root survives is not specified).
class UnionFind {
 public:
  explicit UnionFind(std::size_t n = 0)
      : parent_(huge_vector<std::uint32_t>(n, 0)), size_(huge_vector<std::uint32_t>(n, 1)) {
    make_sets(parent_);
  }
  std::size_t size() const { return parent_.size(); }
  /// Adds a singleton set; returns its element.
  std::uint32_t add() {
    parent_.push_back(static_cast<std::uint32_t>(parent_.size()));
    size_.push_back(1);
    return parent_.back();
  }
  std::uint32_t find(std::uint32_t x) { return find_root(parent_, x); }
  /// Unites two roots; returns the root of the union (a == b: a).
  std::uint32_t unite_roots(std::uint32_t a, std::uint32_t b) {
    if (a == b) return a;
    if (size_[a] < size_[b]) std::swap(a, b);
    parent_[b] = a;
    size_[a] += size_[b];
    return a;
  }
  /// Returns true if a and b were in different sets.
  bool unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    unite_roots(a, b);
    return true;
  }

 private:
  std::vector<std::uint32_t> parent_;
  std::vector<std::uint32_t> size_;
};

}  // namespace reebshape::detail
