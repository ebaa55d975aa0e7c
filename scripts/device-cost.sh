#!/usr/bin/env bash
# The "Device cost" section of report/report.md (issue 12, part 1): guest instructions of one
# solved simulation step of the aarch64 and armhf release builds, counted exactly under qemu-user
# with our TCG plugin (scripts/device-cost/insn_count.c), turned into time estimates for a
# Cortex-A53 at 1.2 GHz and a Cortex-A9 at 1.0 GHz with a CPI from llvm-mca's models of those
# cores on the step's hot blocks (scripts/device-cost/mca_cpi.py), beside x86-64 callgrind counts.
#
#   scripts/report.sh device        (or scripts/device-cost.sh): only this section, ~10 min here
#   scripts/report.sh               runs it at the end of the whole report (REPORT_SKIP_DEVICE=1: not)
#
# The step alone: folio-sim replays the benchmark sequence (tests/data/bench.gesture: its first
# forward turn) for N and for 2N frames, every frame solved, and the difference of the two
# counts divided by N is one solved step (start-up, scene set-up and exit cancel out).
# Scenes: tests/data/bench_book.ini (11x8, the report's default) and the same book at 22x16.
# Knobs: REPORT_DIR (default report), DEVICE_COST_N (default 40), DEVICE_COST_SKIP_X86=1.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${REPORT_DIR:-report}
N=${DEVICE_COST_N:-40}
work=build/device-cost
start=$(date +%s)
say() { printf 'device-cost: [%4ss] %s\n' "$(( $(date +%s) - start ))" "$*" >&2; }
die() { echo "device-cost: ERROR: $*" >&2; exit 1; }

# ---- packages (by Debian name) and commands ------------------------------------------------------
scripts/install-deps.sh cross >/dev/null || die "scripts/install-deps.sh cross failed"
need=()
for p in llvm valgrind gcc python3 qemu-user binutils-aarch64-linux-gnu binutils-arm-linux-gnueabihf; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || need+=("$p")
done
if [ ${#need[@]} -ne 0 ]; then
  say "installing ${need[*]}"
  run=(); [ "$(id -u)" -eq 0 ] || run=(sudo)
  "${run[@]}" apt-get update -qq || die "apt-get update failed"
  "${run[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${need[@]}" \
    </dev/null || die "could not install ${need[*]}"
fi
for c in qemu-aarch64 qemu-arm llvm-mca llvm-objdump llvm-nm valgrind gcc python3 cmake; do
  command -v "$c" >/dev/null || die "missing command $c (packages: qemu-user llvm valgrind gcc python3 cmake)"
done
qemu_version=$(qemu-aarch64 --version | head -n 1)
mca_version=$(llvm-mca --version | grep -m1 -i 'version' | sed 's/^ *//')

# ---- builds: the release folio-sim of each architecture ------------------------------------------
say "building folio-sim (presets aarch64, armhf, host; x86-64-v3)"
for p in aarch64 armhf host; do
  cmake --preset $p >/dev/null
  cmake --build build/$p -j2 --target folio-sim >/dev/null
done
if [ "${DEVICE_COST_SKIP_X86:-0}" != 1 ]; then
  cmake -S . -B build/x86-64-v3 -G Ninja -DCMAKE_BUILD_TYPE=Release -DFOLIO_BUILD_TESTS=OFF \
    -DCMAKE_CXX_FLAGS=-march=x86-64-v3 >/dev/null
  cmake --build build/x86-64-v3 -j2 --target folio-sim >/dev/null
fi
mkdir -p "$work" "$out"
gcc -O2 -shared -fPIC -Wall -Wextra -Werror -o $work/insn_count.so scripts/device-cost/insn_count.c

# The plugin counts exactly: a loop of known length (1 + 2 x 1000000 + 3 instructions) on each.
cat > $work/selfcheck-aarch64.S <<'EOF'
  .global _start
_start: ldr x0, =1000000
1: subs x0, x0, #1
  b.ne 1b
  mov x0, #0
  mov x8, #93
  svc #0
EOF
cat > $work/selfcheck-armhf.S <<'EOF'
  .syntax unified
  .global _start
_start: ldr r0, =1000000
1: subs r0, r0, #1
  bne 1b
  mov r0, #0
  mov r7, #1
  svc #0
EOF
for arch in aarch64 armhf; do
  case $arch in aarch64) t=aarch64-linux-gnu; q=qemu-aarch64 ;; armhf) t=arm-linux-gnueabihf; q=qemu-arm ;; esac
  $t-as -o $work/selfcheck-$arch.o $work/selfcheck-$arch.S && $t-ld -o $work/selfcheck-$arch $work/selfcheck-$arch.o \
    || die "could not assemble the $arch self-check"
  timeout -s KILL 60 $q -plugin $work/insn_count.so,out=$work/selfcheck-$arch.txt $work/selfcheck-$arch \
    || die "$q does not run the plugin"
  got=$(awk '/^insns/ {print $2}' $work/selfcheck-$arch.txt)
  [ "$got" = 2000004 ] || die "the plugin counted $got instructions on $arch, 2000004 expected"
