#!/usr/bin/env python3
"""Cycles per instruction on a Cortex-A53 (llvm-mca) of the code a marked window ran, JIT code
included: llvmpipe's shaders exist only at run time, so mca_cpi.py's disassembly of the binary
cannot see them. The plugin (insn_count.c, hot=1,mark=NUM,window=CODE:...) prints every
translation run in a window with its executions there and its bytes ("wtb CODE VADDR N EXEC HEX").
Blocks are taken by instructions executed until COVER of the window's are reached, each
disassembled from its bytes (llvm-mc) and timed by llvm-mca as one region, as mca_cpi.py does
(its limits hold: no caches, no branch prediction, PC-relative instructions as nops).

  jit_cpi.py MARKS.txt --window CODE [--cover 0.95]  ->  JSON: cpi, coverage, blocks, nop_share
"""
import argparse
import json
import re
import subprocess
import sys

ap = argparse.ArgumentParser()
ap.add_argument("marks")
ap.add_argument("--window", type=int, required=True)
ap.add_argument("--cover", type=float, default=0.95)
ap.add_argument("--max-blocks", type=int, default=2000)
ap.add_argument("--mcpu", default="cortex-a53")
a = ap.parse_args()

blocks = []  # (vaddr, n, executions, bytes)
for line in open(a.marks):
    if line.startswith("wtb "):
        _, w, v, n, c, hx = line.split()
        if int(w) == a.window:
            blocks.append((int(v, 16), int(n), int(c), bytes.fromhex(hx)))
window = sum(n * c for _, n, c, _ in blocks)
if not window:
    sys.exit("jit_cpi.py: no window blocks (wtb lines) in " + a.marks)
blocks.sort(key=lambda b: -b[1] * b[2])

NOP = "nop"
pcrel = re.compile(r"^(b|bl|br|blr|ret|cbz|cbnz|tbz|tbnz|adr|adrp)(\s|$)|^b\.[a-z]{2}\s|^ldr\w*\s+\w+,\s*#?-?0x")


def disassemble(code):
    """aarch64: fixed 4-byte instructions; one line each (an undecodable word becomes a nop)."""
    words = " ".join("0x%02x" % x for x in code)
    p = subprocess.run(["llvm-mc", "--disassemble", "-triple=aarch64", "-mattr=+neon,+crc,+crypto"],
                       input=words + "\n", capture_output=True, text=True)
    out = []
    for ln in p.stdout.splitlines():
        t = ln.split("//")[0].strip()
        if not t or t.startswith("."):
            continue
        out.append(t)
    return out


chosen, covered = [], 0
for v, n, c, code in blocks:
    if covered >= a.cover * window or len(chosen) >= a.max_blocks:
        break
    chosen.append((v, n, c, code))
    covered += n * c
# One llvm-mc for all blocks (a line per 4-byte word); block by block if a word did not decode.
whole = disassemble(b"".join(b[3] for b in chosen))
split = len(whole) == sum(b[1] for b in chosen)
regions, at = [], 0
for v, n, c, code in chosen:
    ins = whole[at:at + n] if split else disassemble(code)
    at += n
    if len(ins) != n:  # a word llvm-mc could not decode: time the block as nops there
        ins = (ins + [NOP] * n)[:n]
    ins = [NOP if pcrel.match(t) else t for t in ins]
    regions.append((v, n, c, ins))

for attempt in range(100):
    src = []
    for k, r in enumerate(regions):
        src.append("# LLVM-MCA-BEGIN b%d" % k)
        src.extend(r[3])
        src.append("# LLVM-MCA-END")
    p = subprocess.run(["llvm-mca", "-mtriple=aarch64", "-mcpu=" + a.mcpu, "-iterations=100", "-all-views=false",
                        "-summary-view"], input="\n".join(src) + "\n", capture_output=True, text=True)
    bad = {int(m.group(1)) for m in re.finditer(r"<stdin>:(\d+):\d+: error", p.stderr)}
    if p.returncode == 0 and not bad:
        break
    if not bad:
        sys.exit("llvm-mca failed: " + p.stderr[:2000])
    line = 0
    for r in regions:  # source line numbers -> region instructions
        line += 1
        for j in range(len(r[3])):
            line += 1
            if line in bad:
                r[3][j] = NOP
        line += 1
else:
    sys.exit("llvm-mca: too many rejected instructions")
cycles = [float(m.group(1)) / 100.0 for m in re.finditer(r"Total Cycles:\s+(\d+)", p.stdout)]
if len(cycles) != len(regions):
    sys.exit("llvm-mca: %d regions analysed, %d expected" % (len(cycles), len(regions)))
wc = sum(r[2] * cyc for r, cyc in zip(regions, cycles))
wi = sum(r[2] * r[1] for r in regions)
nops = sum(t == NOP for r in regions for t in r[3])
print(json.dumps({"window": a.window, "cpu": a.mcpu, "cpi": wc / wi, "coverage": wi / window, "window_insns": window,
                  "blocks": len(regions), "nop_share": nops / max(1, sum(len(r[3]) for r in regions))}))
