#!/usr/bin/env bash
# Installs the Debian packages the build and the tests need, only those missing,
# so `make demo` / `make test` work on a fresh machine and cost nothing on a ready one.
set -euo pipefail
pkgs=(cmake ninja-build g++ gcc make pkg-config
      libeigen3-dev libsuitesparse-dev libceres-dev libgtest-dev
      libcli11-dev nlohmann-json3-dev libtomlplusplus-dev
      gcc-arm-none-eabi libnewlib-arm-none-eabi
      python3-matplotlib valgrind
      parallel slurm-wlm munge)   # rtigen-campaign: GNU parallel, a local Slurm cluster
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "install-deps: installing ${missing[*]}"
sudo=""
[ "$(id -u)" -ne 0 ] && sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
