#include "tools/bench/kkt_solvers.h"

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <chrono>
#include <cmath>
#include <map>
#include <type_traits>

#include "solver/skyline_ldlt.h"
#include "solver/supernodal_ldlt.h"

namespace folio::bench {

namespace {

using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

double maxAbs(const std::vector<solver::KktEntry>& lower) {
  double m = 0;
  for (const auto& e : lower) m = std::max(m, std::abs(e.value));
  return m;
}

// A x = b for one pattern size; implementations keep their analysis per size n (the two systems
// of a book, with and without the active page, always differ in size).
struct Runner {
  virtual ~Runner() = default;
  // rhs in, solution out. Times in seconds.
  virtual bool run(int n, int num_primal, const std::vector<solver::KktEntry>& lower,
                   std::vector<double>& rhs, double& t_factor, double& t_solve) = 0;
  virtual double flops(int) const { return 0.0; }
};

template <class Scalar>
Eigen::SparseMatrix<Scalar> sparseMatrix(int n, int num_primal, const std::vector<solver::KktEntry>& lower,
                                         bool full, double reg) {
  std::vector<Eigen::Triplet<Scalar>> t;
  t.reserve(lower.size() * (full ? 2 : 1) + std::size_t(n));
  for (const auto& e : lower) {
    t.emplace_back(e.row, e.col, Scalar(e.value));
    if (full && e.row != e.col) t.emplace_back(e.col, e.row, Scalar(e.value));
  }
  for (int r = 0; r < n; ++r) t.emplace_back(r, r, Scalar(r >= num_primal ? -reg : 0.0));
  Eigen::SparseMatrix<Scalar> a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  a.makeCompressed();
  return a;
}

template <class Solver, class Scalar, bool kFull>
struct SparseRunner final : Runner {
  explicit SparseRunner(double eps) : eps_(eps) {}
  bool run(int n, int num_primal, const std::vector<solver::KktEntry>& lower, std::vector<double>& rhs,
           double& t_factor, double& t_solve) override {
    const auto a = sparseMatrix<Scalar>(n, num_primal, lower, kFull, eps_ * maxAbs(lower));
    auto& slot = solvers_[n];
    if (!slot) {
      slot = std::make_unique<Solver>();
      slot->analyzePattern(a);
    }
    const Eigen::Matrix<Scalar, Eigen::Dynamic, 1> b =
        Eigen::Map<const Eigen::VectorXd>(rhs.data(), n).template cast<Scalar>();
    const auto t0 = Clock::now();
    slot->factorize(a);
    const auto t1 = Clock::now();
    bool ok = slot->info() == Eigen::Success;
    Eigen::Matrix<Scalar, Eigen::Dynamic, 1> x;
    if (ok) x = slot->solve(b);
    const auto t2 = Clock::now();
    t_factor = seconds(t0, t1);
    t_solve = seconds(t1, t2);
    if (!ok) return false;
    if constexpr (!kFull) {  // SimplicialLDLT: the work its fill implies, once per pattern
      double& f = fill_flops_[n];
      if (f == 0) {
        const auto& l = slot->matrixL().nestedExpression();  // strictly lower, unit diagonal implied
        for (int j = 0; j < n; ++j) {
          const double c = double(l.outerIndexPtr()[j + 1] - l.outerIndexPtr()[j]);
          f += c * (c + 1);  // 2 x the multiply-adds of column j's update
        }
      }
    }
    for (int i = 0; i < n; ++i) rhs[i] = double(x[i]);
    return x.allFinite();
  }
  double flops(int n) const override {
    const auto it = fill_flops_.find(n);
    return it == fill_flops_.end() ? 0.0 : it->second;
  }
  double eps_;
  std::map<int, std::unique_ptr<Solver>> solvers_;
  std::map<int, double> fill_flops_;
};

struct DenseRunner final : Runner {
  bool run(int n, int num_primal, const std::vector<solver::KktEntry>& lower, std::vector<double>& rhs,
           double& t_factor, double& t_solve) override {
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
    for (const auto& e : lower) {
      a(e.row, e.col) += e.value;
      if (e.row != e.col) a(e.col, e.row) += e.value;
    }
    const double reg = outsideRegularization(SolverKind::DenseLdlt) * maxAbs(lower);
    for (int r = num_primal; r < n; ++r) a(r, r) -= reg;
    const Eigen::VectorXd b = Eigen::Map<const Eigen::VectorXd>(rhs.data(), n);
    const auto t0 = Clock::now();
    ldlt_.compute(a);
    const auto t1 = Clock::now();
    const bool ok = ldlt_.info() == Eigen::Success;
    Eigen::VectorXd x;
    if (ok) x = ldlt_.solve(b);
    const auto t2 = Clock::now();
    t_factor = seconds(t0, t1);
    t_solve = seconds(t1, t2);
    if (!ok) return false;
    for (int i = 0; i < n; ++i) rhs[i] = x[i];
    return x.allFinite();
  }
  Eigen::LDLT<Eigen::MatrixXd> ldlt_;
};

// The project's factorizations (SkylineLdlt, SupernodalLdlt): analyze once per size, then
// assembly through add(), factor, solve with the default refinement.
template <class Solver>
struct LdltRunner final : Runner {
  using Scalar = typename Solver::scalar_type;
  explicit LdltRunner(bool amd = false) : amd_(amd) {}
  bool run(int n, int num_primal, const std::vector<solver::KktEntry>& lower, std::vector<double>& rhs,
           double& t_factor, double& t_solve) override {
    auto& slot = solvers_[n];
    if (!slot) {
      slot = std::make_unique<Solver>();
      if constexpr (std::is_same_v<Solver, solver::SupernodalLdlt<Scalar>>)
        if (amd_) slot->ordering = Solver::Ordering::Amd;
      solver::KktPattern pattern;
      pattern.n = n;
      pattern.num_primal = num_primal;
      for (const auto& e : lower) pattern.entries.emplace_back(e.row, e.col);
      slot->analyze(pattern);
      b_.resize(std::size_t(n));
    }
    slot->setZero();
    for (const auto& e : lower) slot->add(e.row, e.col, Scalar(e.value));
    for (int i = 0; i < n; ++i) b_[std::size_t(i)] = Scalar(rhs[std::size_t(i)]);
    const auto t0 = Clock::now();
    const bool ok = slot->factor();
    const auto t1 = Clock::now();
    slot->solve(b_.data());
    const auto t2 = Clock::now();
    t_factor = seconds(t0, t1);
    t_solve = seconds(t1, t2);
    for (int i = 0; i < n; ++i) rhs[std::size_t(i)] = double(b_[std::size_t(i)]);
    return ok;
  }
  double flops(int n) const override {
    const auto it = solvers_.find(n);
    return it == solvers_.end() ? 0.0 : it->second->factorFlops();
  }
  bool amd_;
  std::map<int, std::unique_ptr<Solver>> solvers_;
  std::vector<Scalar> b_;
};

std::unique_ptr<Runner> makeRunner(SolverKind kind, bool skyline_double) {
  const double eps = outsideRegularization(kind);
  switch (kind) {
    case SolverKind::Skyline:
      if (skyline_double) return std::make_unique<LdltRunner<solver::SkylineLdlt<double>>>();
      return std::make_unique<LdltRunner<solver::SkylineLdlt<float>>>();
    case SolverKind::SupernodalFloat:
      return std::make_unique<LdltRunner<solver::SupernodalLdlt<float>>>();
    case SolverKind::SupernodalAmdDouble:
      return std::make_unique<LdltRunner<solver::SupernodalLdlt<double>>>(true);
    case SolverKind::SupernodalAmdFloat:
      return std::make_unique<LdltRunner<solver::SupernodalLdlt<float>>>(true);
    case SolverKind::SparseLu:
      return std::make_unique<SparseRunner<Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>>,
                                           double, true>>(eps);
    case SolverKind::SimplicialLdltFloat:
      return std::make_unique<SparseRunner<Eigen::SimplicialLDLT<Eigen::SparseMatrix<float>, Eigen::Lower>,
                                           float, false>>(eps);
    case SolverKind::SimplicialLdltDouble:
      return std::make_unique<SparseRunner<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower>,
                                           double, false>>(eps);
    case SolverKind::DenseLdlt:
      return std::make_unique<DenseRunner>();
  }
  return nullptr;
}

class OutsideSolver final : public sim::KktSolver {
 public:
  explicit OutsideSolver(SolverKind kind) : runner_(makeRunner(kind, false)) {}
  bool solve(int, int n, int num_primal, const std::vector<solver::KktEntry>& lower,
             std::vector<double>& rhs, double& t_factor, double& t_solve, double& residual) override {
    b_.assign(rhs.begin(), rhs.end());
    const bool ok = runner_->run(n, num_primal, lower, rhs, t_factor, t_solve);
    residual = ok ? relativeResidual(n, lower, b_.data(), rhs.data()) : 1.0;
    return ok;
  }

