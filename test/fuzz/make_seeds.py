#!/usr/bin/env python3
"""Writes the hand-made seeds of test/fuzz/corpus/ (valid inputs the fuzzers mutate from): the package's own
camera, scene and planning files, and small compressedDepth messages (PNG and RVL) built here byte by byte.
Run from anywhere; existing seeds of the same name are overwritten, fuzzer-found inputs are left alone."""
import json
import pathlib
import struct
import zlib

ROOT = pathlib.Path(__file__).resolve().parents[2]
CORPUS = ROOT / "test" / "fuzz" / "corpus"


def put(target, name, data):
    d = CORPUS / target
    d.mkdir(parents=True, exist_ok=True)
    (d / name).write_bytes(data if isinstance(data, bytes) else data.encode())


def png16(width, height, values):
    rows = b"".join(b"\0" + b"".join(struct.pack(">H", v) for v in values[r * width:(r + 1) * width])
                    for r in range(height))

    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))

    ihdr = struct.pack(">IIBBBBB", width, height, 16, 0, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b"")


def rvl(values):
    words, nibbles = [], []

    def value(v):
        while True:
            n = v & 7
            v >>= 3
            nibbles.append(n | (8 if v else 0))
            if not v:
                return

    i, previous = 0, 0
    while i < len(values):
        start = i
        while i < len(values) and values[i] == 0:
            i += 1
        value(i - start)
        start = i
        while i < len(values) and values[i] != 0:
            i += 1
        value(i - start)
        for v in values[start:i]:
            delta = v - previous
            value(2 * delta if delta >= 0 else -2 * delta - 1)
            previous = v
    while len(nibbles) % 8:
        nibbles.append(0)
    for k in range(0, len(nibbles), 8):
        w = 0
        for n in nibbles[k:k + 8]:
            w = (w << 4) | n
        words.append(struct.pack("<I", w))
    return b"".join(words)


def main():
    put("camera_yaml", "kinect_frame.yaml", (ROOT / "test/data/kinect_frame/camera_info.yaml").read_text())
    for scene in sorted((ROOT / "config/scenes").glob("*.yaml")):
        put("scene_yaml", scene.name, scene.read_text())
    points = json.dumps({"points": [[0, 0], [1, 0.5], [1, 0.5], [2, 1]]})
    put("json_io", "points.json", b"\0" + points.encode())
    for planning in sorted((ROOT / "test/data/planning").glob("*.json")):
        doc = json.loads(planning.read_text())
        if "polygons" in doc:
            put("json_io", "polygons_" + planning.name, b"\1" + json.dumps({"polygons": doc["polygons"]}).encode())
    values = [0, 500, 501, 0, 0, 3000]
    header16 = struct.pack("<iff", 0, 0.0, 0.0)
    header32 = struct.pack("<iff", 0, 100.0 * 0.5, -0.5)  # quant_a, quant_b as the reference publisher picks
    put("compressed_depth", "png16", b"\0" + header16 + png16(3, 2, values))
    put("compressed_depth", "rvl16", b"\1" + header16 + struct.pack("<II", 3, 2) + rvl(values))
    put("compressed_depth", "png32", b"\2" + header32 + png16(3, 2, values))
    put("compressed_depth", "rvl32", b"\3" + header32 + struct.pack("<II", 3, 2) + rvl(values))
    put("compressed_depth", "rvl_stream", b"\xff" + rvl(values))
    for target in ("depth_projection", "clustering", "hull", "polygonizer", "planners"):
        put(target, "zeros", bytes(64))
        put(target, "ramp", bytes(range(256)))


if __name__ == "__main__":
    main()
