#!/usr/bin/env bash
# Runs ALL of folio's tests on a Debian 12 machine (x86-64 host), from a fresh checkout:
#   deps     scripts/install-deps.sh cross (host + aarch64/armhf cross toolchains, qemu-user, clang)
#   host     configure + build + ctest, preset host (unit + integration tests, native)
#   aarch64  configure + build + ctest, preset aarch64 (tests run under qemu-aarch64-static)
#   armhf    configure + build + ctest, preset armhf (Debian's armhf FPU, VFPv3-D16: unit + integration
#            tests under qemu-arm-static on a Cortex-A9), then preset armhf-neon (-mfpu=neon-vfpv4:
#            only the solver and simulation unit tests are built and run, on a Cortex-A7)
#   fuzz     configure + build + ctest, preset fuzz (clang libFuzzer targets, 20 s each)
#   system   tests/system/run.sh: an emulated arm64 device (qemu-system-aarch64) boots, installs
#            folio's arm64 .deb (from the aarch64 stage's build) and is driven by touch. It starts
#            in the background as soon as the aarch64 stage is done and runs beside the armhf and
#            fuzz stages (SYSTEM_OVERLAP): the device uses about one core, mostly waiting on its
#            own emulated clock, and the stages beside it run under `nice -n 19` meanwhile, so it
#            keeps that core (its steps have real-time limits). Its lines are printed when it ends.
# Every stage runs even if an earlier one failed; the exit status is non-zero if any stage failed.
# The last line is "N passed, N failed": ctest results summed over the stages, where a step that
# failed without producing ctest results (configure, build, a ctest run killed by its time limit)
# counts as one failed.
#
# Knobs (environment):
#   FOLIO_JOBS=2                parallel build/test jobs
#   FOLIO_STAGES="deps host aarch64 armhf fuzz system"   stages to run
#   AARCH64_INTEGRATION=1       also run the integration tests under qemu-aarch64 (0: unit only)
#   ARMHF_TESTS=1               0: build armhf only (no tests, no armhf-neon)
#   ARMHF_NEON=1                0: leave out the armhf-neon variant
#   ARMHF_NEON_EXCLUDE=REGEX    ctest -E for the armhf-neon run. Default: ClampedSheet (the model
#                               against the continuum elastica, tip drop within 3 %, 2 min under
#                               qemu-arm; it runs on the host, aarch64 and the default armhf build:
#                               a NEON rounding difference is orders below its bound, while the
#                               dense KKT and stability suites, which do see one, run here)
#   CROSS_EXCLUDE=REGEX         ctest -E REGEX for the qemu runs (tests too slow under emulation).
#                               Default: the big headless screenshot suites (20-70 s each under
#                               qemu's llvmpipe; they all run on the host); the cross runs keep the
#                               cover screenshots, the headless display, frame store, e-ink GLSL
#                               and folio_headless end to end. Also host-only: kill_state (20
#                               SIGKILLed replays; the record format and the torn-write cases run
#                               on ARM in test_reader/test_linux), idle_measure (the idle test's
#                               own measuring logic, bash), reader_replay (every scenario of it runs
#                               on ARM as test_reader's Reader.* and the recording path as
#                               test_evdev; the ARM binary end to end is the ARM-guest system
#                               test's), Reader.RightToLeftMirrorsDragsAndTapZones (six whole
#                               turns, 28 CPU-s under qemu-aarch64; what it relies on that could
#                               differ on ARM, the mirrored camera's rays and projection, runs
#                               there as Camera.MirroredCameraShowsTheMirrorImage, 0.06 CPU-s, and
#                               the turns as the other Reader.*), Reader.JumpAcrossTheBookTurnsALeaf
#                               (three turns held 3 s; the hand's lead is GestureDriver arithmetic
#                               that the other Reader.* run on ARM, and the ARM binary's jumped drag
#                               is the system test's first drag), SharpText (five renderers through
#                               llvmpipe: 31 CPU-s under qemu-aarch64; the filtering it checks is
#                               llvmpipe's, the same code on every architecture, and the sizing it
#                               relies on runs on ARM as test_view's PagePixels and test_render's
#                               PageTextureExtent), GrayPages (four settled books: 20 CPU-s under
#                               qemu-aarch64; GL_LUMINANCE sampling is llvmpipe's, the same code on
#                               every architecture, and the gray decode and texel choice run on ARM
#                               as test_render's ImageDecoder and PageTexels), PageInHand (eleven
#                               320x240 frames and 40 steps; depth testing and polygon offset are
#                               llvmpipe's, the same code on every architecture), ContactInTheStep
#                               and BenchGestures.PageDroppedOnItsBlockRestsWithTheContactsInTheStep
#                               (turns and a drop with 3-30 Newton iterations a step: each is a few
#                               host CPU-s' worth of emulation; the contact terms they rely on run
#                               on ARM as SimDerivatives.PagePressedIntoItsBlockWithContactsInTheStep),
#                               KktDenseBooks (1, 24 and 5000 leaves against a dense LU: 17.5 s under
#                               qemu-aarch64; the skyline against the dense solve on ARM is
#                               test_sim's KktDense on the 200-leaf book, and the thin and thick
#                               books' steps run there in the stability suite) and seed_preset (the
#                               seed preset's stretch figures: the model's, the same code on every
#                               architecture; its step runs on ARM in the other integration scripts).
#                               armhf runs what aarch64 runs but ARMHF_EXCLUDE
#                               (below).
#                               qemu-arm needs a /proc/cpuinfo for the
#                               emulated core or llvmpipe computes floor(x) == x: the armhf toolchain
#                               gives it one (toolchains/qemu-arm-root.cmake, docs/armhf-llvmpipe.md).
#                               CROSS_EXCLUDE='^$' runs everything.
#   ARMHF_EXCLUDE=REGEX         ctest -E for the armhf run on top of CROSS_EXCLUDE. Default: the
#                               scripts that drive the whole binary and together took 11 min under
#                               qemu-arm here (machine loaded; folio_headless, the 363-frame tour through llvmpipe;
#                               bench_smoke, the bench's output format; idle, the rest loop's
#                               poll), which the 45-minute budget cannot hold twice. They run on the
#                               host and under qemu-aarch64 (bench_smoke on the host only: neither
#                               cross preset builds folio-bench, whose output format is the same
#                               everywhere; the device figures come from folio-sim,
#                               scripts/device-cost.sh); what differs on armhf (the FPU, the
#                               32-bit ABI: time_t in input_event, size_t in book files, llvmpipe's
#                               ARM32 JIT) is covered there by the unit tests, which all run, and
#                               the other integration scripts. Also Screens/PageOnScreen (the
#                               page in hand on screen over whole gesture files: 109 CPU-s under
#                               qemu-aarch64, GL-free camera and simulation arithmetic that the
#                               host and aarch64 runs check), and RightToLeft.* (a right-to-left
#                               frame against the mirrored left-to-right one at 64x48: 15 CPU-s
#                               under qemu-aarch64 and under qemu-arm, two renderers' shader
#                               variants; it passes on armhf, run by hand). ARMHF_EXCLUDE='^$' adds
#                               nothing.
#   FOLIO_FUZZ_SECONDS=20       seconds per fuzz target
#   SYSTEM_LIMIT=1500           seconds for the whole system test (its own steps have their own limits)
#   SYSTEM_OVERLAP=1            0: the system stage runs last, alone (as before; a stage's time is then
#                               its own, not shared)
#   FOLIO_ALLOW_SKIP=0          1: a skipped test (missing dependency) is not a failure (partial runs)
#   Time limits in seconds (each command is killed with SIGKILL when over):
#   CONFIGURE_LIMIT=300 BUILD_LIMIT=1200 TEST_LIMIT=1200 ARMHF_TEST_LIMIT=1800 DEPS_LIMIT=900
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
ROOT=$PWD

