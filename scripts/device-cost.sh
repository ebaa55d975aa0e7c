#!/usr/bin/env bash
# The "Device cost" section of report/report.md (issue 12, part 1): guest instructions of one
# solved simulation step of the aarch64, armhf and armhf-neon release builds, counted exactly under qemu-user
# with our TCG plugin (scripts/device-cost/insn_count.c), turned into time estimates for a
# Cortex-A53 at 1.2 GHz and a Cortex-A9 at 1.0 GHz with a CPI from llvm-mca's models of those
# cores on the step's hot blocks (scripts/device-cost/mca_cpi.py), beside x86-64 callgrind counts.
#
#   scripts/report.sh device        (or scripts/device-cost.sh): only this section, 12-25 min here
#                                   (2 shared cores; callgrind of the x86-64-v3 22x16 run is the slowest)
#   scripts/report.sh               runs it at the end of the whole report (REPORT_SKIP_DEVICE=1: not)
#
# The step alone: folio-sim replays the benchmark sequence (tests/data/bench.gesture: its first
# forward turn) for N and for 2N frames, every frame solved, and the difference of the two
# counts divided by N is one solved step (start-up, scene set-up and exit cancel out).
# Scenes: tests/data/bench_book.ini (11x8, the report's default) and the same book at 22x16.
# Knobs: REPORT_DIR (default report), DEVICE_COST_N (default 36), DEVICE_COST_SKIP_X86=1,
# DEVICE_COST_SKIP_RENDER=1 (not the render side: scripts/device-cost/render_cpu.sh, ~1.5 min,
# whose table also goes into the README's Render cost section between its render-cpu markers).
# The plugin's own test (a loop of known length): tests/device_cost/ (ctest -R insn_count, host build).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/report-sections.bash
out=${REPORT_DIR:-report}
# 36 (it was 40): since the finger holds the point under it (ed2025a), the aarch64 build's first
# turn comes to rest within 80 frames of the benchmark (its 80th frame is not solved), and every one
# of the 2N frames must be.
N=${DEVICE_COST_N:-36}
work=build/device-cost
root=$PWD
start=$(date +%s)
say() { printf 'device-cost: [%4ss] %s\n' "$(( $(date +%s) - start ))" "$*" >&2; }
die() { echo "device-cost: ERROR: $*" >&2; exit 1; }

# ---- packages (by Debian name) and commands ------------------------------------------------------
scripts/install-deps.sh device >/dev/null || die "scripts/install-deps.sh device failed (llvm valgrind gcc python3 qemu-user ...)"
for c in qemu-aarch64 qemu-arm llvm-mca llvm-mc llvm-objdump llvm-nm valgrind gcc python3 cmake; do
  command -v "$c" >/dev/null || die "missing command $c (scripts/install-deps.sh device)"
done
qemu_version=$(qemu-aarch64 --version | head -n 1)
mca_version=$(llvm-mca --version | grep -m1 -i 'version' | sed 's/^ *//')

# ---- builds: the release folio-sim of each architecture ------------------------------------------
say "building folio-sim (presets aarch64, armhf, armhf-neon, host; x86-64-v3)"
# (armhf-neon's build preset builds only its two test binaries: folio-sim is built here explicitly.)
for p in aarch64 armhf armhf-neon host; do
  cmake --preset $p >/dev/null
  cmake --build build/$p -j2 --target folio-sim >/dev/null
done
mkdir -p "$work" "$out"
# The x86-64-v3 build (no preset; the slowest when the compile cache is cold) runs in the
# background while qemu counts; callgrind waits for it.
v3_build=
if [ "${DEVICE_COST_SKIP_X86:-0}" != 1 ]; then
  cmake -S . -B build/x86-64-v3 -G Ninja -DCMAKE_BUILD_TYPE=Release -DFOLIO_BUILD_TESTS=OFF \
    -DCMAKE_CXX_FLAGS=-march=x86-64-v3 >/dev/null
  cmake --build build/x86-64-v3 -j2 --target folio-sim > $work/x86-64-v3-build.log 2>&1 &
  v3_build=$!
fi
gcc -O2 -shared -fPIC -Wall -Wextra -Werror -o $work/insn_count.so scripts/device-cost/insn_count.c

