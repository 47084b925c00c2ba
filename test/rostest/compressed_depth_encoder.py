"""compressedDepth messages written from the format's description with the standard library only (no
OpenCV, none of the package's code): a 12-byte little-endian header {int32 0, float32 a, float32 b}, then
a 16-bit grey PNG or an RVL stream. Used by the rostests and the dpn project-bag test."""
import struct
import zlib

import numpy as np


def png16(values):
    """A 16-bit greyscale PNG of a (rows, cols) uint16 array."""
    rows, cols = values.shape
    scanlines = b"".join(b"\x00" + values[r].astype(">u2").tobytes() for r in range(rows))

    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)

    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", cols, rows, 16, 0, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(scanlines)) + chunk(b"IEND", b""))


def rvl(values):
    """RVL: (zero run, non-zero run, zig-zag deltas of the non-zeros) as 3-bit nibble varints, eight nibbles to a
    little-endian 32-bit word, most significant nibble first; the last word padded with zero nibbles."""
    flat = [int(v) for v in values.reshape(-1)]
    nibbles = []

    def put(v):
        while True:
            nib, v = v & 7, v >> 3
            nibbles.append(nib | (8 if v else 0))
            if not v:
                return

    i, previous = 0, 0
    while i < len(flat):
        start = i
        while i < len(flat) and flat[i] == 0:
            i += 1
        put(i - start)
        start = i
        while i < len(flat) and flat[i] != 0:
            i += 1
        put(i - start)
        for v in flat[start:i]:
            delta = v - previous
            put(2 * delta if delta >= 0 else -2 * delta - 1)
            previous = v
    nibbles += [0] * (-len(nibbles) % 8)
    words = [sum(n << (28 - 4 * k) for k, n in enumerate(nibbles[j:j + 8])) for j in range(0, len(nibbles), 8)]
    rows, cols = values.shape
    return struct.pack("<II", cols, rows) + struct.pack("<%dI" % len(words), *words)


def quantise(metres, depth_max=10.0, depth_quantization=100.0):
    """32FC1 metres -> (uint16 inverse depth, a, b) as the reference publisher computes them (float32)."""
    z0, d_max = np.float32(depth_quantization), np.float32(depth_max)
    a = np.float32(z0 * (z0 + np.float32(1.0)))
    b = np.float32(np.float32(1.0) - a / d_max)
    d = metres.astype(np.float32)
    ok = np.isfinite(d) & (d > 0) & (d < d_max)
    q = np.zeros(d.shape, dtype=np.uint16)
    with np.errstate(divide="ignore", invalid="ignore"):
        q[ok] = np.minimum(a / d[ok] + b, np.float32(65535)).astype(np.uint16)
    return q, a, b


def dequantise(q, a, b):
    """What a decoder must give for quantised inverse depth: a / (q - b) in float32, NaN for 0."""
    with np.errstate(divide="ignore"):
        out = (a / (q.astype(np.float32) - b)).astype(np.float32)
    out[q == 0] = np.nan
    return out


def message_bytes(q, a=0.0, b=0.0, method="png"):
    payload = png16(q) if method == "png" else rvl(q)
    return struct.pack("<iff", 0, a, b) + payload
