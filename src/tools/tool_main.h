#pragma once
// What folio's command-line tools share: the error contract (bad input is one line on stderr and
// exit 2, InputError lines already name file:line) and the percentile their reports print.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "core/error.h"

namespace folio::tools {

// Runs `body` (returns the exit status); any exception becomes one line on stderr and exit 2.
template <class Body>
int runTool(const char* tool, Body&& body) {
  try {
    return body();
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", tool, e.what());
  }
  return 2;
}

// The q-quantile (nearest rank) of v; NaN for an empty v.
inline double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t k = std::min(v.size() - 1, std::size_t(q * double(v.size() - 1) + 0.5));
  return v[k];
}

}  // namespace folio::tools
