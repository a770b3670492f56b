#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine for cmaps and builds it into build/.
# Idempotent: installs only the Debian packages that are missing (as root, or via sudo),
# then configures and builds. Usage: bash setup.sh [--product] [extra cmake args...]
# --product builds only the three programs (build/bin/cmaps, cmaps-server, cmaps-load),
# not the tests and benchmarks: about half the compile work on a fresh machine
# (docs/RESULTS.md, "Quick start"). A later `bash setup.sh` builds the rest and reuses
# what is built.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"
targets=()
if [[ ${1:-} == --product ]]; then
  targets=(--target cmaps cmaps-server cmaps-load)
  shift
fi

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libabsl-dev libopenmesh-dev libspectra-dev
  libgrpc++-dev libprotobuf-dev protobuf-compiler protobuf-compiler-grpc
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-grpcio python3-grpc-tools python3-protobuf
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  sudo_cmd=()
  [[ $(id -u) -eq 0 ]] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

jobs=$(nproc 2>/dev/null || echo 2)
# Ninja for a new build directory: it keeps both cores busy across libraries, where
# make waits for each library to finish (docs/RESULTS.md, "Quick start"). A build
# directory made earlier keeps its generator (CMake refuses to switch).
generator=()
[[ -f build/CMakeCache.txt ]] || generator=(-G Ninja)
cmake -S . -B build "${generator[@]}" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build build -j"${jobs}" "${targets[@]}"
