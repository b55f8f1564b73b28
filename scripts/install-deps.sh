#!/usr/bin/env bash
# Installs the Debian packages the build and the tests need, only those missing,
# so `make demo` / `make test` work on a fresh machine and cost nothing on a ready one.
set -euo pipefail
pkgs=(cmake ninja-build g++ gcc make pkg-config ccache
      libeigen3-dev libsuitesparse-dev libceres-dev libgtest-dev
      libcli11-dev nlohmann-json3-dev libtomlplusplus-dev
      gcc-arm-none-eabi libnewlib-arm-none-eabi
      python3-matplotlib valgrind
      qemu-system-arm               # tests/embedded: the solvers on an emulated Cortex-M
      parallel slurm-wlm munge)     # rtigen-campaign: GNU parallel, a local Slurm cluster
# `install-deps.sh fuzz` (make fuzz): clang and its libFuzzer / sanitizer runtimes as well
if [ "${1:-}" = fuzz ]; then
  pkgs+=(clang libclang-rt-14-dev libomp-14-dev)  # libomp: the tests' OpenMP with clang
fi
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# Test-only Python: CasADi (with IPOPT) for the independent cross-checks of the whole OCP
# (tests/ocp_casadi), for the python3 that CMake finds first on PATH.
if ! python3 -c "import casadi" 2>/dev/null; then
  echo "install-deps: installing casadi (pip) for $(command -v python3)"
  python3 -m pip install --quiet casadi 2>/dev/null ||
    python3 -m pip install --quiet --break-system-packages casadi
fi
