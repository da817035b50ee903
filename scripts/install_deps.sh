#!/usr/bin/env bash
# Install granular's build and test dependencies from Debian's packages (Debian 12).
# Usage: sudo scripts/install_deps.sh [--with-lammps]
#   --with-lammps  also install LAMMPS (the reference code for cross-checks and benchmarks)
set -euo pipefail
pkgs=(build-essential cmake pkg-config
      libeigen3-dev libboost-dev libfftw3-dev libcairo2-dev
      catch2 libbenchmark-dev libcli11-dev nlohmann-json3-dev
      python3 python3-numpy python3-matplotlib
      python3-pandas python3-pytest python3-yaml
      snakemake slurm-wlm munge)
[[ "${1:-}" == "--with-lammps" ]] && pkgs+=(lammps)
missing=()
for p in "${pkgs[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if ((${#missing[@]})); then
  SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO=sudo
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
echo "granular dependencies installed"
