#!/usr/bin/env bash
# Regenerates tests/golden/*.png with Mesa's llvmpipe through the gl-oracle (an independent
# implementation of the same equation), so that the golden test compares ilumina against it.
#   bash scripts/make_goldens.sh [path/to/gl-oracle]     (default: ../shared/tools/gl-oracle)
# Needs the oracle installed (its setup.sh). The list of goldens is tests/golden/list.txt.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
ORACLE="${1:-../shared/tools/gl-oracle}"
cargo build -q -p examples --bin oracle_scene
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
while read -r name scene shading flat size specular mode; do
    [[ -z "$name" || "$name" == \#* ]] && continue
    # mode: glsl (default, the equation per vertex or pixel) or fixed (OpenGL's own
    # fixed-function lighting: GL_EMISSION, GL_LIGHT_MODEL_TWO_SIDE, GL_LIGHT_MODEL_LOCAL_VIEWER).
    args=(--shading "$shading" --flat-source "$flat" --size "$size" --mode "${mode:-glsl}")
    ./target/debug/oracle_scene "$scene" -o "$work/$name.json" "${args[@]}"
    if [[ "$specular" == "blinn-phong" ]]; then
        python3 - "$work/$name.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); s["specular"] = "blinn"; json.dump(s, open(sys.argv[1], "w"))
PY
    fi
    python3 "$ORACLE/oracle.py" "$work/$name.json" -o "tests/golden/$name.png"
    echo "tests/golden/$name.png"
done < tests/golden/list.txt
