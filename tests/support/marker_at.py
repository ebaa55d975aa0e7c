#!/usr/bin/env python3
"""Reads which marker colour (tests/support/make_marker_book.py) a frame shows at a point.
Usage: marker_at.py FRAME.png X Y  (X, Y normalized, 0..1 from the top left). Prints the marker
index 0..5 of the nearest hue, or -1 when the pixel is not a marker (paper white, gray, shadow).
Decodes 8-bit RGB/RGBA PNGs (folio's frames) with the standard library only."""
import struct
import sys
import zlib

sys.path.insert(0, __file__.rsplit("/", 1)[0])
from make_marker_book import MARKERS  # noqa: E402


def read_png(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise SystemExit(f"{path}: not a PNG")
    pos, idat, w = 8, b"", 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, ctype = struct.unpack(">IIBB", body[:10])
            if depth != 8 or ctype not in (2, 6):
                raise SystemExit(f"{path}: only 8-bit RGB/RGBA")
            ch = 3 if ctype == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw = zlib.decompress(idat)
    stride = w * ch
    rows, prev = [], bytearray(stride)
    for y in range(h):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - ch] if i >= ch else 0
            b, c = prev[i], prev[i - ch] if i >= ch else 0
            if f == 1: line[i] = (line[i] + a) & 255
            elif f == 2: line[i] = (line[i] + b) & 255
            elif f == 3: line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        prev = line
    return w, h, ch, rows


def classify(rgb):
    m = max(rgb)
    if m < 40 or max(rgb) - min(rgb) < 40:  # too dark, or gray/white: not a marker
        return -1
    n = [v / m for v in rgb]
    best, err = -1, 1e9
    for i, mk in enumerate(MARKERS):
        mm = max(mk)
        e = sum((a - b / mm) ** 2 for a, b in zip(n, mk))
        if e < err:
            best, err = i, e
    return best if err < 0.25 else -1


def main():
    w, h, ch, rows = read_png(sys.argv[1])
    x, y = int(float(sys.argv[2]) * (w - 1)), int(float(sys.argv[3]) * (h - 1))
    # The median-ish of a 3x3 neighbourhood (dither, texture filtering): the most common class.
    votes = {}
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            px = rows[min(h - 1, max(0, y + dy))][min(w - 1, max(0, x + dx)) * ch:][:3]
            k = classify(tuple(px))
            votes[k] = votes.get(k, 0) + 1
    print(max(votes, key=votes.get))


if __name__ == "__main__":
    main()
