#!/usr/bin/env bash
# The test command of README.md: installs what the tests need (scripts/setup.sh), then runs
# every unit, integration and doc test of the workspace.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/setup.sh
cargo test -j2 --workspace
