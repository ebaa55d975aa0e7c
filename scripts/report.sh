#!/usr/bin/env bash
# Regenerates report/: the error-against-run-time report of the simulation (issue 3).
#   scripts/report.sh            build (preset bench: Release, -march=native), run, write report/
# Steps: folio-bench on the benchmark sequence (every configuration interleaved in one process);
# the portable build's solver timings (preset host, no -march); the stability suite's table and the
# clamped-sheet errors (test_sim); callgrind instruction counts of the default configuration (portable
# build); peak
# RSS of folio-sim; the stripped size of the aarch64 release binary (when the cross compiler is
# installed). Then report/report.md and the README's report section are rewritten.
# Then the "Device cost" section (scripts/device-cost.sh: aarch64/armhf/armhf-neon instruction
# counts under qemu-user, Cortex-A53/A9 estimates from llvm-mca, x86 callgrind) is added to
# report/report.md and its summary to the README (after the report section).
#   scripts/report.sh device     only the Device cost section (the rest of report/ stays as it is)
# Before it, the "Seed preset" section (scripts/seed-preset.sh: the seed's own model against the
# seed's stretch figures, ~1.5 min) and its summary in the README.
#   scripts/report.sh seed       only the Seed preset section
# Knobs: REPORT_DIR (default report), REPORT_SKIP_AARCH64=1, REPORT_SKIP_CALLGRIND=1,
# REPORT_SKIP_SEED=1, REPORT_SKIP_DEVICE=1 (and scripts/device-cost.sh's own).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/report-sections.bash
case "${1:-}" in
  device) exec scripts/device-cost.sh ;;
  seed) exec scripts/seed-preset.sh ;;
  "") ;;
  *) echo "usage: scripts/report.sh [device | seed]" >&2; exit 2 ;;
esac
root=$PWD
out=${REPORT_DIR:-report}
start=$(date +%s)
say() { printf 'report: [%4ss] %s\n' "$(( $(date +%s) - start ))" "$*" >&2; }

scripts/install-deps.sh host >/dev/null
say "building (presets bench and host)"
cmake --preset bench >/dev/null
cmake --build build/bench -j"$(nproc)" --target folio-bench folio-sim test_sim >/dev/null
cmake --preset host >/dev/null
cmake --build build/host -j"$(nproc)" --target folio-bench folio-sim >/dev/null
mkdir -p "$out"

say "folio-bench (all configurations, interleaved)"
build/bench/folio-bench --out "$out"
say "folio-bench --solvers-only on the portable build"
build/host/folio-bench --solvers-only --out "$out/portable" 2>/dev/null

say "stability suite and clamped sheet (test_sim)"
build/bench/tests/test_sim --gtest_filter='Stability*' > "$out/stability.txt" 2>&1 || true
build/bench/tests/test_sim --gtest_filter='ClampedSheet*' > "$out/clamped.txt" 2>&1 || true

scene=tests/data/bench_book.ini
gesture=tests/data/bench.gesture
json=$(build/host/folio-sim --scene $scene --gesture $gesture --frames 750 --json | tail -n 1)
solved=$(printf '%s' "$json" | grep -o '"frames_solved": [0-9]*' | grep -o '[0-9]*$')

callgrind="(skipped: REPORT_SKIP_CALLGRIND=1)"
if [ "${REPORT_SKIP_CALLGRIND:-0}" != 1 ] && command -v valgrind >/dev/null; then
  # The portable build: valgrind 3.19 does not know every -march=native instruction (AVX-512).
  say "callgrind (instruction counts, default configuration, 750 frames, portable build)"
  cg=$(mktemp)
  valgrind --tool=callgrind --callgrind-out-file="$cg" \
    --toggle-collect='folio::sim::BookSim<float, 11, 8>::step()' \
    build/host/folio-sim --scene $scene --gesture $gesture --frames 750 >/dev/null 2>&1
  ir=$(callgrind_annotate "$cg" 2>/dev/null | grep -m1 'PROGRAM TOTALS' | grep -o '^[0-9,]*' | tr -d ,)
  rm -f "$cg"
  callgrind="$(printf '%s' "$ir" | sed ':a;s/\B[0-9]\{3\}\>/,&/;ta') instructions in BookSim<float, 11, 8>::step() over 750 frames ($solved solved steps): $(( ir / (solved > 0 ? solved : 1) )) per solved step (build/host: Release, no -march)."
fi

