// KLU and UMFPACK backends of SparseLu (giraffe/README.md, "Speed": the measured choice), and
// CHOLMOD's LDL' of the symmetric part (linear_solver.hpp).
#include "linear_solver.hpp"

#include <suitesparse/cholmod.h>
#include <suitesparse/klu.h>
#include <suitesparse/umfpack.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace giraffe {

struct SparseLu::Backend {
  virtual ~Backend() = default;
  virtual void analyze(const SparseMatrix& a) = 0;
  virtual bool factor(const SparseMatrix& a) = 0;
  /// Numeric factorisation of a matrix with the pattern of the last factor() call; may reuse
  /// that call's pivot sequence. Default: a full factorisation.
  virtual bool refactor(const SparseMatrix& a) { return factor(a); }
  virtual void solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) = 0;
  /// The matrix factorised when it is not the one given (null: the one given).
  virtual const SparseMatrix* factorised() const { return nullptr; }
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

/// Simplicial LDL' of (A + A^T) / 2 (CHOLMOD reads the upper triangle of the symmetric matrix
/// it is given; the ordering is CHOLMOD's default choice, AMD or METIS by fill).
class CholmodLdltBackend final : public SparseLu::Backend {
 public:
  CholmodLdltBackend() {
    cholmod_start(&common_);
    common_.supernodal = CHOLMOD_SIMPLICIAL;
    common_.final_ll = 0;  // keep LDL'
    common_.print = 0;
  }
  ~CholmodLdltBackend() override {
    release();
    for (cholmod_dense** d : {&x_, &y_, &e_}) cholmod_free_dense(d, &common_);
    cholmod_finish(&common_);
  }
  CholmodLdltBackend(const CholmodLdltBackend&) = delete;
  CholmodLdltBackend& operator=(const CholmodLdltBackend&) = delete;
  void analyze(const SparseMatrix& a) override {
    release();
    mirror_.clear();  // a new pattern
    if (!symmetrize(a)) return;
    cholmod_sparse v = view();
    factor_ = cholmod_analyze(&v, &common_);
    if (factor_ == nullptr) throw std::runtime_error("CHOLMOD: symbolic analysis failed");
  }
  bool factor(const SparseMatrix& a) override {
    if (factor_ == nullptr || !symmetrize(a)) return false;
    cholmod_sparse v = view();
    const int ok = cholmod_factorize(&v, factor_, &common_);
    return ok == 1 && common_.status == CHOLMOD_OK && factor_->minor == factor_->n;
  }
  void solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) override {
    cholmod_dense rhs{};
    rhs.nrow = static_cast<std::size_t>(b.size());
    rhs.ncol = 1;
    rhs.nzmax = rhs.nrow;
    rhs.d = rhs.nrow;
    rhs.x = const_cast<double*>(b.data());
    rhs.xtype = CHOLMOD_REAL;
    rhs.dtype = CHOLMOD_DOUBLE;
    cholmod_solve2(CHOLMOD_A, factor_, &rhs, nullptr, &x_, nullptr, &y_, &e_, &common_);  // x_, y_, e_ reused
    x = Eigen::Map<const Eigen::VectorXd>(static_cast<const double*>(x_->x), b.size());
  }
  const SparseMatrix* factorised() const override { return &symmetric_; }

 private:
  // false: the pattern is not symmetric (factor then fails, SparseLu falls back to the LU)
  bool symmetrize(const SparseMatrix& a) {
    // with the pattern of the analysis: each value's mirror (j, i) by its slot, found once
    if (symmetric_.nonZeros() != a.nonZeros() || mirror_.size() != static_cast<std::size_t>(a.nonZeros())) {
      symmetric_ = a;
      mirror_.assign(static_cast<std::size_t>(a.nonZeros()), -1);
      const int* outer = a.outerIndexPtr();
      const int* inner = a.innerIndexPtr();
      for (int j = 0; j < a.cols(); ++j)
        for (int k = outer[j]; k < outer[j + 1]; ++k) {
          const int i = inner[k];
          const int* first = inner + outer[i];
          const int* last = inner + outer[i + 1];
          const int* at = std::lower_bound(first, last, j);
          if (at == last || *at != j) {
            mirror_.clear();
            return false;
          }
          mirror_[static_cast<std::size_t>(k)] = static_cast<int>(at - inner);
        }
    }
    const double* v = a.valuePtr();
    double* s = symmetric_.valuePtr();
    for (std::size_t k = 0; k < mirror_.size(); ++k) s[k] = 0.5 * (v[k] + v[mirror_[k]]);
    return true;
  }
  cholmod_sparse view() {
    cholmod_sparse v{};
    v.nrow = v.ncol = static_cast<std::size_t>(symmetric_.rows());
    v.nzmax = static_cast<std::size_t>(symmetric_.nonZeros());
    v.p = symmetric_.outerIndexPtr();
    v.i = symmetric_.innerIndexPtr();
    v.x = symmetric_.valuePtr();
    v.stype = 1;
    v.itype = CHOLMOD_INT;
    v.xtype = CHOLMOD_REAL;
    v.dtype = CHOLMOD_DOUBLE;
    v.sorted = 1;
    v.packed = 1;
    return v;
  }
  void release() {
    if (factor_ != nullptr) cholmod_free_factor(&factor_, &common_);
  }
  cholmod_common common_{};
  cholmod_factor* factor_ = nullptr;
  cholmod_dense *x_ = nullptr, *y_ = nullptr, *e_ = nullptr;  // solve workspace
  SparseMatrix symmetric_;
  std::vector<int> mirror_;  // per value slot: the slot of its transposed entry
};

}  // namespace

