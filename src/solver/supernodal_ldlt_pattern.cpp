// Supernodal LDL^T, the pattern half: the ordering, the symbolic factorization (elimination
// tree, column structures, supernodes, the update schedule), storage, and assembly into the
// compact list of A's values. Start-up code: allocates freely. The numeric half is
// supernodal_ldlt.cpp; the scheme is described in supernodal_ldlt.h.
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cassert>
#include <limits>
#include <stdexcept>

#include "solver/supernodal_ldlt.h"

namespace folio::solver {
namespace {

// Relaxed amalgamation (as CHOLMOD's nrelax / zrelax, tighter): a merged supernode of at most
// kRelaxWidth[k] columns is accepted while its share of explicit zeros stays below kRelaxZeros[k].
// On the AMD-ordered 12x9 grid the setting changes little: 0.79 MFLOP without amalgamation,
// 0.92 with these, 0.97 with (8, 0.8), (16, 0.3), (48, 0.1), for about the same time.
constexpr int kRelaxWidth[3] = {4, 16, 48};
constexpr double kRelaxZeros[3] = {0.5, 0.1, 0.03};

// Symmetric adjacency (no diagonal, no duplicates) of a pattern in its own indices.
std::vector<std::vector<int>> adjacency(const KktPattern& p) {
  std::vector<std::vector<int>> adj(static_cast<std::size_t>(p.n));
  for (const auto& [i, j] : p.entries) {
    if (i == j) continue;
    adj[i].push_back(j);
    adj[j].push_back(i);
  }
  for (auto& a : adj) {
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
  }
  return adj;
}

// AMD order (position -> vertex) of a graph given by its adjacency lists.
std::vector<int> amdOrder(const std::vector<std::vector<int>>& adj) {
  const int n = static_cast<int>(adj.size());
  std::vector<Eigen::Triplet<float, int>> t;
  for (int v = 0; v < n; ++v) {
    t.emplace_back(v, v, 1.0f);
    for (int w : adj[v]) t.emplace_back(w, v, 1.0f);
  }
  Eigen::SparseMatrix<float, Eigen::ColMajor, int> a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> p;
  Eigen::AMDOrdering<int>()(a, p);
  // Eigen's AMD hands back position -> vertex (the k-th pivot is vertex p[k]).
  std::vector<int> order(p.indices().data(), p.indices().data() + n);
  return order;
}

// perm (old -> new) from an order of the primal unknowns: each constraint row right after the
// last primal unknown it touches (rows touching none at the end), ties in original order.
std::vector<int> placeAfterPrimal(const KktPattern& p, const std::vector<std::vector<int>>& adj,
                                  const std::vector<int>& primal_order) {
  const int n = p.n, np = p.num_primal;
  std::vector<int> position(static_cast<std::size_t>(np));
  for (int k = 0; k < np; ++k) position[primal_order[k]] = k;
  std::vector<std::vector<int>> after(static_cast<std::size_t>(np) + 1);
  for (int c = np; c < n; ++c) {
    int last = -1;
    for (int v : adj[c])
      if (v < np) last = std::max(last, position[v]);
    after[last < 0 ? np : last].push_back(c);
  }
  std::vector<int> perm(static_cast<std::size_t>(n));
  int next = 0;
  for (int k = 0; k <= np; ++k) {
    if (k < np) perm[primal_order[k]] = next++;
    for (int c : after[k]) perm[c] = next++;
  }
  return perm;
}

// The elimination tree and the structure of every column of L (rows below the diagonal,
// ascending) of the pattern in the ordering perm. As QDLDL's etree: row j of L is the set of
// nodes reached walking up the tree from each i < j with A(i, j) != 0, stopping at nodes
// already visited for j.
struct Symbolic {
  std::vector<int> parent;
  std::vector<std::vector<int>> col;  // col[k]: rows of L below the diagonal in column k
  double fill_flops = 0.0;
};

Symbolic symbolic(const std::vector<std::vector<int>>& adj, const std::vector<int>& perm) {
  const int n = static_cast<int>(adj.size());
  std::vector<std::vector<int>> upper(static_cast<std::size_t>(n));  // upper[j]: i < j
  for (int v = 0; v < n; ++v)
    for (int w : adj[v])
      if (perm[w] < perm[v]) upper[perm[v]].push_back(perm[w]);
  Symbolic s;
  s.parent.assign(static_cast<std::size_t>(n), -1);
  s.col.assign(static_cast<std::size_t>(n), {});
  std::vector<int> visited(static_cast<std::size_t>(n), -1);
  for (int j = 0; j < n; ++j) {
    visited[j] = j;
    for (int i : upper[j]) {
      while (visited[i] != j) {
        if (s.parent[i] < 0) s.parent[i] = j;
        s.col[i].push_back(j);
        visited[i] = j;
        i = s.parent[i];
      }
    }
  }
  for (const auto& c : s.col) s.fill_flops += double(c.size()) * double(c.size() + 1);
  return s;
}

// Postorder of the tree (children before parents, each subtree contiguous): post[old] = new.
std::vector<int> postorder(const std::vector<int>& parent) {
  const int n = static_cast<int>(parent.size());
  std::vector<int> head(static_cast<std::size_t>(n), -1), next(static_cast<std::size_t>(n), -1);
  for (int v = n - 1; v >= 0; --v)  // children lists in increasing order
    if (parent[v] >= 0) {
      next[v] = head[parent[v]];
      head[parent[v]] = v;
    }
  std::vector<int> post(static_cast<std::size_t>(n)), stack;
  int k = 0;
  for (int root = 0; root < n; ++root) {
    if (parent[root] >= 0) continue;
    stack.push_back(root);
    while (!stack.empty()) {
      const int v = stack.back();
      if (head[v] >= 0) {  // descend into the next unvisited child
        const int c = head[v];
        head[v] = next[c];
        stack.push_back(c);
      } else {
        post[v] = k++;
        stack.pop_back();
      }
    }
  }
  return post;
}

}  // namespace

template <class Scalar>
void SupernodalLdlt<Scalar>::analyze(const KktPattern& pattern) {
  const int n = pattern.n, np = pattern.num_primal;
  if (n < 0 || np < 0 || np > n) throw std::invalid_argument("SupernodalLdlt::analyze: bad sizes");
  for (const auto& [i, j] : pattern.entries)
    if (i < 0 || j < 0 || i >= n || j >= n)
      throw std::invalid_argument("SupernodalLdlt::analyze: entry out of range");
  const auto adj = adjacency(pattern);
  if (ordering == Ordering::Amd) {  // AMD on the whole KKT graph, as SimplicialLDLT orders it
    const std::vector<int> order = amdOrder(adj);
    std::vector<int> perm(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) perm[order[k]] = k;
    build(pattern, perm);
    return;
  }
  // Candidate 1: AMD on the primal graph, H plus a clique over each constraint row's unknowns.
  std::vector<std::vector<int>> primal(static_cast<std::size_t>(np));
  for (int v = 0; v < np; ++v)
    for (int w : adj[v])
      if (w < np) primal[v].push_back(w);
  for (int c = np; c < n; ++c)
    for (int a : adj[c])
      for (int b : adj[c])
        if (a < np && b < np && a != b) primal[a].push_back(b);
  for (auto& a : primal) {
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
  }
  std::vector<std::vector<int>> candidates;
  candidates.push_back(placeAfterPrimal(pattern, adj, amdOrder(primal)));
  // Candidate 2: AMD on the whole KKT graph, its primal order kept, constraints delayed.
  {
    const std::vector<int> order = amdOrder(adj);
    std::vector<int> primal_order;
    for (int v : order)
      if (v < np) primal_order.push_back(v);
    candidates.push_back(placeAfterPrimal(pattern, adj, primal_order));
  }
  candidates.push_back(orderKkt(pattern));  // candidate 3: the skyline's RCM
  std::size_t best = 0;
  double best_flops = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const double f = symbolic(adj, candidates[k]).fill_flops;
    if (f < best_flops) {
      best_flops = f;
      best = k;
    }
  }
  build(pattern, candidates[best]);
}

