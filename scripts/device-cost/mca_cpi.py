#!/usr/bin/env python3
"""Cycles per instruction of the hot code of one solved step, from llvm-mca's in-order models.

Inputs: the release binary, the load base qemu-user gave it (`-d page`: start_code), and the
per-block counts of insn_count.so (hot=1) for a run of N and one of 2N frames. The blocks' counts
of the 2N run minus those of the N run are the blocks executed by the frames in between (the
steps alone). Blocks of the binary are taken in order of instructions executed until COVER of
them is reached; each block's instructions come from llvm-objdump of the same binary and are
analysed by llvm-mca as one code region (the block repeated: its steady-state cycles per pass).
CPI = sum(executions x cycles per pass) / sum(executions x instructions) over those blocks.

Limits (said in the report): llvm-mca models issue and execution only -- no cache misses, no
branch mispredictions, no fetch; a block is timed as if it ran back to back with itself;
PC-relative instructions (branches, adr/adrp, literal loads) are replaced by a nop (one issue
slot each; on armhf `mov r0, r0`, as the A9 model cannot schedule nop); armhf Thumb-2 code is analysed as the same instructions in ARM state.

Prints a JSON object: cpi, coverage (share of the window's instructions in the modelled
blocks), blocks, and the top functions with their share and CPI.
"""
import argparse
import json
import re
import subprocess
import sys
from collections import defaultdict

ap = argparse.ArgumentParser()
ap.add_argument("--binary", required=True)
ap.add_argument("--arch", choices=["aarch64", "armhf"], required=True)
ap.add_argument("--base", required=True, help="load base (hex), qemu -d page start_code")
ap.add_argument("--end", required=True, help="end_code (hex)")
ap.add_argument("--tb-n", required=True)
ap.add_argument("--tb-2n", required=True)
ap.add_argument("--cover", type=float, default=0.95)
ap.add_argument("--max-blocks", type=int, default=600)
ap.add_argument("--mca", default="llvm-mca")
ap.add_argument("--objdump", default="llvm-objdump")
ap.add_argument("--mattr", default="", help="extra target features for llvm-objdump and llvm-mca, e.g. "
                "+neon,+vfp4 for the armhf-neon build (LLVM's Cortex-A9 model has neither by default)")
a = ap.parse_args()

if a.arch == "aarch64":
    mtriple, mcpu, odtriple, comment, NOP = "aarch64", "cortex-a53", "aarch64-linux-gnu", "//", "nop"
else:  # LLVM 14's Cortex-A9 model has no scheduling class for nop: a 1-cycle ALU move instead
    mtriple, mcpu, odtriple, comment, NOP = "armv7a", "cortex-a9", "armv7a-linux-gnueabihf", "@", "mov r0, r0"
base, end = int(a.base, 16), int(a.end, 16)


def read_tb(path):
    blocks = {}
    for line in open(path):
        p = line.split()
        if p and p[0] == "tb":
            v, n, c = int(p[1], 16), int(p[2]), int(p[3])
            old = blocks.get(v)
            if old is None:
                blocks[v] = [n, c]
            else:  # retranslated at the same address: sum the executions
                old[1] += c
                old[0] = max(old[0], n)
    return blocks


b1, b2 = read_tb(a.tb_n), read_tb(a.tb_2n)
window = {}
total_window = 0
for v, (n, c) in b2.items():
    d = c - b1.get(v, [n, 0])[1]
    if d > 0:
        window[v] = (n, d)
        total_window += n * d
in_binary = {v: nd for v, nd in window.items() if base <= v < end}
ranked = sorted(in_binary.items(), key=lambda kv: -kv[1][0] * kv[1][1])

# The binary's disassembly: address -> (function, instruction text).
mattr = ["--mattr=" + a.mattr] if a.mattr else []
dis = subprocess.run([a.objdump, "-d", "--no-show-raw-insn", "-C", "--triple=" + odtriple] + mattr + [a.binary],
                     check=True, capture_output=True, text=True).stdout
insn_at, order, func_of = {}, [], {}
func = "?"
fre = re.compile(r"^[0-9a-f]+ <(.*)>:$")
ire = re.compile(r"^\s+([0-9a-f]+):\s+(.*)$")
for line in dis.splitlines():
    m = fre.match(line)
    if m:
        func = m.group(1)
        continue
    m = ire.match(line)
    if m:
        addr = int(m.group(1), 16)
        text = m.group(2).split(comment)[0].strip()
        insn_at[addr] = text
        order.append(addr)
        func_of[addr] = func
index = {addr: i for i, addr in enumerate(order)}
# Function names from the symbol table (llvm-objdump labels Thumb code by its $t mapping symbols).
import bisect
syms = []
for line in subprocess.run(["llvm-nm", "-n", "-C", "--defined-only", a.binary], check=True, capture_output=True,
                           text=True).stdout.splitlines():
    p3 = line.split(" ", 2)
    if len(p3) == 3 and p3[1] in "tTwW" and not p3[2].startswith("$"):
        syms.append((int(p3[0], 16) & ~1, p3[2]))
syms.sort()
sym_addrs = [s_[0] for s_ in syms]


def function_at(addr):
    k = bisect.bisect_right(sym_addrs, addr) - 1
    return syms[k][1] if k >= 0 else "?"


