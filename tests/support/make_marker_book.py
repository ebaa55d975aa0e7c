#!/usr/bin/env python3
"""Writes a book folder whose pages carry markers a screenshot check can read: page image i is
filled with MARKERS[i % 6] (six hues, so any two pages within five of each other differ), with a
white margin. Usage: make_marker_book.py DIR [LEAVES [OPEN_AT_LEAF]]. Standard library only."""
import os
import struct
import sys
import zlib

MARKERS = [(220, 40, 40), (40, 170, 40), (40, 60, 220), (230, 200, 30), (30, 190, 200), (200, 50, 200)]
W, H = 74, 105  # the page aspect of 148 x 210 mm


def png(path, rgb):
    rows = []
    for y in range(H):
        row = bytearray([0])
        for x in range(W):
            margin = x < 6 or x >= W - 6 or y < 6 or y >= H - 6
            row += bytes((250, 250, 250) if margin else rgb)
        rows.append(bytes(row))
    raw = zlib.compress(b"".join(rows), 9)

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", W, H, 8, 2, 0, 0, 0)) +
                chunk(b"IDAT", raw) + chunk(b"IEND", b""))


def main():
    out = sys.argv[1]
    leaves = int(sys.argv[2]) if len(sys.argv) > 2 else 16
    open_at = int(sys.argv[3]) if len(sys.argv) > 3 else leaves // 2
    os.makedirs(os.path.join(out, "pages"), exist_ok=True)
    for i in range(2 * leaves):
        png(os.path.join(out, "pages", f"{i:03d}.png"), MARKERS[i % len(MARKERS)])
    with open(os.path.join(out, "book.ini"), "w") as f:
        f.write(f"# A test book: page image i is filled with marker colour i % 6 (tests/support/make_marker_book.py)\n"
                f"[book]\nleaves = {leaves}\nwidth_mm = 148\nheight_mm = 210\nopen_at_leaf = {open_at}\npaper = book\n"
                f"[pages]\npattern = pages/%03d.png\nfirst = 0\ncount = {2 * leaves}\n")


if __name__ == "__main__":
    main()
