#!/usr/bin/env bash
# Which stability cases are knife edges: runs the stability suite (test_sim, host build) with the
# Newton systems refined to other tolerances than the default 1e-6, with the Newton and with the
# projected corrections, and prints the cases that fail in each. A case that fails only under a
# perturbed solve passes by its rounding, not by a margin (see SimParams::kkt_tolerance).
#   scripts/knife-edges.sh [BUILD_DIR]   (default build/host; builds test_sim first)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build=${1:-build/host}
if [[ ! -f "$build/CMakeCache.txt" ]]; then
  echo "knife-edges.sh: $build is not a configured build (cmake --preset host first)" >&2
  exit 2
fi
cmake --build "$build" --target test_sim >/dev/null
printf '%-10s %-11s %s\n' tolerance corrections "failing cases"
for project in "" 1; do
  for tol in 1e-6 2e-6 5e-6 1e-5 3e-5 1e-4; do
    # test_sim exits non-zero when a case fails: that is the answer here, not an error.
    output=$(FOLIO_STABILITY_KKT_TOLERANCE=$tol FOLIO_STABILITY_PROJECT=$project \
      "$build/tests/test_sim" --gtest_filter='Stability/*' 2>&1) || true
    failing=$(sed -n 's/^\[  FAILED  \] Stability.*GetParam() = \([A-Za-z0-9_]*\)$/\1/p' <<<"$output" |
      sort -u | tr '\n' ' ')
    kind=newton
    [[ -n "$project" ]] && kind=projected
    printf '%-10s %-11s %s\n' "$tol" "$kind" "${failing:-none}"
  done
done
