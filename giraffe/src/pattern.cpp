// Block sparsity pattern of the Newton matrix (see pattern.hpp).
#include "pattern.hpp"

#include <algorithm>
#include <cassert>

namespace giraffe {

FreeNumbering::FreeNumbering(const std::vector<int>& eq) : equation(eq) {
  const std::size_t nodes = eq.size() / 6;
  rank.assign(nodes, {-1, -1, -1, -1, -1, -1});
  count.assign(nodes, 0);
  for (std::size_t n = 0; n < nodes; ++n)
    for (std::size_t k = 0; k < 6; ++k)
      if (eq[6 * n + k] >= 0) rank[n][k] = count[n]++;
}

BlockPattern::BlockPattern(const FreeNumbering& num, std::vector<std::vector<int>> rows, int free_equations)
    : num_(&num), rows_(std::move(rows)) {
  const std::size_t nodes = num.count.size();
  assert(rows_.size() == nodes);
  start_.resize(nodes);
  std::size_t nnz = 0;
  for (std::size_t j = 0; j < nodes; ++j) {
    std::vector<int>& r = rows_[j];
    std::sort(r.begin(), r.end());
    r.erase(std::unique(r.begin(), r.end()), r.end());
    std::vector<int>& s = start_[j];
    s.resize(r.size());
    int offset = 0;
    for (std::size_t p = 0; p < r.size(); ++p) {
      s[p] = offset;
      offset += num.count[static_cast<std::size_t>(r[p])];
    }
    nnz += static_cast<std::size_t>(offset) * static_cast<std::size_t>(num.count[j]);
  }
  matrix_.resize(free_equations, free_equations);
  matrix_.resizeNonZeros(static_cast<Eigen::Index>(nnz));
  int* outer = matrix_.outerIndexPtr();
  int* inner = matrix_.innerIndexPtr();
  int pos = 0;
  outer[0] = 0;
  // columns in free-equation order = (node, component) order
  for (std::size_t j = 0; j < nodes; ++j) {
    for (std::size_t kj = 0; kj < 6; ++kj) {
      const int c = num.equation[6 * j + kj];
      if (c < 0) continue;
      for (int i : rows_[j])
        for (std::size_t ki = 0; ki < 6; ++ki) {
          const int r = num.equation[6 * static_cast<std::size_t>(i) + ki];
          if (r >= 0) inner[pos++] = r;
        }
      outer[c + 1] = pos;
    }
  }
  std::fill(matrix_.valuePtr(), matrix_.valuePtr() + nnz, 0.0);
}

int BlockPattern::block_index(int row_node, int col_node) const {
  const std::vector<int>& r = rows_[static_cast<std::size_t>(col_node)];
  const auto it = std::lower_bound(r.begin(), r.end(), row_node);
  return it != r.end() && *it == row_node ? static_cast<int>(it - r.begin()) : -1;
}

bool BlockPattern::has_block(int row_node, int col_node) const { return block_index(row_node, col_node) >= 0; }

int BlockPattern::slot(int row_node, int ki, int col_node, int kj) const {
  const int c = num_->equation[static_cast<std::size_t>(6 * col_node + kj)];
  const int rr = num_->rank[static_cast<std::size_t>(row_node)][static_cast<std::size_t>(ki)];
  if (c < 0 || rr < 0) return -1;
  const int p = block_index(row_node, col_node);
  assert(p >= 0);
  return matrix_.outerIndexPtr()[c] + start_[static_cast<std::size_t>(col_node)][static_cast<std::size_t>(p)] + rr;
}

std::vector<int> embed_slots(const BlockPattern& sub, const BlockPattern& super, const FreeNumbering& num) {
  std::vector<int> map(static_cast<std::size_t>(sub.matrix().nonZeros()));
  const int* outer = sub.matrix().outerIndexPtr();
  for (std::size_t j = 0; j < sub.rows().size(); ++j) {
    for (int kj = 0; kj < 6; ++kj) {
      const int c = num.equation[6 * j + static_cast<std::size_t>(kj)];
      if (c < 0) continue;
      int pos = outer[c];
      for (int i : sub.rows()[j]) {
        const int n = num.count[static_cast<std::size_t>(i)];
        if (n == 0) continue;
        int first = 0;  // first free component of node i
        while (num.rank[static_cast<std::size_t>(i)][static_cast<std::size_t>(first)] < 0) ++first;
        const int target = super.slot(i, first, static_cast<int>(j), kj);
        for (int r = 0; r < n; ++r) map[static_cast<std::size_t>(pos++)] = target + r;
      }
    }
  }
  return map;
}

}  // namespace giraffe