SparseLu::SparseLu(LinearSolverType type) {
  if (type == LinearSolverType::klu)
    lu_.backend = std::make_unique<KluBackend>();
  else
    lu_.backend = std::make_unique<UmfpackBackend>();
}
SparseLu::~SparseLu() = default;
SparseLu::SparseLu(SparseLu&&) noexcept = default;
SparseLu& SparseLu::operator=(SparseLu&&) noexcept = default;

bool SparseLu::factorize_with(Analysed& f, const SparseMatrix& a) {
  const int n = static_cast<int>(a.cols());
  const int nnz = static_cast<int>(a.nonZeros());
  const bool same = static_cast<int>(f.outer.size()) == n + 1 && static_cast<int>(f.inner.size()) == nnz &&
                    std::equal(f.outer.begin(), f.outer.end(), a.outerIndexPtr()) &&
                    std::equal(f.inner.begin(), f.inner.end(), a.innerIndexPtr());
  if (!same) {
    f.outer.clear();  // (a failed analysis leaves no pattern behind)
    f.backend->analyze(a);
    f.outer.assign(a.outerIndexPtr(), a.outerIndexPtr() + n + 1);
    f.inner.assign(a.innerIndexPtr(), a.innerIndexPtr() + nnz);
    ++analyses_;
    return f.backend->factor(a);
  }
  return f.backend->refactor(a);
}

bool SparseLu::factorize(const SparseMatrix& a, Part part) {
  if (!a.isCompressed() || a.rows() != a.cols()) throw std::invalid_argument("SparseLu: needs a compressed square matrix");
  last_ = nullptr;
  if (part == Part::symmetric) {
    if (!ldlt_.backend) ldlt_.backend = std::make_unique<CholmodLdltBackend>();
    if (factorize_with(ldlt_, a)) {
      last_ = ldlt_.backend.get();
      return true;
    }
  }
  if (!factorize_with(lu_, a)) return false;
  last_ = lu_.backend.get();
  return true;
}

void SparseLu::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) const { last_->solve(b, x); }

const SparseMatrix& SparseLu::factorised(const SparseMatrix& a) const {
  const SparseMatrix* f = last_ != nullptr ? last_->factorised() : nullptr;
  return f != nullptr ? *f : a;
}

int SparseLu::analyses() const { return analyses_; }

}  // namespace giraffe