template <class Scalar>
void SupernodalLdlt<Scalar>::analyze(const KktPattern& pattern, const std::vector<int>& perm) {
  const int n = pattern.n;
  if (n < 0 || pattern.num_primal < 0 || pattern.num_primal > n)
    throw std::invalid_argument("SupernodalLdlt::analyze: bad sizes");
  if (static_cast<int>(perm.size()) != n)
    throw std::invalid_argument("SupernodalLdlt::analyze: permutation has the wrong size");
  std::vector<int> seen(static_cast<std::size_t>(n), 0);
  for (int i = 0; i < n; ++i) {
    if (perm[i] < 0 || perm[i] >= n || seen[perm[i]])
      throw std::invalid_argument("SupernodalLdlt::analyze: not a permutation");
    seen[perm[i]] = 1;
  }
  for (const auto& [i, j] : pattern.entries)
    if (i < 0 || j < 0 || i >= n || j >= n)
      throw std::invalid_argument("SupernodalLdlt::analyze: entry out of range");
  build(pattern, perm);
}

template <class Scalar>
void SupernodalLdlt<Scalar>::build(const KktPattern& pattern, const std::vector<int>& perm0) {
  const int n = pattern.n;
  const auto adj = adjacency(pattern);
  // Postorder the elimination tree: same fill, subtrees contiguous (chains become supernodes).
  std::vector<int> perm(perm0);
  {
    const std::vector<int> post = postorder(symbolic(adj, perm0).parent);
    for (int i = 0; i < n; ++i) perm[i] = post[perm0[i]];
  }
  const Symbolic sym = symbolic(adj, perm);
  n_ = n;
  num_primal_ = pattern.num_primal;
  perm_ = perm;
  iperm_.assign(static_cast<std::size_t>(n), 0);
  for (int i = 0; i < n; ++i) iperm_[perm_[i]] = i;
  fill_flops_ = sym.fill_flops;
  bandwidth_ = 0;
  for (int k = 0; k < n; ++k)
    if (!sym.col[k].empty()) bandwidth_ = std::max(bandwidth_, sym.col[k].back() - k);

  // Fundamental supernodes: j + 1 joins j when it is j's parent and col(j) = {j + 1} + col(j + 1).
  std::vector<int> first;  // first column of each fundamental supernode
  for (int j = 0; j < n; ++j) {
    const bool chain = j > 0 && sym.parent[j - 1] == j &&
                       sym.col[j - 1].size() == sym.col[j].size() + 1;
    if (!chain) first.push_back(j);
  }
  first.push_back(n);
  // Relaxed amalgamation: a supernode merged into the next one when its last column's parent is
  // the next one's first column, while the zeros it adds stay within kRelaxWidth/kRelaxZeros.
  // A group's rows are its columns and the rows below its last column.
  super_first_.clear();
  {
    auto exactEntries = [&](int a, int b) {  // nonzeros of columns a .. b - 1 (diagonal too)
      double e = 0;
      for (int c = a; c < b; ++c) e += 1.0 + double(sym.col[c].size());
      return e;
    };
    auto storedEntries = [&](int a, int b) {  // lower trapezoid of the merged panel
      const double w = b - a, below = double(sym.col[b - 1].size()) - 0.0;
      return w * (w + 1) / 2 + w * below;
    };
    int a = first[0];
    for (std::size_t k = 1; k + 1 < first.size(); ++k) {
      const int b = first[k], e = first[k + 1];  // group [a, b), next supernode [b, e)
      bool merge = sym.parent[b - 1] == b;
      if (merge) {
        const double stored = storedEntries(a, e), zeros = (stored - exactEntries(a, e)) / stored;
        const int w = e - a;
        merge = (w <= kRelaxWidth[0] && zeros < kRelaxZeros[0]) ||
                (w <= kRelaxWidth[1] && zeros < kRelaxZeros[1]) ||
                (w <= kRelaxWidth[2] && zeros < kRelaxZeros[2]);
      }
      if (!merge) {
        super_first_.push_back(a);
        a = b;
      }
    }
    if (n > 0) super_first_.push_back(a);
    super_first_.push_back(n);
  }
  num_super_ = static_cast<int>(super_first_.size()) - 1;
  col_super_.assign(static_cast<std::size_t>(n), 0);
  row_start_.assign(static_cast<std::size_t>(num_super_) + 1, 0);
  panel_start_.assign(static_cast<std::size_t>(num_super_) + 1, 0);
  rows_.clear();
  std::size_t max_rows = 0;
  for (int s = 0; s < num_super_; ++s) {
    const int a = super_first_[s], b = super_first_[s + 1];
    for (int c = a; c < b; ++c) {
      col_super_[c] = s;
      rows_.push_back(c);
    }
    for (int r : sym.col[b - 1]) rows_.push_back(r);
    row_start_[s + 1] = static_cast<int>(rows_.size());
    const std::int64_t nr = row_start_[s + 1] - row_start_[s];
    max_rows = std::max(max_rows, static_cast<std::size_t>(nr));
    panel_start_[s + 1] = panel_start_[s] + nr * (b - a);
  }
  if (panel_start_[num_super_] > std::numeric_limits<std::int32_t>::max())
    throw std::invalid_argument("SupernodalLdlt::analyze: factor too large");

  // The update schedule: each source's rows below its columns, grouped by target supernode.
  update_start_.assign(static_cast<std::size_t>(num_super_) + 1, 0);
  std::vector<std::vector<Update>> by_target(static_cast<std::size_t>(num_super_));
  for (int s = 0; s < num_super_; ++s) {
    const int ws = super_first_[s + 1] - super_first_[s];
    const int begin = row_start_[s] + ws, end = row_start_[s + 1];
    for (int p = begin; p < end;) {
      const int t = col_super_[rows_[p]];
      int q = p;
      while (q < end && rows_[q] < super_first_[t + 1]) ++q;
      by_target[t].push_back({s, p - row_start_[s], q - p, 0, false});
      p = q;
    }
  }
  update_.clear();
  rel_.clear();
  std::vector<int> map(static_cast<std::size_t>(n), -1);  // row -> position in the target's rows
  for (int t = 0; t < num_super_; ++t) {
    for (int p = row_start_[t]; p < row_start_[t + 1]; ++p) map[rows_[p]] = p - row_start_[t];
    for (Update up : by_target[t]) {
      const int s = up.source;
      up.rel_begin = static_cast<int>(rel_.size());
      for (int p = row_start_[s] + up.row_begin; p < row_start_[s + 1]; ++p) {
        assert(map[rows_[p]] >= 0);
        rel_.push_back(map[rows_[p]]);
      }
      up.contiguous = rel_.back() - rel_[up.rel_begin] == static_cast<int>(rel_.size()) - 1 - up.rel_begin;
      update_.push_back(up);
    }
    for (int p = row_start_[t]; p < row_start_[t + 1]; ++p) map[rows_[p]] = -1;
    update_start_[t + 1] = static_cast<int>(update_.size());
  }
  factor_flops_ = flopsOfSchedule();

  // A's values: the lower triangle in permuted indices, by column, each once, diagonal included.
  a_col_start_.assign(static_cast<std::size_t>(n) + 1, 0);
  {
    std::vector<std::vector<int>> colrows(static_cast<std::size_t>(n));
    for (int v = 0; v < n; ++v) {
      colrows[perm_[v]].push_back(perm_[v]);
      for (int w : adj[v])
        if (perm_[w] > perm_[v]) colrows[perm_[v]].push_back(perm_[w]);
    }
    a_row_.clear();
    a_col_.clear();
    for (int c = 0; c < n; ++c) {
      std::sort(colrows[c].begin(), colrows[c].end());
      for (int r : colrows[c]) {
        a_row_.push_back(r);
        a_col_.push_back(c);
      }
      a_col_start_[c + 1] = static_cast<int>(a_row_.size());
    }
  }
  a_pos_.assign(a_row_.size(), 0);
  for (int s = 0; s < num_super_; ++s) {
    const int nr = row_start_[s + 1] - row_start_[s];
    for (int p = 0; p < nr; ++p) map[rows_[row_start_[s] + p]] = p;
    for (int c = super_first_[s]; c < super_first_[s + 1]; ++c)
      for (int k = a_col_start_[c]; k < a_col_start_[c + 1]; ++k) {
        assert(map[a_row_[k]] >= 0);
        a_pos_[k] = static_cast<std::int32_t>(panel_start_[s] +
                                              std::int64_t(c - super_first_[s]) * nr +
                                              map[a_row_[k]]);
      }
    for (int p = 0; p < nr; ++p) map[rows_[row_start_[s] + p]] = -1;
  }

  is_constraint_.assign(static_cast<std::size_t>(n), 0);
  for (int r = 0; r < n; ++r) is_constraint_[r] = iperm_[r] >= num_primal_ ? 1 : 0;
  for (int c = num_primal_; c < n; ++c)
    for (int v : adj[c])
      if (v < num_primal_ && perm_[v] > perm_[c]) is_constraint_[perm_[c]] = 2;
  has_early_ = std::find(is_constraint_.begin(), is_constraint_.end(), 2) != is_constraint_.end();
  values_.assign(a_row_.size(), Scalar(0));
  factor_.assign(static_cast<std::size_t>(panel_start_[num_super_]), Scalar(0));
  inv_pivot_.assign(static_cast<std::size_t>(n), Scalar(0));
  scale_.assign(static_cast<std::size_t>(n), Scalar(1));
  size_.assign(static_cast<std::size_t>(n), Scalar(0));
  norm_.assign(static_cast<std::size_t>(n), Scalar(0));
  w_.assign(factor_.size(), Scalar(0));
  tmp_.assign(std::max<std::size_t>(max_rows, 1), Scalar(0));
  work_.assign(static_cast<std::size_t>(n), Scalar(0));
  x_.assign(static_cast<std::size_t>(n), Scalar(0));
  x_prev_.assign(static_cast<std::size_t>(n), Scalar(0));
  rhs_.assign(static_cast<std::size_t>(n), 0.0);
  residual_.assign(static_cast<std::size_t>(n), 0.0);
  stats_ = FactorStats{};
  shift_ = last_shift_ = 0.0;
}