pcrel = re.compile(r"^(b|bl|blx|bx|br|blr|ret|cbz|cbnz|tbz|tbnz|tbb|tbh|adr|adrp)(\.|\s|$)|^b[a-z]{2}(\.w|\.n)?\s|^b\.[a-z]{2}\s")


def clean(text):
    if not text or "<" in text or pcrel.match(text) or re.search(r"\bpc\b", text):
        return NOP
    if a.arch == "armhf":
        text = re.sub(r"^(\w+)\.(w|n)\b", r"\1", text)
        # LLVM 14's Cortex-A9 model cannot schedule VFP load/store-multiple with writeback
        # ("unable to resolve scheduling class"): a single register becomes vldr/vstr, more
        # registers a vldm/vstm without writeback (the same transfers).
        m = re.match(r"^v(ld|st)m(ia)?\s+(\w+)!,\s*\{([^}]*)\}$", text)
        if m:
            regs = m.group(4).split(",")
            if len(regs) == 1:
                return "v%sr %s, [%s]" % (m.group(1), regs[0].strip(), m.group(3))
            return "v%sm %s, {%s}" % (m.group(1), m.group(3), m.group(4))
        if text.startswith("it"):
            return NOP
    return text


regions = []  # (vaddr, n, count, [insns])
covered = 0
for v, (n, c) in ranked:
    if covered >= a.cover * total_window or len(regions) >= a.max_blocks:
        break
    off = v - base
    if off not in index:
        continue
    i = index[off]
    ins = [clean(insn_at[order[j]]) for j in range(i, min(i + n, len(order)))]
    if len(ins) < n:
        continue
    regions.append((v, n, c, ins, function_at(off)))
    covered += n * c


def run_mca(regions):
    src = [".syntax unified"] if a.arch == "armhf" else []
    lines_of = {}
    for k, r in enumerate(regions):
        src.append("# LLVM-MCA-BEGIN b%d" % k)
        for t in r[3]:
            src.append(t)
            lines_of[len(src)] = (k, len(src))
        src.append("# LLVM-MCA-END")
    return src, lines_of


# llvm-mca rejects an instruction now and then (ARM-state encodings of Thumb-only forms, ...):
# replace each rejected line by a nop and run again.
for attempt in range(50):
    src, _ = run_mca(regions)
    p = subprocess.run([a.mca, "-mtriple=" + mtriple, "-mcpu=" + mcpu] + (["-mattr=" + a.mattr] if a.mattr else [])
                       + ["-iterations=100", "-all-views=false", "-summary-view"], input="\n".join(src) + "\n", capture_output=True, text=True)
    bad = [int(m.group(1)) for m in re.finditer(r"<stdin>:(\d+):\d+: error", p.stderr)]
    if p.returncode == 0 and not bad:
        break
    if not bad:
        # An instruction llvm-mca cannot schedule (e.g. Cortex-A9's vldmia with writeback): each
        # copy becomes its single-register load/store, or a nop.
        m = re.search(r"note: instruction:\s*(.+)", p.stderr)
        if not m:
            sys.exit("llvm-mca failed: " + p.stderr[:2000])
        what = m.group(1).strip()
        one = re.match(r"^v(ld|st)m\w*\s+(\w+)!?,\s*\{(\w+)\}$", what)
        repl = "v%sr %s, [%s]" % (one.group(1), one.group(3), one.group(2)) if one else NOP
        hits = 0
        for r in regions:
            for j, t in enumerate(r[3]):
                if re.sub(r"\s+", " ", t) == re.sub(r"\s+", " ", what):
                    r[3][j] = repl
                    hits += 1
        if not hits:
            sys.exit("llvm-mca failed on an instruction not found: " + what)
        print("mca_cpi: replaced %d x '%s' by '%s'" % (hits, what, repl), file=sys.stderr)
        continue
    # map source line -> region instruction
    line = 0
    fix = set(bad)
    line = 1 if a.arch == "armhf" else 0
    for k, r in enumerate(regions):
        line += 1  # BEGIN
        for j in range(len(r[3])):
            line += 1
            if line in fix:
                r[3][j] = NOP
        line += 1  # END
else:
    sys.exit("llvm-mca: too many rejected instructions")

cycles = [float(m.group(1)) / 100.0 for m in re.finditer(r"Total Cycles:\s+(\d+)", p.stdout)]
if len(cycles) != len(regions):
    sys.exit("llvm-mca: %d regions analysed, %d expected" % (len(cycles), len(regions)))
nops = sum(t == NOP for r in regions for t in r[3])
wc = sum(r[2] * cyc for r, cyc in zip(regions, cycles))
wi = sum(r[2] * r[1] for r in regions)
per_func = defaultdict(lambda: [0.0, 0])
for r, cyc in zip(regions, cycles):
    per_func[r[4]][0] += r[2] * cyc
    per_func[r[4]][1] += r[2] * r[1]
top = sorted(per_func.items(), key=lambda kv: -kv[1][1])[:6]
print(json.dumps({
    "cpu": mcpu,
    "mattr": a.mattr,
    "cpi": wc / wi,
    "coverage": wi / total_window if total_window else 0.0,
    "in_binary_share": sum(n * c for n, c in in_binary.values()) / total_window if total_window else 0.0,
    "blocks": len(regions),
    "nop_share": nops / max(1, sum(len(r[3]) for r in regions)),
    "functions": [{"name": f, "share": ic / total_window, "cpi": cc / ic} for f, (cc, ic) in top],
}))
