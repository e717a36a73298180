#pragma once
// Disjoint sets (union-find with path halving) over 0..n-1: the one partition structure of giraffe
// (welded nodes into equation nodes, rods into solve spaces and into independent parts).

#include <algorithm>
#include <cstddef>
#include <numeric>
#include <vector>

namespace giraffe {

class DisjointSets {
 public:
  explicit DisjointSets(int n) : parent_(static_cast<std::size_t>(n)) { std::iota(parent_.begin(), parent_.end(), 0); }

  int find(int i) {
    while (parent_[at(i)] != i) i = parent_[at(i)] = parent_[at(parent_[at(i)])];
    return i;
  }
  /// Merges the sets of a and b; the smaller root becomes the root.
  void join(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[at(std::max(a, b))] = std::min(a, b);
  }
  /// Per member: its set, numbered 0, 1, ... in the order of each set's smallest member.
  std::vector<int> labels() {
    std::vector<int> label(parent_.size(), -1), root_label(parent_.size(), -1);
    int count = 0;
    for (std::size_t i = 0; i < parent_.size(); ++i) {
      int& r = root_label[at(find(static_cast<int>(i)))];
      if (r < 0) r = count++;
      label[i] = r;
    }
    return label;
  }
  /// The sets, each ascending, ordered by their smallest member.
  std::vector<std::vector<int>> sets() {
    std::vector<std::vector<int>> out;
    const std::vector<int> label = labels();
    for (std::size_t i = 0; i < label.size(); ++i) {
      if (label[i] == static_cast<int>(out.size())) out.emplace_back();
      out[at(label[i])].push_back(static_cast<int>(i));
    }
    return out;
  }

 private:
  static std::size_t at(int i) { return static_cast<std::size_t>(i); }
  std::vector<int> parent_;
};

}  // namespace giraffe