# The plugin counts exactly: a loop of known length on each target (the ctest's script).
for arch in aarch64 armhf armhf-thumb; do
  case $arch in aarch64) t=aarch64-linux-gnu; q=qemu-aarch64 ;; *) t=arm-linux-gnueabihf; q=qemu-arm ;; esac
  mkdir -p $work/selfcheck-$arch
  (cd $work/selfcheck-$arch && bash "$root/tests/device_cost/plugin_count.sh" ../insn_count.so $arch \
     "$(command -v $t-as)" "$(command -v $t-ld)" "$(command -v $q)") > $work/selfcheck-$arch.log 2>&1 \
    || die "the plugin does not count exactly on $arch: $(cat $work/selfcheck-$arch.log)"
done
say "plugin self-check: exact on aarch64, armhf (ARM) and armhf (Thumb-2): $(grep -m1 iterations $work/selfcheck-aarch64.log)"

# ---- the render side (issue 12 part 5): the tour's mesh update, upload, damage; llvmpipe ----------
if [ "${DEVICE_COST_SKIP_RENDER:-0}" != 1 ]; then
  say "render CPU: folio-frame-bench --cpu-marks under qemu-aarch64 (about 1.5 min)"
  bash scripts/device-cost/render_cpu.sh $work > $work/render-cpu.log 2>&1 \
    || die "scripts/device-cost/render_cpu.sh failed: see $work/render-cpu.log"
fi

# ---- scenes --------------------------------------------------------------------------------------
scene_default=tests/data/bench_book.ini
scene_big=$work/bench_book_22x16.ini
sed 's/^grid = 11x8 /grid = 22x16 /' $scene_default > $scene_big
grep -q '^grid = 22x16 ' $scene_big || die "could not make the 22x16 scene from $scene_default"
gesture=tests/data/bench.gesture

# emulator ARCH: sets q (qemu-user with the core the build is for: the counts include libc's
# run-time choices, e.g. its memcpy variant and atomics, so the emulated core matters), sysroot.
emulator() {
  case $1 in
    aarch64) q="qemu-aarch64 -cpu cortex-a53"; sysroot=/usr/aarch64-linux-gnu ;;
    armhf) q="qemu-arm -cpu cortex-a9"; sysroot=/usr/arm-linux-gnueabihf ;;
    armhf-neon) q="qemu-arm -cpu cortex-a7"; sysroot=/usr/arm-linux-gnueabihf ;;  # VFPv4: not an A9
  esac
}

solved_of() { grep -o '"frames_solved": [0-9]*' "$1" | grep -o '[0-9]*$'; }
iterations_of() { grep -o '"newton_iterations": [0-9]*' "$1" | grep -o '[0-9]*$'; }
# iterations_per_step FILE_N FILE_2N: Newton iterations (one factorization each) a step of the window
iterations_per_step() { python3 -c "print(f'{($(iterations_of "$2") - $(iterations_of "$1")) / $N:.2f}')"; }

# count ARCH SCENE_NAME SCENE: runs N and 2N frames under qemu-user; sets step_insns and writes
# $work/ARCH-NAME-{N,2N}.tb (per-block counts for the CPI).
count() {
  local arch=$1 name=$2 scene=$3 q sysroot n1 n2
  emulator $arch
  for f in $N $((2 * N)); do
    timeout -s KILL 1800 $q -L $sysroot -plugin $work/insn_count.so,out=$work/$arch-$name-$f.tb,hot=1 \
      build/$arch/folio-sim --scene "$scene" --gesture $gesture --frames $f --json | tail -n 1 > $work/$arch-$name-$f.json \
      || die "$q folio-sim --frames $f ($name) failed"
    [ "$(solved_of $work/$arch-$name-$f.json)" = "$f" ] || die "$arch $name: not every one of $f frames solved"
  done
  n1=$(awk '/^insns/ {print $2}' $work/$arch-$name-$N.tb)
  n2=$(awk '/^insns/ {print $2}' $work/$arch-$name-$((2 * N)).tb)
  step_insns=$(( (n2 - n1) / N ))
  step_iterations=$(iterations_per_step $work/$arch-$name-$N.json $work/$arch-$name-$((2 * N)).json)
}