say "peak RSS and binary sizes"
rss=$( { /usr/bin/time -f '%M' build/bench/folio-sim --scene $scene --gesture $gesture --frames 750 >/dev/null; } 2>&1 | tail -n 1)
aarch64="(skipped)"
if [ "${REPORT_SKIP_AARCH64:-0}" != 1 ] && command -v aarch64-linux-gnu-g++ >/dev/null; then
  say "aarch64 release folio-sim (cross build)"
  cmake --preset aarch64 >/dev/null
  cmake --build build/aarch64 -j"$(nproc)" --target folio-sim >/dev/null
  aarch64-linux-gnu-strip -o build/aarch64/folio-sim.stripped build/aarch64/folio-sim
  aarch64="$(stat -c %s build/aarch64/folio-sim.stripped) bytes (aarch64-linux-gnu, Release, stripped; unstripped $(stat -c %s build/aarch64/folio-sim))"
fi

cpu=$(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //')
flags=$(grep -m1 '^flags' /proc/cpuinfo | tr ' ' '\n' | grep -xE 'sse4_2|avx|avx2|fma|avx512f|avx512vl' | tr '\n' ' ')
commit=$(git rev-parse --short HEAD)$(git diff --quiet HEAD -- src tests scripts CMakeLists.txt 2>/dev/null || echo "+uncommitted")
compiler=$(c++ --version | head -n 1)
cxxflags="-O3 -DNDEBUG -std=c++20 -march=native (preset bench; the portable table: preset host, no -march)"

{
  echo "# folio simulation report: error against run time"
  echo
  echo "Regenerate with \`scripts/report.sh\` (about $(( ($(date +%s) - start + 59) / 60 )) min on this machine). Generated $(date -u '+%Y-%m-%d %H:%M UTC') from commit $commit."
  echo
  echo "- Machine: $cpu, $(nproc) cores; vector extensions: $flags"
  echo "- Compiler: $compiler; flags: $cxxflags"
  echo "- Every configuration ran in one process, interleaved frame by frame; one core each (the process is single-threaded)."
  echo
  cat "$out/bench.md"
  echo
  echo "## Solvers, portable build (no -march: SSE2 only)"
  echo
  sed -n '/^| solver/,/^$/p' "$out/portable/bench.md"
  grep -h 'FMA peak\|factorization rate' "$out/portable/bench.md" || true
  echo
  echo "## Stability suite (test_sim, BookSim<float, 11, 8>, the sample book)"
  echo
  grep '^|' "$out/stability.txt" || echo "(the suite printed no table)"
  grep 'KNOWN ISSUE' "$out/stability.txt" | sed 's/^/- /' || true
  echo
  echo "## Clamped sheet against the heavy elastica (test_sim)"
  echo
  grep -iE 'alpha|tip' "$out/clamped.txt" | sed 's/^/    /' || echo "(no lines)"
  echo
  echo "## Instructions and memory"
  echo
  echo "- callgrind: $callgrind"
  echo "- Peak RSS of folio-sim on the benchmark sequence: ${rss} KiB"
  echo "- Simulation state (static): $(printf '%s' "$json" | grep -o '"state_bytes": [0-9]*' | grep -o '[0-9]*$') bytes"
  echo "- aarch64 release binary: $aarch64"
  echo "- Heap allocations per frame: see the allocs / step column (counted by folio-bench's malloc wrap)."
} > "$out/report.md"

# The README shows the latest ratios and the plot between its report markers.
if grep -q '<!-- report:begin -->' README.md; then
  section=$(mktemp)
  {
    echo '<!-- report:begin -->'
    echo "Generated by \`scripts/report.sh\` on $cpu, commit $commit; the whole report: [report/report.md](report/report.md)."
    echo
    sed -n '/^## Ratios/,/^## What/p' "$out/bench.md" | sed '1d;$d'
    echo "| configuration | ms / frame | trajectory RMS mm | step error mm (median) | stretch max mean |"
    echo "|---|---|---|---|---|"
    awk -F, 'NR > 1 { gsub(/"/, "", $1); printf "| %s%s | %s | %s | %s | %s |\n", $1, ($9 == 1 ? " (default)" : ""), $11, $23, $21, $27 }' "$out/configs.csv"
    echo
    echo "![error against time](report/error-vs-time.svg)"
    echo
    grep -m1 'Pareto front' "$out/bench.md" || true
    echo '<!-- report:end -->'
  } > "$section"
  replace_section README.md report "$section"
  rm -f "$section"
fi
if [ "${REPORT_SKIP_SEED:-0}" != 1 ]; then
  say "seed preset (scripts/seed-preset.sh)"
  scripts/seed-preset.sh
fi
if [ "${REPORT_SKIP_DEVICE:-0}" != 1 ]; then
  say "device cost (scripts/device-cost.sh)"
  scripts/device-cost.sh
fi
say "done: $out/report.md"
