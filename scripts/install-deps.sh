#!/usr/bin/env bash
# Installs the Debian 12 packages Frana needs to build, test and run, and only those that are
# missing. Quiet when everything is already there; safe to run any number of times.
set -euo pipefail

packages=(
  # toolchain
  g++ cmake ninja-build pkg-config make
  # numerics: Eigen, SuiteSparse (CHOLMOD) on OpenBLAS, hypre (BoomerAMG, built with MPI),
  # CGAL (+ GMP/MPFR) with TBB for parallel Delaunay
  libeigen3-dev libsuitesparse-dev libopenblas0-pthread libhypre-dev mpi-default-dev
  libcgal-dev libgmp-dev libmpfr-dev libtbb-dev
  # GIS, state and meshes
  libgdal-dev libproj-dev libhdf5-dev libvtk9-dev zlib1g-dev
  # small libraries: case files, CLI, formatting, JSON
  libtomlplusplus-dev libcli11-dev libfmt-dev nlohmann-json3-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # fuzzing (tests/fuzz): clang with libFuzzer and the sanitizer runtimes
  clang-14 libclang-rt-14-dev
  # plots of the verification cases against their references (PNG)
  gnuplot-nox
  # the historical cases' terrain generators (cases/*/make_terrain.py) and the checks of
  # their outputs: Python's standard library, GDAL's and HDF5's command-line tools
  python3 gdal-bin hdf5-tools
)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null || true)
  [ "$status" = "installed" ] || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "install-deps: installing ${missing[*]}"
if [ "$(id -u)" -eq 0 ]; then
  sudo=()
elif command -v sudo >/dev/null 2>&1; then
  sudo=(sudo)
else
  echo "install-deps: not root and no sudo; run as root: apt-get install ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
