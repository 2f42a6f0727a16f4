#!/usr/bin/env bash
# Installs the Debian packages rstep needs to build, test and draw its plots, if missing.
# Debian bookworm; run as root (or with sudo available).
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev          # core: linear algebra (the only dependency of the core library)
  googletest libgtest-dev libgmock-dev  # tests
  libbenchmark-dev       # benchmarks
  libcli11-dev           # the rstep command line
  libyaml-cpp-dev        # rstep_config: YAML robot descriptions
  gnuplot-nox            # PNG plots of the experiments
  coinor-libipopt-dev    # tests/mpc: Ipopt cross-checks the MPC's QP solver
  libmujoco-dev          # rstep_mujoco: the simulated Nao (MuJoCo 2.2.2)
  libglfw3-dev xvfb xauth ffmpeg  # rstep_mujoco: off-screen video (GLFW under Xvfb, encoding)
  libopenmpi-dev openmpi-bin      # experiment campaigns over MPI ranks (mpirun)
  python3-dev python3-pybind11 python3-numpy  # the Python module rstep (python/)
  python3-pytest python3-matplotlib           # its tests and examples (tests/python, examples/python)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps: run as root (missing: ${missing[*]})" >&2; exit 1; }
  sudo="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q
$sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
