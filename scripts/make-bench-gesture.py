#!/usr/bin/env python3
"""Writes tests/data/bench.gesture, the benchmark sequence of folio-bench (issue 3).

750 frames at 60 Hz (12.5 s) of touch input, like the seed's recorded sequence: a forward turn
grabbed at the fore-edge, a backward turn grabbed near the top corner, a peek and put-back, a slow
drag, a fast backward flick, then settling. Coordinates are normalized screen coordinates of the
default camera (folio-sim --screen 1872x1404). Run from the repository root.
"""
import math

FRAME_MS = 1000.0 / 60.0
events = []


def stroke(t0, t1, p0, p1, step_ms=FRAME_MS, ease=True):
    """One finger from p0 to p1 between t0 and t1 (ms); eased in and out unless told otherwise."""
    events.append((t0, "down", p0))
    n = max(2, int((t1 - t0) / step_ms))
    for k in range(1, n + 1):
        s = k / n
        if ease:
            s = 0.5 - 0.5 * math.cos(math.pi * s)
        events.append((t0 + (t1 - t0) * k / n, "move",
                       (p0[0] + (p1[0] - p0[0]) * s, p0[1] + (p1[1] - p0[1]) * s)))
    events.append((t1, "up", p1))


def path(keys):
    """One finger through keyframes (t_ms, x, y), linear between them."""
    events.append((keys[0][0], "down", keys[0][1:]))
    for (ta, xa, ya), (tb, xb, yb) in zip(keys, keys[1:]):
        n = max(1, int((tb - ta) / FRAME_MS))
        for k in range(1, n + 1):
            s = k / n
            events.append((ta + (tb - ta) * s, "move", (xa + (xb - xa) * s, ya + (yb - ya) * s)))
    events.append((keys[-1][0], "up", keys[-1][1:]))


stroke(0, 800, (0.85, 0.50), (0.12, 0.50))                    # forward turn, fore-edge middle
stroke(2200, 3000, (0.15, 0.22), (0.86, 0.28))                # backward turn, near the top corner
path([(4300, 0.86, 0.78), (4800, 0.62, 0.70), (5300, 0.62, 0.70), (5700, 0.86, 0.78)])  # peek
stroke(6600, 9600, (0.84, 0.38), (0.13, 0.40), ease=False)    # slow drag over 3 s
stroke(10300, 10450, (0.20, 0.55), (0.82, 0.50), step_ms=FRAME_MS / 2, ease=False)  # fast flick

header = [
    "# The benchmark sequence of folio-bench: 750 frames at 60 Hz (12.5 s). Written by",
    "# scripts/make-bench-gesture.py (edit that, not this): a forward turn grabbed at the fore-edge,",
    "# a backward turn near the top corner, a peek and put-back, a slow 3 s drag, a 150 ms flick back.",
    "# Format: T_MS down|move|up SLOT X Y (src/input/gesture_script.h); default camera, 1872x1404.",
]
events.sort(key=lambda e: e[0])
with open("tests/data/bench.gesture", "w") as f:
    f.write("\n".join(header) + "\n")
    for t, kind, (x, y) in events:
        f.write(f"{int(round(t))} {kind} 0 {x:.4f} {y:.4f}\n")
