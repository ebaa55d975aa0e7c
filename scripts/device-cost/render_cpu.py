#!/usr/bin/env python3
"""Render CPU cost from a marked run (scripts/device-cost/render_cpu.sh).

folio-frame-bench --cpu-marks brackets work with marker system calls; the plugin
(insn_count.c, mark=NUM) logs "mark CODE VALUE INSNS" for each, in order. Codes (see
frame_bench_main.cpp, runMarks): 10 p begins phase p, 10 p + 1 ends it; 1000 ends a tour frame
(value 1: the frame is drawn). Phases: 0 an empty pair (the markers' own instructions, taken off
every phase), 1 mesh update, 2 vertex upload, 3 damage, 4 prefetch in a frame with nothing to
draw (end value: pages uploaded), 5 draw of an 8x8 region with the shadow pass (the fourth
moving frame; 8: the same in the first three, which build llvmpipe variants), 6 the same at rest
without it, 7 the whole view (6 and 7 twice); 9, before the tour: a renderer made with the
book's pages (twice: the second is taken) and one without (end value: pages uploaded).

  render_cpu.py MARKS.txt RUN.json [--cpi CPI.jsonl] [--hz HZ] [--markdown]  ->  JSON on stdout
  (CPI.jsonl: jit_cpi.py's line per window, 10 mesh update, 20 upload, 30 damage, 50 shadow
  pass, 70 whole view; --markdown: the README's table instead)
"""
import argparse
import json
import statistics


