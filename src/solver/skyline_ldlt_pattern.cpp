// Blocked skyline LDL^T, the pattern half: analyze() (ordering, envelope, storage; the only
// allocation) and assembly into the envelope (add, slot/addAt, exportLower). The numeric half,
// equilibration, factorization and solves, is skyline_ldlt.cpp; the layout is described there.
#include <algorithm>
#include <cassert>
#include <limits>
#include <stdexcept>

#include "solver/skyline_ldlt.h"

namespace folio::solver {
namespace {
constexpr int kB = 8;  // == SkylineLdlt::kBlock
}  // namespace

template <class Scalar>
void SkylineLdlt<Scalar>::analyze(const KktPattern& pattern) {
  analyze(pattern, orderKkt(pattern));
}

template <class Scalar>
void SkylineLdlt<Scalar>::analyze(const KktPattern& pattern, const std::vector<int>& perm) {
  static_assert(kBlock == kB);
  const int n = pattern.n;
  if (n < 0 || pattern.num_primal < 0 || pattern.num_primal > n)
    throw std::invalid_argument("SkylineLdlt::analyze: bad sizes");
  if (static_cast<int>(perm.size()) != n)
    throw std::invalid_argument("SkylineLdlt::analyze: permutation has the wrong size");
  std::vector<int> iperm(n, -1);
  for (int i = 0; i < n; ++i) {
    if (perm[i] < 0 || perm[i] >= n || iperm[perm[i]] >= 0)
      throw std::invalid_argument("SkylineLdlt::analyze: not a permutation");
    iperm[perm[i]] = i;
  }
  for (const auto& [i, j] : pattern.entries)
    if (i < 0 || j < 0 || i >= n || j >= n)
      throw std::invalid_argument("SkylineLdlt::analyze: entry out of range");
  n_ = n;
  num_primal_ = pattern.num_primal;
  perm_ = perm;
  iperm_ = std::move(iperm);
  num_blocks_ = (n + kB - 1) / kB;
  n_padded_ = num_blocks_ * kB;

  // Exact envelope: first column of each row.
  std::vector<int> first(n_padded_);
  for (int r = 0; r < n_padded_; ++r) first[r] = r;
  for (const auto& [i, j] : pattern.entries) {
    const int a = perm_[i], b = perm_[j];
    const int r = std::max(a, b), c = std::min(a, b);
    first[r] = std::min(first[r], c);
  }
  bandwidth_ = 0;
  double profile = 0.0;
  for (int i = 0; i < n; ++i) {
    bandwidth_ = std::max(bandwidth_, i - first[i]);
    for (int j = first[i]; j < i; ++j) profile += 2.0 * (j - std::max(first[i], first[j])) + 1.0;
    profile += 2.0 * (i - first[i]) + 1.0;
  }
  profile_flops_ = profile;

  // Blocked envelope.
  block_first_.resize(num_blocks_);
  panel_start_.resize(num_blocks_ + 1);
  panel_start_[0] = 0;
  int max_columns = 0;
  for (int b = 0; b < num_blocks_; ++b) {
    int f = first[b * kB];
    for (int r = 1; r < kB; ++r) f = std::min(f, first[b * kB + r]);
    block_first_[b] = f;
    const int columns = (b + 1) * kB - f;
    max_columns = std::max(max_columns, columns);
    panel_start_[b + 1] = panel_start_[b] + static_cast<std::int64_t>(columns) * kB;
  }
  const std::int64_t stored = panel_start_[num_blocks_];
  if (stored > std::numeric_limits<std::int32_t>::max())  // slot() hands out 32-bit offsets
    throw std::invalid_argument("SkylineLdlt::analyze: envelope too large");

  // Flops as the kernel runs them.
  double flops = 0.0;
  for (int b = 0; b < num_blocks_; ++b) {
    const int f = block_first_[b], i0 = b * kB;
    for (int jb = f / kB; jb < b; ++jb) {
      const int j0 = jb * kB, kc = std::max(f, block_first_[jb]), cs = std::max(0, f - j0);
      flops += 2.0 * kB * kB * std::max(0, j0 - kc);                         // tile product
      flops += 2.0 * kB * ((kB - cs) * (kB - cs - 1) / 2) + kB * (kB - cs);  // triangle, scaling
    }
    flops += 2.0 * kB * kB * (i0 - f) + 4.0 * kB * (i0 - f);  // diagonal tile, pivot sums
    for (int q = 0; q < kB; ++q) flops += 1.0 + (kB - 1 - q) * (1.0 + (kB - q));  // in-block
  }
  factor_flops_ = flops;

  is_constraint_.assign(n_padded_, 0);
  for (int r = 0; r < n; ++r) is_constraint_[r] = iperm_[r] >= num_primal_ ? 1 : 0;
  in_pattern_.assign(stored, 0);
  for (int r = 0; r < n; ++r) in_pattern_[offset(r, r)] = 1;
  for (const auto& [i, j] : pattern.entries)
    in_pattern_[offset(std::max(perm_[i], perm_[j]), std::min(perm_[i], perm_[j]))] = 1;

  // Per block, the columns left of its diagonal block where one of its rows has a structural
  // nonzero, then the 8 of the diagonal block: the equilibration norms visit only these, the
  // residual these but the diagonal block's (a third of the envelope's columns on the page KKT;
  // the factorization needs them all, for the fill).
  nz_start_.assign(num_blocks_ + 1, 0);
  nz_cols_.clear();
  for (int b = 0; b < num_blocks_; ++b) {
    const int f = block_first_[b], i0 = b * kB;
    for (int c = f; c < i0; ++c) {
      bool any = false;
      for (int r = 0; r < kB && !any; ++r) any = in_pattern_[offset(i0 + r, c)] != 0;
      if (any) nz_cols_.push_back(c - f);
    }
    for (int q = 0; q < kB; ++q) nz_cols_.push_back(i0 - f + q);
    nz_start_[b + 1] = static_cast<std::int32_t>(nz_cols_.size());
  }

  values_.assign(stored, Scalar(0));
  factor_.assign(stored, Scalar(0));
  inv_pivot_.assign(n_padded_, Scalar(0));
  scale_.assign(n_padded_, Scalar(1));
  panel_w_.assign(static_cast<std::size_t>(max_columns) * kB, Scalar(0));
  norm_bits_.assign(n_padded_, 0);
  work_.assign(n_padded_, Scalar(0));
  x_.assign(n_padded_, Scalar(0));
  x_prev_.assign(n_padded_, Scalar(0));
  rhs_.assign(n_padded_, 0.0);
  residual_.assign(n_padded_, 0.0);
  stats_ = FactorStats{};
  shift_ = last_shift_ = 0.0;
}

template <class Scalar>
void SkylineLdlt<Scalar>::setZero() {
  // Only the columns with a structural nonzero: add() writes nothing else, and the rest of the
  // envelope keeps the zeros analyze() left (a third of the envelope is structural on the page).
  for (int b = 0; b < num_blocks_; ++b) {
    Scalar* panel = values_.data() + panel_start_[b];
    for (std::int32_t i = nz_start_[b]; i < nz_start_[b + 1]; ++i)
      std::fill_n(panel + static_cast<std::ptrdiff_t>(nz_cols_[i]) * kB, kB, Scalar(0));
  }
}

template <class Scalar>
void SkylineLdlt<Scalar>::add(int i, int j, Scalar v) {
  assert(i >= 0 && j >= 0 && i < n_ && j < n_);
  int r = perm_[i], c = perm_[j];
  if (r < c) std::swap(r, c);
  assert(c >= block_first_[r / kB] && "SkylineLdlt::add: entry outside the envelope");
  const std::int64_t at = offset(r, c);
  assert(in_pattern_[at] && "SkylineLdlt::add: entry outside the pattern");
  values_[at] += v;
}

template <class Scalar>
std::int32_t SkylineLdlt<Scalar>::slot(int i, int j) const {
  if (i < 0 || j < 0 || i >= n_ || j >= n_)
    throw std::invalid_argument("SkylineLdlt::slot: index out of range");
  int r = perm_[i], c = perm_[j];
  if (r < c) std::swap(r, c);
  if (c < block_first_[r / kB] || !in_pattern_[offset(r, c)])
    throw std::invalid_argument("SkylineLdlt::slot: entry outside the pattern");
  return static_cast<std::int32_t>(offset(r, c));
}

template <class Scalar>
void SkylineLdlt<Scalar>::addAt(std::int32_t slot, Scalar v) {
  values_[static_cast<std::size_t>(slot)] += v;
}

template <class Scalar>
void SkylineLdlt<Scalar>::addAt(const std::int32_t* slots, const Scalar* v, int count) {
  Scalar* values = values_.data();
  for (int k = 0; k < count; ++k) values[slots[k]] += v[k];
}

template <class Scalar>
void SkylineLdlt<Scalar>::exportLower(std::vector<KktEntry>& out) const {
  for (int r = 0; r < n_; ++r)
    for (int c = block_first_[r / kB]; c <= r; ++c) {
      const std::int64_t at = offset(r, c);
      if (!in_pattern_[at]) continue;
      const int i = iperm_[r], j = iperm_[c];
      out.push_back({std::max(i, j), std::min(i, j), double(values_[at])});
    }
}

// The members defined here, for both scalars (the class itself is instantiated in
// skyline_ldlt.cpp; a program may hold only one explicit instantiation of it).
#define FOLIO_SKYLINE_PATTERN_MEMBERS(S)                                                     \
  template void SkylineLdlt<S>::analyze(const KktPattern&);                                 \
  template void SkylineLdlt<S>::analyze(const KktPattern&, const std::vector<int>&);        \
  template void SkylineLdlt<S>::setZero();                                                   \
  template void SkylineLdlt<S>::add(int, int, S);                                            \
  template std::int32_t SkylineLdlt<S>::slot(int, int) const;                                \
  template void SkylineLdlt<S>::addAt(std::int32_t, S);                                      \
  template void SkylineLdlt<S>::addAt(const std::int32_t*, const S*, int);                   \
  template void SkylineLdlt<S>::exportLower(std::vector<KktEntry>&) const;
FOLIO_SKYLINE_PATTERN_MEMBERS(float)
FOLIO_SKYLINE_PATTERN_MEMBERS(double)
#undef FOLIO_SKYLINE_PATTERN_MEMBERS

}  // namespace folio::solver