JOBS=${FOLIO_JOBS:-2}
STAGES=${FOLIO_STAGES:-"deps host aarch64 armhf fuzz system"}
AARCH64_INTEGRATION=${AARCH64_INTEGRATION:-1}
ARMHF_TESTS=${ARMHF_TESTS:-1}
ARMHF_NEON=${ARMHF_NEON:-1}
ARMHF_NEON_EXCLUDE=${ARMHF_NEON_EXCLUDE:-'^ClampedSheet\.'}
CROSS_EXCLUDE=${CROSS_EXCLUDE:-'^(Sizes/BookSizes|Translucency|Shadows|Levels/EinkLevels|Damage\.CoversWhatChanged|Reading|SharpText|kill_state$|idle_measure$|reader_replay$|Reader\.RightToLeftMirrorsDragsAndTapZones$|Reader\.JumpAcrossTheBookTurnsALeaf$|GrayPages|PageInHand|ContactInTheStep|BenchGestures\.PageDroppedOnItsBlockRestsWithTheContactsInTheStep|KktDenseBooks|seed_preset$)'}
cross_filter=()
[ -z "$CROSS_EXCLUDE" ] || cross_filter=(-E "$CROSS_EXCLUDE")
ARMHF_EXCLUDE=${ARMHF_EXCLUDE:-'^(folio_headless|bench_smoke|idle)$|^Screens/PageOnScreen\.|^RightToLeft\.'}
armhf_filter=("${cross_filter[@]}")
if [ -n "$ARMHF_EXCLUDE" ] && [ "$ARMHF_EXCLUDE" != '^$' ]; then
  armhf_filter=(-E "${CROSS_EXCLUDE:+$CROSS_EXCLUDE|}$ARMHF_EXCLUDE")
