#!/usr/bin/env python3
"""Time to picture: start to PNG at 1920×1080 of `render MODEL -o OUT.png` against Debian's f3d
(`f3d --output OUT.png`, VTK on Mesa's llvmpipe under a private Xvfb), on six models: the
project's Stanford bunny (69k triangles) and spot (textured) OBJs, its CornellBox glTF, and three
written here: a 65k-triangle OBJ sphere with normals, a glTF plane with 4096² base-colour, normal
and metal-roughness PNGs, and a 1M-triangle OBJ sphere with uvs and no normals (ilumina computes
them). Runs alternate (ilumina given the model, f3d, ilumina given the scene file `render
--write-scene` wrote for it, the baseline where given); each cell is the median.

    python3 scripts/time_to_picture.py [--render BIN] [--baseline BIN] [--runs N] > table.md

Needs a release build of `render` (`cargo build --release -p examples --bin render`), and the
`f3d` and `xvfb` packages (`apt-get install f3d xvfb`). `--baseline` adds a column for another
`render` binary (an earlier commit's), and the ratio of the two.
"""

import argparse
import math
import os
import random
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def sphere_obj(path, segments, normals=True, uvs=False):
    """A UV sphere of radius 1 (`segments` around, half as many rings): its triangle count."""
    rings = segments // 2
    with open(path, "w") as out:
        for j in range(rings + 1):
            theta = math.pi * j / rings
            for i in range(segments + 1):
                phi = 2 * math.pi * i / segments
                x, y, z = math.sin(theta) * math.cos(phi), math.cos(theta), math.sin(theta) * math.sin(phi)
                out.write(f"v {x:.9f} {y:.9f} {z:.9f}\n")
                if normals:
                    out.write(f"vn {x:.7f} {y:.7f} {z:.7f}\n")
                if uvs:
                    out.write(f"vt {i / segments:.7f} {1 - j / rings:.7f}\n")
        form = "{0}//{0}" if normals and not uvs else "{0}/{0}" if uvs and not normals else "{0}/{0}/{0}" if uvs else "{0}"
        triangles = 0
        for j in range(rings):
            for i in range(segments):
                a = j * (segments + 1) + i + 1
                b, c, d = a + 1, a + segments + 2, a + segments + 1
                corners = []
                if j > 0:
                    corners.append((a, c, b))
                if j < rings - 1:
                    corners.append((a, d, c))
                for t in corners:
                    out.write("f " + " ".join(form.format(k) for k in t) + "\n")
                    triangles += 1
    return triangles


def png(path, side, seed):
    """A `side`² RGB PNG of blocky noise (each byte four times: deflate packs it about 3:1, as a
    photograph, and it takes seconds to write with the standard library alone)."""
    rng = random.Random(seed)
    rows = [b"".join(bytes([c]) * 4 for c in rng.randbytes(side * 3 // 4)) for _ in range(61)]
    raw = b"".join(b"\0" + rows[y % len(rows)] for y in range(side))
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    with open(path, "wb") as out:
        out.write(b"\x89PNG\r\n\x1a\n")
        out.write(chunk(b"IHDR", struct.pack(">IIBBBBB", side, side, 8, 2, 0, 0, 0)))
        out.write(chunk(b"IDAT", zlib.compress(raw, 6)))
        out.write(chunk(b"IEND", b""))


def textured_plane_gltf(folder, side, grid):
    """A `grid`×`grid`-quad plane with base-colour, normal and metal-roughness PNGs of `side`²."""
    import json
    positions, uvs, indices = bytearray(), bytearray(), bytearray()
    for j in range(grid + 1):
        for i in range(grid + 1):
            u, v = i / grid, j / grid
            positions += struct.pack("<3f", u * 2 - 1, 0.0, v * 2 - 1)
            uvs += struct.pack("<2f", u, v)
    for j in range(grid):
        for i in range(grid):
            a = j * (grid + 1) + i
            indices += struct.pack("<6I", a, a + grid + 1, a + 1, a + 1, a + grid + 1, a + grid + 2)
    normals = struct.pack("<3f", 0.0, 1.0, 0.0) * ((grid + 1) ** 2)
    data = bytes(positions + normals + uvs + indices)
    with open(os.path.join(folder, "plane.bin"), "wb") as out:
        out.write(data)
    views, offset = [], 0
    for part in (positions, normals, uvs, indices):
        views.append({"buffer": 0, "byteOffset": offset, "byteLength": len(part)})
        offset += len(part)
    count = (grid + 1) ** 2
    low, high = [-1.0, 0.0, -1.0], [1.0, 0.0, 1.0]
    for k, name in enumerate(["base.png", "normal.png", "metal_roughness.png"]):
        png(os.path.join(folder, name), side, k)
    document = {
        "asset": {"version": "2.0"},
        "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "buffers": [{"uri": "plane.bin", "byteLength": len(data)}],
        "bufferViews": views,
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": count, "type": "VEC3", "min": low, "max": high},
            {"bufferView": 1, "componentType": 5126, "count": count, "type": "VEC3"},
            {"bufferView": 2, "componentType": 5126, "count": count, "type": "VEC2"},
            {"bufferView": 3, "componentType": 5125, "count": grid * grid * 6, "type": "SCALAR"},
        ],
        "images": [{"uri": "base.png"}, {"uri": "normal.png"}, {"uri": "metal_roughness.png"}],
        "textures": [{"source": 0}, {"source": 1}, {"source": 2}],
        "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0},
                                                "metallicRoughnessTexture": {"index": 2}},
                       "normalTexture": {"index": 1}}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2},
                                    "indices": 3, "material": 0}]}],
    }
    path = os.path.join(folder, "plane.gltf")
    with open(path, "w") as out:
        json.dump(document, out)
    return path, grid * grid * 2


