#!/usr/bin/env python3
"""Draws the app icons (assets/icon-192.png, icon-512.png): a blue rounded
square with two white segments meeting at a joint. Plain zlib PNG, no
imaging library needed; run once, the PNGs are committed."""
import math
import struct
import zlib
from pathlib import Path


def icon(size):
    blue, white = (11, 92, 173), (255, 255, 255)
    r = size * 0.18  # corner radius

    def inside_rounded(x, y):
        cx = min(max(x, r), size - r)
        cy = min(max(y, r), size - r)
        return (x - cx) ** 2 + (y - cy) ** 2 <= r * r

    def near_segment(x, y, a, b, width):
        (ax, ay), (bx, by) = a, b
        dx, dy = bx - ax, by - ay
        t = max(0.0, min(1.0, ((x - ax) * dx + (y - ay) * dy) / (dx * dx + dy * dy)))
        px, py = ax + t * dx, ay + t * dy
        return (x - px) ** 2 + (y - py) ** 2 <= (width / 2) ** 2

    s = size
    joint = (0.52 * s, 0.55 * s)
    forearm = ((0.14 * s, 0.62 * s), joint)
    hand = (joint, (0.84 * s, 0.30 * s))
    rows = []
    for y in range(size):
        row = bytearray([0])
        for x in range(size):
            px, py = x + 0.5, y + 0.5
            if not inside_rounded(px, py):
                row += bytes((0, 0, 0, 0))
            elif (near_segment(px, py, *forearm, 0.13 * s) or near_segment(px, py, *hand, 0.10 * s)
                  or math.dist((px, py), joint) <= 0.09 * s):
                row += bytes(white + (255,))
            else:
                row += bytes(blue + (255,))
        rows.append(bytes(row))

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    header = struct.pack(">IIBBBBB", size, size, 8, 6, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(b"".join(rows), 9)) + chunk(b"IEND", b"")


if __name__ == "__main__":
    out = Path(__file__).resolve().parent.parent / "assets"
    out.mkdir(exist_ok=True)
    for size in (192, 512):
        (out / f"icon-{size}.png").write_bytes(icon(size))
