#!/usr/bin/env bash
# Install granular's build and test dependencies from Debian's packages (Debian 12).
# Usage: sudo scripts/install_deps.sh [--with-lammps]
#   --with-lammps  also install LAMMPS (the reference code for cross-checks and benchmarks)
# Prints one line per step and what it installed; apt's full output goes to the log file
# (GRANULAR_DEPS_LOG, default /tmp/granular_install_deps.log), and its tail is shown if apt fails.
set -euo pipefail
pkgs=(build-essential cmake pkg-config
      libeigen3-dev libboost-dev libfftw3-dev libcairo2-dev
      catch2 libbenchmark-dev libcli11-dev nlohmann-json3-dev
      python3 python3-dev python3-numpy python3-matplotlib python3-pandas python3-scipy python3-pytest python3-yaml
      pybind11-dev python3-pybind11
      snakemake slurm-wlm munge)
[[ "${1:-}" == "--with-lammps" ]] && pkgs+=(lammps)
log=${GRANULAR_DEPS_LOG:-/tmp/granular_install_deps.log}
missing=()
for p in "${pkgs[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if ((${#missing[@]} == 0)); then
  echo "granular dependencies: all ${#pkgs[@]} Debian packages already installed"
  exit 0
fi
SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO=sudo
export DEBIAN_FRONTEND=noninteractive
: > "$log"
apt_step() { # what, apt-get arguments...: runs quietly into the log; on failure shows its tail
  local what=$1; shift
  echo "granular dependencies: $what ..."
  if ! $SUDO apt-get "$@" >> "$log" 2>&1; then
    echo "granular dependencies: apt-get $1 failed; the last lines of $log:" >&2
    tail -n 20 "$log" >&2
    exit 1
  fi
}
before=$(dpkg-query -W -f='${binary:Package}\n' | wc -l)
apt_step "updating the package lists" update
apt_step "installing ${#missing[*]} packages: ${missing[*]}" install -y --no-install-recommends "${missing[@]}"
after=$(dpkg-query -W -f='${binary:Package}\n' | wc -l)
echo "granular dependencies installed: ${missing[*]} ($((after - before)) Debian packages with what they need); full apt log: $log"
