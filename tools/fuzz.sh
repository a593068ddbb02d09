#!/usr/bin/env bash
# Run libFuzzer harnesses for a while:
#
#   tools/fuzz.sh TARGET[,TARGET...] SECONDS [SEED]   TARGET: vdb_render, scene_file or cli_options
#
# SEED fixes libFuzzer's random seed (CI passes one, so a run there is repeatable).
#
# Builds build-asan/ with clang-14 (-DZETA_FUZZ=ON: coverage, ASan, UBSan; configured as
# tools/test.sh --sanitize address,undefined configures it, so CI builds once), seeds each
# corpus (fuzz/corpus/TARGET, kept between runs) from ../shared/assets/real and the
# repository's assets, and fuzzes each harness for SECONDS on one core, as many side by side
# as there are cores (each one's output goes to build-asan/fuzz/TARGET.log and is printed when
# it ends). A crash leaves fuzz/crashes/TARGET/crash-* and exits non-zero; move it to
# fuzz/findings/TARGET/ (ctest's FuzzReplay.TARGET replays every file there, and
# tests/cli/fuzz_regression_test.cpp runs the CLI on the .vdb ones) and fix it.
set -euo pipefail
cd "$(dirname "$0")/.."
usage="usage: tools/fuzz.sh vdb_render|scene_file|cli_options[,...] SECONDS [SEED]"
IFS=, read -r -a targets <<< "${1:?$usage}"
seconds="${2:?$usage}"
seed="${3:-0}"  # 0: libFuzzer draws one
case "$seconds" in ''|*[!0-9]*) echo "tools/fuzz.sh: SECONDS must be a whole number, not $seconds" >&2; exit 2 ;; esac
for target in "${targets[@]}"; do
  case "$target" in vdb_render|scene_file|cli_options) ;; *) echo "tools/fuzz.sh: unknown target $target" >&2; exit 2 ;; esac
done

tools/setup.sh
generator=(); [ -f build-asan/CMakeCache.txt ] || generator=(-GNinja)
CC=clang-14 CXX=clang++-14 cmake -S . -B build-asan "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBUILD_TESTING=ON \
  -DZETA_SANITIZE=address,undefined -DZETA_FUZZ=ON >/dev/null
cmake --build build-asan -j"$(nproc)" --target "${targets[@]/#/fuzz_}"

# One harness: its corpus seeded, then SECONDS of fuzzing.
fuzz() {
  local target=$1
  local corpus="fuzz/corpus/$target" crashes="fuzz/crashes/$target"
  mkdir -p "$corpus" "$crashes"
  # Seeds: small real files whole, the others' first 64 KiB (header, metadata, first nodes).
  case "$target" in
    vdb_render)
      for f in ../shared/assets/real/*.vdb assets/*.vdb; do
        [ -f "$f" ] || continue
        head -c 65536 "$f" > "$corpus/seed-$(basename "$f")"
      done ;;
    scene_file)
      cp -f assets/scenes/*.json fuzz/seeds/scene_file/* "$corpus/" ;;
    cli_options)
      cp -f fuzz/seeds/cli_options/* "$corpus/" ;;
  esac
  # Every earlier finding too, so a run starts where an old crash or hang was.
  if compgen -G "fuzz/findings/$target/*" >/dev/null; then cp -f fuzz/findings/"$target"/* "$corpus/"; fi

  # Why no leak check for vdb_render: OpenVDB 10's readTopology leaks the nodes it has read
  # when a damaged stream throws part-way (RootNode.h:2449, InternalNode.h:2255); the leak is
  # the library's, on a file zeta refuses, and would stop every run at its first such input.
  # Why a malloc limit of 1 TiB for it: bloscFromStream allocates the chunk size a damaged file
  # claims before reading it. In zeta's sandboxed first read (a forked child) that allocation
  # fails and the parent refuses the file (exit 2), but libFuzzer's malloc hook, inherited by
  # the child, would call the attempt a crash. The RSS limit still bounds the memory used.
  local leaks=1 malloc_limit=4096
  [ "$target" = vdb_render ] && leaks=0 malloc_limit=1048576
  ASAN_OPTIONS="detect_leaks=$leaks:abort_on_error=1" UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
    "build-asan/fuzz/fuzz_$target" "$corpus" -max_total_time="$seconds" -rss_limit_mb=4096 -malloc_limit_mb="$malloc_limit" -timeout=10 \
    -max_len=1048576 -seed="$seed" -artifact_prefix="$crashes/" -print_final_stats=1
}

# The harnesses side by side, one a core; each one's log printed as it ends.
status=0
running=()
finish() {
  local pid=$1 target=$2 rc=0
  wait "$pid" || rc=$?
  sed "s/^/fuzz $target: /" "build-asan/fuzz/$target.log"
  echo "fuzz $target: exit $rc"
  [ "$rc" -eq 0 ] || status=1
}
for target in "${targets[@]}"; do
  if [ "${#running[@]}" -ge "$(nproc)" ]; then
    finish ${running[0]}
    running=("${running[@]:1}")
  fi
  fuzz "$target" > "build-asan/fuzz/$target.log" 2>&1 &
  running+=("$! $target")
done
for job in "${running[@]}"; do finish $job; done
exit "$status"
