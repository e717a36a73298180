#pragma once
// Sparse LU of the (non-symmetric) Newton matrix with SuiteSparse. The symbolic analysis is
// reused for as long as the sparsity pattern is unchanged (across iterations and steps); KLU then
// also reuses the pivot order of the last pivoted factorisation while it stays accurate.

#include "giraffe/model_def.hpp"

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <memory>
#include <vector>

namespace giraffe {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

class SparseLu {
 public:
  explicit SparseLu(LinearSolverType type);
  ~SparseLu();
  SparseLu(SparseLu&&) noexcept;
  SparseLu& operator=(SparseLu&&) noexcept;

  /// Numeric factorisation of a compressed square matrix; the symbolic analysis is redone only
  /// when the pattern differs from the last one (then with a full pivoted factorisation).
  /// Returns false if the matrix is singular.
  [[nodiscard]] bool factorize(const SparseMatrix& a);
  /// x = A^{-1} b with the last successful factorisation.
  void solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) const;
  /// Number of symbolic analyses performed so far.
  int analyses() const;

  struct Backend;

 private:
  std::unique_ptr<Backend> backend_;
  std::vector<int> outer_, inner_;  // pattern of the analysed matrix
  int analyses_ = 0;
};

}  // namespace giraffe