# cpi ARCH NAME: llvm-mca CPI of the window's hot blocks; writes $work/ARCH-NAME.cpi.json
cpi() {
  local arch=$1 name=$2 q sysroot log
  emulator $arch
  # Where qemu-user loads the (position-independent) binary: -d page prints start_code/end_code.
  log=$work/$arch.page.log
  timeout -s KILL 60 $q -L $sysroot -d page -D $log build/$arch/folio-sim --help >/dev/null 2>&1 || true
  local base end
  base=$(awk '$1 == "start_code" {print $2}' $log)
  end=$(awk '$1 == "end_code" {print $2}' $log)
  [ -n "$base" ] && [ -n "$end" ] || die "$q -d page printed no start_code/end_code"
  local mca_arch=$arch mattr=""
  # armhf-neon: no LLVM model of its Cortex-A7; the Cortex-A9 model with NEON and VFPv4 enabled
  # (a real A9 has NEON but no VFPv4 fused multiply-add, so this is an A9-class estimate only).
  [ $arch = armhf-neon ] && { mca_arch=armhf; mattr=+neon,+vfp4; }
  python3 scripts/device-cost/mca_cpi.py --binary build/$arch/folio-sim --arch $mca_arch --mattr "$mattr" --base "$base" --end "$end" \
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
  step_iterations=$(iterations_per_step $work/cg-$build-$name-$N.json $work/cg-$build-$name-$((2 * N)).json)
}

