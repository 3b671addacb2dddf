#!/usr/bin/env bash
# The test command of README.md: every unit, integration and doc test of the workspace.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
cargo test -j2 --workspace
