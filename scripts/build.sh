#!/usr/bin/env bash
# Installs the dependencies (idempotent) and builds granshear with the given preset
# (default: release).  The binary is build/<preset>/src/granshear.
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${1:-release}
bash scripts/install-deps.sh
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset" -j "$(nproc)"