declare -A I C T
for name in default 22x16; do
  scene=$scene_default; [ $name = 22x16 ] && scene=$scene_big
  for arch in aarch64 armhf armhf-neon; do
    say "qemu-user instruction counts: $arch, $name, $N and $((2 * N)) frames"
    count $arch $name "$scene"; I[$arch-$name]=$step_insns T[$arch-$name]=$step_iterations
    say "llvm-mca CPI: $arch, $name"
    cpi $arch $name
    C[$arch-$name]=$(python3 -c "import json; print(json.load(open('$work/$arch-$name.cpi.json'))['cpi'])")
  done
  if [ "${DEVICE_COST_SKIP_X86:-0}" != 1 ]; then
    if [ -n "$v3_build" ]; then
      wait $v3_build || die "the x86-64-v3 build failed: see $work/x86-64-v3-build.log"
      v3_build=
    fi
    for build in host x86-64-v3; do
      say "callgrind: $build, $name"
      callgrind $build $name "$scene"; I[$build-$name]=$step_insns T[$build-$name]=$step_iterations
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
  echo "Instructions of one solved step: folio-sim replays \`$gesture\` (the benchmark's first forward turn, every frame solved) on \`$scene_default\` (11x8, float, 1 Newton step: the default configuration) and on the same book at 22x16, for $N and for $((2 * N)) frames; the difference of the two counts divided by $N is one step (frames $((N + 1))-$((2 * N)) of the turn), with start-up and exit cancelled out. ARM: every guest instruction counted by \`scripts/device-cost/insn_count.c\` (a TCG plugin, inline add per translated block; checked on loops of known length, where N iterations must count exactly 3 N + 4 instructions, on aarch64 and on armhf in ARM and Thumb-2 state: \`tests/device_cost/\`, ctest \`insn_count_*\`, and at the start of this script) under qemu-user 7.2 emulating the core each build is for (\`-cpu cortex-a53\`, \`cortex-a9\`, \`cortex-a7\`), release builds of the presets \`aarch64\`, \`armhf\` (Debian's default FPU: VFPv3-D16, no NEON) and \`armhf-neon\` (\`FOLIO_ARMHF_FPU=neon-vfpv4\`: NEON + VFPv4, Cortex-A7 and newer). x86-64: callgrind's Ir, preset \`host\` (Release, no -march) and the same with \`-march=x86-64-v3\` (AVX2 + FMA; valgrind 3.19 cannot run the preset \`bench\`'s \`-march=native\` build on this AVX-512 machine)."
  echo
  echo "| build | default (11x8) M instr / step | Newton iterations / step | M instr / iteration | 22x16 M instr / step | Newton iterations / step |"
  echo "|---|---|---|---|---|---|"
  for b in aarch64 armhf armhf-neon host x86-64-v3; do
    [ -n "${I[$b-default]:-}" ] || continue
    label=$b; [ $b = host ] && label="x86-64 portable (host)"; [ $b = x86-64-v3 ] && label="x86-64-v3"
    [ $b = aarch64 ] && label="aarch64 (qemu-aarch64)"; [ $b = armhf ] && label="armhf, VFPv3-D16 (qemu-arm)"
    [ $b = armhf-neon ] && label="armhf-neon, NEON + VFPv4 (qemu-arm)"
    echo "| $label | $(fmt_m ${I[$b-default]}) | ${T[$b-default]} | $(python3 -c "print(f'{${I[$b-default]} / ${T[$b-default]} / 1e6:.2f}')") | $(fmt_m ${I[$b-22x16]}) | ${T[$b-22x16]} |"
  done
  echo
  echo "Newton iterations: folio-sim's \`newton_iterations\` (JSON) of the two runs, the difference over $N; each factors the KKT once. The default takes one a step while the hand holds the page and four while a released page whose fore-edge lies on a block settles (1 + \`SimParams::max_corrections\`: the settling corrections never stop early, \`kSettleStep\` in \`src/sim/book_sim_step.h\`). The window ends in the turn's landing, which starts a few frames earlier or later in each build (their rounding parts the trajectories), so a step of the window is that mix, and an iteration is what one Newton step costs."
  echo
  echo "armhf-neon's step takes $(python3 -c "print(f'{100 * ${I[armhf-neon-default]} / ${I[armhf-default]}:.0f}')") % of the VFPv3-D16 build's instructions (22x16: $(python3 -c "print(f'{100 * ${I[armhf-neon-22x16]} / ${I[armhf-22x16]}:.0f}')") %): GCC auto-vectorises float arithmetic for NEON only with \`-funsafe-math-optimizations\` (ARMv7 NEON flushes denormals to zero; GCC's ARM options manual), which folio does not use, so the skyline's dense kernels (tile products, triangle, panel scaling and norms: \`src/solver/tile_kernels.h\`) are written with NEON intrinsics, and the rest of that build's float math stays scalar VFP (VFPv4: fused multiply-add, 32 double registers). The default armhf build (VFPv3-D16, no NEON) runs the same kernels as scalar loops."
  echo
  echo "Time estimates: instructions x CPI / clock. The CPI is llvm-mca's (\`-mtriple=aarch64 -mcpu=cortex-a53\`, \`-mtriple=armv7a -mcpu=cortex-a9\`; for armhf-neon \`-mcpu=cortex-a9 -mattr=+neon,+vfp4\`, as LLVM has no Cortex-A7 model and its A9 model enables neither by default; \`-iterations=100\`) over the hottest basic blocks of the same window: the plugin's per-block execution counts of the $((2 * N))-frame run minus those of the $N-frame run, blocks of folio-sim taken by instructions executed until 95 % of the step's instructions are covered, each block's instructions disassembled from the release binary (llvm-objdump) and timed by llvm-mca as one region; CPI = sum(executions x cycles per pass) / sum(executions x instructions)."
  echo
  echo "| core (model) | scene | M instr / step | CPI (llvm-mca) | estimated step |"
  echo "|---|---|---|---|---|"
  for name in default 22x16; do
    echo "| Cortex-A53 @ 1.2 GHz (aarch64) | $name | $(fmt_m ${I[aarch64-$name]}) | $(printf '%.2f' ${C[aarch64-$name]}) | $(ms ${I[aarch64-$name]} ${C[aarch64-$name]} 1.2e9) ms |"
  done
  for name in default 22x16; do
    echo "| Cortex-A9 @ 1.0 GHz (armhf, VFPv3-D16) | $name | $(fmt_m ${I[armhf-$name]}) | $(printf '%.2f' ${C[armhf-$name]}) | $(ms ${I[armhf-$name]} ${C[armhf-$name]} 1.0e9) ms |"
  done
  for name in default 22x16; do
    echo "| Cortex-A9 model + NEON + VFPv4 @ 1.0 GHz (armhf-neon; code for a Cortex-A7, which LLVM does not model) | $name | $(fmt_m ${I[armhf-neon-$name]}) | $(printf '%.2f' ${C[armhf-neon-$name]}) | $(ms ${I[armhf-neon-$name]} ${C[armhf-neon-$name]} 1.0e9) ms |"
  done
  echo
  echo "Where the cycles go (default scene):"
  echo
  echo "- A53: $(functions $work/aarch64-default.cpi.json). Modelled: $(cov $work/aarch64-default.cpi.json)."
  echo "- A9: $(functions $work/armhf-default.cpi.json). Modelled: $(cov $work/armhf-default.cpi.json)."
  echo "- armhf-neon on the A9 model: $(functions $work/armhf-neon-default.cpi.json). Modelled: $(cov $work/armhf-neon-default.cpi.json)."
  echo "- 22x16, A53: $(functions $work/aarch64-22x16.cpi.json)."
  echo "- 22x16, A9: $(functions $work/armhf-22x16.cpi.json)."
  echo "- 22x16, armhf-neon on the A9 model: $(functions $work/armhf-neon-22x16.cpi.json)."
  echo
  echo "Limits: the instruction counts are exact for these builds and this window; the times are estimates. llvm-mca models issue, latencies and pipeline resources of an idealised core: no cache or TLB misses, no branch mispredictions, no fetch or decode stalls, no memory-system contention; each block is timed as if it ran back to back with itself, so dependencies across blocks are not seen; PC-relative instructions (branches, adr/adrp, literal loads) are replaced by a nop (one issue slot; \`mov r0, r0\` on the A9, whose LLVM model cannot schedule a nop), and a few instructions the A9 model cannot schedule (VFP load/store-multiple with writeback, push/vpop) by their single-register form or one ALU op; armhf's Thumb-2 code is timed as the same instructions in ARM state; the 5 % of instructions outside the modelled blocks (and in libc/libm) are assumed to run at the same CPI. So a real core is slower than these estimates by whatever its caches and branch predictor cost; the counts, not the times, are what to compare between builds."
  if [ -f $work/render-cpu.md ] && [ "${DEVICE_COST_SKIP_RENDER:-0}" != 1 ]; then
    echo
    echo "Render side (issue 12 part 5; \`scripts/device-cost/render_cpu.sh\`): \`folio-frame-bench --cpu-marks\` of the release aarch64 build replays the page-turn tour (\`assets/sample/tour.gesture\`, 400-page book) at 1404x1872 under qemu-aarch64 -cpu cortex-a53 as the frame loop does, without drawing; each frame's mesh update, vertex upload and damage run between marker system calls (the plugin's \`mark=\`: the count at each, exact to the instruction, \`tests/device_cost/\`), the markers' own instructions taken off. llvmpipe (LP_NUM_THREADS=0, optimised JIT code): the whole view at rest minus an 8x8-pixel region, per fragment counted by the renderer; the shadow pass of a moving frame minus that region; one page texture: a renderer made with the book's pages (the second of two) minus one without, per page. A53 times: llvm-mca's CPI (\`scripts/device-cost/jit_cpi.py\`: the blocks run between each phase's markers, disassembled from the bytes the plugin saw, 95 % of their instructions) at 1.2 GHz."
    echo
    cat $work/render-cpu.md
  fi
  echo "<!-- device-cost:end -->"
} > $md