fi
FUZZ_SECONDS=${FOLIO_FUZZ_SECONDS:-20}
ALLOW_SKIP=${FOLIO_ALLOW_SKIP:-0}
[ "$ALLOW_SKIP" != 1 ] || echo "test.sh: FOLIO_ALLOW_SKIP=1: skipped tests do not count as failures (partial run)"
CONFIGURE_LIMIT=${CONFIGURE_LIMIT:-300}
BUILD_LIMIT=${BUILD_LIMIT:-1200}
TEST_LIMIT=${TEST_LIMIT:-1200}
ARMHF_TEST_LIMIT=${ARMHF_TEST_LIMIT:-1800}
DEPS_LIMIT=${DEPS_LIMIT:-900}
SYSTEM_LIMIT=${SYSTEM_LIMIT:-1500}
SYSTEM_OVERLAP=${SYSTEM_OVERLAP:-1}
# Commands of the stages that run beside the background system stage get this prefix.
NICE=()

LOGDIR=$ROOT/build/logs
mkdir -p "$LOGDIR"

# Mesa's llvmpipe under qemu-user spins forever without these (see docs / toolchains).
export LP_NUM_THREADS=${LP_NUM_THREADS:-0}
export MESA_SHADER_CACHE_DISABLE=${MESA_SHADER_CACHE_DISABLE:-true}

total_passed=0
total_failed=0
summary=()
any_failed=0
T0=$SECONDS

# cpu_now: sets CPU_NOW to the CPU seconds (user + sys) used so far by finished child processes.
# `times` must run in this shell (a subshell starts with zero child times), hence the file.
cpu_now() {
  times >"$LOGDIR/.times"
  CPU_NOW=$(awk 'NR == 2 { s = 0; for (i = 1; i <= 2; i++) { split($i, a, "m"); s += a[1] * 60 + a[2] }
                 printf "%d", s }' "$LOGDIR/.times")
}

banner() {
  echo
  echo "=================================================================="
  echo "== $*"
  echo "=================================================================="
}