 private:
  std::unique_ptr<Runner> runner_;
  std::vector<double> b_;
};

}  // namespace

const char* solverName(SolverKind kind) {
  switch (kind) {
    case SolverKind::Skyline: return "skyline";
    case SolverKind::SparseLu: return "sparselu";
    case SolverKind::SimplicialLdltFloat: return "simplicial-ldlt-float";
    case SolverKind::SimplicialLdltDouble: return "simplicial-ldlt-double";
    case SolverKind::DenseLdlt: return "dense-ldlt";
    case SolverKind::SupernodalFloat: return "supernodal-float";
    case SolverKind::SupernodalAmdDouble: return "supernodal-amd-double";
    case SolverKind::SupernodalAmdFloat: return "supernodal-amd-float";
  }
  return "?";
}

double outsideRegularization(SolverKind kind) {
  return kind == SolverKind::SimplicialLdltFloat ? 1e-6 : 1e-10;
}

double relativeResidual(int n, const std::vector<solver::KktEntry>& lower, const double* b,
                        const double* x) {
  std::vector<double> r(b, b + n);
  for (const auto& e : lower) {
    r[std::size_t(e.row)] -= e.value * x[e.col];
    if (e.row != e.col) r[std::size_t(e.col)] -= e.value * x[e.row];
  }
  double rr = 0, bb = 0;
  for (int i = 0; i < n; ++i) {
    rr += r[std::size_t(i)] * r[std::size_t(i)];
    bb += b[i] * b[i];
  }
  return bb > 0 ? std::sqrt(rr / bb) : std::sqrt(rr);
}

std::unique_ptr<sim::KktSolver> makeKktSolver(SolverKind kind) {
  return std::make_unique<OutsideSolver>(kind);
}

struct SolverTimer::Impl {
  SolverKind kind;
  bool skyline_double;
  std::unique_ptr<Runner> runner;
  std::vector<double> x;
  double last_flops = 0;
};

SolverTimer::SolverTimer(SolverKind kind, bool skyline_double)
    : impl_(std::make_unique<Impl>(Impl{kind, skyline_double, makeRunner(kind, skyline_double), {}, 0})) {}
SolverTimer::~SolverTimer() = default;

bool SolverTimer::run(const KktSystem& sys, double& t_factor, double& t_solve, double& residual) {
  impl_->x = sys.rhs;
  const bool ok = impl_->runner->run(sys.n, sys.num_primal, sys.lower, impl_->x, t_factor, t_solve);
  residual = ok ? relativeResidual(sys.n, sys.lower, sys.rhs.data(), impl_->x.data()) : 1.0;
  impl_->last_flops = impl_->runner->flops(sys.n);
  return ok;
}

const std::vector<double>& SolverTimer::solution() const { return impl_->x; }

std::string SolverTimer::name() const {
  if (impl_->kind == SolverKind::Skyline) return impl_->skyline_double ? "skyline-double" : "skyline-float";
  return solverName(impl_->kind);
}

double SolverTimer::lastFactorFlops() const { return impl_->last_flops; }

}  // namespace folio::bench