template <class Scalar>
double SupernodalLdlt<Scalar>::flopsOfSchedule() const {
  double f = 0.0;
  for (int t = 0; t < num_super_; ++t) {
    for (int u = update_start_[t]; u < update_start_[t + 1]; ++u) {
      const Update& up = update_[u];
      const int s = up.source, ws = super_first_[s + 1] - super_first_[s];
      const double m = row_start_[s + 1] - row_start_[s] - up.row_begin, k = up.row_count;
      f += 2.0 * ws * (k * m - k * (k - 1) / 2);         // lower trapezoid of W L^T
      f += 3.0 * ws * k;                                 // pivot term sizes
    }
    const int w = super_first_[t + 1] - super_first_[t], nr = row_start_[t + 1] - row_start_[t];
    f += double(w) * (nr - w);  // W = L D below the columns
    for (int q = 0; q < w; ++q) {
      f += 1.0 + (nr - q - 1);  // 1 / d, scaling of the column
      for (int c = q + 1; c < w; ++c) f += 4.0 + 2.0 * (nr - c);  // l, size, column update
    }
  }
  return f;
}

template <class Scalar>
void SupernodalLdlt<Scalar>::setZero() {
  std::fill(values_.begin(), values_.end(), Scalar(0));
}

template <class Scalar>
std::int32_t SupernodalLdlt<Scalar>::slot(int i, int j) const {
  if (i < 0 || j < 0 || i >= n_ || j >= n_)
    throw std::invalid_argument("SupernodalLdlt::slot: index out of range");
  int r = perm_[i], c = perm_[j];
  if (r < c) std::swap(r, c);
  const auto begin = a_row_.begin() + a_col_start_[c], end = a_row_.begin() + a_col_start_[c + 1];
  const auto it = std::lower_bound(begin, end, r);
  if (it == end || *it != r)
    throw std::invalid_argument("SupernodalLdlt::slot: entry outside the pattern");
  return static_cast<std::int32_t>(it - a_row_.begin());
}

