#pragma once
// Supernodal LDL^T for symmetric quasi-definite KKT systems, without pivoting: the same public
// interface, regularization, equilibration, inertia check and refinement as SkylineLdlt, but a
// fill-reducing ordering and a sparse factor instead of the envelope.
//
// Start-up (analyze, supernodal_ldlt_pattern.cpp; the only allocation):
//   ordering   approximate minimum degree (Eigen::AMDOrdering) on the primal graph (H plus a
//              clique per constraint row), then each constraint row right after the last primal
//              unknown it touches, so that its pivot is a Schur complement value and never the
//              bare -eps (a -eps pivot taken first would put 1/eps into the primal block); the
//              ordering kept is the one with the fewest flops of: that, AMD on the whole KKT graph
//              with the constraint rows delayed the same way, and orderKkt (RCM).
//   symbolic   elimination tree and column structures (as QDLDL: row subtrees of the etree),
//              postordered; fundamental supernodes (columns with nested structure along a chain
//              of the tree), then relaxed amalgamation (a child merged into its parent while the
//              explicit zeros it adds stay small).
//   storage    per supernode a dense column-major panel: its columns' rows (diagonal block whole,
//              then the rows below), values of the assembled A kept apart in a compact list
//              (slot(i, j) is an index into it), and per target supernode the list of
//              descendant supernodes that update it.
// Per step (factor, supernodal_ldlt.cpp): K = S A S + diag(delta on primal, -eps on constraint
// rows) scattered into the panels; then supernode by supernode, left-looking: every descendant
// update is a dense product L_s D_s L_s^T of the descendant's rows (lower trapezoid only),
// scattered into the target panel; then a dense right-looking LDL^T of the target panel with the
// skyline's pivot tests (tiny pivots, clamped constraint pivots, inertia count).
#include <cstdint>
#include <vector>

#include "solver/kkt_pattern.h"
#include "solver/skyline_ldlt.h"  // FactorStats

namespace folio::solver {

template <class Scalar>
class SupernodalLdlt {
 public:
  using scalar_type = Scalar;

  // As SkylineLdlt: analyze once per scene (allocates; throws std::invalid_argument on a bad
  // pattern or perm). With `perm` (perm[old] = new) that ordering is used as given, except that
  // the elimination tree is postordered (which changes no fill and keeps every constraint row
  // after its primal unknowns if perm had it so).
  void analyze(const KktPattern& pattern);
  void analyze(const KktPattern& pattern, const std::vector<int>& perm);

  void setZero();
  void add(int i, int j, Scalar v);
  std::int32_t slot(int i, int j) const;
  void addAt(std::int32_t slot, Scalar v);

  // Same contract as SkylineLdlt::factor / solve (shift schedule, inertia, clamped pivots,
  // refinement against the unregularized or shifted matrix in a double residual).
  bool factor();
  void solve(Scalar* b, double target_residual = 1e-6, int max_refinement = 2);

  void exportLower(std::vector<KktEntry>& out) const;
  void multiply(const Scalar* x, double* y) const;

  const FactorStats& stats() const { return stats_; }
  int size() const { return n_; }
  int numPrimal() const { return num_primal_; }
  int bandwidth() const { return bandwidth_; }  // of the ordering, for comparison
  // Flops of one factorization attempt as the kernels run them (multiply-add = 2; the explicit
  // zeros of amalgamated supernodes included), without equilibration.
  double factorFlops() const { return factor_flops_; }
  // The textbook count of the exact fill of L in this ordering, sum over columns c (c + 1) with
  // c the nonzeros below the diagonal (the count folio-bench gives SimplicialLDLT).
  double fillFlops() const { return fill_flops_; }
  std::int64_t factorNonzeros() const { return static_cast<std::int64_t>(factor_.size()); }
  int numSupernodes() const { return num_super_; }
  const std::vector<int>& permutation() const { return perm_; }  // perm[old] = new

  // The ordering analyze(pattern) computes.
  //   ConstraintsLate (default): every constraint row after all the primal unknowns it touches
  //     (the fewest fill flops of the three candidates above). Safe in float, but on the page
  //     KKT the constraint rows waiting for their unknowns widen every front: 4.85 MFLOP a
  //     factorization on folio-bench's captured systems (n = 620), 7.4x SimplicialLDLT's fill,
  //     barely below the skyline's 5.43 (RCM is nearly always the candidate kept).
  //   Amd: AMD on the whole KKT graph, constraint rows wherever AMD puts them (SimplicialLDLT's
  //     ordering; 6-7x less fill on the page grids). A constraint row eliminated before its primal
  //     unknowns has the pivot -eps, and its update puts J^T J / eps into the primal block; the
  //     primal pivots after it are then differences of O(1/eps) terms. Such rows get the larger
  //     early_regularization (below), which refinement takes out again. 0.826 MFLOP on the
  //     captured systems (1.26x SimplicialLDLT's fill). In double accurate (residual 6.8e-7, as
  //     the skyline in double); in float the captured systems need 1-2 raises and the default two
  //     refinement steps leave residuals up to 6.4e-3: not for the simulation in float.
  enum class Ordering { ConstraintsLate, Amd };
  Ordering ordering = Ordering::ConstraintsLate;

