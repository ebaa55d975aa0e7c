#!/usr/bin/env bash
# render_cpu.sh WORK_DIR [CPI]: the render side's CPU cost on aarch64 (issue 12 part 5), counted
# under qemu-aarch64 -cpu cortex-a53 with the instruction-count plugin's markers
# (insn_count.c, mark=0x4f00; its test: tests/device_cost/plugin_count.sh).
#
# folio-frame-bench --cpu-marks (the release aarch64 build) replays the page-turn tour at
# 1404x1872 as the frame loop does but without drawing, and brackets each frame's mesh update,
# vertex upload and damage (and the page prefetch of frames with nothing to draw) with markers;
# then, at rest, llvmpipe's draws of an 8x8 region with and without the shadow pass and of the
# whole view. render_cpu.py turns the plugin's marks into medians per drawn frame and llvmpipe's
# instructions per fragment; with CPI (llvm-mca's A53 CPI, as device-cost.sh measures it for the
# step) also times at 1.2 GHz. Writes WORK_DIR/render-cpu.json; prints it.
# Needs build/host and build/aarch64 configured (device-cost.sh does both); run from the
# repository root. About 6 min here, one core.
set -euo pipefail
work=$1
cpi=${2:-}
mkdir -p "$work"
nice -n 10 cmake --build build/host -j2 --target folio-frame-bench >/dev/null
nice -n 10 cmake --build build/aarch64 -j2 --target folio-frame-bench >/dev/null
[ -f "$work/insn_count.so" ] || gcc -O2 -shared -fPIC -Wall -Wextra -Werror -o "$work/insn_count.so" scripts/device-cost/insn_count.c
book=$work/frame-bench-book
build/host/folio-frame-bench --dir "$book" --book-only  # 400 PNGs: natively, once
# LP_NUM_THREADS=0: llvmpipe rasterizes on the calling thread (the plugin's counter is not
# atomic, and without it llvmpipe spins under qemu-user, tests/CMakeLists.txt); no shader cache.
# -L /: the multiarch loader and libc, as the aarch64 toolchain's emulator (toolchains/aarch64.cmake).
timeout -s KILL 3600 env LP_NUM_THREADS=0 MESA_SHADER_CACHE_DISABLE=true \
  qemu-aarch64 -cpu cortex-a53 -L / -plugin "$work/insn_count.so,out=$work/render-marks.txt,mark=0x4f00" \
  build/aarch64/folio-frame-bench --dir "$book" --cpu-marks > "$work/render-marks.json"
python3 scripts/device-cost/render_cpu.py "$work/render-marks.txt" "$work/render-marks.json" \
  ${cpi:+--cpi "$cpi"} > "$work/render-cpu.json"
cat "$work/render-cpu.json"
