#pragma once
// The structure of a symmetric KKT system [H, J^T; J, -eps I], fixed for the life of a scene.
// Unknowns 0..num_primal-1 are primal (node coordinates), num_primal..n-1 are constraint rows.
#include <utility>
#include <vector>

namespace folio::solver {

struct KktPattern {
  int n = 0;             // total size (primal + constraint rows)
  int num_primal = 0;    // leading block: the Hessian block
  // Structurally nonzero entries (i, j) of the symmetric matrix; either triangle, duplicates
  // allowed. Diagonal entries are implied for every row (explicit zeros are kept).
  std::vector<std::pair<int, int>> entries;
};

// One value of an assembled KKT matrix, lower triangle (row >= col), original indices.
struct KktEntry {
  int row, col;
  double value;
};

// Bandwidth-reducing symmetric ordering: reverse Cuthill-McKee on the primal graph (two primal
// unknowns are adjacent when they share an entry or a constraint row), then every constraint row
// placed right after the last primal unknown it touches, so its pivot is a true Schur complement
// value rather than the regularization. Returns perm with perm[old] = new.
std::vector<int> orderKkt(const KktPattern& pattern);

}  // namespace folio::solver
