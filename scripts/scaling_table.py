#!/usr/bin/env python3
"""The scaling table: time per frame of ilumina's CPU renderer and of Mesa's llvmpipe (through
the gl-oracle), their ratio, and ilumina's peak memory, as triangles grow (1k to 4M), pixels
grow (0.3 to 8.3 MP) and lights grow (1 to 32). Phong shading, one UV sphere written as an OBJ
file that both read, alternating runs, the better median of two rounds each.

    python3 scripts/scaling_table.py [--oracle DIR] [--frames N] [--quick] > table.md

Needs a release build of `render` (`cargo build --release -p examples --bin render`) and the
oracle's packages (its setup.sh). `--quick` stops the triangle row at 262k, for a look. Triangles: 960 to 4.2M (segments 32 to
2048); pixels and lights on the 65k-triangle sphere.
"""

import argparse
import json
import math
import os
import resource
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import time_to_picture  # noqa: E402 (the sphere writer, shared)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def sphere_obj(path, segments):
    """A UV sphere of radius 1 with `segments` around and `segments // 2` rings, exact normals."""
    return time_to_picture.sphere_obj(path, segments)


def lights(count):
    """`count` point lights on a ring in front of the sphere, dimmed so their sum stays near 1."""
    out = []
    for k in range(count):
        angle = 2 * math.pi * k / count
        out.append(([3 * math.cos(angle), 3 * math.sin(angle), 4.0], 0.9 / count**0.5))
    return out


def scene_toml(path, obj, size, light_list):
    width, height = size
    text = f'shading = "phong"\n[output]\nwidth = {width}\nheight = {height}\nbackground = [0.05, 0.05, 0.05]\n'
    text += "[camera]\neye = [0.0, 0.0, 3.2]\nfar = 20.0\n"
    text += '[[lights]]\ntype = "ambient"\ncolor = [0.2, 0.2, 0.2]\n'
    for position, strength in light_list:
        text += f'[[lights]]\ntype = "point"\nposition = {position}\ndiffuse = [{strength}, {strength}, {strength}]\n'
        text += f"specular = [{strength}, {strength}, {strength}]\nattenuation = [1.0, 0.0, 0.01]\n"
    text += f'[[objects]]\nmesh = "{obj}"\n[objects.material]\nambient = [0.2, 0.05, 0.05]\n'
    text += "diffuse = [0.8, 0.2, 0.2]\nspecular = [0.9, 0.9, 0.9]\nshininess = 60.0\n"
    with open(path, "w") as out:
        out.write(text)


def oracle_json(path, obj, size, light_list):
    width, height = size
    scene = {
        "mesh": {"obj": obj},
        "camera": {"eye": [0, 0, 3.2], "target": [0, 0, 0], "up": [0, 1, 0], "fov_deg": 45, "near": 0.1,
                   "far": 20.0, "width": width, "height": height},
        "material": {"Ka": [0.2, 0.05, 0.05], "Kd": [0.8, 0.2, 0.2], "Ks": [0.9, 0.9, 0.9], "shininess": 60},
        "lights": [{"type": "ambient", "La": [0.2, 0.2, 0.2]}]
        + [{"type": "point", "position": p, "Ld": [s] * 3, "Ls": [s] * 3, "kc": 1, "kl": 0, "kq": 0.01}
           for p, s in light_list],
        "background": [0.05, 0.05, 0.05],
        "shading": "phong",
        "mode": "glsl",
    }
    with open(path, "w") as out:
        json.dump(scene, out)


def llvmpipe_ms(oracle, scene, frames):
    """The oracle's median, or `None` where it cannot draw the scene (past its light limit)."""
    out = subprocess.run([sys.executable, os.path.join(oracle, "oracle.py"), scene, "--repeat", str(frames),
                          "--target", "rgba8"], capture_output=True, text=True)
    return json.loads(out.stdout)["median_ms"] if out.returncode == 0 else None


def ilumina_ms_and_peak(render, scene, frames):
    """The median frame time, and the peak resident memory (MiB) of the whole run."""
    child = f"import resource, subprocess, sys; r = subprocess.run(sys.argv[1:], capture_output=True, text=True, check=True); " \
            f"print(r.stdout.strip()); print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)"
    # A budget past the default 2 GiB: 4.2M triangles need about 2.5 GiB.
    out = subprocess.run([sys.executable, "-c", child, render, scene, "--bench", str(frames), "--memory-budget", "8192"],
                         capture_output=True, text=True, check=True).stdout.split("\n")
    median = float(out[0].split("median=")[1].split()[0])
    return median, int(out[1]) / 1024


def measure(row, label, obj, size, light_list, args, work):
    scene, oracle_scene = os.path.join(work, "scene.toml"), os.path.join(work, "scene.json")
    scene_toml(scene, obj, size, light_list)
    oracle_json(oracle_scene, obj, size, light_list)
    best_gl, best_il, peak = math.inf, math.inf, 0.0
    for _ in range(2):
        gl = llvmpipe_ms(args.oracle, oracle_scene, args.frames)
        best_gl = min(best_gl, gl if gl is not None else math.inf)
        il, memory = ilumina_ms_and_peak(args.render, scene, args.frames)
        best_il, peak = min(best_il, il), max(peak, memory)
    if math.isinf(best_gl):
        gl_text, ratio = "— (the oracle's limit)", "—"
    else:
        gl_text, ratio = f"{best_gl:.2f}", f"{best_gl / best_il:.2f}×"
    print(f"| {row} | {label} | {gl_text} | {best_il:.2f} | {ratio} | {peak:.0f} |", flush=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--oracle", default=os.path.join(ROOT, "..", "shared", "tools", "gl-oracle"))
    parser.add_argument("--render", default=os.path.join(ROOT, "target", "release", "render"))
    parser.add_argument("--frames", type=int, default=10)
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args()
    os.environ.setdefault("LP_NUM_THREADS", "2")
    with tempfile.TemporaryDirectory() as work:
        print(f"machine: {os.cpu_count()} cores; llvmpipe with LP_NUM_THREADS={os.environ['LP_NUM_THREADS']}; "
              f"ilumina `render --bench {args.frames}`, one thread a core; Phong, the better median of two rounds\n")
        print("| grows | case | llvmpipe ms | ilumina ms | ilumina fps / llvmpipe fps | ilumina peak MiB |")
        print("|---|---|---|---|---|---|")
        meshes = {}
        segments = [32, 64, 128, 256, 512] + ([] if args.quick else [1024, 2048])
        for s in segments:
            obj = os.path.join(work, f"sphere{s}.obj")
            meshes[s] = (obj, sphere_obj(obj, s))
        for s in segments:
            obj, triangles = meshes[s]
            measure("triangles", f"{triangles:,} (1920×1080, 1 light)", obj, (1920, 1080), lights(1), args, work)
        obj, triangles = meshes[256]
        for size in [(640, 480), (1280, 720), (1920, 1080), (2560, 1440), (3840, 2160)]:
            megapixels = size[0] * size[1] / 1e6
            measure("pixels", f"{size[0]}×{size[1]} ({megapixels:.1f} MP, {triangles:,} triangles, 1 light)",
                    obj, size, lights(1), args, work)
        for count in [1, 2, 4, 8, 16, 32]:
            measure("lights", f"{count} point (1920×1080, {triangles:,} triangles)", obj, (1920, 1080),
                    lights(count), args, work)


if __name__ == "__main__":
    main()
