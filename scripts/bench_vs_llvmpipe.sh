#!/usr/bin/env bash
# Runs Mesa's llvmpipe (through the gl-oracle) and ilumina's CPU renderer alternately on the
# same scenes (exported from the same TOML with oracle_scene), and prints the ratio table.
#   bash scripts/bench_vs_llvmpipe.sh [path/to/gl-oracle] [frames]
# llvmpipe: LP_NUM_THREADS=2, --target rgba8 (an 8-bit target, like ilumina's PNG output).
# ilumina: `render --bench N` (N frames after one warm-up, file I/O excluded), 2 threads.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
ORACLE="${1:-../shared/tools/gl-oracle}"
FRAMES="${2:-30}"
export LP_NUM_THREADS=2
# The oracle needs Mesa's OSMesa (libosmesa6): its setup.sh installs it on a fresh machine.
if ! dpkg -s libosmesa6 >/dev/null 2>&1; then
    bash "$ORACLE/setup.sh" >/dev/null || { echo "bench: $ORACLE/setup.sh failed (run it as root)" >&2; exit 1; }
fi
cargo build -q --release -p examples --bin render --bin oracle_scene
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs); load $(cut -d' ' -f1-3 /proc/loadavg)"
echo
echo "| scene | shading | size | llvmpipe ms | ilumina ms | ilumina fps / llvmpipe fps |"
echo "|---|---|---|---|---|---|"
for case in "sphere phong" "sphere gouraud" "sphere flat" "bunny phong" "bunny gouraud" \
    "sphere_8_lights phong" "spot_4_lights phong" "sphere phong 3840x2160" "bunny gouraud 3840x2160" \
    "bunny phong 3840x2160"; do
    set -- $case
    scene="examples/scenes/bench/$1.toml"
    size="${3:-1920x1080}"
    ./target/release/oracle_scene "$scene" -o "$work/$1_$2.json" --shading "$2" --size "$size"
    # Alternate: llvmpipe, ilumina, llvmpipe, ilumina; keep the better median of each.
    best_gl=""; best_il=""
    for round in 1 2; do
        gl=$(python3 "$ORACLE/oracle.py" "$work/$1_$2.json" --repeat "$FRAMES" --target rgba8 | python3 -c 'import json,sys; print(json.load(sys.stdin)["median_ms"])')
        il=$(./target/release/render "$scene" --shading "$2" --size "$size" --bench "$FRAMES" | sed -E 's/.*median=([0-9.]+).*/\1/')
        best_gl=$(python3 -c "print(min(float(x) for x in '$gl $best_gl'.split()))")
        best_il=$(python3 -c "print(min(float(x) for x in '$il $best_il'.split()))")
    done
    ratio=$(python3 -c "print(f'{$best_gl / $best_il:.2f}')")
    echo "| $1 | $2 | $size | $best_gl | $best_il | $ratio× |"
done