def seconds(command, env=None):
    start = time.perf_counter()
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    return time.perf_counter() - start


def median(values):
    values = sorted(values)
    return values[len(values) // 2]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--render", default=os.path.join(ROOT, "target", "release", "render"))
    parser.add_argument("--baseline", help="another render binary, for a before/after column")
    parser.add_argument("--runs", type=int, default=5)
    args = parser.parse_args()
    for tool in ("f3d", "Xvfb"):
        if shutil.which(tool) is None:
            sys.exit(f"{tool} is not installed (apt-get install f3d xvfb)")
    work = tempfile.mkdtemp(prefix="time_to_picture_")
    display = ":%d" % (90 + os.getpid() % 9)
    xvfb = subprocess.Popen(["Xvfb", display, "-screen", "0", "1920x1080x24"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(1.5)
    env = dict(os.environ, DISPLAY=display)
    try:
        assets = os.path.join(ROOT, "tests", "assets")
        models = [
            ("Stanford bunny OBJ", os.path.join(assets, "obj", "stanford-bunny", "stanford-bunny.obj"), "69,451"),
            ("spot OBJ, textured", os.path.join(assets, "obj", "spot", "spot_triangulated.obj"), "5,856"),
            ("CornellBox glTF", os.path.join(assets, "gltf", "CornellBox", "CornellBox.glb"), "36"),
        ]
        sphere = os.path.join(work, "sphere65k.obj")
        models.append(("sphere OBJ with normals", sphere, f"{sphere_obj(sphere, 256):,}"))
        plane, triangles = textured_plane_gltf(work, 4096, 100)
        models.append(("plane glTF, three 4096² PNGs", plane, f"{triangles:,}"))
        big = os.path.join(work, "sphere1m.obj")
        models.append(("sphere OBJ with uvs, no normals", big, f"{sphere_obj(big, 1000, normals=False, uvs=True):,}"))
        header = "| model | triangles | file MB | ilumina s | f3d s | f3d / ilumina | in a scene file s |"
        rule = "|---|---|---|---|---|---|---|"
        if args.baseline:
            header += " baseline s | baseline / ilumina |"
            rule += "---|---|"
        print(header)
        print(rule, flush=True)
        out = os.path.join(work, "out.png")
        for k, (name, path, triangles) in enumerate(models):
            ours, theirs, scened, before = [], [], [], []
            scene = os.path.join(work, f"scene{k}.toml")
            subprocess.run([args.render, path, "--size", "1920x1080", "--write-scene", scene, "-o", out],
                           check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            for _ in range(args.runs):
                ours.append(seconds([args.render, path, "--size", "1920x1080", "-o", out]))
                theirs.append(seconds(["f3d", "--output", out, "--resolution", "1920,1080", path], env))
                scened.append(seconds([args.render, scene, "-o", out]))
                if args.baseline:
                    before.append(seconds([args.baseline, path, "--size", "1920x1080", "-o", out]))
            size = os.path.getsize(path) / 1e6
            row = (f"| {name} | {triangles} | {size:.1f} | {median(ours):.3f} | {median(theirs):.3f} | "
                   f"{median(theirs) / median(ours):.1f}× | {median(scened):.3f} |")
            if args.baseline:
                row += f" {median(before):.3f} | {median(before) / median(ours):.2f}× |"
            print(row, flush=True)
    finally:
        xvfb.terminate()
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
