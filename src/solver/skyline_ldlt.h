#pragma once
// Skyline (envelope) LDL^T for symmetric quasi-definite KKT systems, without pivoting.
// Storage and ordering are set up once (analyze); factor/solve run every step with no allocation.
//
// The numbers, in the permuted order:
//   S = diag(scale)          symmetric Ruiz equilibration, powers of two (exact), per factor()
//   K = S A S + diag(delta on primal rows, -eps on constraint rows)        (the scaled matrix)
//   K = L D L^T              up-looking, by blocks of 8 rows: row block I of L is
//                            W_I = K_I - sum_J W_I L_J^T over the column blocks J < I (8x8 tiles)
// Storage is a blocked envelope: the 8 rows of a block share the first column of the earliest of
// them, and are kept column by column (8 values per column: "panels"), so the tile products are
// outer products over contiguous memory that the compiler vectorizes from plain loops.
// A constraint pivot whose sign is decided by rounding (dependent rows of J) gets the
// quasi-definite sign ("clamped_pivots"); see factorAttempt.
#include <cstdint>
#include <type_traits>
#include <vector>

#include "solver/kkt_pattern.h"

namespace folio::solver {

struct FactorStats {
  int negative_pivots = 0;         // after the last (accepted) factorization
  int inertia_corrections = 0;     // how many times the Hessian block was shifted this call
  double hessian_shift = 0.0;      // the shift finally used (0 when none was needed), relative:
                                   // delta on the equilibrated primal diagonal
  int refinement_steps = 0;        // done by the last solve
  double relative_residual = 0.0;  // ||b - A x||_2 / ||b||_2 after the last solve (double)
  bool factored = false;           // the last factor() succeeded (solve() is usable)
  // Constraint pivots whose sign was rounding (tiny, or positive while the Hessian block was
  // positive definite so far): set to -max(|d|, tol, eps). Nonzero on flat pages in float.
  int clamped_pivots = 0;
  // SupernodalLdlt only: how many times this call raised the regularization of the constraint rows
  // ordered before their primal unknowns (tenfold each) after a tiny primal pivot, before any shift.
  int regularization_raises = 0;
};

template <class Scalar>
class SkylineLdlt {
 public:
  using scalar_type = Scalar;

  // Start-up: computes the ordering (or takes `perm`, perm[old] = new), the envelope and all
  // storage. Allocates; call once per scene. Throws std::invalid_argument on a bad pattern/perm.
  void analyze(const KktPattern& pattern);
  void analyze(const KktPattern& pattern, const std::vector<int>& perm);

  // Per step: clear the values, then add entries in original indices. add(i, j, v) with i != j
  // adds v at (i, j) and (j, i) (give each off-diagonal pair once); entries outside the pattern are
  // a programming error (asserted in debug builds).
  void setZero();
  void add(int i, int j, Scalar v);

  // Assembly without lookups: slot(i, j) is where add(i, j, .) writes (start-up: it throws
  // std::invalid_argument for an entry outside the pattern); addAt(slot(i, j), v) is add(i, j, v)
  // without the permutation and the envelope arithmetic, for a caller that keeps the slots of
  // its fixed sequence of adds (the frame path). Out of line on purpose, as add(): inlined into
  // the caller, GCC (C++ contracts by default) fuses the caller's last multiply with this add
  // into an FMA on FMA targets, and the sums no longer round as add()'s do.
  std::int32_t slot(int i, int j) const;
  void addAt(std::int32_t slot, Scalar v);
  // addAt(slots[k], v[k]) for k = 0 .. count - 1, in that order: the same sums, one call.
  void addAt(const std::int32_t* slots, const Scalar* v, int count);

  // Factors A + diag(0 on primal, -eps on constraint rows), equilibrated. Checks the inertia
  // (negative pivots must equal the number of constraint rows); when it is wrong or a pivot is
  // tiny, shifts the primal diagonal by delta (growing geometrically) and refactors. Returns false
  // only if no shift up to the limit gives the right inertia, or A holds a non-finite value.
  // Shift schedule (as IPOPT): 0 first; then initial_shift, or the last accepted shift divided by
  // shift_growth if that is larger; times shift_growth per retry while <= max_shift.
  bool factor();

  // Solves A x = b in place (b in original indices), with iterative refinement against the
  // unregularized matrix using a double-precision residual, until the relative residual is below
  // `target_residual` or `max_refinement` steps were done (a step that does not lower the residual
  // is undone, and refinement stops when a step gains less than 2x).
  // When factor() had to shift the Hessian block, refinement targets that shifted matrix
  // (A + delta S^-2 on the primal diagonal): the correction is meant, the -eps is not; refining
  // towards the unshifted A would undo the inertia correction. After a failed factor(), solve()
  // returns x = 0 (relative_residual 1, or 0 for b = 0).
  void solve(Scalar* b, double target_residual = 1e-6, int max_refinement = 2);