template <class Scalar>
void SupernodalLdlt<Scalar>::add(int i, int j, Scalar v) {
  assert(i >= 0 && j >= 0 && i < n_ && j < n_);
  int r = perm_[i], c = perm_[j];
  if (r < c) std::swap(r, c);
  const auto begin = a_row_.begin() + a_col_start_[c], end = a_row_.begin() + a_col_start_[c + 1];
  const auto it = std::lower_bound(begin, end, r);
  assert(it != end && *it == r && "SupernodalLdlt::add: entry outside the pattern");
  values_[static_cast<std::size_t>(it - a_row_.begin())] += v;
}

template <class Scalar>
void SupernodalLdlt<Scalar>::addAt(std::int32_t slot, Scalar v) {
  values_[static_cast<std::size_t>(slot)] += v;
}

template <class Scalar>
void SupernodalLdlt<Scalar>::exportLower(std::vector<KktEntry>& out) const {
  for (std::size_t k = 0; k < values_.size(); ++k) {
    const int i = iperm_[a_row_[k]], j = iperm_[a_col_[k]];
    out.push_back({std::max(i, j), std::min(i, j), double(values_[k])});
  }
}

#define FOLIO_SUPERNODAL_PATTERN_MEMBERS(S)                                               \
  template void SupernodalLdlt<S>::analyze(const KktPattern&);                           \
  template void SupernodalLdlt<S>::analyze(const KktPattern&, const std::vector<int>&);  \
  template void SupernodalLdlt<S>::build(const KktPattern&, const std::vector<int>&);    \
  template double SupernodalLdlt<S>::flopsOfSchedule() const;                            \
  template void SupernodalLdlt<S>::setZero();                                             \
  template void SupernodalLdlt<S>::add(int, int, S);                                      \
  template std::int32_t SupernodalLdlt<S>::slot(int, int) const;                          \
  template void SupernodalLdlt<S>::addAt(std::int32_t, S);                                \
  template void SupernodalLdlt<S>::exportLower(std::vector<KktEntry>&) const;
FOLIO_SUPERNODAL_PATTERN_MEMBERS(float)
FOLIO_SUPERNODAL_PATTERN_MEMBERS(double)
#undef FOLIO_SUPERNODAL_PATTERN_MEMBERS

}  // namespace folio::solver
