#pragma once
// Sparse LU of the (non-symmetric) Newton matrix with SuiteSparse. The symbolic analysis is
// reused for as long as the sparsity pattern is unchanged (across iterations and steps); KLU then
// also reuses the pivot order of the last pivoted factorisation while it stays accurate.
// A matrix that is symmetric up to small terms (the Newton matrix of linear rods, whose grain
// and rod contacts add small non-symmetric blocks) can be factorised instead as the LDL' of its
// symmetric part (CHOLMOD, simplicial, its fill-reducing ordering): on the 28k-equation sieve
// screen the same fill as KLU's, but a solve in 0.43 ms against KLU's 2.1 ms (KLU's column
// storage interleaves indices and values). Newton then iterates away the non-symmetric rest.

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

  /// What factorize factorises: the matrix (LU), or its symmetric part (A + A^T) / 2 (LDL').
  enum class Part { whole, symmetric };

  /// Numeric factorisation of a compressed square matrix (with a symmetric pattern for
  /// Part::symmetric); the symbolic analysis is redone only when the pattern differs from the
  /// last one of that part (then with a full pivoted factorisation). Returns false if the matrix
  /// is singular (Part::symmetric: or its LDL' meets a zero pivot; then it falls back to the LU).
  [[nodiscard]] bool factorize(const SparseMatrix& a, Part part = Part::whole);
  /// The matrix the last successful factorisation holds: the symmetric part (A + A^T) / 2 that
  /// an LDL' factorised (the backend's own copy, formed for it), or `a` itself for an LU.
  const SparseMatrix& factorised(const SparseMatrix& a) const;
  /// x = A^{-1} b with the last successful factorisation (of either part).
  void solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) const;
  /// Number of symbolic analyses performed so far.
  int analyses() const;

  struct Backend;

 private:
  struct Analysed {
    std::unique_ptr<Backend> backend;
    std::vector<int> outer, inner;  // pattern of the analysed matrix
  };
  bool factorize_with(Analysed& f, const SparseMatrix& a);
  Analysed lu_, ldlt_;     // ldlt_.backend is made at the first Part::symmetric call
  Backend* last_ = nullptr;  // the backend of the last successful factorisation
  int analyses_ = 0;
};

}  // namespace giraffe
