#!/usr/bin/env bash
# The dependency rules the README states: each library crate can be taken alone without
# pulling in what it does not need. Checks the normal (non-dev) dependency tree of each.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
failed=0
check() {
    local package=$1; shift
    local tree
    tree=$(cargo tree -q -p "$package" -e normal --prefix none --offline 2>/dev/null || cargo tree -q -p "$package" -e normal --prefix none)
    for forbidden in "$@"; do
        if grep -q "^$forbidden v" <<<"$tree"; then
            echo "dependency rule broken: $package depends on $forbidden" >&2
            failed=1
        fi
    done
    echo "$package: none of $*"
}
check ilumina-lighting-math wgpu rayon image tobj gltf
check ilumina-mesh wgpu rayon
check ilumina-scene wgpu rayon
check ilumina-shading-cpu wgpu naga
check ilumina-shading-gpu ilumina-shading-cpu rayon
exit $failed
