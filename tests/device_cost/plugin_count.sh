#!/usr/bin/env bash
# plugin_count.sh PLUGIN.so ARCH AS LD QEMU   (ARCH: aarch64 | armhf | armhf-thumb)
# A loop of known length: 1 instruction before it, 3 per iteration (add, subs, branch), 3 after it
# (the exit system call). Under qemu-user with the plugin, N iterations must count exactly
# 3 N + 4 instructions and 2N exactly 6 N + 4: the difference of the two runs is what
# scripts/device-cost.sh divides into one step, so it must be exact.
# Markers (the plugin's mark=NUM): the N-iteration loop again between two system calls number
# MARK (ENOSYS), arguments 1 and 2; the plugin's two "mark" lines must differ by exactly the
# loop and the second marker's two instructions: 3 N + 3 (the counter is loaded after the first);
# and with hot=1,window=1 the blocks it lists for that window (instructions x executions) must add
# up to the same.
set -euo pipefail
plugin=$1 arch=$2 as=$3 ld=$4 qemu=$5
N=${INSN_COUNT_N:-100000}
MARK=0x4f00  # also scripts/device-cost/render_cpu.sh's; encodable as an immediate in every ISA here
prog() {  # prog ITERATIONS FILE [marked]
  if [ "${3:-}" = marked ]; then
    case $arch in
      aarch64) cat <<ASM
  .global _start
_start: mov x8, #$MARK
  mov x0, #1
  svc #0
  ldr x2, =$1
1: add x1, x1, #3
  subs x2, x2, #1
  b.ne 1b
  mov x0, #2
  svc #0
  mov x0, #0
  mov x8, #93
  svc #0
ASM
      ;;
      armhf|armhf-thumb) cat <<ASM
  .syntax unified
  $([ $arch = armhf-thumb ] && echo ".thumb" || echo ".arm")
  .global _start
  $([ $arch = armhf-thumb ] && echo ".thumb_func")
_start: mov r7, #$MARK
  mov r0, #1
  svc #0
  ldr r2, =$1
1: add r1, r1, #3
  subs r2, r2, #1
  bne 1b
  mov r0, #2
  svc #0
  mov r0, #0
  mov r7, #1
  svc #0
ASM
      ;;
    esac > $2.S
    "$as" -o $2.o $2.S
    "$ld" -o $2 $2.o
    return
  fi
  case $arch in
    aarch64) cat <<ASM
  .global _start
_start: ldr x0, =$1
1: add x1, x1, #3
  subs x0, x0, #1
  b.ne 1b
  mov x0, #0
  mov x8, #93
  svc #0
ASM
    ;;
    armhf|armhf-thumb) cat <<ASM
  .syntax unified
  $([ $arch = armhf-thumb ] && echo ".thumb" || echo ".arm")
  .global _start
  $([ $arch = armhf-thumb ] && echo ".thumb_func")
_start: ldr r0, =$1
1: add r1, r1, #3
  subs r0, r0, #1
  bne 1b
  mov r0, #0
  mov r7, #1
  svc #0
ASM
    ;;
    *) echo "plugin_count: unknown arch $arch" >&2; exit 2 ;;
  esac > $2.S
  "$as" -o $2.o $2.S
  "$ld" -o $2 $2.o
}
count() {  # count PROGRAM -> the plugin's total
  rm -f $1.txt
  timeout -s KILL 60 "$qemu" -plugin "$plugin",out=$1.txt,mark=$MARK${2:-} ./$1 || { echo "FAIL: $qemu -plugin ... $1 failed" >&2; exit 1; }
  awk '/^insns / {print $2}' $1.txt
}
prog $N loop1
prog $((2 * N)) loop2
c1=$(count loop1)
c2=$(count loop2)
echo "$arch: $N iterations: $c1 instructions (expected $((3 * N + 4))); $((2 * N)): $c2 (expected $((6 * N + 4)))"
echo "$arch: difference $((c2 - c1)) (expected $((3 * N)))"
[ "$c1" = $((3 * N + 4)) ] && [ "$c2" = $((6 * N + 4)) ] || { echo "FAIL: the plugin's count is not exact" >&2; exit 1; }
prog $N marked marked
count marked ,hot=1,window=1 >/dev/null
m=$(awk '$1 == "mark" {printf "%s:%s:%s ", $2, $3, $4}' marked.txt)
w=$(awk '$1 == "wtb" && $2 == 1 {s += $4 * $5} END {print s + 0}' marked.txt)
m1=$(awk '$1 == "mark" && $2 == 1 {print $4}' marked.txt)
m2=$(awk '$1 == "mark" && $2 == 2 {print $4}' marked.txt)
echo "$arch: markers $m(between them $((m2 - m1)), expected $((3 * N + 3))); window's blocks: $w"
[ "$(grep -c '^mark ' marked.txt)" = 2 ] && [ $((m2 - m1)) = $((3 * N + 3)) ] \
  || { echo "FAIL: the markers do not bracket the loop exactly" >&2; exit 1; }
[ "$w" = $((3 * N + 3)) ] || { echo "FAIL: the window's blocks do not add up to the markers' difference" >&2; exit 1; }
echo PASS
