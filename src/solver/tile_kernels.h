#pragma once
// The dense kernels of the blocked skyline LDL^T (skyline_ldlt.cpp), on 8-row panels: the 8x8
// tile product (the Schur updates, about half of a solved step's instructions on ARM), the
// triangle of a column block, the panel scaling, the L = W D^-1 split, the pivots' term sizes,
// the equilibration norms, and the two panel products of the solves. Layout: t[q * 8 + r] is
// row r, column q (the 8 rows of a column contiguous).
//
// tile::portable is the reference and the fallback: plain loops that GCC vectorizes for SSE and
// for aarch64's Advanced SIMD. GCC 12 does not vectorize float for ARMv7 NEON at all (its V4SF
// arithmetic needs -funsafe-math-optimizations, because ARMv7 NEON flushes denormals to zero), so
// with __ARM_NEON the float kernels are written with arm_neon.h intrinsics, on aarch64 too (one
// NEON path; there the tile product also keeps its accumulators in registers, where GCC's
// vectorized loop spilled them every iteration).
//
// Rounding: the NEON kernels do the same multiply-adds in the same order as the portable loops,
// fused where the target has FMA (aarch64, ARMv7 with VFPv4: as GCC contracts the portable loop),
// so they differ from them only by ARMv7 NEON's flush-to-zero, and on ARMv7 NEON without VFPv4
// (-mfpu=neon, a Cortex-A9) by the rounding of VMLA's separate multiply. Flush-to-zero is harmless
// here: the matrix is Ruiz-equilibrated (entries of order 1), a flushed value is below 1.2e-38,
// ~5e30 times smaller than a rounding (6e-8) of the sums of order 1 it enters, and the pivots are
// decided in scalar VFP code (IEEE, denormals kept) against a tolerance of 64 float roundings of
// their terms plus a regularization of at least 3.8e-6: no pivot sign or tiny-pivot decision can
// turn on a denormal term.
#if defined(__ARM_NEON)
#include <arm_neon.h>
#endif
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

