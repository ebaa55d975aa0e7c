#!/usr/bin/env python3
"""Writes the reader's replay gestures (tests/data/replay/*.gesture): scripted touches on the sample
book's default camera (normalized screen coordinates, any 4:3 screen), which the reader tests turn
into evemu recordings with `folio-touch synth` and replay through `folio --input-replay`.
Run from the repository root; the output is committed (tests/integration/reader_replay.sh)."""
import os

RIGHT, LEFT, MID = 0.85, 0.15, 0.5
OUT = "tests/data/replay"


class Script:
    def __init__(self, comment):
        self.lines = ["# " + line for line in comment.strip().splitlines()]

    def at(self, t, kind, slot, x, y):
        self.lines.append(f"{t:.0f} {kind} {slot} {x:.4f} {y:.4f}")

    def drag(self, t0, slot, x0, y0, x1, y1, ms, lift=True):
        self.at(t0, "down", slot, x0, y0)
        n = max(1, int(ms / 16))
        for k in range(1, n + 1):
            s = k / n
            self.at(t0 + s * ms, "move", slot, x0 + s * (x1 - x0), y0 + s * (y1 - y0))
        if lift:
            self.at(t0 + ms + 16, "up", slot, x1, y1)

    def tap(self, t, x, y):
        self.at(t, "down", 0, x, y)
        self.at(t + 80, "up", 0, x, y)

    def write(self, name):
        with open(os.path.join(OUT, name), "w") as f:
            f.write("\n".join(self.lines) + "\n")


def main():
    os.makedirs(OUT, exist_ok=True)
    s = Script("Three leaves forward by drags, then one back (2.5 s apart).")
    t = 0
    for _ in range(3):
        s.drag(t, 0, RIGHT, MID, LEFT, MID, 800)
        t += 2500
    s.drag(t, 0, LEFT, MID, RIGHT, MID, 800)
    s.write("drags.gesture")

    s = Script("Taps: right third forward, left third back twice, the middle third nothing.")
    for i, x in enumerate([0.9, 0.1, 0.1, 0.5]):
        s.tap(3000 * i, x, MID)
    s.write("taps.gesture")

    s = Script("A bouncing double tap on the right third: the second lands 100 ms after the first lift.")
    s.tap(0, 0.9, MID)
    s.tap(180, 0.9, MID)
    s.write("bounce.gesture")

    s = Script("Peek: lift the right page a little and let it fall back.")
    s.drag(0, 0, RIGHT, MID, 0.62, 0.45, 500)
    s.write("peek.gesture")

    def bookmark(name, toward, away, comment):
        s = Script(comment)
        s.drag(0, 0, RIGHT, MID, 0.72, 0.45, 300, lift=False)
        t = 600
        for _ in range(toward):
            s.drag(t, 1, 0.20, 0.6, 0.40, 0.6, 150)
            t += 400
        for _ in range(away):
            s.drag(t, 1, 0.40, 0.6, 0.20, 0.6, 150)
            t += 400
        n = 50
        for k in range(1, n + 1):
            s.at(t + 16 * k, "move", 0, 0.72 + (LEFT - 0.72) * k / n, 0.45)
        s.at(t + 16 * n + 16, "up", 0, LEFT, 0.45)
        s.write(name)

    bookmark("bookmark.gesture", 5, 0, "Finger bookmarking: finger 0 holds the right page, finger 1 swipes toward the binding\n"
             "five times, then finger 0 carries the grip (6 leaves) over the binding.")
    bookmark("swipe_away.gesture", 3, 1, "Finger bookmarking: three swipes toward the binding, one away (grip 3), carried over.")

    s = Script("Stack grab: a long press on the right page (0.95 s: the grip grows to 5 leaves), then the drag.")
    s.at(0, "down", 0, RIGHT, MID)
    s.at(450, "move", 0, RIGHT + 0.0005, MID)
    s.at(950, "move", 0, RIGHT + 0.0005, MID)
    n = 50
    for k in range(1, n + 1):
        s.at(950 + 16 * k, "move", 0, RIGHT + (LEFT - RIGHT) * k / n, MID)
    s.at(950 + 16 * n + 16, "up", 0, LEFT, MID)
    s.write("stack.gesture")

    s = Script("Page keys (folio-touch's script line `T_MS key forward|back`): forward, forward, back.")
    s.lines += ["0 key forward", "2500 key forward", "5000 key back"]
    s.write("keys.gesture")


if __name__ == "__main__":
    main()
