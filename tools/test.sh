#!/usr/bin/env bash
# Quick start, part 2: install what is missing, build everything, run every test.
# Exits non-zero if any test fails.
#
#   tools/test.sh                              Release build in build/, every test
#   tools/test.sh --sanitize address,undefined ASan + UBSan build (clang-14) in build-asan/, every test
#   tools/test.sh --sanitize thread            TSan build (clang-14) in build-tsan/, the threaded tests
set -euo pipefail
cd "$(dirname "$0")/.."

sanitize=""
if [ "${1:-}" = "--sanitize" ]; then
  sanitize="${2:?--sanitize needs address,undefined or thread}"
  case "$sanitize" in
    address,undefined|undefined,address|address|undefined) build=build-asan ;;
    thread) build=build-tsan ;;
    *) echo "tools/test.sh: --sanitize $sanitize: give address,undefined or thread" >&2; exit 2 ;;
  esac
elif [ $# -gt 0 ]; then
  echo "tools/test.sh: unknown option $1 (see the comment at the top)" >&2; exit 2
fi

tools/setup.sh
# A new build folder gets Ninja (its .ninja_log times every file); an existing one keeps the
# generator it was made with.
generator() { [ -f "$1/CMakeCache.txt" ] || echo "-GNinja"; }
if [ -z "$sanitize" ]; then
  cmake -S . -B build $(generator build) -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=ON >/dev/null
  cmake --build build -j"$(nproc)"
  cd build
  ctest --output-on-failure -j"$(nproc)"
  exit
fi

# Optimized (ASan -O1, TSan -O2: CMakeLists.txt) with debug lines, so the sanitized suites stay
# within CI's time; clang, which builds the sanitized kernels several times faster than g++.
# The ASan build is the one tools/fuzz.sh fuzzes with (ZETA_FUZZ: the harnesses and coverage),
# so CI builds it once.
fuzz=OFF
[ "$build" = build-asan ] && fuzz=ON
CC=clang-14 CXX=clang++-14 cmake -S . -B "$build" $(generator "$build") -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBUILD_TESTING=ON \
  -DZETA_SANITIZE="$sanitize" -DZETA_FUZZ="$fuzz" >/dev/null
targets=()
# TSan runs the threaded tests only: the fuzz replays and benchmarks are not built for it.
[ "$sanitize" = thread ] && targets=(--target zeta zeta_tests zeta_cli_tests)
cmake --build "$build" -j"$(nproc)" "${targets[@]}"
cd "$build"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=1"
export LSAN_OPTIONS="suppressions=$PWD/../tools/lsan.supp"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# die_after_fork=0: the sandboxed reader's children start TBB's threads; they are forked
# from a process whose only other thread is TSan's own (see src/vdb/sandboxed_read.h).
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:die_after_fork=0:suppressions=$PWD/../tools/tsan.supp"
if [ "$sanitize" = thread ]; then
  # The tests whose renders run on several threads: determinism, the API's progress and
  # cancellation, the shadow caches filled and the shadow maps swept by all threads, sequences.
  ctest --output-on-failure -j"$(nproc)" -R 'Determinism|RenderApi|Sequence|Effects|LeafBricks|VdbRenderModel|Crop|ShadowMap.IsTheSame'
else
  ctest --output-on-failure -j"$(nproc)"
fi