# run_step LIMIT LOG CMD...: runs CMD with stdin from /dev/null, output to the terminal and LOG,
# killed (whole process group, SIGKILL) after LIMIT seconds. Returns the command's status.
run_step() {
  local limit=$1 log=$2; shift 2
  echo "+ $*" | tee -a "$log"
  local t0=$SECONDS
  timeout -s KILL "$limit" "${NICE[@]}" "$@" </dev/null 2>&1 | tee -a "$log"
  local rc=${PIPESTATUS[0]} dt=$((SECONDS - t0))
  if [ "$rc" -eq 137 ] || [ "$rc" -eq 124 ]; then
    if [ "$dt" -ge "$limit" ]; then
      echo "!! killed at the time limit (${limit}s): $*" | tee -a "$log"
    else
      echo "!! killed by a signal from outside after ${dt}s (limit ${limit}s): $*" | tee -a "$log"
    fi
  fi
  return "$rc"
}

# run_ctest STAGE LIMIT ARGS...: runs ctest, adds its pass/fail counts to the totals.
# Sets stage_passed / stage_failed. Returns non-zero if ctest failed.
run_ctest() {
  local stage=$1 limit=$2; shift 2
  local log=$LOGDIR/$stage-ctest.log
  : >"$log"
  run_step "$limit" "$log" ctest "$@"
  local rc=$?
  local line
  line=$(grep -E '[0-9]+% tests passed, [0-9]+ tests? failed out of [0-9]+' "$log" | tail -n1)
  if [ -n "$line" ]; then
    local failed total
    failed=$(sed -E 's/.* ([0-9]+) tests? failed out of ([0-9]+).*/\1/' <<<"$line")
    total=$(sed -E 's/.* ([0-9]+) tests? failed out of ([0-9]+).*/\2/' <<<"$line")
    # A skipped test (GTEST_SKIP, exit 77: a missing dependency such as EGL or poppler) is a
    # failure here, unless FOLIO_ALLOW_SKIP=1 (developers' partial runs; printed in the summary).
    local skipped
    # (Disabled tests, gtest's DISABLED_ prefix, are off on purpose and are not counted.)
    skipped=$(sed -n '/^The following tests did not run:/,/^$/p' "$log" | grep -cE '\(Skipped\)$')
    stage_skipped=$((stage_skipped + skipped))
    stage_passed=$((stage_passed + total - failed - skipped))
    if [ "$skipped" -gt 0 ] && [ "$ALLOW_SKIP" != 1 ]; then
      echo "!! $skipped test(s) skipped in $stage: a skip counts as a failure (FOLIO_ALLOW_SKIP=1 allows it)" | tee -a "$log"
      sed -n '/^The following tests did not run:/,/^$/p' "$log" | grep -E '\(Skipped\)$' || true
      stage_failed=$((stage_failed + skipped))
    fi
    stage_failed=$((stage_failed + failed))
    # ctest can fail with all tests passing (e.g. a discovery error): count that as one failure.
    if [ "$rc" -ne 0 ] && [ "$failed" -eq 0 ]; then stage_failed=$((stage_failed + 1)); fi
    if [ "$skipped" -gt 0 ] && [ "$ALLOW_SKIP" != 1 ] && [ "$rc" -eq 0 ]; then rc=1; fi
  elif [ "$rc" -eq 0 ]; then   # ctest prints no summary when no test is registered
    echo "(no tests registered for $stage)"
  else
    stage_failed=$((stage_failed + 1))
    [ "$rc" -ne 0 ] || rc=1
  fi
  return "$rc"
}