done
say "plugin self-check: 2000004 of 2000004 instructions on aarch64 and armhf"

# ---- scenes --------------------------------------------------------------------------------------
scene_default=tests/data/bench_book.ini
scene_big=$work/bench_book_22x16.ini
sed 's/^grid = 11x8 /grid = 22x16 /' $scene_default > $scene_big
grep -q '^grid = 22x16 ' $scene_big || die "could not make the 22x16 scene from $scene_default"
gesture=tests/data/bench.gesture

solved_of() { grep -o '"frames_solved": [0-9]*' "$1" | grep -o '[0-9]*$'; }

# count ARCH SCENE_NAME SCENE: runs N and 2N frames under qemu-user; sets step_insns and writes
# $work/ARCH-NAME-{N,2N}.tb (per-block counts for the CPI).
count() {
  local arch=$1 name=$2 scene=$3 q sysroot n1 n2
  case $arch in
    aarch64) q=qemu-aarch64; sysroot=/usr/aarch64-linux-gnu ;;
    armhf) q=qemu-arm; sysroot=/usr/arm-linux-gnueabihf ;;
  esac
  for f in $N $((2 * N)); do
    timeout -s KILL 1800 $q -L $sysroot -plugin $work/insn_count.so,out=$work/$arch-$name-$f.tb,hot=1 \
      build/$arch/folio-sim --scene "$scene" --gesture $gesture --frames $f --json | tail -n 1 > $work/$arch-$name-$f.json \
      || die "$q folio-sim --frames $f ($name) failed"
    [ "$(solved_of $work/$arch-$name-$f.json)" = "$f" ] || die "$arch $name: not every one of $f frames solved"
  done
  n1=$(awk '/^insns/ {print $2}' $work/$arch-$name-$N.tb)
  n2=$(awk '/^insns/ {print $2}' $work/$arch-$name-$((2 * N)).tb)
  step_insns=$(( (n2 - n1) / N ))
}

# cpi ARCH NAME: llvm-mca CPI of the window's hot blocks; writes $work/ARCH-NAME.cpi.json
cpi() {
  local arch=$1 name=$2 q sysroot log
  case $arch in
    aarch64) q=qemu-aarch64; sysroot=/usr/aarch64-linux-gnu ;;
    armhf) q=qemu-arm; sysroot=/usr/arm-linux-gnueabihf ;;
  esac
  # Where qemu-user loads the (position-independent) binary: -d page prints start_code/end_code.
  log=$work/$arch.page.log
  timeout -s KILL 60 $q -L $sysroot -d page -D $log build/$arch/folio-sim --help >/dev/null 2>&1 || true
  local base end
  base=$(awk '$1 == "start_code" {print $2}' $log)
  end=$(awk '$1 == "end_code" {print $2}' $log)
  [ -n "$base" ] && [ -n "$end" ] || die "$q -d page printed no start_code/end_code"
  python3 scripts/device-cost/mca_cpi.py --binary build/$arch/folio-sim --arch $arch --base "$base" --end "$end" \
    --tb-n $work/$arch-$name-$N.tb --tb-2n $work/$arch-$name-$((2 * N)).tb > $work/$arch-$name.cpi.json \
    2> $work/$arch-$name.cpi.log || die "mca_cpi.py failed ($arch $name): see $work/$arch-$name.cpi.log"
}

