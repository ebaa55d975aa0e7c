#!/usr/bin/env bash
# Which results are knife edges: runs the stability suite (test_sim) and the benchmark's dropped
# page (test_input, BenchGestures.PageDroppedOnItsBlockRests* and .PageLyingStill*: the page left
# lying past the merge, its largest move a frame and its Newton iterations in 100 frames) with the
# Newton systems refined to other tolerances than the default 1e-6, with the Newton and with the
# projected corrections, and prints what fails in each. A result that fails only under a
# perturbed solve passes by its rounding, not by a margin (see SimParams::kkt_tolerance).
#   scripts/knife-edges.sh [BUILD_DIR]   (default build/host; builds test_sim and test_input first)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build=${1:-build/host}
if [[ ! -f "$build/CMakeCache.txt" ]]; then
  echo "knife-edges.sh: $build is not a configured build (cmake --preset host first)" >&2
  exit 2
fi
cmake --build "$build" --target test_sim test_input >/dev/null
tolerances="1e-6 2e-6 5e-6 1e-5 3e-5 1e-4"
printf '%-10s %-11s %s\n' tolerance corrections "failing stability cases"
for project in "" 1; do
  for tol in $tolerances; do
    # test_sim exits non-zero when a case fails: that is the answer here, not an error.
    output=$(FOLIO_KNIFE_EDGE_KKT_TOLERANCE=$tol FOLIO_KNIFE_EDGE_PROJECT=$project \
      "$build/tests/test_sim" --gtest_filter='Stability/*' 2>&1) || true
    failing=$(sed -n 's/^\[  FAILED  \] Stability.*GetParam() = \([A-Za-z0-9_]*\)$/\1/p' <<<"$output" |
      sort -u | tr '\n' ' ')
    kind=newton
    [[ -n "$project" ]] && kind=projected
    printf '%-10s %-11s %s\n' "$tol" "$kind" "${failing:-none}"
  done
done
# The dropped page: its two tests print the largest reversal and the last frame's move, the third
# how far the page left lying moves and how many iterations it costs (their bounds are in
# tests/unit/input/test_frame_alloc.cpp).
printf '\n%-10s %-11s %s\n' tolerance corrections \
  "dropped page (Newton iterations a frame: reversal / last frame's move, mm; left lying: largest move, iterations)"
for project in "" 1; do
  for tol in $tolerances; do
    output=$(FOLIO_KNIFE_EDGE_KKT_TOLERANCE=$tol FOLIO_KNIFE_EDGE_PROJECT=$project \
      "$build/tests/test_input" \
      --gtest_filter='BenchGestures.PageDroppedOnItsBlockRests*:BenchGestures.PageLyingStill*' 2>&1) || true
    runs=$(sed -n 's/^dropped page, \([0-9]*\) Newton iterations: .*largest reversal \([0-9.]*\) mm, last frame.s move \([0-9.]*\) mm$/N\1: \2 \/ \3/p' \
      <<<"$output" | tr '\n' ' ')
    still=$(sed -n 's/^page lying still: .*largest move \([0-9.]*\) mm, \([0-9]*\) Newton iterations$/still \1, \2 it./p' \
      <<<"$output")
    failing=$(sed -n 's/^\[  FAILED  \] BenchGestures\.\([A-Za-z]*\) .*/\1/p' <<<"$output" | sort -u |
      sed 's/PageDroppedOnItsBlockRests//; s/PageLyingStillOnItsBlockCostsOneIterationAFrame/LyingStill/' |
      tr '\n' ' ')
    kind=newton
    [[ -n "$project" ]] && kind=projected
    printf '%-10s %-11s %s %s failing: %s\n' "$tol" "$kind" "$runs" "$still" "${failing:-none}"
  done
done
