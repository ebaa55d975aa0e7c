// The skyline's 8x8 tile kernels (solver/tile_kernels.h) against a double-precision reference on
// random tiles: the kernel the factorization calls (NEON intrinsics for float on ARM, the portable
// loops elsewhere) and the portable reference itself, for panel lengths that are and are not
// multiples of 4, and with products in the denormal range (flushed to zero by ARMv7 NEON); the
// elementwise panel kernels (scaling, norms, pivot sizes) exactly or within their roundings, and
// the solves' panel products.
#include "solver/tile_kernels.h"

#include <gtest/gtest.h>

#include <bit>
#include <cfloat>
#include <climits>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace folio::solver {
namespace {

constexpr int kB = tile::kB;

template <class T>
std::vector<T> randomPanel(std::mt19937& rng, int columns, double magnitude) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<T> v(static_cast<size_t>(columns) * kB);
  for (T& x : v) x = static_cast<T>(u(rng) * magnitude);
  return v;
}

// c - w^T p in double and the size of its terms, |c| + sum |w p|, per entry.
template <class T>
void productReference(const std::vector<T>& w, const std::vector<T>& p, int len,
                      const std::vector<T>& c, std::vector<double>& ref,
                      std::vector<double>& size) {
  ref.assign(kB * kB, 0.0);
  size.assign(kB * kB, 0.0);
  for (int q = 0; q < kB; ++q)
    for (int r = 0; r < kB; ++r) {
      double s = static_cast<double>(c[q * kB + r]), m = std::abs(s);
      for (int k = 0; k < len; ++k) {
        const double t = static_cast<double>(w[k * kB + r]) * static_cast<double>(p[k * kB + q]);
        s -= t;
        m += std::abs(t);
      }
      ref[q * kB + r] = s;
      size[q * kB + r] = m;
    }
}

// Each entry within (len + 2) roundings of the size of its terms, plus, for float, one smallest
// normal per term: what a product flushed to zero may lose.
template <class T>
void expectProductClose(const std::vector<T>& got, const std::vector<double>& ref,
                        const std::vector<double>& size, int len, const char* which) {
  const double eps = std::numeric_limits<T>::epsilon();
  const double ftz = sizeof(T) == 4 ? (len + 1) * static_cast<double>(FLT_MIN) : 0.0;
  for (int i = 0; i < kB * kB; ++i)
    ASSERT_LE(std::abs(static_cast<double>(got[i]) - ref[i]), (len + 2) * eps * size[i] + ftz)
        << which << ", len " << len << ", column " << i / kB << ", row " << i % kB;
}

template <class T>
void checkProduct(double w_magnitude, double p_magnitude) {
  std::mt19937 rng(12);
  for (int len : {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 13, 16, 23, 40}) {
    const auto w = randomPanel<T>(rng, len, w_magnitude);
    const auto p = randomPanel<T>(rng, len, p_magnitude);
    const auto c = randomPanel<T>(rng, kB, w_magnitude * p_magnitude);
    std::vector<double> ref, size;
    productReference(w, p, len, c, ref, size);
    auto got = c;
    tile::product(w.data(), p.data(), len, got.data());
    expectProductClose(got, ref, size, len, "tile::product");
    got = c;
    tile::portable::product(w.data(), p.data(), len, got.data());
    expectProductClose(got, ref, size, len, "tile::portable::product");
  }
}

// One test each (the binary's start-up under qemu costs more than the checks).
TEST(TileKernels, Product) {
  checkProduct<float>(1.0, 1.0);
  checkProduct<double>(1.0, 1.0);
  // Products near 1e-40: below float's smallest normal (1.2e-38), flushed by ARMv7 NEON.
  checkProduct<float>(1e-20, 1e-20);
}

