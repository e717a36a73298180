#pragma once
// Sparsity pattern of the Newton matrix (not installed). The pattern is built at the level of
// equation nodes: a block (I, J) holds every free equation of node I (rows) times every free
// equation of node J (columns). Because free equations are numbered in (node, component) order,
// the rows of one block are contiguous inside each CSC column, so an entry's value slot is
//   outer[column] + block_start + rank of the row component among I's free components.
//
// Ownership: a BlockPattern owns its CSC arrays (an Eigen matrix whose values are scratch).

#include "linear_solver.hpp"

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace giraffe {

/// Free-equation numbering of the equation nodes, shared by every pattern of one model.
struct FreeNumbering {
  std::vector<int> equation;  ///< 6 * node + k -> free equation or -1 (Model::Impl::equation)
  std::vector<std::array<int, 6>> rank;  ///< per node: rank of component k among its free ones, or -1
  std::vector<int> count;     ///< per node: number of free components (0..6)

  explicit FreeNumbering(const std::vector<int>& eq);
  FreeNumbering() = default;
};

class BlockPattern {
 public:
  BlockPattern() = default;
  /// rows[J]: row nodes of the blocks in column node J (any order, duplicates allowed).
  BlockPattern(const FreeNumbering& num, std::vector<std::vector<int>> rows, int free_equations);

  /// Value slot of (row node I, component ki) x (column node J, component kj); -1 if either
  /// equation is fixed. The block (I, J) must exist (has_block).
  int slot(int row_node, int ki, int col_node, int kj) const;
  bool has_block(int row_node, int col_node) const;
  /// The CSC matrix of this pattern (values are scratch for the owner to fill).
  SparseMatrix& matrix() { return matrix_; }
  const SparseMatrix& matrix() const { return matrix_; }
  /// Block rows per column node (sorted, unique).
  const std::vector<std::vector<int>>& rows() const { return rows_; }

 private:
  int block_index(int row_node, int col_node) const;  ///< position in rows_[col] or -1
  const FreeNumbering* num_ = nullptr;
  std::vector<std::vector<int>> rows_;   ///< per column node: sorted row nodes
  std::vector<std::vector<int>> start_;  ///< per column node: offset of each block in a column
  SparseMatrix matrix_;
};

/// For every entry of `sub` (whose blocks all exist in `super`), its value slot in `super`.
std::vector<int> embed_slots(const BlockPattern& sub, const BlockPattern& super, const FreeNumbering& num);

}  // namespace giraffe
