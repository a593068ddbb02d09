#!/usr/bin/env bash
# Quick start, part 1: install what is missing, build, render the bundled smoke plume.
# Writes out/demo.exr (float RGBA) and out/demo.png (8-bit sRGB preview).
set -euo pipefail
cd "$(dirname "$0")/.."

tools/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target zeta >/dev/null

mkdir -p out
start=$(date +%s%N)
build/zeta render assets/smoke1.vdb -o out/demo.exr --png out/demo.png --stats
ms=$(( ($(date +%s%N) - start) / 1000000 ))
echo "demo: rendered assets/smoke1.vdb to $(pwd)/out/demo.exr and $(pwd)/out/demo.png in ${ms} ms (wall, load included)"