# callgrind BUILD NAME SCENE: x86-64 instructions of one solved step (the same N / 2N difference)
callgrind() {
  local build=$1 name=$2 scene=$3 f ir=() 
  for f in $N $((2 * N)); do
    valgrind --tool=callgrind --callgrind-out-file=$work/cg-$build-$name-$f.out \
      build/$build/folio-sim --scene "$scene" --gesture $gesture --frames $f --json 2>/dev/null | tail -n 1 \
      > $work/cg-$build-$name-$f.json || die "callgrind $build $name failed"
    [ "$(solved_of $work/cg-$build-$name-$f.json)" = "$f" ] || die "x86 $build $name: not every frame solved"
    ir+=("$(awk '/^(summary|totals):/ {print $2; exit}' $work/cg-$build-$name-$f.out)")
  done
  step_insns=$(( (ir[1] - ir[0]) / N ))
}

declare -A I C
for name in default 22x16; do
  scene=$scene_default; [ $name = 22x16 ] && scene=$scene_big
  for arch in aarch64 armhf; do
    say "qemu-user instruction counts: $arch, $name, $N and $((2 * N)) frames"
    count $arch $name "$scene"; I[$arch-$name]=$step_insns
    say "llvm-mca CPI: $arch, $name"
    cpi $arch $name
    C[$arch-$name]=$(python3 -c "import json; print(json.load(open('$work/$arch-$name.cpi.json'))['cpi'])")
  done
  if [ "${DEVICE_COST_SKIP_X86:-0}" != 1 ]; then
    for build in host x86-64-v3; do
      say "callgrind: $build, $name"
      callgrind $build $name "$scene"; I[$build-$name]=$step_insns
    done
  fi
done

# ---- the section ---------------------------------------------------------------------------------
fmt_m() { python3 -c "print(f'{$1 / 1e6:.2f}')"; }
ms() { python3 -c "print(f'{$1 * $2 / $3 * 1e3:.1f}')"; }   # insns cpi hz -> ms
commit=$(git rev-parse --short HEAD)$(git diff --quiet HEAD -- src scripts CMakeLists.txt 2>/dev/null || echo "+uncommitted")
gxx=$(aarch64-linux-gnu-g++ --version | head -n 1)
functions() {  # the top functions of a CPI file, as "name share% CPI"
  python3 - "$1" <<'EOF'
import json, re, sys
d = json.load(open(sys.argv[1]))
def short(n):
    n = re.sub(r"\(.*", "", n)
    n = re.sub(r"<(float|double)[^>]*>", r"<\1>", n)
    return n.replace("folio::", "")
print("; ".join("`%s` %.0f %% of the step's instructions, CPI %.2f" % (short(f["name"]), 100 * f["share"], f["cpi"])
                for f in d["functions"][:4]))
EOF
}
cov() { python3 -c "import json; d=json.load(open('$1')); print(f\"{100*d['coverage']:.0f} % of the step's instructions in {d['blocks']} blocks; {100*d['nop_share']:.1f} % of them PC-relative, modelled as nops\")"; }