  // The regularization of a constraint row the ordering puts before one of its primal unknowns
  // (Ordering::Amd), relative as `regularization`; refinement removes it as it removes eps.
  // In float 1e-4: the primal pivots after such a row are differences of O(1 / eps) terms, and
  // with eps = 3.8e-6 they fall under the tiny-pivot tolerance (shifts, residuals of 0.6-6 on
  // the grid KKT after refinement); with 1e-4 none does and two refinement steps reach 1e-7 -
  // 1e-6 on the flat and rolled 12x9 grids (1e-3: 5e-7 - 7e-6; 1e-2: 1e-5 - 8e-5). When a
  // primal pivot is still tiny, factor() raises it tenfold up to max_early_regularization before
  // it shifts the Hessian block (FactorStats::regularization_raises; a badly scaled random KKT
  // needs 1e-3).
  double early_regularization = sizeof(Scalar) == 4 ? 1e-4 : 1e-7;
  double max_early_regularization = 1e-2;

  // Tunables, as SkylineLdlt.
  double regularization = 1e-7;
  double initial_shift = 1e-6;
  double shift_growth = 10.0;
  double max_shift = 1e3;

 private:
  void build(const KktPattern& pattern, const std::vector<int>& perm);  // the symbolic part
  bool factorAttempt(double delta);
  double effectiveRegularization() const;
  bool equilibrate();
  void substitute(Scalar* y) const;      // y <- K^-1 y (permuted, scaled)
  double residual(const Scalar* x);      // residual_ = rhs_ - (A + shift) x, permuted; ||.||_2
  double flopsOfSchedule() const;

  int n_ = 0, num_primal_ = 0, bandwidth_ = 0, num_super_ = 0;
  double factor_flops_ = 0.0, fill_flops_ = 0.0;
  FactorStats stats_;
  double shift_ = 0.0, last_shift_ = 0.0;
  double early_ = 0.0;        // the regularization of early constraint rows in this attempt
  bool has_early_ = false;    // the ordering has such rows
  bool tiny_primal_ = false;  // the last attempt failed on a tiny primal pivot
  std::vector<int> perm_, iperm_;  // perm_[old] = new, iperm_[new] = old

  // The assembled A: lower triangle in permuted indices, one value per pattern position (the
  // diagonal included), sorted by column then row; a_pos_ is where each lands in factor_.
  std::vector<int> a_row_, a_col_, a_col_start_;  // column c: a_col_start_[c] .. [c + 1]
  std::vector<std::int32_t> a_pos_;
  std::vector<Scalar> values_;

  // Supernodes: columns super_first_[s] .. super_first_[s + 1] - 1; their rows
  // rows_[row_start_[s] .. row_start_[s + 1]) (own columns first, ascending); the panel at
  // factor_[panel_start_[s]], column-major with leading dimension = number of rows.
  std::vector<int> super_first_, row_start_, rows_, col_super_;
  std::vector<std::int64_t> panel_start_;
  // Updates of target t: update_[update_start_[t] .. update_start_[t + 1]), each the source
  // supernode and the first of its rows that falls in t (its rows up to t's last column follow).
  // rel_[rel_begin + i]: the position in t's rows of the source's row row_begin + i (all its
  // rows from there on); contiguous: those positions are consecutive (no scatter needed).
  struct Update {
    int source, row_begin, row_count, rel_begin;
    bool contiguous;
  };
  std::vector<int> update_start_;
  std::vector<Update> update_;
  std::vector<int> rel_;

  std::vector<unsigned char> is_constraint_;  // per permuted row: 0 primal, 1 constraint, 2 early
  std::vector<Scalar> factor_;                // L (unit lower) and D on the panels' diagonals
  std::vector<Scalar> inv_pivot_, scale_, size_;  // 1 / D; equilibration; pivot term sizes
  std::vector<Scalar> norm_;                      // equilibration row norms
  std::vector<Scalar> w_, tmp_;  // L D below each panel's columns (factor_'s layout); a column
  std::vector<Scalar> work_, x_, x_prev_;
  std::vector<double> rhs_, residual_;
};

extern template class SupernodalLdlt<float>;
extern template class SupernodalLdlt<double>;

}  // namespace folio::solver
