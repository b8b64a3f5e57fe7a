#pragma once
// Disjoint sets (union-find) with union by size and path halving: the
// report's "standard disjoint sets data structure" (section 3.2).
#include <cstdint>
#include <numeric>
#include <vector>

namespace rgbd {

class DisjointSets {
 public:
  explicit DisjointSets(size_t n = 0) { reset(n); }
  void reset(size_t n) {
    parent_.resize(n);
    std::iota(parent_.begin(), parent_.end(), 0);
    size_.assign(n, 1);
    sets_ = n;
  }
  size_t elements() const { return parent_.size(); }
  size_t sets() const { return sets_; }
  /// The representative of x's set.
  int32_t find(int32_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  /// Joins the sets of a and b; false when they were already one set.
  bool unite(int32_t a, int32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    if (size_[a] < size_[b]) std::swap(a, b);
    parent_[b] = a;
    size_[a] += size_[b];
    --sets_;
    return true;
  }
  int32_t setSize(int32_t x) { return size_[find(x)]; }

 private:
  std::vector<int32_t> parent_;
  std::vector<int32_t> size_;
  size_t sets_ = 0;
};

}  // namespace rgbd