def pct(v, q):
    """The q-quantile, nearest rank (as tools::percentile: sorted, index round(q (n - 1)))."""
    s = sorted(v)
    return s[int(round(q * (len(s) - 1)))]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("marks")
    ap.add_argument("run")
    ap.add_argument("--cpi", default=None, help="jit_cpi.py's output, a JSON line per window")
    ap.add_argument("--markdown", action="store_true")
    ap.add_argument("--hz", type=float, default=1.2e9)
    a = ap.parse_args()
    run = json.loads(open(a.run).read().strip().splitlines()[-1])
    marks = []
    for line in open(a.marks):
        f = line.split()
        if f and f[0] == "mark":
            marks.append((int(f[1]), int(f[2]), int(f[3])))
    if len(marks) < 4 or marks[0][0] != 0 or marks[1][0] != 1:
        raise SystemExit("render_cpu.py: no calibration pair first in %s (%d marks)" % (a.marks, len(marks)))
    overhead = marks[1][2] - marks[0][2]
    frames, cur, draws = [], {}, {}
    begin = {}
    for code, value, insns in marks[2:]:
        if code == 1000:
            cur["drawn"] = bool(value)
            frames.append(cur)
            cur = {}
        elif code % 10 == 0:
            begin[code // 10] = insns
        elif code % 10 == 1:
            p = code // 10
            n = insns - begin.pop(p) - overhead
            if p == 9:
                draws.setdefault(9, []).append((n, value))
            elif p <= 4:
                cur[p] = cur.get(p, 0) + n
                if p == 4:
                    cur["pages"] = value
            else:
                draws.setdefault(p, []).append(n)
        else:
            raise SystemExit("render_cpu.py: unknown marker code %d" % code)
    if len(frames) != run["frames"]:
        raise SystemExit("render_cpu.py: %d frames marked, the run says %d" % (len(frames), run["frames"]))
    drawn = [f for f in frames if f["drawn"]]
    names = {1: "mesh_update", 2: "upload", 3: "damage"}
    out = {"size": run["size"], "frames": len(frames), "drawn": len(drawn), "marker_overhead": overhead}

    def stats(v):
        return [statistics.median(v), pct(v, 0.99), max(v)]

    for p, name in names.items():
        out[name] = stats([f.get(p, 0) for f in drawn])
    out["total"] = stats([sum(f.get(p, 0) for p in names) for f in drawn])
    uploads = [f[4] for f in frames if f.get("pages", 0) > 0]
    idle = [f[4] for f in frames if 4 in f and f.get("pages", 0) == 0]
    out["page_uploads"] = len(uploads)  # in the tour's frames
    out["page_upload_insns"] = stats(uploads) if uploads else None  # decode + glTexImage2D + mipmaps
    # One page's decode + upload: (renderer with N pages - renderer without) / N.
    (first_p, _), (with_p, n_p), (without_p, _) = draws.pop(9)  # the first: llvmpipe's first use
    out["page_upload_first_renderer_insns"] = first_p
    out["page_upload_insns_each"] = (with_p - without_p) / n_p
    out["page_uploads_measured"] = n_p
    out["prefetch_idle_insns"] = stats(idle) if idle else None
    # llvmpipe: the shadow pass = (tiny with it) - (tiny without, at rest); the book pass per fragment =
    # (whole view - tiny) / (their fragment difference), from the second (warm) pair.
    tiny, full = draws[6][-1], draws[7][-1]
    shadow = draws[5][-1] - draws[6][-1]
    frag_book = run["full_fragments"][-1] - run["tiny_fragments"][-1]
    out["llvmpipe"] = {
        "draws": {str(k): v for k, v in sorted(draws.items())},
        "shadow_pass_insns": shadow,
        "shadow_fragments": run["shadow_fragments"],
        "shadow_insns_per_fragment": shadow / run["shadow_fragments"],
        "book_pass_insns": full - tiny,
        "book_fragments": frag_book,
        "book_insns_per_fragment": (full - tiny) / frag_book,
        "book_insns_per_fragment_first_pair": (draws[7][0] - draws[6][0]) / frag_book,
        "tiny_draw_insns": tiny,
    }
    if a.cpi:
        cpi = {}
        for line in open(a.cpi):
            if line.strip():
                d = json.loads(line)
                cpi[d["window"]] = d
        out["cpi"] = {str(k): v["cpi"] for k, v in sorted(cpi.items())}
        out["cpi_coverage"] = {str(k): v["coverage"] for k, v in sorted(cpi.items())}
        out["hz"] = a.hz
        ms = lambda insns, w: insns * cpi[w]["cpi"] / a.hz * 1e3
        out["a53_ms"] = {k: [ms(x, w) for x in out[k]]
                         for k, w in (("mesh_update", 10), ("upload", 20), ("damage", 30))}
        lp = out["llvmpipe"]
        lp["a53_ns_per_fragment"] = {"shadow": ms(lp["shadow_insns_per_fragment"], 50) * 1e6,
                                     "book": ms(lp["book_insns_per_fragment"], 70) * 1e6}
    if a.markdown:
        def k_(x):
            return "%.1f k" % (x / 1e3) if x < 1e4 else "%.0f k" % (x / 1e3)

        def row(name, k):
            v = out[k]
            t = " / ".join(k_(x) for x in v)
            if "a53_ms" in out and k in out["a53_ms"]:
                t += " (A53: %.3f ms median, CPI %.2f)" % (out["a53_ms"][k][0], float(out["cpi"][str(
                    {"mesh_update": 10, "upload": 20, "damage": 30}[k])]))
            print("| %s | %s |" % (name, t))
        print("| per drawn frame (%d of %d), aarch64 instructions, median / p99 / max | %s |" %
              (out["drawn"], out["frames"], out["size"]))
        print("|---|---|")
        row("mesh update (`BookMesh::update`)", "mesh_update")
        row("vertex upload (`Renderer::upload`: glBufferSubData + what moved, for the damage)", "upload")
        row("damage rectangle (`Renderer::damage`)", "damage")
        tot = " / ".join(k_(x) for x in out["total"])
        if "a53_ms" in out:
            tot += " (A53: %.2f ms, the medians' sum)" % sum(out["a53_ms"][k][0] for k in ("mesh_update", "upload", "damage"))
        print("| all three | %s |" % tot)
        t = "%.1f M" % (out["page_upload_insns_each"] / 1e6)
        if "90" in out.get("cpi", {}):
            t += " (A53: %.0f ms, CPI %.2f)" % (out["page_upload_insns_each"] * out["cpi"]["90"] / a.hz * 1e3,
                                                out["cpi"]["90"])
        print("| one page texture: PNG decode + glTexImage2D + mipmaps (none in the tour's drawn frames; "
              "%d at start-up: renderers made with them (twice) and without; CPI over all three) | %s |" % (out["page_uploads_measured"], t))
        lp = out["llvmpipe"]
        ns = lp.get("a53_ns_per_fragment", {})
        print("| llvmpipe, shadow pass: instructions per fragment | %.0f%s |" % (
            lp["shadow_insns_per_fragment"], " (A53: %.0f ns, CPI %.2f)" % (ns["shadow"], out["cpi"]["50"]) if ns else ""))
        print("| llvmpipe, book pass: instructions per fragment | %.0f%s |" % (
            lp["book_insns_per_fragment"], " (A53: %.0f ns, CPI %.2f)" % (ns["book"], out["cpi"]["70"]) if ns else ""))
        return
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