// The triangle: columns q >= cs become x_q = t_q - sum_{cs <= u < q} x_u L(q, u).
template <class T>
void checkTriangle() {
  std::mt19937 rng(7);
  const double eps = std::numeric_limits<T>::epsilon();
  for (int trial = 0; trial < 4; ++trial)
    for (int cs = 0; cs < kB; ++cs) {
      const auto t = randomPanel<T>(rng, kB, 1.0);
      const auto l = randomPanel<T>(rng, kB, 0.5);  // diag[u * kB + q] = L(q, u), u < q used
      std::vector<double> x(kB * kB), size(kB * kB);
      for (int q = 0; q < kB; ++q)
        for (int r = 0; r < kB; ++r) {
          double s = static_cast<double>(t[q * kB + r]), m = std::abs(s);
          for (int u = cs; u < q && q >= cs; ++u) {
            const double v = x[u * kB + r] * static_cast<double>(l[u * kB + q]);
            s -= v;
            m += std::abs(v) + size[u * kB + r] * std::abs(static_cast<double>(l[u * kB + q]));
          }
          x[q * kB + r] = s;
          size[q * kB + r] = m;
        }
      for (int pass = 0; pass < 2; ++pass) {
        auto got = t;
        if (pass == 0)
          tile::triangle(got.data(), l.data(), cs);
        else
          tile::portable::triangle(got.data(), l.data(), cs);
        for (int i = 0; i < kB * kB; ++i)
          ASSERT_LE(std::abs(static_cast<double>(got[i]) - x[i]), 2 * kB * eps * size[i])
              << (pass == 0 ? "tile::triangle" : "tile::portable::triangle") << ", cs " << cs
              << ", column " << i / kB << ", row " << i % kB;
      }
    }
}

TEST(TileKernels, Triangle) {
  checkTriangle<float>();
  checkTriangle<double>();
}

// Powers of two in [2^-8, 2^8]: the equilibration's scales (products with them are exact).
template <class T>
std::vector<T> randomScales(std::mt19937& rng, int n) {
  std::uniform_int_distribution<int> e(-8, 8);
  std::vector<T> v(n);
  for (T& x : v) x = std::ldexp(T(1), e(rng));
  return v;
}