  // The assembled matrix A (as added, before equilibration and regularization) as its lower
  // triangle in original indices, row >= col, one entry per pattern position (explicit zeros
  // included), row-major by permuted row. For reports that hand the same matrix to other solvers;
  // appends to `out` (allocates).
  void exportLower(std::vector<KktEntry>& out) const;

  // y = A x (unregularized, unshifted), double accumulation; for residuals and tests.
  void multiply(const Scalar* x, double* y) const;

  const FactorStats& stats() const { return stats_; }
  int size() const { return n_; }
  int numPrimal() const { return num_primal_; }
  int bandwidth() const { return bandwidth_; }  // max over rows of (row - first column)
  // Values stored: the blocked envelope (rows padded to their block's first column, the size
  // padded to a multiple of 8, diagonal blocks whole).
  std::int64_t envelopeSize() const { return static_cast<std::int64_t>(values_.size()); }
  // Flops of one factorization attempt as the blocked kernel runs them (multiply-add = 2), without
  // equilibration; profileFlops() is the textbook count of the exact (unblocked) envelope:
  // sum over rows i, columns j of 2 (j - max(first_i, first_j)) + 1, plus 2 (i - first_i) + 1.
  double factorFlops() const { return factor_flops_; }
  // Bytes the solver holds (every array it allocated in analyze; nothing grows after it).
  std::size_t storageBytes() const;
  double profileFlops() const { return profile_flops_; }
  const std::vector<int>& permutation() const { return perm_; }  // perm[old] = new

  // Tunables (defaults are what folio uses).
  // eps on the constraint block, relative to the scaled matrix; at least 32 roundings of Scalar
  // (3.8e-6 for float: below ~8 float cannot resolve it on a flat page and the inertia breaks).
  double regularization = 1e-7;
  double initial_shift = 1e-6;  // first delta tried on the primal block, relative
  double shift_growth = 10.0;
  double max_shift = 1e3;

 private:
  static constexpr int kBlock = 8;   // rows per block = values per panel column
  bool factorAttempt(double delta);  // one LDL^T of K with this shift; false: wrong inertia
  double effectiveRegularization() const;
  bool equilibrate();                        // scale_ from values_ (Ruiz, powers of two); A finite?
  void substitute(Scalar* y) const;          // y <- K^-1 y (permuted, scaled, padded)
  double residual(const Scalar* x);          // residual_ = rhs_ - (A + shift) x, permuted; ||.||_2
  std::int64_t offset(int r, int c) const {  // (r, c), c <= r, permuted
    const int block = r / kBlock;
    return panel_start_[block] + static_cast<std::int64_t>(c - block_first_[block]) * kBlock +
           (r - block * kBlock);
  }

  int n_ = 0, num_primal_ = 0, bandwidth_ = 0;
  int num_blocks_ = 0, n_padded_ = 0;  // n_padded_ = 8 num_blocks_; rows >= n_ are identity rows
  double factor_flops_ = 0.0, profile_flops_ = 0.0;
  FactorStats stats_;
  double shift_ = 0.0, last_shift_ = 0.0;  // relative delta of the accepted / last shifted factor
  std::vector<int> perm_, iperm_;          // perm_[old] = new, iperm_[new] = old
  std::vector<int> block_first_;           // first column of each block of 8 (permuted) rows
  std::vector<std::int64_t> panel_start_;  // offset of (block row 0, block_first_) in values_
  std::vector<unsigned char> is_constraint_;  // per permuted row
  std::vector<unsigned char> in_pattern_;     // per stored value (debug checks of add)
  // Block b's columns left of its diagonal block holding a structural nonzero, then its 8 diagonal
  // columns, as c - block_first_ ascending: nz_cols_[nz_start_[b] .. nz_start_[b + 1])
  // (equilibration and the scaling of K walk these, the residual these but the last 8).
  std::vector<std::int32_t> nz_cols_, nz_start_;
  std::vector<Scalar> values_;     // the assembled matrix A (permuted, blocked lower envelope)
  std::vector<Scalar> factor_;     // L (unit lower) and D on its diagonal, same layout
  std::vector<Scalar> inv_pivot_;  // 1 / D
  std::vector<Scalar> scale_;      // equilibration, permuted order
  std::vector<Scalar> panel_w_;    // W = L D of the block being factored, panel layout
  // Row norms during equilibration, as bit patterns (see tile::panelNormsAt).
  std::vector<std::conditional_t<sizeof(Scalar) == 4, std::int32_t, std::int64_t>> norm_bits_;
  std::vector<Scalar> work_;        // permuted right-hand side / correction
  std::vector<Scalar> x_, x_prev_;  // permuted solution during refinement
  std::vector<double> rhs_;         // permuted b, double
  std::vector<double> residual_;    // double residual for refinement
};

extern template class SkylineLdlt<float>;
extern template class SkylineLdlt<double>;

}  // namespace folio::solver
