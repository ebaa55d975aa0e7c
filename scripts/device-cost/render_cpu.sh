#!/usr/bin/env bash
# render_cpu.sh WORK_DIR: the render side's CPU cost on aarch64 (issue 12 part 5), counted
# under qemu-aarch64 -cpu cortex-a53 with the instruction-count plugin's markers
# (insn_count.c, mark=0x4f00; its test: tests/device_cost/plugin_count.sh).
#
# folio-frame-bench --cpu-marks (the release aarch64 build) replays the page-turn tour at
# 1404x1872 as the frame loop does but without drawing, and brackets each frame's mesh update,
# vertex upload and damage (and the page prefetch of frames with nothing to draw) with markers;
# then, at rest, llvmpipe's draws of an 8x8 region with and without the shadow pass and of the
# whole view. render_cpu.py turns the plugin's marks into medians per drawn frame and llvmpipe's
# instructions per fragment, and times for a Cortex-A53 at 1.2 GHz at llvm-mca's CPI of each
# phase's own blocks (jit_cpi.py: from the bytes the plugin saw run, llvmpipe's JIT code too).
# Writes WORK_DIR/render-cpu.json and render-cpu.md (the README's table); prints the table.
# Needs build/host and build/aarch64 configured (device-cost.sh does both); run from the
# repository root. About 1 min here once built (qemu 45-50 s).
set -euo pipefail
work=$1
mkdir -p "$work"
nice -n 10 cmake --build build/host -j2 --target folio-frame-bench >/dev/null
nice -n 10 cmake --build build/aarch64 -j2 --target folio-frame-bench >/dev/null
gcc -O2 -shared -fPIC -Wall -Wextra -Werror -o "$work/insn_count.so" scripts/device-cost/insn_count.c
book=$work/frame-bench-book
build/host/folio-frame-bench --dir "$book" --book-only  # 400 PNGs: natively, once
# LP_NUM_THREADS=0: llvmpipe rasterizes on the calling thread (the plugin's counter is not
# atomic, and without it llvmpipe spins under qemu-user, tests/CMakeLists.txt); no shader cache.
# -L /: the multiarch loader and libc, as the aarch64 toolchain's emulator (toolchains/aarch64.cmake).
timeout -s KILL 3600 env LP_NUM_THREADS=0 MESA_SHADER_CACHE_DISABLE=true \
  qemu-aarch64 -cpu cortex-a53 -L / \
  -plugin "$work/insn_count.so,out=$work/render-marks.txt,mark=0x4f00,hot=1,window=10:20:30:50:70:90" \
  build/aarch64/folio-frame-bench --dir "$book" --cpu-marks > "$work/render-marks.json"
# CPI windows (render_cpu.py's phase codes x 10): mesh update, upload, damage, shadow pass, whole
# view, page uploads before the tour.
for w in 10 20 30 50 70 90; do
  python3 scripts/device-cost/jit_cpi.py "$work/render-marks.txt" --window $w
done > "$work/render-cpi.jsonl"
args=("$work/render-marks.txt" "$work/render-marks.json" --cpi "$work/render-cpi.jsonl")
python3 scripts/device-cost/render_cpu.py "${args[@]}" > "$work/render-cpu.json"
python3 scripts/device-cost/render_cpu.py "${args[@]}" --markdown > "$work/render-cpu.md"
cat "$work/render-cpu.md"