// The elementwise panel kernels: scalePanelAt and panelNormsAt (here on every column of the
// panel) and splitColumns are exact (scales are powers of two; one rounded multiply),
// diagonalSize within len roundings of its double sum.
template <class T>
void checkPanelOps() {
  std::mt19937 rng(5);
  const double eps = std::numeric_limits<T>::epsilon();
  for (int len : {0, 1, 2, 3, 5, 8, 9, 14, 27}) {
    const auto a = randomPanel<T>(rng, len, 1.0), b = randomPanel<T>(rng, len, 1.0);
    const auto sr = randomScales<T>(rng, kB), sc = randomScales<T>(rng, len);
    std::vector<std::int32_t> all(len);
    for (int c = 0; c < len; ++c) all[c] = c;
    for (bool dispatch : {true, false}) {  // the kernel the solver calls, then the reference
      std::vector<T> k(a.size());
      if (dispatch)
        tile::scalePanelAt(a.data(), sr.data(), sc.data(), all.data(), len, k.data());
      else
        tile::portable::scalePanelAt(a.data(), sr.data(), sc.data(), all.data(), len, k.data());
      for (int c = 0; c < len; ++c)
        for (int r = 0; r < kB; ++r)
          ASSERT_EQ(k[c * kB + r], a[c * kB + r] * sc[c] * sr[r])
              << "scalePanel " << dispatch << ", len " << len << ", column " << c << ", row " << r;

      T size[kB];
      if (dispatch)
        tile::diagonalSize(a.data(), b.data(), len, size);
      else
        tile::portable::diagonalSize(a.data(), b.data(), len, size);
      for (int r = 0; r < kB; ++r) {
        double ref = 0.0;
        for (int i = 0; i < len; ++i)
          ref += std::abs(static_cast<double>(a[i * kB + r]) * static_cast<double>(b[i * kB + r]));
        ASSERT_LE(std::abs(static_cast<double>(size[r]) - ref), (len + 1) * eps * ref)
            << "diagonalSize " << dispatch << ", len " << len << ", row " << r;
      }

      using I = tile::Bits<T>;
      std::vector<I> col(len);
      for (int c = 0; c < len; ++c) col[c] = c % 3 == 0 ? std::bit_cast<I>(T(0.75)) : 0;
      I row[kB] = {};
      if (dispatch)
        tile::panelNormsAt(a.data(), sr.data(), sc.data(), all.data(), len, row, col.data());
      else
        tile::portable::panelNormsAt(a.data(), sr.data(), sc.data(), all.data(), len, row,
                                     col.data());
      for (int r = 0; r < kB; ++r) {
        T m = 0;
        for (int c = 0; c < len; ++c) m = std::max(m, std::abs(a[c * kB + r]) * sr[r] * sc[c]);
        ASSERT_EQ(std::bit_cast<T>(row[r]), m) << "panelNorms rows " << dispatch << ", row " << r;
      }
      for (int c = 0; c < len; ++c) {
        T m = c % 3 == 0 ? T(0.75) : T(0);
        for (int r = 0; r < kB; ++r) m = std::max(m, std::abs(a[c * kB + r]) * sr[r] * sc[c]);
        ASSERT_EQ(std::bit_cast<T>(col[c]), m) << "panelNorms columns " << dispatch << ", " << c;
      }
    }
  }
  // The same kernels on a gathered list (every other column, ascending, as SkylineLdlt lists its
  // columns with a structural nonzero): the listed columns as above, the others untouched;
  // row_max accumulated into.
  for (int len : {0, 1, 2, 5, 9, 14, 27}) {
    const auto a = randomPanel<T>(rng, len, 1.0);
    const auto sr = randomScales<T>(rng, kB), sc = randomScales<T>(rng, len);
    std::vector<std::int32_t> cols;
    for (int c = len % 2; c < len; c += 2) cols.push_back(c);
    const int count = static_cast<int>(cols.size());
    for (bool dispatch : {true, false}) {
      std::vector<T> k(a.size(), T(7));
      if (dispatch)
        tile::scalePanelAt(a.data(), sr.data(), sc.data(), cols.data(), count, k.data());
      else
        tile::portable::scalePanelAt(a.data(), sr.data(), sc.data(), cols.data(), count, k.data());
      for (int c = 0; c < len; ++c) {
        const bool listed = (c - len % 2) % 2 == 0 && c >= len % 2;
        for (int r = 0; r < kB; ++r)
          ASSERT_EQ(k[c * kB + r], listed ? a[c * kB + r] * sc[c] * sr[r] : T(7))
              << "scalePanelAt " << dispatch << ", len " << len << ", column " << c;
      }
      using I = tile::Bits<T>;
      std::vector<I> col(len, std::bit_cast<I>(T(0.75)));
      I row[kB];
      for (int r = 0; r < kB; ++r) row[r] = r == 3 ? std::bit_cast<I>(T(1e3)) : 0;
      if (dispatch)
        tile::panelNormsAt(a.data(), sr.data(), sc.data(), cols.data(), count, row, col.data());
      else
        tile::portable::panelNormsAt(a.data(), sr.data(), sc.data(), cols.data(), count, row,
                                     col.data());
      for (int r = 0; r < kB; ++r) {
        T m = r == 3 ? T(1e3) : T(0);
        for (int c : cols) m = std::max(m, std::abs(a[c * kB + r]) * sr[r] * sc[c]);
        ASSERT_EQ(std::bit_cast<T>(row[r]), m) << "panelNormsAt rows " << dispatch << ", " << r;
      }
      for (int c = 0; c < len; ++c) {
        T m = T(0.75);
        if ((c - len % 2) % 2 == 0 && c >= len % 2)
          for (int r = 0; r < kB; ++r) m = std::max(m, std::abs(a[c * kB + r]) * sr[r] * sc[c]);
        ASSERT_EQ(std::bit_cast<T>(col[c]), m) << "panelNormsAt columns " << dispatch << ", " << c;
      }
    }
  }
  // splitColumns on the last `columns` columns of a tile, as the factorization calls it.
  for (int columns = 0; columns <= kB; ++columns) {
    const auto t = randomPanel<T>(rng, kB, 1.0), inv = randomPanel<T>(rng, 1, 4.0);
    for (bool dispatch : {true, false}) {
      std::vector<T> w(kB * kB, T(7)), l(kB * kB, T(7));
      const int cs = kB - columns;
      if (dispatch)
        tile::splitColumns(t.data() + cs * kB, inv.data() + cs, columns, w.data() + cs * kB,
                           l.data() + cs * kB);
      else
        tile::portable::splitColumns(t.data() + cs * kB, inv.data() + cs, columns,
                                     w.data() + cs * kB, l.data() + cs * kB);
      for (int i = 0; i < kB * kB; ++i) {
        const bool in = i / kB >= cs;
        ASSERT_EQ(w[i], in ? t[i] : T(7)) << "splitColumns w " << dispatch << ", " << i;
        ASSERT_EQ(l[i], in ? t[i] * inv[i / kB] : T(7))
            << "splitColumns l " << dispatch << ", " << i;
      }
    }
  }
}

TEST(TileKernels, PanelOps) {
  checkPanelOps<float>();
  checkPanelOps<double>();
}

