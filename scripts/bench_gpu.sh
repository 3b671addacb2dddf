#!/usr/bin/env bash
# GPU (wgpu; lavapipe where there is no GPU) against the CPU renderer in the same run, and
# specialised pipelines against one generic pipeline. `render --bench N`: N frames after a
# warm-up; the GPU frame includes the draw and the read-back of the float framebuffer.
#   bash scripts/bench_gpu.sh [frames] [WIDTHxHEIGHT]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
FRAMES="${1:-20}"
SIZE="${2:-1920x1080}"
cargo build -q --release -p examples --bin render
median() { sed -E 's/.*median=([0-9.]+).*/\1/'; }
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
./target/release/render examples/scenes/bench/sphere.toml --backend gpu --bench 1 --size 8x8 2>/dev/null >/dev/null \
    || { echo "no GPU adapter"; exit 1; }
echo
echo "| scene ($SIZE, phong) | cpu ms | gpu ms | gpu generic pipeline ms | cpu / gpu | generic / specialised |"
echo "|---|---|---|---|---|---|"
for scene in sphere bunny sphere_8_lights; do
    file="examples/scenes/bench/$scene.toml"
    cpu=$(./target/release/render "$file" --size "$SIZE" --bench "$FRAMES" | median)
    gpu=$(./target/release/render "$file" --size "$SIZE" --bench "$FRAMES" --backend gpu 2>/dev/null | median)
    generic=$(./target/release/render "$file" --size "$SIZE" --bench "$FRAMES" --backend gpu --gpu-generic 2>/dev/null | median)
    echo "| $scene | $cpu | $gpu | $generic | $(python3 -c "print(f'{$cpu/$gpu:.2f}')") | $(python3 -c "print(f'{$generic/$gpu:.2f}')") |"
done