# finish_stage NAME STATUS START NOTE   (uses stage_cpu0 set by the stage)
finish_stage() {
  local name=$1 status=$2 start=$3 note=${4:-}
  local dt=$((SECONDS - start)) cpu
  cpu_now; cpu=$((CPU_NOW - stage_cpu0))
  total_passed=$((total_passed + stage_passed))
  total_failed=$((total_failed + stage_failed))
  [ "$status" = FAIL ] && any_failed=1
  summary+=("$(printf '%-8s %-4s %4ds (cpu %4ds)  tests: %d passed, %d failed, %d skipped%s' "$name" \
    "$status" "$dt" "$cpu" "$stage_passed" "$stage_failed" "$stage_skipped" "${note:+  ($note)}")")
  echo "== stage $name: $status in ${dt}s (cpu ${cpu}s)"
}

# build_stage PRESET test|build [CTEST_ARGS...]: configure + build PRESET, then (test) run its ctest.
build_stage() {
  local preset=$1 mode=$2; shift 2
  local start=$SECONDS status=PASS note=""
  stage_passed=0; stage_failed=0; stage_skipped=0; cpu_now; stage_cpu0=$CPU_NOW
  banner "stage $preset: configure + build$([ "$mode" = test ] && echo " + test")   ($(date +%T))"
  local log=$LOGDIR/$preset-build.log
  : >"$log"
  local extra=()
  [ "$preset" != fuzz ] || extra=(-DFOLIO_FUZZ_SECONDS="$FUZZ_SECONDS")
  if ! run_step "$CONFIGURE_LIMIT" "$log" cmake --preset "$preset" "${extra[@]}"; then
    status=FAIL; stage_failed=$((stage_failed + 1)); note="configure failed"
  elif ! run_step "$BUILD_LIMIT" "$log" cmake --build --preset "$preset" -j"$JOBS"; then
    status=FAIL; stage_failed=$((stage_failed + 1)); note="build failed"
  else
    echo "== $preset built in $((SECONDS - start))s"
    if [ "$mode" = test ]; then
      local t1=$SECONDS
      if ! run_ctest "$preset" "$TEST_LIMIT" --preset "$preset" -j"$JOBS" "$@"; then
        status=FAIL; note="tests failed"
      fi
      note="${note:+$note, }ctest $((SECONDS - t1))s"
    else
      note="build only"
    fi
  fi
  finish_stage "$preset" "$status" "$start" "$note"
}

stage_enabled() { [[ " $STAGES " == *" $1 "* ]]; }

if stage_enabled deps; then
  start=$SECONDS; stage_passed=0; stage_failed=0; stage_skipped=0; cpu_now; stage_cpu0=$CPU_NOW
  banner "stage deps: scripts/install-deps.sh cross   ($(date +%T))"
  : >"$LOGDIR/deps.log"
  if run_step "$DEPS_LIMIT" "$LOGDIR/deps.log" bash scripts/install-deps.sh cross; then
    finish_stage deps PASS "$start"
  else
    stage_failed=1
    finish_stage deps FAIL "$start" "install-deps failed"
  fi
fi

if stage_enabled host; then
  build_stage host test --no-tests=error
fi

if stage_enabled aarch64; then
  if [ "$AARCH64_INTEGRATION" = 1 ]; then
    build_stage aarch64 test --no-tests=error "${cross_filter[@]}"
  else
    build_stage aarch64 test --no-tests=error -LE integration "${cross_filter[@]}"
  fi
fi

# system_stage_run: the system test itself, output to its log (and the terminal when in front).
system_stage_run() {
  run_step "$SYSTEM_LIMIT" "$LOGDIR/system.log" bash tests/system/run.sh
}

