#!/usr/bin/env bash
# Quick-start command 2: install, build and run the test suite (CTest, label 'validate'
# excluded; run `ctest --preset validate` for the long comparisons with the paper).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh release
ctest --preset release "$@"
