#!/bin/sh
# Installs everything the toolkit needs from Debian's packages (Debian 12 "bookworm").
# Run as root, or as a user with sudo. Nothing else is downloaded, at install or build time.
# OpenMPI (libopenmpi-dev openmpi-bin) is optional: it builds the MPI backend of the sweeps
# (DESIGN_WITH_MPI) and its tests; without it everything runs on threads.
set -eu
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends \
  g++ cmake ninja-build pkg-config git \
  libeigen3-dev \
  libnlopt-dev libnlopt-cxx-dev \
  coinor-libipopt-dev \
  libsuitesparse-dev \
  libslicot-dev \
  nlohmann-json3-dev libtomlplusplus-dev libcli11-dev \
  libgtest-dev libgmock-dev libbenchmark-dev \
  python3-matplotlib python3-numpy \
  python3-dev python3-pybind11 pybind11-dev \
  libopenmpi-dev openmpi-bin \
  libboost-dev \
  >/dev/null
echo "install-deps: done"