# system_stage_finish RC START NOTE: counts the system test's "system: N passed, N failed" line.
system_stage_finish() {
  local rc=$1 start=$2 note=${3:-} line
  line=$(grep -E '^system: [0-9]+ passed, [0-9]+ failed' "$LOGDIR/system.log" | tail -n1)
  if [ -n "$line" ]; then
    stage_passed=$(sed -E 's/^system: ([0-9]+) passed.*/\1/' <<<"$line")
    stage_failed=$(sed -E 's/.* ([0-9]+) failed.*/\1/' <<<"$line")
  fi
  if [ "$rc" -ne 0 ] && [ "$stage_failed" -eq 0 ]; then stage_failed=1; fi
  if [ "$rc" -eq 0 ] && [ "$stage_failed" -eq 0 ] && [ -n "$line" ]; then
    finish_stage system PASS "$start" "$note"
  else
    finish_stage system FAIL "$start" "exit $rc${note:+, $note}"
  fi
}

# The system test prints one line per scenario step and ends with "system: N passed, N failed"
# (a step it could not run, a missing qemu or package among them, is a failed step). It needs
# only the aarch64 build, so by default it starts in the background here, beside the armhf and
# fuzz stages, which are niced meanwhile.
system_pid=""
if stage_enabled system && [ "$SYSTEM_OVERLAP" = 1 ]; then
  system_epoch=$(date +%s)
  banner "stage system: tests/system/run.sh, in the background beside the next stages (log build/logs/system.log)   ($(date +%T))"
  : >"$LOGDIR/system.log"; rm -f "$LOGDIR/.system.rc"
  ( system_stage_run >/dev/null; echo "$? $(date +%s)" >"$LOGDIR/.system.rc" ) &
  system_pid=$!
  NICE=(nice -n 19)
fi

if stage_enabled armhf; then
  if [ "$ARMHF_TESTS" = 1 ]; then
    # qemu-arm without NEON is the slowest emulation here: its tests get ARMHF_TEST_LIMIT.
    TEST_LIMIT=$ARMHF_TEST_LIMIT build_stage armhf test --no-tests=error "${armhf_filter[@]}"
    # The NEON build registers only the solver and simulation tests (FOLIO_TESTS_ONLY).
    [ "$ARMHF_NEON" != 1 ] || build_stage armhf-neon test --no-tests=error -E "$ARMHF_NEON_EXCLUDE"
  else
    build_stage armhf build
  fi
fi

if stage_enabled fuzz; then
  build_stage fuzz test
fi

if stage_enabled system; then
  stage_passed=0; stage_failed=0; stage_skipped=0
  if [ -n "$system_pid" ]; then
    NICE=()
    echo
    echo "== waiting for the background system stage ($(date +%T))"
    cpu_now; stage_cpu0=$CPU_NOW
    wait "$system_pid"
    read -r rc system_end <"$LOGDIR/.system.rc" || { rc=1; system_end=$(date +%s); }
    banner "stage system: its lines (it ran beside the armhf and fuzz stages)"
    grep -E '^(system|build-guest):' "$LOGDIR/system.log"
    [ "$rc" -eq 0 ] || { echo "-- the end of build/logs/system.log:"; tail -n 30 "$LOGDIR/system.log"; }
    # Its time is from its start to its own end, not to this wait.
    # Its CPU time shows here only if it ends during this wait: bash reaps it as it ends, so one
    # that ended beside a later stage adds its CPU time to that stage's.
    system_stage_finish "$rc" "$((SECONDS - (system_end - system_epoch)))" "beside armhf and fuzz"
  else
    start=$SECONDS; cpu_now; stage_cpu0=$CPU_NOW
    banner "stage system: tests/system/run.sh   ($(date +%T))"
    : >"$LOGDIR/system.log"
    system_stage_run
    system_stage_finish $? "$start"
  fi
fi

cpu_now
banner "summary   (total $((SECONDS - T0))s wall, ${CPU_NOW}s cpu, $(nproc) cores; logs in build/logs/)"
for s in "${summary[@]}"; do echo "  $s"; done
if [ "$any_failed" -ne 0 ]; then
  echo "RESULT: FAILED"
else
  echo "RESULT: OK"
fi
echo "$total_passed passed, $total_failed failed"
[ "$any_failed" -eq 0 ] && [ "$total_failed" -eq 0 ]