// The solves' panel products, against double sums: a - sum_k p[k] y[k] (columnsUpdate) and
// y[k] - p[k] . x (transposedProduct).
template <class T>
void checkSolveProducts() {
  std::mt19937 rng(3);
  const double eps = std::numeric_limits<T>::epsilon();
  for (int len : {0, 1, 2, 3, 4, 5, 7, 8, 13, 30}) {
    const auto p = randomPanel<T>(rng, len, 1.0), a = randomPanel<T>(rng, 1, 1.0),
               y = randomPanel<T>(rng, len, 1.0), x = randomPanel<T>(rng, 1, 1.0);
    for (bool dispatch : {true, false}) {  // the kernel the solver calls, then the reference
      std::vector<T> got(a.begin(), a.end());
      if (dispatch)
        tile::columnsUpdate(p.data(), y.data(), len, got.data());
      else
        tile::portable::columnsUpdate(p.data(), y.data(), len, got.data());
      for (int r = 0; r < kB; ++r) {
        double ref = static_cast<double>(a[r]), size = std::abs(ref);
        for (int k = 0; k < len; ++k) {
          const double t = static_cast<double>(p[k * kB + r]) * static_cast<double>(y[k]);
          ref -= t;
          size += std::abs(t);
        }
        ASSERT_LE(std::abs(static_cast<double>(got[r]) - ref), (len + 2) * eps * size)
            << "columnsUpdate " << dispatch << ", len " << len << ", row " << r;
      }

      std::vector<T> yt(y.begin(), y.begin() + len);
      if (dispatch)
        tile::transposedProduct(p.data(), x.data(), len, yt.data());
      else
        tile::portable::transposedProduct(p.data(), x.data(), len, yt.data());
      for (int k = 0; k < len; ++k) {
        double ref = static_cast<double>(y[k]), size = std::abs(ref);
        for (int r = 0; r < kB; ++r) {
          const double t = static_cast<double>(p[k * kB + r]) * static_cast<double>(x[r]);
          ref -= t;
          size += std::abs(t);
        }
        ASSERT_LE(std::abs(static_cast<double>(yt[k]) - ref), (kB + 2) * eps * size)
            << "transposedProduct " << dispatch << ", len " << len << ", column " << k;
      }
    }
  }
}

TEST(TileKernels, SolveProducts) {
  checkSolveProducts<float>();
  checkSolveProducts<double>();
}

// The Ruiz update against the library calls it replaces (ilogb, frexp, ldexp): every scale the
// equilibration can hold (2^-61 .. 2^59) against norms over the whole range, subnormal, zero,
// infinite and NaN included; the scale and the step must match exactly.
template <class T>
void checkRuizUpdate() {
  auto reference = [](T& scale, T norm) {
    if (!(norm > T(0))) return 0;
    const int e = std::ilogb(norm);
    if (e == FP_ILOGBNAN || e == INT_MAX) return 0;  // NaN / inf: no finite step
    const int k = -((e + 1) >> 1);
    if (k == 0) return 0;
    int current = 0;
    std::frexp(scale, &current);
    if (current + k < -60 || current + k > 60) return 0;
    scale = std::ldexp(scale, k);
    return std::abs(k);
  };
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> mantissa(1.0, 2.0);
  std::vector<T> norms = {T(0), -T(0), T(1), T(0.5), T(2), std::numeric_limits<T>::min(),
                          std::numeric_limits<T>::denorm_min(), std::numeric_limits<T>::max(),
                          std::numeric_limits<T>::infinity(), std::numeric_limits<T>::quiet_NaN(),
                          -T(3)};
  const int lo = std::numeric_limits<T>::min_exponent - std::numeric_limits<T>::digits - 1;
  for (int e = lo; e <= std::numeric_limits<T>::max_exponent; ++e)
    norms.push_back(static_cast<T>(std::ldexp(mantissa(rng), e)));
  int changed = 0;
  for (int se = -61; se <= 59; ++se)
    for (const T norm : norms) {
      T got = std::ldexp(T(1), se), want = got;
      const int step = tile::ruizUpdate(got, norm);
      const int want_step = reference(want, norm);
      ASSERT_EQ(std::bit_cast<tile::Bits<T>>(got), std::bit_cast<tile::Bits<T>>(want))
          << "scale 2^" << se << ", norm " << norm;
      ASSERT_EQ(step, want_step) << "scale 2^" << se << ", norm " << norm;
      changed += step > 0;
    }
  EXPECT_GT(changed, 1000);  // the sweep above moves scales, not only leaves them
}

TEST(TileKernels, RuizUpdateMatchesTheLibraryCalls) {
  checkRuizUpdate<float>();
  checkRuizUpdate<double>();
}

}  // namespace
}  // namespace folio::solver
