#!/usr/bin/env bash
# Installs what granshear needs, from Debian's packages.  Idempotent: packages already present
# are not reinstalled; apt-get runs only if one is missing.
#
#   install-deps.sh [main|all]   (default: all)
#
# main: what `scripts/main.sh` needs to build the binary and the Python module and to run
#   `granshear reproduce` (compilers and libraries, numpy and matplotlib for the figures, ffmpeg
#   for the paper run's movie; GoogleTest and Google Benchmark because the CMake configuration
#   of the one build directory looks for them; OpenMPI, so that `mpirun granshear dem` runs one
#   system on several ranks, docs/mpi.md).
# all: main and what the tests, fuzzing and the validate tier need besides: python3-pytest (the
#   module's tests); python3-vtk9 and python3-ase (the tests read the ParaView (.vtu/.pvd) and
#   OVITO (extended XYZ) snapshots with VTK's and ASE's own readers); chromium (the report's
#   movie played in a real headless browser); clang (fuzzing) and clang-format; slurm-wlm and
#   munge (the test of `granshear sweep --submit slurm` runs a real one-node cluster,
#   scripts/slurm-local.sh; granshear itself does not need them).
# python3-dev, pybind11-dev and python3-pybind11: the Python module
# `granshear` (docs/python.md).
set -euo pipefail
profile=${1:-all}
main_packages=(
  build-essential cmake ninja-build git pkg-config
  libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libfmt-dev
  libeigen3-dev libboost-dev libboost-math-dev libsundials-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-numpy python3-matplotlib
  python3-dev pybind11-dev python3-pybind11
  ffmpeg
  libopenmpi-dev openmpi-bin
)
test_packages=(
  python3-pytest python3-vtk9 python3-ase chromium
  clang clang-format
  slurm-wlm munge
)
case "$profile" in
  main) packages=("${main_packages[@]}") ;;
  all) packages=("${main_packages[@]}" "${test_packages[@]}") ;;
  *) echo "install-deps: unknown profile '$profile' (main or all)" >&2; exit 2 ;;
esac
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install-deps: installing ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
