#!/usr/bin/env bash
# Runs gles_probe (tests/gles_probe) on the host, under qemu-aarch64 and under qemu-arm in the
# configurations that change llvmpipe's code generation, and prints one line per configuration:
# how many of its 1280 values (10 functions x 64 inputs x highp/mediump) are wrong, and the time.
# Not part of the test command (about 5-8 minutes); docs/armhf-llvmpipe.md shows its output.
#
#   tests/gles_probe/matrix.sh [-v]    (after building the presets host, aarch64 and armhf;
#                                       missing builds are left out; -v: the probe's rows too)
# Every qemu run is killed after PROBE_LIMIT seconds (default 300).
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
ROOT=$PWD
verbose=0
[ "${1:-}" = -v ] && verbose=1
limit=${PROBE_LIMIT:-300}
export LP_NUM_THREADS=0 MESA_SHADER_CACHE_DISABLE=true   # Mesa under qemu-user (README)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# root CPU: a qemu -L prefix with a /proc/cpuinfo for CPU (as the armhf toolchain makes it).
root() {
  local dir=$work/root-${1//[,=]/-}
  [ -d "$dir" ] || cmake -DDIR="$dir" -DCPU="$1" -P "$ROOT/toolchains/qemu-arm-root.cmake" >/dev/null
  echo "$dir"
}

# run LABEL ENV... -- CMD...: one configuration.
run() {
  local label=$1; shift
  local envs=()
  while [ "$1" != -- ]; do envs+=("$1"); shift; done
  shift
  local t0=$SECONDS out rc
  out=$(env "${envs[@]}" timeout -s KILL "$limit" "$@" 2>&1)
  rc=$?
  local last
  last=$(grep -E '^gles_probe: ' <<<"$out" | tail -n1)
  [ -n "$last" ] || last="(no result, exit $rc)"
  printf '%-62s %-36s %4ds\n' "$label" "${last#gles_probe: }" "$((SECONDS - t0))"
  if [ "$verbose" = 1 ]; then grep -vE '^(gles_probe|LP_|GALLIVM_)' <<<"$out" | sed 's/^/    /'; fi
}

host=$ROOT/build/host/gles_probe
a64=$ROOT/build/aarch64/gles_probe
arm=$ROOT/build/armhf/gles_probe
q32=(qemu-arm-static)
echo "configuration                                                  result                               time"
[ -x "$host" ] && run "host x86-64 (llvmpipe 256 bits)" -- "$host"
[ -x "$a64" ] && run "qemu-aarch64, host /proc/cpuinfo" -- qemu-aarch64-static -L /usr/aarch64-linux-gnu "$a64"
if [ -x "$arm" ]; then
  sys=/usr/arm-linux-gnueabihf
  run "qemu-arm (cpu max), host /proc/cpuinfo" -- "${q32[@]}" -L $sys "$arm"
  run "  same, LP_NATIVE_VECTOR_WIDTH=256" LP_NATIVE_VECTOR_WIDTH=256 -- "${q32[@]}" -L $sys "$arm"
  run "  same, GALLIVM_PERF=nopt (no LLVM optimisation passes)" GALLIVM_PERF=nopt -- "${q32[@]}" -L $sys "$arm"
  run "  same, -cpu cortex-a9,neon=off (Mesa sees no NEON)" -- "${q32[@]}" -cpu cortex-a9,neon=off -L $sys "$arm"
  run "  same, -cpu cortex-a9" -- "${q32[@]}" -cpu cortex-a9 -L $sys "$arm"
  run "qemu-arm -cpu cortex-a9, A9 /proc/cpuinfo (the armhf tests)" -- "${q32[@]}" -cpu cortex-a9 -L "$(root cortex-a9)" "$arm"
  run "qemu-arm -cpu cortex-a7, A7 /proc/cpuinfo (armhf-neon tests)" -- "${q32[@]}" -cpu cortex-a7 -L "$(root cortex-a7)" "$arm"
  run "qemu-arm -cpu cortex-a9,neon=off, its /proc/cpuinfo" -- "${q32[@]}" -cpu cortex-a9,neon=off -L "$(root cortex-a9,neon=off)" "$arm"
  run "qemu-arm -cpu cortex-a9, A9 /proc/cpuinfo, LP_NATIVE_VECTOR_WIDTH=256" LP_NATIVE_VECTOR_WIDTH=256 -- "${q32[@]}" -cpu cortex-a9 -L "$(root cortex-a9)" "$arm"
fi
