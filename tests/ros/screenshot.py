#!/usr/bin/python3
"""An X screen dump (xwd -root) as a PNG, and how much of a region changed:
    screenshot.py SHOT.xwd OUT.png BEFORE.xwd MIN_FRACTION
Exits 0 when at least MIN_FRACTION of the pixels of the screen's central region (the middle
half each way) differ from the same pixels of BEFORE (the same window before the data came)
by more than 24 in some channel."""
import struct, sys, zlib

def read_xwd(path):
    data = open(path, "rb").read()
    h = struct.unpack(">25I", data[:100])
    header_size, depth, width, height, byte_order, bpp, bpl, ncolors = h[0], h[3], h[4], h[5], h[7], h[11], h[12], h[19]
    if bpp not in (24, 32) or depth < 24:
        sys.exit("%s: %d bits per pixel, depth %d: expected a 24-bit TrueColor screen" % (path, bpp, depth))
    n = bpp // 8
    off = header_size + 12 * ncolors
    rows = []
    for y in range(height):
        line = data[off + y * bpl: off + y * bpl + n * width]
        px = []
        for x in range(width):
            b = line[n * x: n * x + n]  # LSBFirst: blue, green, red (, pad); MSBFirst: (pad,) red, green, blue
            px.append((b[2], b[1], b[0]) if byte_order == 0 else (b[n - 3], b[n - 2], b[n - 1]))
        rows.append(px)
    return width, height, rows

def write_png(path, width, height, rows):
    raw = b"".join(b"\x00" + bytes(c for p in row for c in p) for row in rows)
    chunk = lambda t, d: struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)) +
                chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b""))

xwd, png, before, need = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4])
w, h, rows = read_xwd(xwd)
w0, h0, rows0 = read_xwd(before)
if (w, h) != (w0, h0):
    sys.exit("%s is %dx%d, %s %dx%d" % (xwd, w, h, before, w0, h0))
write_png(png, w, h, rows)
central = lambda r: [p for row in r[h // 4: 3 * h // 4] for p in row[w // 4: 3 * w // 4]]
region, region0 = central(rows), central(rows0)
drawn = sum(1 for p, q in zip(region, region0) if max(abs(a - b) for a, b in zip(p, q)) > 24)
fraction = drawn / len(region)
print("%s: %dx%d; %.1f %% of the central region changed" % (png, w, h, 100 * fraction))
sys.exit(0 if fraction >= need else 1)
