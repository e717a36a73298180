// KLU and UMFPACK backends of SparseLu (giraffe/README.md, "Speed": the measured choice).
#include "linear_solver.hpp"

#include <suitesparse/klu.h>
#include <suitesparse/umfpack.h>

#include <algorithm>
#include <stdexcept>

namespace giraffe {

struct SparseLu::Backend {
  virtual ~Backend() = default;
  virtual void analyze(const SparseMatrix& a) = 0;
  virtual bool factor(const SparseMatrix& a) = 0;
  /// Numeric factorisation of a matrix with the pattern of the last factor() call; may reuse
  /// that call's pivot sequence. Default: a full factorisation.
  virtual bool refactor(const SparseMatrix& a) { return factor(a); }
  virtual void solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) = 0;
};

namespace {

class KluBackend final : public SparseLu::Backend {
 public:
  KluBackend() { klu_defaults(&common_); }
  ~KluBackend() override { release(); }
  void analyze(const SparseMatrix& a) override {
    release();
    auto& m = const_cast<SparseMatrix&>(a);
    symbolic_ = klu_analyze(static_cast<int>(a.rows()), m.outerIndexPtr(), m.innerIndexPtr(), &common_);
    if (symbolic_ == nullptr) throw std::runtime_error("KLU: symbolic analysis failed");
  }
  bool factor(const SparseMatrix& a) override {
    if (numeric_ != nullptr) klu_free_numeric(&numeric_, &common_);
    auto& m = const_cast<SparseMatrix&>(a);
    numeric_ = klu_factor(m.outerIndexPtr(), m.innerIndexPtr(), m.valuePtr(), symbolic_, &common_);
    if (numeric_ == nullptr || common_.status != KLU_OK) return false;
    klu_rcond(symbolic_, numeric_, &common_);
    pivot_rcond_ = common_.rcond;
    return true;
  }
  // klu_refactor keeps the pivot order of the last klu_factor (no pivot search, no allocation:
  // about 10x faster for rod matrices). Without pivoting it can lose accuracy when the values
  // have changed much, so the cheap pivot-ratio estimate min|u_ii| / max|u_ii| (klu_rcond) is
  // compared with that of the pivoted factorisation; a drop by more than kRefactorDrop, or a zero
  // pivot, falls back to klu_factor.
  bool refactor(const SparseMatrix& a) override {
    if (numeric_ == nullptr) return factor(a);
    auto& m = const_cast<SparseMatrix&>(a);
    const int ok = klu_refactor(m.outerIndexPtr(), m.innerIndexPtr(), m.valuePtr(), symbolic_, numeric_, &common_);
    if (ok == 1 && common_.status == KLU_OK && klu_rcond(symbolic_, numeric_, &common_) == 1 &&
        common_.rcond >= kRefactorDrop * pivot_rcond_)
      return true;
    return factor(a);
  }
  void solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) override {
    x = b;
    klu_solve(symbolic_, numeric_, static_cast<int>(x.size()), 1, x.data(), &common_);
  }

 private:
  void release() {
    if (numeric_ != nullptr) klu_free_numeric(&numeric_, &common_);
    if (symbolic_ != nullptr) klu_free_symbolic(&symbolic_, &common_);
  }
  klu_common common_{};
  klu_symbolic* symbolic_ = nullptr;
  klu_numeric* numeric_ = nullptr;
  double pivot_rcond_ = 0.0;  // klu_rcond of the last pivoted factorisation
  static constexpr double kRefactorDrop = 1e-3;
};

class UmfpackBackend final : public SparseLu::Backend {
 public:
  UmfpackBackend() { umfpack_di_defaults(control_); }
  ~UmfpackBackend() override { release(); }
  void analyze(const SparseMatrix& a) override {
    release();
    const int n = static_cast<int>(a.rows());
    if (umfpack_di_symbolic(n, n, a.outerIndexPtr(), a.innerIndexPtr(), a.valuePtr(), &symbolic_, control_,
                            info_) != UMFPACK_OK)
      throw std::runtime_error("UMFPACK: symbolic analysis failed");
  }
  bool factor(const SparseMatrix& a) override {
    if (numeric_ != nullptr) umfpack_di_free_numeric(&numeric_);
    const int status =
        umfpack_di_numeric(a.outerIndexPtr(), a.innerIndexPtr(), a.valuePtr(), symbolic_, &numeric_, control_, info_);
    a_ = &a;
    return status == UMFPACK_OK;
  }
  void solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) override {
    x.resize(b.size());
    umfpack_di_solve(UMFPACK_A, a_->outerIndexPtr(), a_->innerIndexPtr(), a_->valuePtr(), x.data(), b.data(),
                     numeric_, control_, info_);
  }

 private:
  void release() {
    if (numeric_ != nullptr) umfpack_di_free_numeric(&numeric_);
    if (symbolic_ != nullptr) umfpack_di_free_symbolic(&symbolic_);
  }
  double control_[UMFPACK_CONTROL]{};
  double info_[UMFPACK_INFO]{};
  void* symbolic_ = nullptr;
  void* numeric_ = nullptr;
  const SparseMatrix* a_ = nullptr;  // the factorised matrix (solve needs its arrays)
};

}  // namespace

SparseLu::SparseLu(LinearSolverType type) {
  if (type == LinearSolverType::klu)
    backend_ = std::make_unique<KluBackend>();
  else
    backend_ = std::make_unique<UmfpackBackend>();
}
SparseLu::~SparseLu() = default;
SparseLu::SparseLu(SparseLu&&) noexcept = default;
SparseLu& SparseLu::operator=(SparseLu&&) noexcept = default;

bool SparseLu::factorize(const SparseMatrix& a) {
  if (!a.isCompressed() || a.rows() != a.cols()) throw std::invalid_argument("SparseLu: needs a compressed square matrix");
  const int n = static_cast<int>(a.cols());
  const int nnz = static_cast<int>(a.nonZeros());
  const bool same = static_cast<int>(outer_.size()) == n + 1 && static_cast<int>(inner_.size()) == nnz &&
                    std::equal(outer_.begin(), outer_.end(), a.outerIndexPtr()) &&
                    std::equal(inner_.begin(), inner_.end(), a.innerIndexPtr());
  if (!same) {
    backend_->analyze(a);
    outer_.assign(a.outerIndexPtr(), a.outerIndexPtr() + n + 1);
    inner_.assign(a.innerIndexPtr(), a.innerIndexPtr() + nnz);
    ++analyses_;
    return backend_->factor(a);
  }
  return backend_->refactor(a);
}

void SparseLu::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) const { backend_->solve(b, x); }

int SparseLu::analyses() const { return analyses_; }

}  // namespace giraffe
