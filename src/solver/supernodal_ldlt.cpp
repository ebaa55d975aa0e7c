// Supernodal LDL^T, the numeric half (equilibration, factorization, solves): see
// supernodal_ldlt.h for the scheme. analyze() (supernodal_ldlt_pattern.cpp) allocates; nothing
// here does. Panel of supernode s: rows rows_[row_start_[s] ..), its columns first; value (row at
// position p, column c) at factor_[panel_start_[s] + (c - super_first_[s]) * nr + p].
// The pivot tests (tiny pivots, clamped constraint pivots, inertia) are the skyline's, in the
// same words: see SkylineLdlt::factorAttempt.
#include "solver/supernodal_ldlt.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "solver/tile_kernels.h"

namespace folio::solver {
namespace {

// As skyline_ldlt.cpp.
constexpr double kTinyPivot = 64.0;
constexpr double kFlipMax = 1.0 / 16;
constexpr double kMinRegularization = 32.0;
constexpr int kRuizSweeps = 6;

// dst[i] -= sum_l w[l * ld + i] lj[l * ld] for i in [from, m): one column of a descendant update,
// four columns of the source at a time (plain a * b + c: contracted to fma where there is one).
template <class T>
inline void updateColumn(const T* __restrict w, int ld, int m, int ws, const T* __restrict lj,
                         int from, T* __restrict dst) {
  int l = 0;
  for (; l + 4 <= ws; l += 4) {
    const T a0 = lj[l * ld], a1 = lj[(l + 1) * ld], a2 = lj[(l + 2) * ld], a3 = lj[(l + 3) * ld];
    const T* w0 = w + l * ld;
    const T* w1 = w0 + ld;
    const T* w2 = w1 + ld;
    const T* w3 = w2 + ld;
    for (int i = from; i < m; ++i) dst[i] -= w0[i] * a0 + w1[i] * a1 + w2[i] * a2 + w3[i] * a3;
  }
  for (; l < ws; ++l) {
    const T a = lj[l * ld];
    const T* wl = w + l * ld;
    for (int i = from; i < m; ++i) dst[i] -= wl[i] * a;
  }
}

// dst[rel[i]] -= sum_l w[l * ld + i] lj[l * ld] for i in [from, m), ws <= 4: the update of one
// column whose target rows are not consecutive, in one pass (no buffer), the narrow sources of
// an AMD ordering.
template <class T>
inline void scatterUpdateColumn(const T* __restrict w, int ld, int m, int ws,
                                const T* __restrict lj, int from, const int* __restrict rel,
                                T* __restrict dst) {
  const T a0 = lj[0], a1 = ws > 1 ? lj[ld] : T(0), a2 = ws > 2 ? lj[2 * ld] : T(0),
          a3 = ws > 3 ? lj[3 * ld] : T(0);
  const T* w0 = w;
  const T* w1 = w + ld;
  const T* w2 = w + 2 * ld;
  const T* w3 = w + 3 * ld;
  switch (ws) {
    case 1:
      for (int i = from; i < m; ++i) dst[rel[i]] -= w0[i] * a0;
      break;
    case 2:
      for (int i = from; i < m; ++i) dst[rel[i]] -= w0[i] * a0 + w1[i] * a1;
      break;
    case 3:
      for (int i = from; i < m; ++i) dst[rel[i]] -= w0[i] * a0 + w1[i] * a1 + w2[i] * a2;
      break;
    default:
      for (int i = from; i < m; ++i)
        dst[rel[i]] -= w0[i] * a0 + w1[i] * a1 + w2[i] * a2 + w3[i] * a3;
      break;
  }
}

}  // namespace

template <class Scalar>
double SupernodalLdlt<Scalar>::effectiveRegularization() const {
  return std::max(regularization,
                  kMinRegularization * static_cast<double>(std::numeric_limits<Scalar>::epsilon()));
}

template <class Scalar>
bool SupernodalLdlt<Scalar>::equilibrate() {
  // Symmetric Ruiz, powers of two, as SkylineLdlt::equilibrate, over the compact list of A.
  std::fill(scale_.begin(), scale_.end(), Scalar(1));
  const std::size_t nnz = values_.size();
  for (int sweep = 0; sweep < kRuizSweeps; ++sweep) {
    std::fill(norm_.begin(), norm_.end(), Scalar(0));
    for (std::size_t k = 0; k < nnz; ++k) {
      const int r = a_row_[k], c = a_col_[k];
      const Scalar v = std::abs(values_[k]) * scale_[r] * scale_[c];
      if (sweep == 0 && !std::isfinite(v)) {
        std::fill(scale_.begin(), scale_.end(), Scalar(1));
        return false;
      }
      norm_[r] = std::max(norm_[r], v);
      norm_[c] = std::max(norm_[c], v);
    }
    int largest_step = 0;
    for (int r = 0; r < n_; ++r)
      largest_step = std::max(largest_step, tile::ruizUpdate(scale_[r], norm_[r]));
    if (largest_step <= 2) break;
  }
  return true;
}

template <class Scalar>
bool SupernodalLdlt<Scalar>::factorAttempt(double delta) {
  const Scalar eps = static_cast<Scalar>(effectiveRegularization());
  const Scalar shift = static_cast<Scalar>(delta);
  const Scalar eps_early = static_cast<Scalar>(std::max(early_, effectiveRegularization()));
  tiny_primal_ = false;
  const Scalar unit = std::numeric_limits<Scalar>::epsilon() * static_cast<Scalar>(kTinyPivot);
  const Scalar flip_max = static_cast<Scalar>(kFlipMax);
  const int num_negative_max = n_ - num_primal_;
  const int num_positive_max = num_primal_;
  Scalar* F = factor_.data();
  Scalar* diag_k = norm_.data();  // |K_ii| before any update (norm_ is free after equilibration)

  // K = S A S + diag(shift on primal, -eps on constraint rows), scattered into the panels.
  std::fill(factor_.begin(), factor_.end(), Scalar(0));
  for (std::size_t k = 0; k < values_.size(); ++k)
    F[a_pos_[k]] = values_[k] * scale_[a_row_[k]] * scale_[a_col_[k]];
  for (int c = 0; c < n_; ++c) {
    Scalar& d = F[a_pos_[a_col_start_[c]]];  // the diagonal is each column's first entry
    d += is_constraint_[c] == 0 ? shift : is_constraint_[c] == 1 ? -eps : -eps_early;
    diag_k[c] = std::abs(d);
  }
  std::fill(size_.begin(), size_.end(), Scalar(0));

  int negatives = 0, positives = 0, clamped = 0, negative_primal = 0;
  for (int t = 0; t < num_super_; ++t) {
    const int c0 = super_first_[t], w = super_first_[t + 1] - c0;
    const int nr = row_start_[t + 1] - row_start_[t];
    Scalar* Ft = F + panel_start_[t];

    // Descendant updates: target -= (L_s D_s)(rows from row_begin) L_s(rows in t)^T.
    for (int u = update_start_[t]; u < update_start_[t + 1]; ++u) {
      const Update& up = update_[u];
      const int s = up.source, ws = super_first_[s + 1] - super_first_[s];
      const int nrs = row_start_[s + 1] - row_start_[s], rb = up.row_begin, m = nrs - rb;
      const int* rows_s = rows_.data() + row_start_[s] + rb;
      const Scalar* Ls = F + panel_start_[s] + rb;       // L_s(row rb + i, l) at [l * nrs + i]
      const Scalar* W = w_.data() + panel_start_[s] + rb;  // (L_s D_s), same layout
      const int* rel = rel_.data() + up.rel_begin;
      for (int j = 0; j < up.row_count; ++j) {
        const int cj = rows_s[j] - c0;
        Scalar* col = Ft + cj * nr;
        const Scalar* lj = Ls + j;  // L_s(row j, l) at lj[l * nrs]
        Scalar term = 0;
        for (int l = 0; l < ws; ++l) term += std::abs(W[l * nrs + j] * lj[l * nrs]);
        size_[c0 + cj] += term;
        if (up.contiguous) {
          updateColumn(W, nrs, m, ws, lj, j, col + rel[0]);
        } else if (ws <= 4) {
          scatterUpdateColumn(W, nrs, m, ws, lj, j, rel, col);
        } else {
          Scalar* acc = tmp_.data();
          for (int i = j; i < m; ++i) acc[i] = 0;
          updateColumn(W, nrs, m, ws, lj, j, acc);
          for (int i = j; i < m; ++i) col[rel[i]] += acc[i];
        }
      }
    }

    // Dense right-looking LDL^T of the panel, with the skyline's pivot tests.
    for (int q = 0; q < w; ++q) {
      const int i = c0 + q;
      Scalar* cq = Ft + q * nr;
      Scalar d = cq[q];
      const Scalar terms = size_[i];
      const Scalar tol = unit * (diag_k[i] + terms);
      bool ok = std::isfinite(d);
      if (ok) {
        if (is_constraint_[i]) {
          const Scalar mag = diag_k[i] + terms;
          const bool rounding =
              negative_primal == 0 ? d > -tol && d <= flip_max * mag : std::abs(d) <= tol;
          if (rounding) {
            d = -std::max(std::max(std::abs(d), tol), eps);
            ++clamped;
          }
        } else if (std::abs(d) <= tol) {
          ok = false;
          tiny_primal_ = true;
        } else if (d < 0) {
          ++negative_primal;
        }
      }
      if (ok) {
        (d < 0 ? negatives : positives) += 1;
        ok = negatives <= num_negative_max && positives <= num_positive_max;
      }
      if (!ok) {
        stats_.negative_pivots = negatives;
        stats_.clamped_pivots = clamped;
        return false;
      }
      const Scalar inv = Scalar(1) / d;
      inv_pivot_[i] = inv;
      cq[q] = d;
      for (int c = q + 1; c < w; ++c) {
        const Scalar wv = cq[c];
        const Scalar l = wv * inv;
        Scalar* cc = Ft + c * nr;
        for (int r = c; r < nr; ++r) cc[r] -= cq[r] * l;
        size_[c0 + c] += std::abs(wv * l);
      }
      for (int r = q + 1; r < nr; ++r) cq[r] *= inv;
    }
    // W = L D on the rows below the panel's columns, read by every update this panel makes.
    Scalar* Wt = w_.data() + panel_start_[t];
    for (int q = 0; q < w; ++q) {
      const Scalar d = Ft[q * nr + q];
      for (int r = w; r < nr; ++r) Wt[q * nr + r] = Ft[q * nr + r] * d;
    }
  }
  stats_.negative_pivots = negatives;
  stats_.clamped_pivots = clamped;
  return true;
}

template <class Scalar>
bool SupernodalLdlt<Scalar>::factor() {
  stats_.inertia_corrections = 0;
  stats_.hessian_shift = 0.0;
  stats_.factored = false;
  stats_.regularization_raises = 0;
  shift_ = 0.0;
  early_ = early_regularization;
  if (!equilibrate()) return false;
  for (;;) {
    if (factorAttempt(0.0)) {
      stats_.factored = true;
      return true;
    }
    if (!tiny_primal_ || !has_early_ || early_ * 10.0 > max_early_regularization) break;
    early_ *= 10.0;
    ++stats_.regularization_raises;
  }
  double delta = initial_shift;
  if (last_shift_ / shift_growth > delta) delta = last_shift_ / shift_growth;
  for (; delta <= max_shift; delta *= shift_growth) {
    ++stats_.inertia_corrections;
    if (factorAttempt(delta)) {
      shift_ = last_shift_ = delta;
      stats_.hessian_shift = delta;
      stats_.factored = true;
      return true;
    }
  }
  return false;
}

template <class Scalar>
void SupernodalLdlt<Scalar>::substitute(Scalar* y) const {
  const Scalar* F = factor_.data();
  for (int s = 0; s < num_super_; ++s) {  // L z = y
    const int c0 = super_first_[s], w = super_first_[s + 1] - c0;
    const int nr = row_start_[s + 1] - row_start_[s];
    const int* rows = rows_.data() + row_start_[s];
    const Scalar* P = F + panel_start_[s];
    for (int q = 0; q < w; ++q) {
      const Scalar z = y[c0 + q];
      const Scalar* cq = P + q * nr;
      for (int r = q + 1; r < w; ++r) y[c0 + r] -= cq[r] * z;
      for (int r = w; r < nr; ++r) y[rows[r]] -= cq[r] * z;
    }
  }
  for (int r = 0; r < n_; ++r) y[r] *= inv_pivot_[r];
  for (int s = num_super_ - 1; s >= 0; --s) {  // L^T x = z
    const int c0 = super_first_[s], w = super_first_[s + 1] - c0;
    const int nr = row_start_[s + 1] - row_start_[s];
    const int* rows = rows_.data() + row_start_[s];
    const Scalar* P = F + panel_start_[s];
    for (int q = w - 1; q >= 0; --q) {
      const Scalar* cq = P + q * nr;
      Scalar acc = y[c0 + q];
      for (int r = w; r < nr; ++r) acc -= cq[r] * y[rows[r]];
      for (int r = q + 1; r < w; ++r) acc -= cq[r] * y[c0 + r];
      y[c0 + q] = acc;
    }
  }
}

template <class Scalar>
double SupernodalLdlt<Scalar>::residual(const Scalar* x) {
  double* y = residual_.data();
  std::fill(residual_.begin(), residual_.end(), 0.0);
  for (std::size_t k = 0; k < values_.size(); ++k) {
    const int r = a_row_[k], c = a_col_[k];
    const double v = static_cast<double>(values_[k]);
    y[r] += v * static_cast<double>(x[c]);
    if (r != c) y[c] += v * static_cast<double>(x[r]);
  }
  if (shift_ > 0.0)
    for (int r = 0; r < n_; ++r)
      if (!is_constraint_[r]) {
        const double s = static_cast<double>(scale_[r]);
        y[r] += shift_ / (s * s) * static_cast<double>(x[r]);
      }
  double norm2 = 0.0;
  for (int r = 0; r < n_; ++r) {
    y[r] = rhs_[r] - y[r];
    norm2 += y[r] * y[r];
  }
  return std::sqrt(norm2);
}

template <class Scalar>
void SupernodalLdlt<Scalar>::solve(Scalar* b, double target_residual, int max_refinement) {
  const int n = n_;
  stats_.refinement_steps = 0;
  double bnorm2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double v = static_cast<double>(b[i]);
    rhs_[perm_[i]] = v;
    bnorm2 += v * v;
  }
  const double bnorm = std::sqrt(bnorm2);
  if (!stats_.factored || !(bnorm > 0.0) || !std::isfinite(bnorm)) {
    std::fill(b, b + n, Scalar(0));
    stats_.relative_residual = bnorm == 0.0 ? 0.0 : 1.0;
    return;
  }
  Scalar* x = x_.data();
  Scalar* w = work_.data();
  for (int r = 0; r < n; ++r) w[r] = static_cast<Scalar>(rhs_[r] * static_cast<double>(scale_[r]));
  substitute(w);
  for (int r = 0; r < n; ++r) x[r] = w[r] * scale_[r];
  double rnorm = residual(x);
  for (int step = 0; step < max_refinement && rnorm > target_residual * bnorm; ++step) {
    for (int r = 0; r < n; ++r)
      w[r] = static_cast<Scalar>(residual_[r] * static_cast<double>(scale_[r]));
    substitute(w);
    std::copy(x_.begin(), x_.end(), x_prev_.begin());
    for (int r = 0; r < n; ++r) x[r] += w[r] * scale_[r];
    const double next = residual(x);
    if (!(next < rnorm)) {
      std::copy(x_prev_.begin(), x_prev_.end(), x_.begin());
      break;
    }
    ++stats_.refinement_steps;
    const bool stalled = next > 0.5 * rnorm;
    rnorm = next;
    if (stalled) break;
  }
  for (int i = 0; i < n; ++i) b[i] = x[perm_[i]];
  stats_.relative_residual = rnorm / bnorm;
}

template <class Scalar>
void SupernodalLdlt<Scalar>::multiply(const Scalar* x, double* y) const {
  std::fill(y, y + n_, 0.0);
  for (std::size_t k = 0; k < values_.size(); ++k) {
    const int i = iperm_[a_row_[k]], j = iperm_[a_col_[k]];
    const double v = static_cast<double>(values_[k]);
    y[i] += v * static_cast<double>(x[j]);
    if (i != j) y[j] += v * static_cast<double>(x[i]);
  }
}

template class SupernodalLdlt<float>;
template class SupernodalLdlt<double>;

}  // namespace folio::solver
