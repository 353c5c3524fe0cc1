// The library's one union-find (mesh/union_find.hpp) against a brute-force partition, and the
// root choices its callers rely on: unite_lowest keeps each set's lowest element as its root.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "reebshape/mesh/union_find.hpp"

namespace reebshape {
namespace {

// Brute force: relabel every member of b's class to a's.
void join(std::vector<int>& cls, int a, int b) {
  const int from = cls[b], to = cls[a];
  for (int& c : cls)
    if (c == from) c = to;
}

TEST(UnionFind, FreeFunctionsKeepTheLowestRoot) {
  std::mt19937 rng(7);
  constexpr int n = 300;
  std::vector<std::uint32_t> parent(n);
  detail::make_sets(parent);
  std::vector<int> cls(n);
  for (int i = 0; i < n; ++i) cls[i] = i;
  for (int step = 0; step < 400; ++step) {
    const auto a = static_cast<std::uint32_t>(rng() % n), b = static_cast<std::uint32_t>(rng() % n);
    EXPECT_EQ(detail::unite_lowest(parent, a, b), cls[a] != cls[b]);
    join(cls, a, b);
    if (step % 50 != 0) continue;
    for (int x = 0; x < n; ++x) {
      int lowest = x;
      for (int y = 0; y < n; ++y)
        if (cls[y] == cls[x]) lowest = std::min(lowest, y);
      ASSERT_EQ(detail::find_root(parent, x), static_cast<std::uint32_t>(lowest)) << x;
    }
  }
}

TEST(UnionFind, ClassMatchesBruteForceAndGrows) {
  std::mt19937 rng(11);
  detail::UnionFind uf(50);
  std::vector<int> cls(50);
  for (int i = 0; i < 50; ++i) cls[i] = i;
  for (int step = 0; step < 200; ++step) {
    if (step % 4 == 0) {
      EXPECT_EQ(uf.add(), static_cast<std::uint32_t>(cls.size()));
      cls.push_back(static_cast<int>(cls.size()));
    }
    const int n = static_cast<int>(cls.size());
    const auto a = static_cast<std::uint32_t>(rng() % n), b = static_cast<std::uint32_t>(rng() % n);
    if (step % 2) {
      EXPECT_EQ(uf.unite(a, b), cls[a] != cls[b]);
    } else {  // unite_roots returns the root of the union
      const std::uint32_t ra = uf.find(a), rb = uf.find(b);
      const std::uint32_t r = uf.unite_roots(ra, rb);
      EXPECT_TRUE(r == ra || r == rb);
      EXPECT_EQ(uf.find(a), r);
      EXPECT_EQ(uf.find(b), r);
    }
    join(cls, a, b);
  }
  ASSERT_EQ(uf.size(), cls.size());
  for (std::size_t x = 0; x < cls.size(); ++x)
    for (std::size_t y = 0; y < cls.size(); ++y)
      ASSERT_EQ(uf.find(x) == uf.find(y), cls[x] == cls[y]) << x << " " << y;
}

}  // namespace
}  // namespace reebshape