md=$work/device-cost.md
{
  echo "<!-- device-cost:begin -->"
  echo "## Device cost"
  echo
  echo "Generated by \`scripts/report.sh device\` ($(( ($(date +%s) - start + 59) / 60 )) min on this machine) on $(date -u '+%Y-%m-%d %H:%M UTC') from commit $commit; $qemu_version; $mca_version; $gxx."
  echo
  echo "Instructions of one solved step: folio-sim replays \`$gesture\` (the benchmark's first forward turn, every frame solved) on \`$scene_default\` (11x8, float, 1 Newton step: the default configuration) and on the same book at 22x16, for $N and for $((2 * N)) frames; the difference of the two counts divided by $N is one step (frames $((N + 1))-$((2 * N)) of the turn), with start-up and exit cancelled out. ARM: every guest instruction counted by \`scripts/device-cost/insn_count.c\` (a TCG plugin, inline add per translated block; checked on a loop of known length: 2000004 of 2000004 instructions on both) under qemu-user, release builds of the presets \`aarch64\` and \`armhf\` (armhf: Debian's default VFPv3-D16, no NEON). x86-64: callgrind's Ir, preset \`host\` (Release, no -march) and the same with \`-march=x86-64-v3\` (AVX2 + FMA)."
  echo
  echo "| build | default (11x8) M instr / step | 22x16 M instr / step |"
  echo "|---|---|---|"
  for b in aarch64 armhf host x86-64-v3; do
    [ -n "${I[$b-default]:-}" ] || continue
    label=$b; [ $b = host ] && label="x86-64 portable (host)"; [ $b = x86-64-v3 ] && label="x86-64-v3"
    [ $b = aarch64 ] && label="aarch64 (qemu-aarch64)"; [ $b = armhf ] && label="armhf, VFPv3-D16 (qemu-arm)"
    echo "| $label | $(fmt_m ${I[$b-default]}) | $(fmt_m ${I[$b-22x16]}) |"
  done
  echo
  echo "Time estimates: instructions x CPI / clock. The CPI is llvm-mca's (\`-mtriple=aarch64 -mcpu=cortex-a53\`, \`-mtriple=armv7a -mcpu=cortex-a9\`, \`-iterations=100\`) over the hottest basic blocks of the same window: the plugin's per-block execution counts of the $((2 * N))-frame run minus those of the $N-frame run, blocks of folio-sim taken by instructions executed until 95 % of the step's instructions are covered, each block's instructions disassembled from the release binary (llvm-objdump) and timed by llvm-mca as one region; CPI = sum(executions x cycles per pass) / sum(executions x instructions)."
  echo
  echo "| core (model) | scene | M instr / step | CPI (llvm-mca) | estimated step |"
  echo "|---|---|---|---|---|"
  for name in default 22x16; do
    echo "| Cortex-A53 @ 1.2 GHz (aarch64) | $name | $(fmt_m ${I[aarch64-$name]}) | $(printf '%.2f' ${C[aarch64-$name]}) | $(ms ${I[aarch64-$name]} ${C[aarch64-$name]} 1.2e9) ms |"
  done
  for name in default 22x16; do
    echo "| Cortex-A9 @ 1.0 GHz (armhf, VFPv3-D16) | $name | $(fmt_m ${I[armhf-$name]}) | $(printf '%.2f' ${C[armhf-$name]}) | $(ms ${I[armhf-$name]} ${C[armhf-$name]} 1.0e9) ms |"
  done
  echo
  echo "Where the cycles go (default scene):"
  echo
  echo "- A53: $(functions $work/aarch64-default.cpi.json). Modelled: $(cov $work/aarch64-default.cpi.json)."
  echo "- A9: $(functions $work/armhf-default.cpi.json). Modelled: $(cov $work/armhf-default.cpi.json)."
  echo "- 22x16, A53: $(functions $work/aarch64-22x16.cpi.json)."
  echo "- 22x16, A9: $(functions $work/armhf-22x16.cpi.json)."
  echo
  echo "Limits: the instruction counts are exact for these builds and this window; the times are estimates. llvm-mca models issue, latencies and pipeline resources of an idealised core: no cache or TLB misses, no branch mispredictions, no fetch or decode stalls, no memory-system contention; each block is timed as if it ran back to back with itself, so dependencies across blocks are not seen; PC-relative instructions (branches, adr/adrp, literal loads) are replaced by a nop (one issue slot; \`mov r0, r0\` on the A9, whose LLVM model cannot schedule a nop), and a few instructions the A9 model cannot schedule (VFP load/store-multiple with writeback, push/vpop) by their single-register form or one ALU op; armhf's Thumb-2 code is timed as the same instructions in ARM state; the 5 % of instructions outside the modelled blocks (and in libc/libm) are assumed to run at the same CPI. So a real core is slower than these estimates by whatever its caches and branch predictor cost; the counts, not the times, are what to compare between builds."
  echo "<!-- device-cost:end -->"
} > $md

# Into report/report.md: replace the section between its markers, or append it.
if [ -f "$out/report.md" ] && grep -q '<!-- device-cost:begin -->' "$out/report.md"; then
  awk -v f="$md" '/<!-- device-cost:begin -->/ { while ((getline l < f) > 0) print l; skip = 1 } /<!-- device-cost:end -->/ { skip = 0; next } !skip' \
    "$out/report.md" > "$out/report.md.new"
  mv "$out/report.md.new" "$out/report.md"
else
  { [ -f "$out/report.md" ] && echo; cat $md; } >> "$out/report.md"
fi
say "done: the Device cost section of $out/report.md ($md)"
