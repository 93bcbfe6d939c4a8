#!/usr/bin/env python3
"""Re-encode a billiards picture (best.png) as a small palette PNG for the repository.

usage: billiards_small_png.py IN.png OUT.png

Reads the image through `convert IN.png ppm:-`, rounds every channel to 6 levels,
keeps the 255 commonest colours (the rest map to the nearest kept one) and writes an
8-bit palette PNG, compressed with zlib level 9 and the 'up' filter on every row.
"""
import struct
import subprocess
import sys
import zlib
from collections import Counter


def read_ppm(path):
    data = subprocess.run(["convert", path, "ppm:-"], check=True, capture_output=True).stdout
    fields, pos = [], 0
    while len(fields) < 4:
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            pos = data.index(b"\n", pos) + 1
            continue
        end = pos
        while not data[end:end + 1].isspace():
            end += 1
        fields.append(data[pos:end])
        pos = end
    pos += 1
    if fields[0] != b"P6" or int(fields[3]) != 255:
        raise SystemExit(f"{path}: not an 8-bit P6 image")
    return int(fields[1]), int(fields[2]), data[pos:]


def chunk(kind, body):
    return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))


def main():
    src, dst = sys.argv[1], sys.argv[2]
    w, h, rgb = read_ppm(src)
    q = lambda v: min(255, (v + 25) // 51 * 51)
    pixels = [(q(rgb[k]), q(rgb[k + 1]), q(rgb[k + 2])) for k in range(0, 3 * w * h, 3)]
    kept = [c for c, _ in Counter(pixels).most_common(255)]
    index = {c: i for i, c in enumerate(kept)}

    def nearest(c):
        return min(range(len(kept)), key=lambda i: sum((a - b) ** 2 for a, b in zip(c, kept[i])))

    for c in set(pixels) - set(index):
        index[c] = nearest(c)
    raw = bytearray()
    prev = bytes(w)
    for y in range(h):
        row = bytes(index[p] for p in pixels[y * w:(y + 1) * w])
        raw.append(2)  # filter 'up'
        raw.extend((a - b) & 0xFF for a, b in zip(row, prev))
        prev = row
    png = b"\x89PNG\r\n\x1a\n"
    png += chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 3, 0, 0, 0))
    png += chunk(b"PLTE", b"".join(bytes(c) for c in kept))
    png += chunk(b"IDAT", zlib.compress(bytes(raw), 9))
    png += chunk(b"IEND", b"")
    with open(dst, "wb") as f:
        f.write(png)
    print(f"{dst}: {w}x{h}, {len(kept)} colours, {len(png)} bytes")


if __name__ == "__main__":
    main()
