#!/usr/bin/env bash
# Installs the Debian 12 packages zeta needs to build (ninja-build: tools/test.sh's generator,
# whose .ninja_log says what each file cost), test, benchmark (time: GNU time's -v for
# peak memory; libbenchmark-dev: Google Benchmark) and compare with vdb_render; the Python
# module (pybind11-dev; libboost-python-dev to take python3-openvdb's grids; pytest) and the
# farm recipe's GNU parallel; clang-14 with its sanitizer and libFuzzer runtimes for
# tools/test.sh --sanitize and tools/fuzz.sh.
# Quiet and quick when everything is already present; uses apt-get otherwise.
set -euo pipefail

packages=(
  cmake g++ make ninja-build pkg-config
  libopenvdb-dev libboost-dev libboost-iostreams-dev
  libopenexr-dev libimath-dev libtbb-dev
  googletest libgtest-dev
  libpng-dev libcli11-dev nlohmann-json3-dev
  libopenvdb-tools
  python3-matplotlib
  time libbenchmark-dev
  pybind11-dev libboost-python-dev python3-dev python3-openvdb python3-numpy python3-pytest
  parallel
  clang-14 libclang-rt-14-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "setup: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done"