namespace folio::solver::tile {

constexpr int kB = 8;

// Floats as integers of their size: for maxima of non-negative values on their bit patterns.
template <class T>
using Bits = std::conditional_t<sizeof(T) == 4, std::int32_t, std::int64_t>;

// One Ruiz update of a power-of-two scale from the largest |S A S| of its row: scale *= 2^k with
// k ~ -log2(norm) / 2 (norms in [1/2, 2) leave it alone), unless that would take the scale out of
// [2^-61, 2^59] (S A S far from over- and underflow). Returns |k| applied. Exponent arithmetic on
// the bit patterns, the same results as ilogb / frexp / ldexp (the scale is an exact power of two,
// a normal number; a subnormal norm takes ilogb, an infinite one is skipped as ilogb's INT_MAX
// was) without their library calls (ldexp's scalbnf alone was 2 % of the step's time, perf,
// x86-64).
template <class T>
inline int ruizUpdate(T& scale, T norm) {
  using U = std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>;
  constexpr int kMantissa = std::numeric_limits<T>::digits - 1;
  constexpr int kBias = std::numeric_limits<T>::max_exponent - 1;
  constexpr U kExpMask = (U(1) << (sizeof(T) * 8 - 1 - kMantissa)) - 1;
  if (!(norm > T(0))) return 0;
  const int biased = int((std::bit_cast<U>(norm) >> kMantissa) & kExpMask);
  if (biased == int(kExpMask)) return 0;
  const int e = biased == 0 ? std::ilogb(norm) : biased - kBias;
  const int k = -((e + 1) >> 1);
  if (k == 0) return 0;
  const int exponent = int((std::bit_cast<U>(scale) >> kMantissa) & kExpMask) - kBias;
  const int current = exponent + 1;  // frexp's exponent of 2^exponent
  if (current + k < -60 || current + k > 60) return 0;
  scale = std::bit_cast<T>(U(exponent + k + kBias) << kMantissa);
  return k < 0 ? -k : k;
}

namespace portable {

// c[q][r] -= sum_k w[k][r] p[k][q] (q, r < 8), w and p panels of `len` columns. Eight separate
// accumulator rows: GCC keeps them in registers and vectorizes over r. Plain a * b + c: C++
// contracts it to an fma where the target has one.
template <class T>
inline void product(const T* __restrict w, const T* __restrict p, int len, T* __restrict c) {
  T a0[kB] = {}, a1[kB] = {}, a2[kB] = {}, a3[kB] = {}, a4[kB] = {}, a5[kB] = {}, a6[kB] = {},
    a7[kB] = {};
  for (int k = 0; k < len; ++k) {
    const T* wk = w + k * kB;
    const T* pk = p + k * kB;
    for (int r = 0; r < kB; ++r) {
      const T x = wk[r];
      a0[r] += x * pk[0];
      a1[r] += x * pk[1];
      a2[r] += x * pk[2];
      a3[r] += x * pk[3];
      a4[r] += x * pk[4];
      a5[r] += x * pk[5];
      a6[r] += x * pk[6];
      a7[r] += x * pk[7];
    }
  }
  for (int r = 0; r < kB; ++r) {
    c[0 * kB + r] -= a0[r];
    c[1 * kB + r] -= a1[r];
    c[2 * kB + r] -= a2[r];
    c[3 * kB + r] -= a3[r];
    c[4 * kB + r] -= a4[r];
    c[5 * kB + r] -= a5[r];
    c[6 * kB + r] -= a6[r];
    c[7 * kB + r] -= a7[r];
  }
}

// The triangle of a column block: tile column q (q >= cs) -= sum_{cs <= u < q} tile column u
// L(j0 + q, j0 + u), right-looking; diag[u * kB + q] = L(j0 + q, j0 + u). The whole block
// (cs = 0, nearly always) is written out on named columns, as product(), so that it stays in
// registers; the partial first block of a row takes the loop.
template <class T>
inline void triangle(T* __restrict tile, const T* __restrict diag, int cs) {
  if (cs == 0) {
    T c0[kB], c1[kB], c2[kB], c3[kB], c4[kB], c5[kB], c6[kB], c7[kB];
    for (int r = 0; r < kB; ++r) {
      c0[r] = tile[0 * kB + r];
      c1[r] = tile[1 * kB + r];
      c2[r] = tile[2 * kB + r];
      c3[r] = tile[3 * kB + r];
      c4[r] = tile[4 * kB + r];
      c5[r] = tile[5 * kB + r];
      c6[r] = tile[6 * kB + r];
      c7[r] = tile[7 * kB + r];
    }
#define FOLIO_TRIANGLE_STEP(u, q) \
  for (int r = 0; r < kB; ++r) c##q[r] -= c##u[r] * diag[u * kB + q];
    FOLIO_TRIANGLE_STEP(0, 1)
    FOLIO_TRIANGLE_STEP(0, 2)
    FOLIO_TRIANGLE_STEP(0, 3)
    FOLIO_TRIANGLE_STEP(0, 4)
    FOLIO_TRIANGLE_STEP(0, 5)
    FOLIO_TRIANGLE_STEP(0, 6)
    FOLIO_TRIANGLE_STEP(0, 7)
    FOLIO_TRIANGLE_STEP(1, 2)
    FOLIO_TRIANGLE_STEP(1, 3)
    FOLIO_TRIANGLE_STEP(1, 4)
    FOLIO_TRIANGLE_STEP(1, 5)
    FOLIO_TRIANGLE_STEP(1, 6)
    FOLIO_TRIANGLE_STEP(1, 7)
    FOLIO_TRIANGLE_STEP(2, 3)
    FOLIO_TRIANGLE_STEP(2, 4)
    FOLIO_TRIANGLE_STEP(2, 5)
    FOLIO_TRIANGLE_STEP(2, 6)
    FOLIO_TRIANGLE_STEP(2, 7)
    FOLIO_TRIANGLE_STEP(3, 4)
    FOLIO_TRIANGLE_STEP(3, 5)
    FOLIO_TRIANGLE_STEP(3, 6)
    FOLIO_TRIANGLE_STEP(3, 7)
    FOLIO_TRIANGLE_STEP(4, 5)
    FOLIO_TRIANGLE_STEP(4, 6)
    FOLIO_TRIANGLE_STEP(4, 7)
    FOLIO_TRIANGLE_STEP(5, 6)
    FOLIO_TRIANGLE_STEP(5, 7)
    FOLIO_TRIANGLE_STEP(6, 7)
#undef FOLIO_TRIANGLE_STEP
    for (int r = 0; r < kB; ++r) {
      tile[1 * kB + r] = c1[r];
      tile[2 * kB + r] = c2[r];
      tile[3 * kB + r] = c3[r];
      tile[4 * kB + r] = c4[r];
      tile[5 * kB + r] = c5[r];
      tile[6 * kB + r] = c6[r];
      tile[7 * kB + r] = c7[r];
    }
    return;
  }
  for (int u = cs; u < kB - 1; ++u) {
    for (int q = u + 1; q < kB; ++q) {
      const T l = diag[u * kB + q];
      for (int r = 0; r < kB; ++r) tile[q * kB + r] -= tile[u * kB + r] * l;
    }
  }
}

// k[c][r] = a[c][r] sc[c] sr[r] on the columns c in cols[0 .. count) (column c: a + 8 c, sc[c],
// k + 8 c): the equilibrated panel.
template <class T>
inline void scalePanelAt(const T* __restrict a, const T* __restrict sr, const T* __restrict sc,
                         const std::int32_t* __restrict cols, int count, T* __restrict k) {
  for (int i = 0; i < count; ++i) {
    const int c = cols[i];
    for (int r = 0; r < kB; ++r) k[c * kB + r] = a[c * kB + r] * sc[c] * sr[r];
  }
}

// The first `columns` columns of a solved tile t: w[q] = t[q] (W = L D), l[q] = t[q] inv[q] (L).
template <class T>
inline void splitColumns(const T* __restrict t, const T* __restrict inv, int columns,
                         T* __restrict w, T* __restrict l) {
  for (int q = 0; q < columns; ++q)
    for (int r = 0; r < kB; ++r) {
      w[q * kB + r] = t[q * kB + r];
      l[q * kB + r] = t[q * kB + r] * inv[q];
    }
}

// size[r] = sum_k |w[k][r] p[k][r]|: the size of the terms of the pivots, for their tolerance.
template <class T>
inline void diagonalSize(const T* __restrict w, const T* __restrict p, int len,
                         T* __restrict size) {
  T m[kB] = {};
  for (int k = 0; k < len; ++k)
    for (int r = 0; r < kB; ++r) m[r] += std::abs(w[k * kB + r] * p[k * kB + r]);
  for (int r = 0; r < kB; ++r) size[r] = m[r];
}

// Equilibration norms of a panel on the columns k in cols[0 .. count) (column k: panel + 8 k,
// sc[k], col_norm[k]; the ones that hold a structural nonzero, the maxima of the others are 0):
// row_max[r] and col_norm[k] are max-accumulated with |panel(k, r)| sr[r] sc[k]. The maxima are
// taken on the bit patterns (for non-negative finite floats they order as the integers do), so
// that the loops vectorize without -ffinite-math-only. Not inlined: inlined into equilibrate(),
// GCC 12 left its products scalar on x86-64 (12 % of the step's time, AVX-512); on its own it
// vectorizes them.
template <class T>
[[gnu::noinline]] void panelNormsAt(const T* __restrict panel, const T* __restrict sr,
                                    const T* __restrict sc, const std::int32_t* __restrict cols,
                                    int count, Bits<T>* __restrict row_max,
                                    Bits<T>* __restrict col_norm) {
  using I = Bits<T>;
  I rm[kB] = {};
  for (int i = 0; i < count; ++i) {
    const int k = cols[i];
    I v[kB];
    for (int r = 0; r < kB; ++r)
      v[r] = std::bit_cast<I>(std::abs(panel[k * kB + r]) * sr[r] * sc[k]);
    for (int r = 0; r < kB; ++r) rm[r] = std::max(rm[r], v[r]);
    for (int r = 0; r < kB / 2; ++r) v[r] = std::max(v[r], v[r + kB / 2]);
    for (int r = 0; r < kB / 4; ++r) v[r] = std::max(v[r], v[r + kB / 4]);
    col_norm[k] = std::max(col_norm[k], std::max(v[0], v[1]));
  }
  for (int r = 0; r < kB; ++r) row_max[r] = std::max(row_max[r], rm[r]);
}

// The solves' panel products. columnsUpdate: a[r] -= sum_k p[k][r] y[k] (forward substitution;
// two interleaved sums, even and odd k, added at the end: half the dependency chain).
template <class T>
inline void columnsUpdate(const T* __restrict p, const T* __restrict y, int columns,
                          T* __restrict a) {
  T a1[kB] = {};
  int k = 0;
  for (; k + 2 <= columns; k += 2) {
    const T y0 = y[k], y1 = y[k + 1];
    for (int r = 0; r < kB; ++r) {
      a[r] -= p[k * kB + r] * y0;
      a1[r] -= p[(k + 1) * kB + r] * y1;
    }
  }
  if (k < columns)
    for (int r = 0; r < kB; ++r) a[r] -= p[k * kB + r] * y[k];
  for (int r = 0; r < kB; ++r) a[r] += a1[r];
}

// Sum of v[0 .. kB) as a tree (independent of the order of the loop around it: vectorizes).
template <class T>
inline T treeSum(T* v) {
  for (int r = 0; r < kB / 2; ++r) v[r] += v[r + kB / 2];
  for (int r = 0; r < kB / 4; ++r) v[r] += v[r + kB / 4];
  return v[0] + v[1];
}

// y[k] -= sum_r p[k][r] x[r]: the transposed panel times the 8 values of its rows (back
// substitution).
template <class T>
inline void transposedProduct(const T* __restrict p, const T* __restrict x, int columns,
                              T* __restrict y) {
  for (int k = 0; k < columns; ++k) {
    T v[kB];
    for (int r = 0; r < kB; ++r) v[r] = p[k * kB + r] * x[r];
    y[k] -= treeSum(v);
  }
}

}  // namespace portable

#if defined(__ARM_NEON)
namespace neon {

// acc + x * s[L], and acc - x * s[L]: fused where the target has FMA (as the portable loops are
// contracted), VMLA/VMLS by scalar on ARMv7 NEON without VFPv4. GCC turns the fused forms on
// aarch64 into fmla/fmls by element; ARMv7 has no fused by-scalar form, so there it is a vdup
// and a vfma.
template <int L>
inline float32x4_t maddLane(float32x4_t acc, float32x4_t x, float32x2_t s) {
#if defined(__ARM_FEATURE_FMA)
  return vfmaq_f32(acc, x, vdupq_lane_f32(s, L));
#else
  return vmlaq_lane_f32(acc, x, s, L);
#endif
}
template <int L>
inline float32x4_t msubLane(float32x4_t acc, float32x4_t x, float32x2_t s) {
#if defined(__ARM_FEATURE_FMA)
  return vfmsq_f32(acc, x, vdupq_lane_f32(s, L));
#else
  return vmlsq_lane_f32(acc, x, s, L);
#endif
}

// portable::product on 4 columns (c and p offset to the first of them): 8 accumulators, a
// quarter of the register file of ARMv7 (16 q registers) that the 16 of all 8 columns would fill.
inline void productColumns4(const float* __restrict w, const float* __restrict p, int len,
                            float* __restrict c) {
  float32x4_t a00 = vdupq_n_f32(0), a01 = a00, a10 = a00, a11 = a00, a20 = a00, a21 = a00,
              a30 = a00, a31 = a00;  // a<column><row half>
  for (int k = 0; k < len; ++k) {
    const float32x4_t w0 = vld1q_f32(w + k * kB), w1 = vld1q_f32(w + k * kB + 4);
    const float32x4_t pk = vld1q_f32(p + k * kB);
    const float32x2_t p01 = vget_low_f32(pk), p23 = vget_high_f32(pk);
    a00 = maddLane<0>(a00, w0, p01);
    a01 = maddLane<0>(a01, w1, p01);
    a10 = maddLane<1>(a10, w0, p01);
    a11 = maddLane<1>(a11, w1, p01);
    a20 = maddLane<0>(a20, w0, p23);
    a21 = maddLane<0>(a21, w1, p23);
    a30 = maddLane<1>(a30, w0, p23);
    a31 = maddLane<1>(a31, w1, p23);
  }
  vst1q_f32(c + 0 * kB, vsubq_f32(vld1q_f32(c + 0 * kB), a00));
  vst1q_f32(c + 0 * kB + 4, vsubq_f32(vld1q_f32(c + 0 * kB + 4), a01));
  vst1q_f32(c + 1 * kB, vsubq_f32(vld1q_f32(c + 1 * kB), a10));
  vst1q_f32(c + 1 * kB + 4, vsubq_f32(vld1q_f32(c + 1 * kB + 4), a11));
  vst1q_f32(c + 2 * kB, vsubq_f32(vld1q_f32(c + 2 * kB), a20));
  vst1q_f32(c + 2 * kB + 4, vsubq_f32(vld1q_f32(c + 2 * kB + 4), a21));
  vst1q_f32(c + 3 * kB, vsubq_f32(vld1q_f32(c + 3 * kB), a30));
  vst1q_f32(c + 3 * kB + 4, vsubq_f32(vld1q_f32(c + 3 * kB + 4), a31));
}

inline void product(const float* __restrict w, const float* __restrict p, int len,
                    float* __restrict c) {
#if defined(__aarch64__)
  // 32 vector registers: all 8 columns in one pass (16 accumulators), each w loaded once.
  float32x4_t a00 = vdupq_n_f32(0), a01 = a00, a10 = a00, a11 = a00, a20 = a00, a21 = a00,
              a30 = a00, a31 = a00, a40 = a00, a41 = a00, a50 = a00, a51 = a00, a60 = a00,
              a61 = a00, a70 = a00, a71 = a00;
  for (int k = 0; k < len; ++k) {
    const float32x4_t w0 = vld1q_f32(w + k * kB), w1 = vld1q_f32(w + k * kB + 4);
    const float32x4_t p0 = vld1q_f32(p + k * kB), p1 = vld1q_f32(p + k * kB + 4);
#define FOLIO_MADD(q, pv, lane)                      \
  a##q##0 = vfmaq_laneq_f32(a##q##0, w0, pv, lane); \
  a##q##1 = vfmaq_laneq_f32(a##q##1, w1, pv, lane);
    FOLIO_MADD(0, p0, 0)
    FOLIO_MADD(1, p0, 1)
    FOLIO_MADD(2, p0, 2)
    FOLIO_MADD(3, p0, 3)
    FOLIO_MADD(4, p1, 0)
    FOLIO_MADD(5, p1, 1)
    FOLIO_MADD(6, p1, 2)
    FOLIO_MADD(7, p1, 3)
#undef FOLIO_MADD
  }
#define FOLIO_STORE(q)                                                          \
  vst1q_f32(c + q * kB, vsubq_f32(vld1q_f32(c + q * kB), a##q##0));         \
  vst1q_f32(c + q * kB + 4, vsubq_f32(vld1q_f32(c + q * kB + 4), a##q##1));
  FOLIO_STORE(0)
  FOLIO_STORE(1)
  FOLIO_STORE(2)
  FOLIO_STORE(3)
  FOLIO_STORE(4)
  FOLIO_STORE(5)
  FOLIO_STORE(6)
  FOLIO_STORE(7)
#undef FOLIO_STORE
#else
  productColumns4(w, p, len, c);
  productColumns4(w, p + 4, len, c + 4 * kB);
#endif
}

// portable::triangle with cs = 0 on the 4 rows h .. h + 3 (rows are independent): 8 columns
// in registers, column u's multipliers diag[u * kB + q] as lanes.
inline void triangleRows4(float* __restrict tile, const float* __restrict diag, int h) {
  float32x4_t c0 = vld1q_f32(tile + 0 * kB + h), c1 = vld1q_f32(tile + 1 * kB + h),
              c2 = vld1q_f32(tile + 2 * kB + h), c3 = vld1q_f32(tile + 3 * kB + h),
              c4 = vld1q_f32(tile + 4 * kB + h), c5 = vld1q_f32(tile + 5 * kB + h),
              c6 = vld1q_f32(tile + 6 * kB + h), c7 = vld1q_f32(tile + 7 * kB + h);
  // d<u>[q / 2] holds diag[u * kB + q] in lane q % 2.
#define FOLIO_DIAG(u)                                                                  \
  const float32x4_t lo##u = vld1q_f32(diag + u * kB), hi##u = vld1q_f32(diag + u * kB + 4); \
  const float32x2_t d##u##_01 = vget_low_f32(lo##u), d##u##_23 = vget_high_f32(lo##u),      \
                    d##u##_45 = vget_low_f32(hi##u), d##u##_67 = vget_high_f32(hi##u);      \
  (void)d##u##_01, (void)d##u##_23, (void)d##u##_45, (void)d##u##_67;
  // The column u pairs of lanes: q = 1 .. 7 below, each c<q> -= c<u> L(q, u) in u order.
  {
    FOLIO_DIAG(0)
    c1 = msubLane<1>(c1, c0, d0_01);
    c2 = msubLane<0>(c2, c0, d0_23);
    c3 = msubLane<1>(c3, c0, d0_23);
    c4 = msubLane<0>(c4, c0, d0_45);
    c5 = msubLane<1>(c5, c0, d0_45);
    c6 = msubLane<0>(c6, c0, d0_67);
    c7 = msubLane<1>(c7, c0, d0_67);
  }
  {
    FOLIO_DIAG(1)
    c2 = msubLane<0>(c2, c1, d1_23);
    c3 = msubLane<1>(c3, c1, d1_23);
    c4 = msubLane<0>(c4, c1, d1_45);
    c5 = msubLane<1>(c5, c1, d1_45);
    c6 = msubLane<0>(c6, c1, d1_67);
    c7 = msubLane<1>(c7, c1, d1_67);
  }
  {
    FOLIO_DIAG(2)
    c3 = msubLane<1>(c3, c2, d2_23);
    c4 = msubLane<0>(c4, c2, d2_45);
    c5 = msubLane<1>(c5, c2, d2_45);
    c6 = msubLane<0>(c6, c2, d2_67);
    c7 = msubLane<1>(c7, c2, d2_67);
  }
  {
    FOLIO_DIAG(3)
    c4 = msubLane<0>(c4, c3, d3_45);
    c5 = msubLane<1>(c5, c3, d3_45);
    c6 = msubLane<0>(c6, c3, d3_67);
    c7 = msubLane<1>(c7, c3, d3_67);
  }
  {
    FOLIO_DIAG(4)
    c5 = msubLane<1>(c5, c4, d4_45);
    c6 = msubLane<0>(c6, c4, d4_67);
    c7 = msubLane<1>(c7, c4, d4_67);
  }
  {
    FOLIO_DIAG(5)
    c6 = msubLane<0>(c6, c5, d5_67);
    c7 = msubLane<1>(c7, c5, d5_67);
  }
  {
    FOLIO_DIAG(6)
    c7 = msubLane<1>(c7, c6, d6_67);
  }
#undef FOLIO_DIAG
  vst1q_f32(tile + 1 * kB + h, c1);
  vst1q_f32(tile + 2 * kB + h, c2);
  vst1q_f32(tile + 3 * kB + h, c3);
  vst1q_f32(tile + 4 * kB + h, c4);
  vst1q_f32(tile + 5 * kB + h, c5);
  vst1q_f32(tile + 6 * kB + h, c6);
  vst1q_f32(tile + 7 * kB + h, c7);
}

inline void triangle(float* __restrict tile, const float* __restrict diag, int cs) {
  if (cs != 0) return portable::triangle(tile, diag, cs);  // the rare partial block
  triangleRows4(tile, diag, 0);
  triangleRows4(tile, diag, 4);
}

inline void scalePanelAt(const float* __restrict a, const float* __restrict sr,
                         const float* __restrict sc, const std::int32_t* __restrict cols,
                         int count, float* __restrict k) {
  const float32x4_t s0 = vld1q_f32(sr), s1 = vld1q_f32(sr + 4);
  for (int i = 0; i < count; ++i) {
    const int c = cols[i];
    const float* ac = a + c * kB;
    vst1q_f32(k + c * kB, vmulq_f32(vmulq_n_f32(vld1q_f32(ac), sc[c]), s0));
    vst1q_f32(k + c * kB + 4, vmulq_f32(vmulq_n_f32(vld1q_f32(ac + 4), sc[c]), s1));
  }
}

inline void splitColumns(const float* __restrict t, const float* __restrict inv, int columns,
                         float* __restrict w, float* __restrict l) {
  for (int q = 0; q < columns; ++q) {
    const float32x4_t t0 = vld1q_f32(t + q * kB), t1 = vld1q_f32(t + q * kB + 4);
    vst1q_f32(w + q * kB, t0);
    vst1q_f32(w + q * kB + 4, t1);
    vst1q_f32(l + q * kB, vmulq_n_f32(t0, inv[q]));
    vst1q_f32(l + q * kB + 4, vmulq_n_f32(t1, inv[q]));
  }
}

inline void diagonalSize(const float* __restrict w, const float* __restrict p, int len,
                         float* __restrict size) {
  float32x4_t m0 = vdupq_n_f32(0), m1 = m0;
  for (int k = 0; k < len; ++k) {
    m0 = vaddq_f32(m0, vabsq_f32(vmulq_f32(vld1q_f32(w + k * kB), vld1q_f32(p + k * kB))));
    m1 = vaddq_f32(m1, vabsq_f32(vmulq_f32(vld1q_f32(w + k * kB + 4), vld1q_f32(p + k * kB + 4))));
  }
  vst1q_f32(size, m0);
  vst1q_f32(size + 4, m1);
}

// On aarch64 too: GCC does not vectorize the portable loop, whose columns are gathered.
inline void panelNormsAt(const float* __restrict panel, const float* __restrict sr,
                         const float* __restrict sc, const std::int32_t* __restrict cols,
                         int count, std::int32_t* __restrict row_max,
                         std::int32_t* __restrict col_norm) {
  const float32x4_t s0 = vld1q_f32(sr), s1 = vld1q_f32(sr + 4);
  int32x4_t rm0 = vld1q_s32(row_max), rm1 = vld1q_s32(row_max + 4);
  for (int i = 0; i < count; ++i) {
    const int k = cols[i];
    const float* pk = panel + k * kB;
    const int32x4_t v0 =
        vreinterpretq_s32_f32(vmulq_n_f32(vmulq_f32(vabsq_f32(vld1q_f32(pk)), s0), sc[k]));
    const int32x4_t v1 =
        vreinterpretq_s32_f32(vmulq_n_f32(vmulq_f32(vabsq_f32(vld1q_f32(pk + 4)), s1), sc[k]));
    rm0 = vmaxq_s32(rm0, v0);
    rm1 = vmaxq_s32(rm1, v1);
    const int32x4_t v = vmaxq_s32(v0, v1);
#if defined(__aarch64__)
    col_norm[k] = std::max(col_norm[k], vmaxvq_s32(v));
#else
    int32x2_t h = vpmax_s32(vget_low_s32(v), vget_high_s32(v));
    h = vpmax_s32(h, h);
    col_norm[k] = std::max(col_norm[k], vget_lane_s32(h, 0));
#endif
  }
  vst1q_s32(row_max, rm0);
  vst1q_s32(row_max + 4, rm1);
}

inline void columnsUpdate(const float* __restrict p, const float* __restrict y, int columns,
                          float* __restrict a) {
  float32x4_t a00 = vld1q_f32(a), a01 = vld1q_f32(a + 4), a10 = vdupq_n_f32(0), a11 = a10;
  int k = 0;
  for (; k + 2 <= columns; k += 2) {
    const float32x2_t yk = vld1_f32(y + k);  // y[k], y[k + 1]
    a00 = msubLane<0>(a00, vld1q_f32(p + k * kB), yk);
    a01 = msubLane<0>(a01, vld1q_f32(p + k * kB + 4), yk);
    a10 = msubLane<1>(a10, vld1q_f32(p + (k + 1) * kB), yk);
    a11 = msubLane<1>(a11, vld1q_f32(p + (k + 1) * kB + 4), yk);
  }
  if (k < columns) {
    const float32x2_t yk = vld1_dup_f32(y + k);
    a00 = msubLane<0>(a00, vld1q_f32(p + k * kB), yk);
    a01 = msubLane<0>(a01, vld1q_f32(p + k * kB + 4), yk);
  }
  vst1q_f32(a, vaddq_f32(a00, a10));
  vst1q_f32(a + 4, vaddq_f32(a01, a11));
}

// The tree of portable::treeSum: lanes r + 4, then r + 2, then the last pair; the first level
// fused where there is FMA, p[r] x[r] + (p[r + 4] x[r + 4]), as GCC contracts the portable loop.
inline void transposedProduct(const float* __restrict p, const float* __restrict x, int columns,
                              float* __restrict y) {
  const float32x4_t x0 = vld1q_f32(x), x1 = vld1q_f32(x + 4);
  for (int k = 0; k < columns; ++k) {
    const float32x4_t upper = vmulq_f32(vld1q_f32(p + k * kB + 4), x1);
#if defined(__ARM_FEATURE_FMA)
    const float32x4_t v = vfmaq_f32(upper, vld1q_f32(p + k * kB), x0);
#else
    const float32x4_t v = vaddq_f32(vmulq_f32(vld1q_f32(p + k * kB), x0), upper);
#endif
    const float32x2_t h = vadd_f32(vget_low_f32(v), vget_high_f32(v));
    y[k] -= vget_lane_f32(vpadd_f32(h, h), 0);
  }
}

}  // namespace neon
#endif

// What the factorization calls: NEON for float where there is NEON, else the portable loops.
template <class T>
inline void product(const T* __restrict w, const T* __restrict p, int len, T* __restrict c) {
#if defined(__ARM_NEON)
  if constexpr (std::is_same_v<T, float>) return neon::product(w, p, len, c);
#endif
  portable::product(w, p, len, c);
}

template <class T>
inline void triangle(T* __restrict tile, const T* __restrict diag, int cs) {
#if defined(__ARM_NEON)
  if constexpr (std::is_same_v<T, float>) return neon::triangle(tile, diag, cs);
#endif
  portable::triangle(tile, diag, cs);
}

template <class T>
inline void scalePanelAt(const T* __restrict a, const T* __restrict sr, const T* __restrict sc,
                         const std::int32_t* __restrict cols, int count, T* __restrict k) {
#if defined(__ARM_NEON)
  if constexpr (std::is_same_v<T, float>) return neon::scalePanelAt(a, sr, sc, cols, count, k);
#endif
  portable::scalePanelAt(a, sr, sc, cols, count, k);
}

template <class T>
inline void splitColumns(const T* __restrict t, const T* __restrict inv, int columns,
                         T* __restrict w, T* __restrict l) {
#if defined(__ARM_NEON)
  if constexpr (std::is_same_v<T, float>) return neon::splitColumns(t, inv, columns, w, l);
#endif
  portable::splitColumns(t, inv, columns, w, l);
}

template <class T>
inline void diagonalSize(const T* __restrict w, const T* __restrict p, int len,
                         T* __restrict size) {
#if defined(__ARM_NEON)
  if constexpr (std::is_same_v<T, float>) return neon::diagonalSize(w, p, len, size);
#endif
  portable::diagonalSize(w, p, len, size);
}

template <class T>
inline void panelNormsAt(const T* __restrict panel, const T* __restrict sr, const T* __restrict sc,
                         const std::int32_t* __restrict cols, int count,
                         Bits<T>* __restrict row_max, Bits<T>* __restrict col_norm) {
#if defined(__ARM_NEON)
  if constexpr (std::is_same_v<T, float>)
    return neon::panelNormsAt(panel, sr, sc, cols, count, row_max, col_norm);
#endif
  portable::panelNormsAt(panel, sr, sc, cols, count, row_max, col_norm);
}

template <class T>
inline void columnsUpdate(const T* __restrict p, const T* __restrict y, int columns,
                          T* __restrict a) {
#if defined(__ARM_NEON)
  if constexpr (std::is_same_v<T, float>) return neon::columnsUpdate(p, y, columns, a);
#endif
  portable::columnsUpdate(p, y, columns, a);
}

template <class T>
inline void transposedProduct(const T* __restrict p, const T* __restrict x, int columns,
                              T* __restrict y) {
#if defined(__ARM_NEON)
  if constexpr (std::is_same_v<T, float>) return neon::transposedProduct(p, x, columns, y);
#endif
  portable::transposedProduct(p, x, columns, y);
}

}  // namespace folio::solver::tile
