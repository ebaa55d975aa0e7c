// Blocked skyline LDL^T, the numeric half (equilibration, factorization, solves): see
// skyline_ldlt.h for the math. analyze() (skyline_ldlt_pattern.cpp) allocates; nothing after it
// does. Layout: block I holds rows 8I .. 8I+7 from column block_first_[I] to 8I+7; value (r, c)
// sits at panel_start_[I] + (c - block_first_[I]) * 8 + (r - 8I): the 8 rows of one column are
// contiguous (entries right of a row's diagonal are zero).
#include "solver/skyline_ldlt.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>

#include "solver/tile_kernels.h"

namespace folio::solver {
namespace {

constexpr int kB = tile::kB;  // == SkylineLdlt::kBlock

using tile::Bits;

using tile::portable::treeSum;

// The two halves of a symmetric product with the columns cols[0 .. count) of one panel (column k
// at p + 8 k), in double (as two loops: mixing the float to double conversions of both in one
// loop keeps GCC from vectorizing it). The columns left out hold only structural zeros, whose
// terms (+-0) would leave every sum bit for bit as it is: the same result as the whole envelope.
// Rows: acc[r] += sum_k p[k][r] xk[k].
template <class T>
inline void panelRowsProduct(const T* __restrict p, const T* __restrict xk,
                             const std::int32_t* __restrict cols, int count,
                             double* __restrict acc) {
  double a[kB] = {};
  for (int i = 0; i < count; ++i) {
    const int k = cols[i];
    const double x = static_cast<double>(xk[k]);
    for (int r = 0; r < kB; ++r) a[r] += static_cast<double>(p[k * kB + r]) * x;
  }
  for (int r = 0; r < kB; ++r) acc[r] += a[r];
}

// Columns: y[k] += sum_r p[k][r] xb[r].
template <class T>
inline void panelColumnsProduct(const T* __restrict p, const double* __restrict xb,
                                const std::int32_t* __restrict cols, int count,
                                double* __restrict y) {
  for (int i = 0; i < count; ++i) {
    const int k = cols[i];
    double v[kB];
    for (int r = 0; r < kB; ++r) v[r] = static_cast<double>(p[k * kB + r]) * xb[r];
    y[k] += treeSum(v);
  }
}

#if defined(__aarch64__)
// Both halves in one pass over the columns, for float on aarch64 (GCC does not vectorize the
// gathered loops well: 53 instructions a column as two loops, 28 here). The same sums in the same
// order: a float times a float is exact in double, so fusing the multiply-adds changes nothing.
inline void panelProducts(const float* __restrict p, const float* __restrict xk,
                          const double* __restrict xb, const std::int32_t* __restrict cols,
                          int count, double* __restrict acc, double* __restrict y) {
  float64x2_t a0 = vdupq_n_f64(0), a1 = a0, a2 = a0, a3 = a0;
  const float64x2_t b0 = vld1q_f64(xb), b1 = vld1q_f64(xb + 2), b2 = vld1q_f64(xb + 4),
                    b3 = vld1q_f64(xb + 6);
  for (int i = 0; i < count; ++i) {
    const int k = cols[i];
    const float32x4_t lo = vld1q_f32(p + k * kB), hi = vld1q_f32(p + k * kB + 4);
    const float64x2_t p0 = vcvt_f64_f32(vget_low_f32(lo)), p1 = vcvt_high_f64_f32(lo),
                      p2 = vcvt_f64_f32(vget_low_f32(hi)), p3 = vcvt_high_f64_f32(hi);
    const double x = static_cast<double>(xk[k]);
    a0 = vfmaq_n_f64(a0, p0, x);
    a1 = vfmaq_n_f64(a1, p1, x);
    a2 = vfmaq_n_f64(a2, p2, x);
    a3 = vfmaq_n_f64(a3, p3, x);
    // treeSum: lanes r + 4, then r + 2, then the last pair.
    const float64x2_t t = vaddq_f64(vaddq_f64(vmulq_f64(p0, b0), vmulq_f64(p2, b2)),
                                    vaddq_f64(vmulq_f64(p1, b1), vmulq_f64(p3, b3)));
    y[k] += vaddvq_f64(t);
  }
  vst1q_f64(acc, vaddq_f64(vld1q_f64(acc), a0));
  vst1q_f64(acc + 2, vaddq_f64(vld1q_f64(acc + 2), a1));
  vst1q_f64(acc + 4, vaddq_f64(vld1q_f64(acc + 4), a2));
  vst1q_f64(acc + 6, vaddq_f64(vld1q_f64(acc + 6), a3));
}
#endif

template <class T>
inline void panelProducts(const T* __restrict p, const T* __restrict xk,
                          const double* __restrict xb, const std::int32_t* __restrict cols,
                          int count, double* __restrict acc, double* __restrict y) {
  panelRowsProduct(p, xk, cols, count, acc);
  panelColumnsProduct(p, xb, cols, count, y);
}

// Pivots whose size is below this many roundings of the size of their terms are "tiny".
constexpr double kTinyPivot = 64.0;
// A constraint pivot that comes out positive where it cannot be is flipped up to this fraction
// of the size of its terms; beyond, it is taken as real (and the inertia as wrong).
constexpr double kFlipMax = 1.0 / 16;
// The regularization is at least this many roundings: below, float cannot resolve it (the flat
// 12x9 page needs >= 8 in float; 4 gives a wrong inertia).
constexpr double kMinRegularization = 32.0;
constexpr int kRuizSweeps = 6;

}  // namespace

template <class Scalar>
bool SkylineLdlt<Scalar>::equilibrate() {
  // Symmetric Ruiz: scale_r <- scale_r / sqrt(max_c |S A S|_rc), rounded to a power of two so that
  // S A S is exact. Returns false if A holds an inf or NaN (found by the first sweep). Zero rows (a
  // constraint that touches nothing) keep scale 1. Stops after a sweep that moved no scale by more
  // than a factor 4 (three sweeps on every factorization of the benchmark: 1063 of 1063 in its
  // 750 frames, counted at 96ab00b).
  // Not warm-started from the last factorization's scales: the results would then depend on the
  // solver's history, and a restored state would no longer continue bit for bit (saveState /
  // loadState, the bench's interleaved run). Per block, the norms visit the diagonal block and the
  // columns left of it with a structural nonzero (nz_cols_), not the envelope's zeros.
  std::fill(scale_.begin(), scale_.end(), Scalar(1));
  Bits<Scalar>* norm = norm_bits_.data();
  for (int sweep = 0; sweep < kRuizSweeps; ++sweep) {
    std::fill(norm_bits_.begin(), norm_bits_.end(), 0);
    for (int b = 0; b < num_blocks_; ++b) {
      const int f = block_first_[b], i0 = b * kB;
      const Scalar* P = values_.data() + panel_start_[b];
      Bits<Scalar> row_max[kB] = {};
      const std::int32_t* cols = nz_cols_.data() + nz_start_[b];
      tile::panelNormsAt(P, scale_.data() + i0, scale_.data() + f, cols,
                         nz_start_[b + 1] - nz_start_[b], row_max, norm + f);
      for (int r = 0; r < kB; ++r) norm[i0 + r] = std::max(norm[i0 + r], row_max[r]);
    }
    if (sweep == 0) {  // scales are 1: the norms are the largest |A_rc|; inf and NaN order last
      Bits<Scalar> largest = 0;
      for (int r = 0; r < n_; ++r) largest = std::max(largest, norm[r]);
      if (largest >= std::bit_cast<Bits<Scalar>>(std::numeric_limits<Scalar>::infinity())) {
        std::fill(scale_.begin(), scale_.end(), Scalar(1));
        return false;
      }
    }
    int largest_step = 0;
    for (int r = 0; r < n_; ++r) {
      const int step = tile::ruizUpdate(scale_[r], std::bit_cast<Scalar>(norm[r]));
      largest_step = std::max(largest_step, step);
    }
    if (largest_step <= 2) break;
  }
  return true;
}

template <class Scalar>
double SkylineLdlt<Scalar>::effectiveRegularization() const {
  return std::max(regularization,
                  kMinRegularization * static_cast<double>(std::numeric_limits<Scalar>::epsilon()));
}

template <class Scalar>
bool SkylineLdlt<Scalar>::factorAttempt(double delta) {
  const Scalar eps = static_cast<Scalar>(effectiveRegularization());
  const Scalar shift = static_cast<Scalar>(delta);
  const Scalar unit = std::numeric_limits<Scalar>::epsilon() * static_cast<Scalar>(kTinyPivot);
  const Scalar flip_max = static_cast<Scalar>(kFlipMax);
  const int num_negative_max = n_ - num_primal_;
  const int num_positive_max = n_padded_ - num_negative_max;  // identity rows are positive
  Scalar* F = factor_.data();
  Scalar* W = panel_w_.data();

  // K = S A S + diag(shift on primal, -eps on constraint rows, 1 on the padding rows): zeros in
  // the columns without a structural nonzero (the last factorization's L is there), the scaled
  // columns with one (S 0 S = +0: the same K as scaling all).
  for (int b = 0; b < num_blocks_; ++b) {
    const int f = block_first_[b], i0 = b * kB;
    const Scalar* a = values_.data() + panel_start_[b];
    Scalar* k = F + panel_start_[b];
    const std::int32_t* cols = nz_cols_.data() + nz_start_[b];
    const int count = nz_start_[b + 1] - nz_start_[b];
    std::int32_t next = 0;  // first column not yet written
    for (int i = 0; i < count; ++i) {
      std::fill(k + static_cast<std::ptrdiff_t>(next) * kB,
                k + static_cast<std::ptrdiff_t>(cols[i]) * kB, Scalar(0));
      next = cols[i] + 1;
    }
    std::fill(k + static_cast<std::ptrdiff_t>(next) * kB, F + panel_start_[b + 1], Scalar(0));
    const Scalar* sr = scale_.data() + i0;
    tile::scalePanelAt(a, sr, scale_.data() + f, cols, count, k);
    for (int r = 0; r < kB; ++r) {
      Scalar& d = k[(i0 + r - f) * kB + r];
      if (i0 + r >= n_)
        d = Scalar(1);
      else
        d += is_constraint_[i0 + r] ? -eps : shift;
    }
  }

  int negatives = 0, positives = 0, clamped = 0, negative_primal = 0;
  Scalar tile[kB * kB];  // tile[q * kB + r]: row i0 + r, column j0 + q
  for (int b = 0; b < num_blocks_; ++b) {
    const int f = block_first_[b], i0 = b * kB;
    Scalar* P = F + panel_start_[b];  // P[(c - f) * kB + r] = (i0 + r, c)

    // Off-diagonal column blocks: W_IJ = K_IJ - sum_{k < j0} W_Ik L_Jk^T, then the triangle of
    // block J, then L_IJ = W_IJ D_J^-1.
    for (int jb = f / kB; jb < b; ++jb) {
      const int j0 = jb * kB, fj = block_first_[jb];
      const Scalar* PJ = F + panel_start_[jb];
      const int cs = std::max(0, f - j0);  // columns j0 .. j0 + cs - 1 are left of the envelope
      for (int q = 0; q < cs; ++q)
        for (int r = 0; r < kB; ++r) tile[q * kB + r] = 0;
      for (int q = cs; q < kB; ++q)
        for (int r = 0; r < kB; ++r) tile[q * kB + r] = P[(j0 + q - f) * kB + r];
      const int kc = std::max(f, fj);
      if (kc < j0) tile::product(W + (kc - f) * kB, PJ + (kc - fj) * kB, j0 - kc, tile);
      tile::triangle(tile, PJ + (j0 - fj) * kB, cs);
      tile::splitColumns(tile + cs * kB, inv_pivot_.data() + j0 + cs, kB - cs,
                         W + (j0 + cs - f) * kB, P + (j0 + cs - f) * kB);
    }

    // Diagonal block: the Schur complement of the columns left of it, then a dense LDL^T.
    for (int q = 0; q < kB; ++q)
      for (int r = 0; r < kB; ++r) tile[q * kB + r] = P[(i0 + q - f) * kB + r];
    Scalar diag_k[kB], size[kB] = {};
    for (int r = 0; r < kB; ++r) diag_k[r] = tile[r * kB + r];
    if (f < i0) {
      tile::product(W, P, i0 - f, tile);
      tile::diagonalSize(W, P, i0 - f, size);
    }
    for (int q = 0; q < kB; ++q) {
      const int i = i0 + q;
      Scalar d = tile[q * kB + q];
      const Scalar terms = size[q];
      const Scalar tol = unit * (std::abs(diag_k[q]) + terms);
      bool ok = std::isfinite(d);
      if (ok) {
        if (is_constraint_[i]) {
          // While no primal pivot was negative (the Hessian block is positive definite on what
          // was eliminated), a constraint pivot is negative in exact arithmetic; a non-negative
          // or tiny one is rounding (dependent rows of J: a difference of O(1) terms that
          // should be ~ -eps) and gets the quasi-definite sign. After a negative primal pivot
          // the signs are counted as they come, and only a tiny pivot is rounding.
          const Scalar mag = std::abs(diag_k[q]) + terms;
          const bool rounding =
              negative_primal == 0 ? d > -tol && d <= flip_max * mag : std::abs(d) <= tol;
          if (rounding) {
            d = -std::max(std::max(std::abs(d), tol), eps);
            ++clamped;
          }
        } else if (std::abs(d) <= tol) {
          ok = false;  // tiny primal pivot: the Hessian block is (nearly) singular here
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
      // Right-looking inside the block: column q of L, update of the columns right of it.
      Scalar* tq = tile + q * kB;
      tq[q] = d;
      for (int t = q + 1; t < kB; ++t) {
        const Scalar w = tq[t];  // W(i0 + t, i) before scaling
        const Scalar l = w * inv;
        Scalar* tt = tile + t * kB;
        for (int r = t; r < kB; ++r) tt[r] -= tq[r] * l;  // (i0 + r, i0 + t) -= W(r) L(t)
        size[t] += std::abs(w * l);
      }
      for (int r = q + 1; r < kB; ++r) tq[r] *= inv;
      Scalar* lq = P + (i - f) * kB;
      for (int r = 0; r < kB; ++r) lq[r] = r < q ? Scalar(0) : tq[r];
    }
  }
  stats_.negative_pivots = negatives;
  stats_.clamped_pivots = clamped;
  return true;
}

template <class Scalar>
bool SkylineLdlt<Scalar>::factor() {
  stats_.inertia_corrections = 0;
  stats_.hessian_shift = 0.0;
  stats_.factored = false;
  shift_ = 0.0;
  if (!equilibrate()) return false;  // a non-finite value in A
  if (factorAttempt(0.0)) {
    stats_.factored = true;
    return true;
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
void SkylineLdlt<Scalar>::substitute(Scalar* y) const {
  const Scalar* F = factor_.data();
  for (int b = 0; b < num_blocks_; ++b) {  // L z = y
    const int f = block_first_[b], i0 = b * kB, columns = i0 - f;
    const Scalar* P = F + panel_start_[b];
    Scalar a0[kB];
    for (int r = 0; r < kB; ++r) a0[r] = y[i0 + r];
    tile::columnsUpdate(P, y + f, columns, a0);
    // The diagonal block on all 8 lanes: its column q is 0 above the pivot, which is there in
    // row q, where it lands on a0[q] once that is no longer needed.
    const Scalar* D = P + columns * kB;
    for (int q = 0; q < kB; ++q) {
      const Scalar z = a0[q];
      y[i0 + q] = z;
      for (int r = 0; r < kB; ++r) a0[r] -= D[q * kB + r] * z;
    }
  }
  for (int r = 0; r < n_padded_; ++r) y[r] *= inv_pivot_[r];
  for (int b = num_blocks_ - 1; b >= 0; --b) {  // L^T x = z
    const int f = block_first_[b], i0 = b * kB, columns = i0 - f;
    const Scalar* P = F + panel_start_[b];
    const Scalar* D = P + columns * kB;
    Scalar x[kB] = {};  // x[r] = 0 for r <= q while row q is solved: all 8 lanes again
    for (int q = kB - 1; q >= 0; --q) {
      Scalar v[kB];
      for (int r = 0; r < kB; ++r) v[r] = D[q * kB + r] * x[r];
      x[q] = y[i0 + q] - treeSum(v);
      y[i0 + q] = x[q];
    }
    tile::transposedProduct(P, x, columns, y + f);
  }
}

template <class Scalar>
double SkylineLdlt<Scalar>::residual(const Scalar* x) {
  double* y = residual_.data();
  std::fill(residual_.begin(), residual_.end(), 0.0);
  for (int b = 0; b < num_blocks_; ++b) {
    const int f = block_first_[b], i0 = b * kB, columns = i0 - f;
    const Scalar* P = values_.data() + panel_start_[b];
    const std::int32_t* cols = nz_cols_.data() + nz_start_[b];
    const int count = nz_start_[b + 1] - nz_start_[b] - kB;  // without the diagonal block
    double xb[kB], acc[kB] = {};
    for (int r = 0; r < kB; ++r) xb[r] = static_cast<double>(x[i0 + r]);
    panelProducts(P, x + f, xb, cols, count, acc, y + f);
    const Scalar* D = P + columns * kB;
    for (int q = 0; q < kB; ++q) {
      acc[q] += static_cast<double>(D[q * kB + q]) * xb[q];
      for (int r = q + 1; r < kB; ++r) {
        const double v = static_cast<double>(D[q * kB + r]);  // (i0 + r, i0 + q)
        acc[r] += v * xb[q];
        acc[q] += v * xb[r];
      }
    }
    for (int r = 0; r < kB; ++r) y[i0 + r] += acc[r];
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
  for (int r = n_; r < n_padded_; ++r) y[r] = 0.0;
  return std::sqrt(norm2);
}

template <class Scalar>
void SkylineLdlt<Scalar>::solve(Scalar* b, double target_residual, int max_refinement) {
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
  for (int r = n; r < n_padded_; ++r) w[r] = Scalar(0);
  substitute(w);
  for (int r = 0; r < n_padded_; ++r) x[r] = r < n ? w[r] * scale_[r] : Scalar(0);
  double rnorm = residual(x);
  for (int step = 0; step < max_refinement && rnorm > target_residual * bnorm; ++step) {
    for (int r = 0; r < n_padded_; ++r)
      w[r] = static_cast<Scalar>(residual_[r] * static_cast<double>(scale_[r]));
    substitute(w);
    std::copy(x_.begin(), x_.end(), x_prev_.begin());
    for (int r = 0; r < n; ++r) x[r] += w[r] * scale_[r];
    const double next = residual(x);
    if (!(next < rnorm)) {  // no gain (or NaN): keep the previous solution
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
std::size_t SkylineLdlt<Scalar>::storageBytes() const {
  auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  return bytes(perm_) + bytes(iperm_) + bytes(block_first_) + bytes(panel_start_) +
         bytes(is_constraint_) + bytes(in_pattern_) + bytes(nz_cols_) + bytes(nz_start_) +
         bytes(values_) + bytes(factor_) + bytes(inv_pivot_) + bytes(scale_) + bytes(panel_w_) +
         bytes(norm_bits_) + bytes(work_) + bytes(x_) + bytes(x_prev_) + bytes(rhs_) +
         bytes(residual_);
}

template <class Scalar>
void SkylineLdlt<Scalar>::multiply(const Scalar* x, double* y) const {
  std::fill(y, y + n_, 0.0);
  for (int b = 0; b < num_blocks_; ++b) {
    const int f = block_first_[b], i0 = b * kB, columns = i0 + kB - f;
    const Scalar* P = values_.data() + panel_start_[b];
    for (int r = 0; r < kB && i0 + r < n_; ++r) {
      const int row = i0 + r, ir = iperm_[row];
      const double xr = static_cast<double>(x[ir]);
      double acc = 0.0;
      for (int k = 0; k < columns && f + k <= row; ++k) {
        const int col = f + k, ic = iperm_[col];
        const double v = static_cast<double>(P[k * kB + r]);
        acc += v * static_cast<double>(x[ic]);
        if (col != row) y[ic] += v * xr;
      }
      y[ir] += acc;
    }
  }
}

template class SkylineLdlt<float>;
template class SkylineLdlt<double>;

}  // namespace folio::solver
