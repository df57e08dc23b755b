#!/usr/bin/env bash
# Installs the Debian 12 packages sipdem needs to build, test and run.
# Idempotent: packages already present are left alone. Run as root (or with sudo).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config   # compiler and build system
  libtomlplusplus-dev   # case files (TOML) with line numbers for error messages
  libcli11-dev          # command-line parsing
  libfmt-dev            # formatting of messages and CSV rows
  nlohmann-json3-dev    # summary.json writing, and reading it back in tests
  libgtest-dev libgmock-dev   # unit, physics and end-to-end tests
  libbenchmark-dev      # micro-benchmarks in bench/
  python3-matplotlib python3-numpy   # study plots (scripts/study_plots.py, run by `sipdem study`)
  libopenmpi-dev openmpi-bin         # optional: `mpirun -np K sipdem study` spreads cases over ranks
  libcairo2-dev         # snapshots/*.png and field heat maps (run, render)
  libpng-dev            # their PNG encoding (cairo draws, libpng writes at a fast zlib level)
  zlib1g-dev            # zlib-compressed binary data in the VTK frames
  ffmpeg                # render --movie: MP4 and GIF from the snapshots; ffprobe in tests
  python3-vtk9          # tests read our .vtp/.vti back with VTK's own readers
  pybind11-dev python3-dev   # the Python module sipdem (python/): pybind11 binding, Python headers
  python3-pytest        # its tests (tests/python/, run by CTest)
  python3-venv python3-pip python3-setuptools python3-wheel  # `pip install --no-build-isolation .` into a venv
  ccache                # CI: the pip build of the module reuses the objects of the CMake build
  clang libclang-rt-14-dev libomp-dev  # the `asan` preset: ASan+UBSan unit tests and libFuzzer (scripts/fuzz.sh)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