# The README's summary (the two tables, between its own markers after the report section).
readme_md=$work/device-cost-readme.md
{
  echo "<!-- device-cost-summary:begin -->"
  echo "Device cost (\`scripts/report.sh device\`, commit $commit; definitions, CPI sources and limits: the report's [Device cost](report/report.md#device-cost) section): instructions of one solved step, exact under qemu-user with our TCG plugin (ARM) and callgrind (x86-64), and estimated times at llvm-mca's CPI."
  echo
  sed -n '/^| build | default/,/^$/p' $md
  sed -n '/^| core (model)/,/^$/p' $md | sed '$d'
  echo "<!-- device-cost-summary:end -->"
} > $readme_md
if [ "$out" = report ] && grep -q '<!-- device-cost-summary:begin -->' README.md; then
  replace_section README.md device-cost-summary "$readme_md"
fi

# The render side's table into the README's Render cost section (between its own markers).
if [ "$out" = report ] && [ -f $work/render-cpu.md ] && [ "${DEVICE_COST_SKIP_RENDER:-0}" != 1 ] \
   && grep -q '<!-- render-cpu:begin -->' README.md; then
  { echo "<!-- render-cpu:begin -->"; cat $work/render-cpu.md; echo "<!-- render-cpu:end -->"; } > $work/render-cpu-readme.md
  replace_section README.md render-cpu "$work/render-cpu-readme.md"
fi

# Into report/report.md: replace the section between its markers, or append it.
if [ -f "$out/report.md" ] && grep -q '<!-- device-cost:begin -->' "$out/report.md"; then
  replace_section "$out/report.md" device-cost "$md"
else
  { [ -f "$out/report.md" ] && echo; cat $md; } >> "$out/report.md"
fi
say "done: the Device cost section of $out/report.md ($md)"
