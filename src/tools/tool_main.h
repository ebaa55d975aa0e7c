#pragma once
// What folio's command-line tools share: the error contract (bad input is one line on stderr and
// exit 2, InputError lines already name file:line) and the percentile their reports print.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "core/error.h"

namespace folio::tools {

// A bad command line: one line naming the tool and what is wrong, exit 2.
[[noreturn]] inline void usageError(const char* tool, const std::string& what) {
  std::fprintf(stderr, "%s: %s (%s --help for usage)\n", tool, what.c_str(), tool);
  std::exit(2);
}

// The value `v` of option `opt` as an integer / a finite number in [lo, hi], or a usage error.
inline int integerArg(const char* tool, const std::string& opt, const std::string& v, int lo, int hi) {
  char* end = nullptr;
  const long d = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || d < lo || d > hi)
    usageError(tool, opt + ": expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                         "], got '" + v + "'");
  return int(d);
}
inline double numberArg(const char* tool, const std::string& opt, const std::string& v, double lo, double hi) {
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !std::isfinite(d) || d < lo || d > hi)
    usageError(tool, opt + ": expected a number in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                         "], got '" + v + "'");
  return d;
}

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
