#!/usr/bin/env bash
# Benchmarks (not tests): zeta side by side with OpenVDB's vdb_render, and zeta's own paths.
#
#   tools/bench.sh [RUNS]       RUNS >= 1 runs of every case (default 5); writes bench/results.md
#
# Every group of cases runs alternately, A B A B ..., RUNS times, under /usr/bin/time -v. For
# each case it reports the median render phase (vdb_render -v: "ray-tracing ... completed in X
# sec"; zeta --stats: setup + integrate), the median wall time of the whole command, the median
# of the per-pair ratios against its reference, primary samples per second per core, and the
# peak RSS. Every image is compared (zeta diff --tolerance 1e-3) before its time counts; a
# disagreement is printed loudly, the row is FAILED and the script exits 1 at the end.
#
# Sections (scenes from ../shared/assets/real/):
#   read         zeta info against vdb_print -l (smoke1.vdb; the large cloud in its section)
#   vdb_render   vdb_render against zeta --model vdb_render (exact shadows, and the shadow
#                cache, whose error against exact shadows is reported): smoke1.vdb 640x480,
#                usd_density_heat.vdb (n/a: its voxels are not cubes, which vdb_render refuses),
#                a fog sphere (sphere_levelset.vdb through zeta convert --from-level-set), and
#                the large cloud (one run each)
#   ea           emission-absorption and absorption only on smoke1.vdb, sparse against --dense;
#                with the effects table (the lit scene assets/scenes/smoke_lit.json)
#   threads      smoke1.vdb EA with --threads 1 against --threads 2
#   sparse       sparse against dense on mostly empty volumes and on a full one (the sphere)
#   cloud        a large generated cloud (zeta cloud, cached in build/bench-cache/) at 1920x1080
#   micro        Google Benchmark micro-benchmarks: span walk, samplers, opacity table
#
# Environment:
#   BENCH_ONLY="ea threads"    run only these sections (default: all of them)
#   BENCH_QUICK=1              images 4x smaller on each side (development; targets indicative)
#   BENCH_CLOUD_RUNS=N         runs of the large cloud (default RUNS)
#   BENCH_CLOUD_VDB_RENDER=0   skip vdb_render and zeta --model vdb_render on the large cloud
#                              (default: one run each, BENCH_CLOUD_VDB_RENDER_RUNS=N for more)
#   BENCH_TIMEOUT=S            kill any one command after S seconds (default 600)
#   BENCH_KEEP=1               keep the scratch folder (images, raw output) and print its path
#   ZETA=path                  the zeta executable (default build/zeta, built if missing)
#
# A zeta feature that is missing (convert, cloud, --shadows cache with --model vdb_render) is
# detected and its rows are reported as n/a, not run.
#
# Exit: 0 when everything ran and every image check passed (targets missed are MISS in the
# report, not failures); 1 when a command failed or images disagree; 2 for bad usage or a
# missing prerequisite.
set -euo pipefail
export LC_ALL=C  # numbers with a decimal point, whatever the locale
cd "$(dirname "$0")/.."

runs=${1:-5}
zeta=${ZETA:-build/zeta}
assets=../shared/assets/real
cache=build/bench-cache
results=bench/results.md
quick=${BENCH_QUICK:-0}
only=${BENCH_ONLY:-read vdb_render ea threads sparse cloud micro}
cloud_runs=${BENCH_CLOUD_RUNS:-$runs}
cloud_vdb_runs=${BENCH_CLOUD_VDB_RENDER_RUNS:-1}
timeout_s=${BENCH_TIMEOUT:-600}
tolerance=1e-3
# The mostly empty volume: a small cloud of sparse blobs, faint enough that rays cross it.
sparse_cloud_args=(--radius 128 --frequency 0.03125 --threshold 0.55 --density 0.2)

# ----------------------------------------------------------------------------------------
# Messages

note() { echo "bench: $*" >&2; }
die() { echo "bench: error: $*" >&2; exit 2; }
loud() {
  printf '\nbench: ################################################################\n' >&2
  printf 'bench: ### %s\n' "$@" >&2
  printf 'bench: ################################################################\n\n' >&2
}

# ----------------------------------------------------------------------------------------
# Setup

check_usage() {
  [[ $runs =~ ^[1-9][0-9]*$ ]] || die "RUNS must be a positive integer, got '$runs' (usage: tools/bench.sh [RUNS])"
  [[ $cloud_runs =~ ^[1-9][0-9]*$ ]] || die "BENCH_CLOUD_RUNS must be a positive integer, got '$cloud_runs'"
  [[ $cloud_vdb_runs =~ ^[1-9][0-9]*$ ]] || die "BENCH_CLOUD_VDB_RENDER_RUNS must be a positive integer, got '$cloud_vdb_runs'"
  [[ $timeout_s =~ ^[1-9][0-9]*$ ]] || die "BENCH_TIMEOUT must be a positive integer, got '$timeout_s'"
  local s
  for s in $only; do
    case $s in read | vdb_render | ea | threads | sparse | cloud | micro) ;; *) die "BENCH_ONLY: unknown section '$s'" ;; esac
  done
}

require_tools() {
  tools/setup.sh
  local t
  for t in vdb_render vdb_print /usr/bin/time python3 timeout; do
    command -v "$t" >/dev/null || die "$t not found (tools/setup.sh installs the Debian packages)"
  done
  local f
  for f in smoke1.vdb usd_density_heat.vdb sphere_levelset.vdb; do
    [ -f "$assets/$f" ] || die "$assets/$f is missing (the shared real assets)"
  done
}

build_zeta() {
  if [ ! -x "$zeta" ]; then
    [ "$zeta" = build/zeta ] || die "ZETA=$zeta is not an executable"
    note "building build/zeta (Release)"
    cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
    cmake --build build -j"$(nproc)" --target zeta >/dev/null
  fi
}

make_work() {
  work=$(mktemp -d "${TMPDIR:-/tmp}/zeta-bench.XXXXXX")
  if [ "${BENCH_KEEP:-0}" = 1 ]; then
    trap 'note "scratch folder kept: $work"' EXIT
  else
    trap 'rm -rf "$work"' EXIT
  fi
  mkdir -p "$work/runs" "$work/img" "$work/checks" "$work/info" "$cache"
  : >"$work/cases.tsv"
}

# Image size WxH, 4x smaller on each side with BENCH_QUICK=1.
res() {
  if [ "$quick" = 1 ]; then echo "$(($1 / 4))x$(($2 / 4))"; else echo "$1x$2"; fi
}

enabled() { [[ " $only " == *" $1 "* ]]; }

meta() { printf '%s\t%s\n' "$1" "$2" >>"$work/meta.tsv"; }

# ----------------------------------------------------------------------------------------
# Cases, runs and checks (the raw files tools/bench_report.py reads)

declare -A CMD=() UNAVAILABLE=() FAILED=()

# add_case ID RENDERER COMMAND...: a command to time; RENDERER is zeta or vdb_render.
add_case() {
  local id=$1 renderer=$2
  shift 2
  CMD[$id]=$(printf '%q ' "$@")
  local shown="$*"
  printf '%s\t%s\t%s\n' "$id" "$renderer" "${shown//$work/\$TMP}" >>"$work/cases.tsv"
}

# unavailable ID WHY: the case cannot run (a zeta feature that is missing); reported, not failed.
unavailable() {
  UNAVAILABLE[$1]=$2
  printf '%s\t%s\n' "$1" "$2" >>"$work/unavailable.tsv"
}

# measure ID RUN: one timed run; its output, GNU time's report, wall time and exit code.
measure() {
  local id=$1 r=$2 base="$work/runs/$1.$2" t0 t1 us rc=0
  t0=$(date +%s%N)
  eval "timeout $timeout_s /usr/bin/time -v -o $(printf %q "$base.time") ${CMD[$id]}" >"$base.out" 2>"$base.err" || rc=$?
  t1=$(date +%s%N)
  us=$(((t1 - t0) / 1000))
  printf '%d.%06d\n' $((us / 1000000)) $((us % 1000000)) >"$base.wall"
  echo "$rc" >"$base.rc"
  printf 'bench: %-16s run %d  %8.3f s wall\n' "$id" $((r + 1)) "$(cat "$base.wall")" >&2
  if [ "$rc" -ne 0 ]; then
    FAILED[$id]=1
    loud "$id FAILED (exit $rc$([ "$rc" -eq 124 ] && echo ", killed after ${timeout_s} s")): $(grep -v '^\s*$' "$base.err" | grep -v 'Command exited' | tail -n 1)"
  fi
}

# run_group N ID...: N rounds, each running every case once, in order: A B A B ...
run_group() {
  local n=$1 r id
  shift
  for ((r = 0; r < n; ++r)); do
    for id in "$@"; do
      [ -n "${UNAVAILABLE[$id]:-}" ] || [ -n "${FAILED[$id]:-}" ] || measure "$id" "$r"
    done
  done
}

# check NAME KIND A B: compare the images of cases A and B with zeta diff.
#   agree: within --tolerance 1e-3; identical: bit for bit; error: report max and RMS only.
check() {
  local name=$1 kind=$2 a=$3 b=$4 tol="" rc=0
  case $kind in agree) tol=$tolerance ;; identical) tol=0 ;; error) ;; *) die "check $name: kind $kind" ;; esac
  printf '%s\t%s\t%s\t%s\t%s\n' "$name" "$kind" "$a" "$b" "$tol" >>"$work/checks.tsv"
  local x
  for x in "$a" "$b"; do
    [ -z "${UNAVAILABLE[$x]:-}" ] && [ -z "${FAILED[$x]:-}" ] || return 0
  done
  "$zeta" diff "$work/img/$a.exr" "$work/img/$b.exr" ${tol:+--tolerance "$tol"} >"$work/checks/$name.txt" 2>&1 || rc=$?
  echo "$rc" >"$work/checks/$name.rc"
  if [ "$rc" -ne 0 ]; then
    loud "IMAGES DISAGREE: $a against $b ($name, tolerance ${tol:-none}):" "$(tr -s ' ' <"$work/checks/$name.txt" | paste -sd ';' -)"
  fi
}

section() { printf '%s\t%s\n' "$1" "$2" >>"$work/sections.tsv"; }
# row SECTION SCENE MODEL RENDERER CASE [REFERENCE] [CHECK]: one line of a side-by-side table.
row() { printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$1" "$2" "$3" "$4" "$5" "${6:-}" "${7:-}" >>"$work/rows.tsv"; }
# target LABEL METRIC CASE REFERENCE OP THRESHOLD UNIT [CHECKS]: METRIC ratio (REFERENCE/CASE,
# render phase), whole (REFERENCE/CASE, whole process), rate (M samples/s/core), rss (GiB),
# rss_grid (peak RSS less the image buffers, CHECKS image:MIB, over the grid's memory, CHECKS
# info:FILE), rms (CASE an error check: the RMS of its two images' difference) or total
# (minutes of the whole bench).
target() { printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$1" "$2" "$3" "$4" "$5" "$6" "$7" "${8:-}" >>"$work/targets.tsv"; }

# info_of FILE: the path of `zeta info FILE`'s output (run once per file: it reads every grid).
info_of() {
  local out
  out="$work/info/$(printf '%s' "$1" | md5sum | cut -c1-16).txt"
  [ -f "$out" ] || "$zeta" info "$1" >"$out" 2>&1 || note "zeta info $1 failed: $(tail -n 1 "$out")"
  echo "$out"
}

# scene_info NAME FILE: a volume for the scenes table.
scene_info() {
  printf '%s\t%s\t%s\n' "$1" "$2" "$(info_of "$2")" >>"$work/scenes.tsv"
}

# ----------------------------------------------------------------------------------------
# What this zeta can do (the features other work adds are detected, not assumed)

has_convert=0 has_cloud=0 vdb_cache_why=""

probe_features() {
  "$zeta" convert --help >/dev/null 2>&1 && has_convert=1
  "$zeta" cloud --help >/dev/null 2>&1 && has_cloud=1
  local rc=0
  "$zeta" render "$assets/smoke1.vdb" -o "$work/probe.exr" --model vdb_render --shadows cache --res 8x6 \
    >/dev/null 2>"$work/probe.err" || rc=$?
  if [ "$rc" -ne 0 ]; then
    vdb_cache_why="zeta --model vdb_render --shadows cache is refused: $(tail -n 1 "$work/probe.err" | sed 's/^zeta: error: //')"
    note "$vdb_cache_why (the shadow-cache rows are skipped)"
  fi
  [ "$has_convert" = 1 ] || note "zeta has no 'convert' subcommand: the fog sphere rows are skipped"
  [ "$has_cloud" = 1 ] || note "zeta has no 'cloud' subcommand: the generated clouds are skipped"
}

# The fog sphere: sphere_levelset.vdb as the fog volume zeta renders with --from-level-set
# (interior as active tiles), written so that vdb_render reads the same density.
sphere=""
prepare_sphere() {
  [ "$has_convert" = 1 ] || return 0
  sphere="$work/sphere_fog.vdb"
  "$zeta" convert "$assets/sphere_levelset.vdb" --out "$sphere" --from-level-set >"$work/convert.txt" ||
    die "zeta convert failed: $(cat "$work/convert.txt")"
}

# cached_cloud NAME ARGS...: build/bench-cache/NAME.vdb from zeta cloud ARGS (made once).
cached_cloud() {
  local name=$1 file="$cache/$1.vdb"
  shift
  if [ ! -f "$file" ]; then
    note "generating $file (zeta cloud $*; cached for later runs)"
    local t0 rc=0
    t0=$(date +%s)
    /usr/bin/time -v -o "$work/$name.gen.time" "$zeta" cloud --out "$file" "$@" >"$work/$name.gen.txt" 2>&1 || rc=$?
    [ "$rc" -eq 0 ] || die "zeta cloud $* failed: $(tail -n 1 "$work/$name.gen.txt")"
    meta "generated_$name" "$(($(date +%s) - t0)) s, peak RSS $(awk -F': ' '/Maximum resident/ {printf "%.0f MiB", $2 / 1024}' "$work/$name.gen.time")"
  fi
  echo "$file"
}

# ----------------------------------------------------------------------------------------
# Sections

# vdb_render_scene KEY LABEL FILE RES CAMERA...: vdb_render, zeta --model vdb_render with exact
# shadows and with the shadow cache, alternated; CAMERA as vdb_render options (-translate ...).
vdb_render_scene() {
  local key=$1 label=$2 file=$3 size=$4
  shift 4
  # The camera in zeta's spelling: -translate V becomes --translate V.
  local vcam=("$@") zcam=() i
  for ((i = 0; i < ${#vcam[@]}; i += 2)); do zcam+=("-${vcam[i]}" "${vcam[i + 1]}"); done
  local model=(-step 1 -shadowstep 3)
  add_case "vr_$key" vdb_render vdb_render "$file" "$work/img/vr_$key.exr" -res "$size" "${model[@]}" "${vcam[@]}" -cpus 0 -v
  add_case "zx_$key" zeta "$zeta" render "$file" -o "$work/img/zx_$key.exr" --model vdb_render --res "$size" \
    --step 1 --shadowstep 3 "${zcam[@]}" --stats
  add_case "zc_$key" zeta "$zeta" render "$file" -o "$work/img/zc_$key.exr" --model vdb_render --res "$size" \
    --step 1 --shadowstep 3 "${zcam[@]}" --shadows cache --stats
  [ -z "$vdb_cache_why" ] || unavailable "zc_$key" "$vdb_cache_why"
  local info
  info=$(info_of "$file")
  if grep -q '(non-uniform)' "$info"; then
    # vdb_render's VolumeRayIntersector refuses such grids ("only supports uniform voxels"),
    # and so does zeta's copy of its model: nothing to compare, which is no failure.
    local why
    why="non-uniform voxels $(awk '/voxel size/ {print $3, $4, $5; exit}' "$info"): vdb_render and zeta's copy of its model need uniform ones"
    unavailable "vr_$key" "$why"
    unavailable "zx_$key" "$why"
    [ -n "${UNAVAILABLE[zc_$key]:-}" ] || unavailable "zc_$key" "$why"
  fi
  run_group "${GROUP_RUNS:-$runs}" "vr_$key" "zx_$key" "zc_$key" ${GROUP_EXTRA:-}
  check "exact_$key" agree "zx_$key" "vr_$key"
  check "cache_$key" error "zc_$key" "zx_$key"
  local s="vdb_render's model"
  row "$s" "$label $size" "vdb_render" "vdb_render" "vr_$key"
  row "$s" "$label $size" "vdb_render" "zeta, exact shadows" "zx_$key" "vr_$key" "exact_$key"
  row "$s" "$label $size" "vdb_render" "zeta, shadow cache" "zc_$key" "vr_$key" "cache_$key"
}

bench_vdb_render_model() {
  section "vdb_render's model" "OpenVDB's \`vdb_render\` (its defaults: absorb 0.1, scatter 1.5, one light, step 1 voxel, shadow step 3) against \`zeta render --model vdb_render\` with the same options; zeta's exact-shadow image must agree with vdb_render's to $tolerance, the shadow cache's is reported against zeta's exact shadows. Both use all cores."
  vdb_render_scene smoke "smoke1.vdb" "$assets/smoke1.vdb" "$(res 640 480)" -translate 0,40,250 -lookat 0,40,0
  target "vdb_render model, smoke1 $(res 640 480), exact shadows: faster than vdb_render" ratio zx_smoke vr_smoke ">=" 10 x exact_smoke
  target "vdb_render model, smoke1 $(res 640 480), shadow cache: faster than vdb_render" ratio zc_smoke vr_smoke ">=" 30 x cache_smoke
  vdb_render_scene usd "usd_density_heat.vdb" "$assets/usd_density_heat.vdb" "$(res 640 480)" \
    -translate 0,-50,12.8 -lookat 0,0,12.8 -up 0,0,1
  if [ -n "$sphere" ]; then
    vdb_render_scene sphere "fog sphere" "$sphere" "$(res 640 480)" -translate 0,0,10 -lookat 0,0,0
  else
    row "vdb_render's model" "fog sphere" "vdb_render" "—" "none_sphere"
    add_case none_sphere zeta "$zeta" convert
    unavailable none_sphere "zeta has no convert subcommand"
  fi
}

bench_ea() {
  local size smoke=$assets/smoke1.vdb lit=assets/scenes/smoke_lit.json emit=assets/scenes/smoke_emission.json
  local fire=assets/scenes/fire_emission.json
  size=$(res 640 480)
  local z=("$zeta" render)
  add_case ea_sparse zeta "${z[@]}" "$smoke" -o "$work/img/ea_sparse.exr" --res "$size" --stats
  add_case ea_scalar zeta "${z[@]}" "$smoke" -o "$work/img/ea_scalar.exr" --res "$size" --simd off --stats
  add_case em_sparse zeta "${z[@]}" "$emit" -o "$work/img/em_sparse.exr" --res "$size" --stats
  add_case em_scalar zeta "${z[@]}" "$emit" -o "$work/img/em_scalar.exr" --res "$size" --simd off --stats
  add_case fire_sparse zeta "${z[@]}" "$fire" -o "$work/img/fire_sparse.exr" --res "$size" --stats
  add_case fire_scalar zeta "${z[@]}" "$fire" -o "$work/img/fire_scalar.exr" --res "$size" --simd off --stats
  add_case ea_dense zeta "${z[@]}" "$smoke" -o "$work/img/ea_dense.exr" --res "$size" --dense --stats
  add_case ab_sparse zeta "${z[@]}" "$smoke" -o "$work/img/ab_sparse.exr" --res "$size" --emission 0,0,0 --stats
  add_case ab_dense zeta "${z[@]}" "$smoke" -o "$work/img/ab_dense.exr" --res "$size" --emission 0,0,0 --dense --stats
  add_case lit_exact zeta "${z[@]}" "$lit" -o "$work/img/lit_exact.exr" --res "$size" --shadows exact --stats
  add_case lit_cache zeta "${z[@]}" "$lit" -o "$work/img/lit_cache.exr" --res "$size" --shadows cache --stats
  add_case lit_map zeta "${z[@]}" "$lit" -o "$work/img/lit_map.exr" --res "$size" --shadows map --stats
  # At the same steps as zeta study runs them (shadow step = step): the map against exact shadows
  # whose own error is then small.
  add_case lit_exact_same zeta "${z[@]}" "$lit" -o "$work/img/lit_exact_same.exr" --res "$size" --shadow-step 0.5 --stats
  add_case lit_map_same zeta "${z[@]}" "$lit" -o "$work/img/lit_map_same.exr" --res "$size" --shadow-step 0.5 \
    --shadows map --stats
  run_group "$runs" ea_sparse ea_scalar ea_dense ab_sparse ab_dense em_sparse em_scalar fire_sparse fire_scalar \
    lit_exact lit_cache lit_map lit_exact_same lit_map_same
  check ea_dense agree ea_sparse ea_dense
  check ea_scalar agree ea_sparse ea_scalar
  check em_scalar agree em_sparse em_scalar
  check fire_scalar agree fire_sparse fire_scalar
  check ab_dense agree ab_sparse ab_dense
  check lit_cache error lit_cache lit_exact
  check lit_map error lit_map lit_exact
  check lit_map_same error lit_map_same lit_exact_same

  local s="Emission–absorption and absorption only"
  section "$s" "zeta's own model on smoke1.vdb (\`zeta render FILE --res $size\`: absorption 1 per world unit, source 1, step 0.5 voxel, trilinear), sparse (the leaf spans) against \`--dense\` (every sample through a dense copy); the two images must agree to $tolerance."
  row "$s" "smoke1.vdb $size" "emission–absorption" "zeta sparse" ea_sparse ea_dense ea_dense
  row "$s" "smoke1.vdb $size" "emission–absorption" "zeta --dense" ea_dense
  row "$s" "smoke1.vdb $size" "emission–absorption" "zeta --simd off" ea_scalar "" ea_scalar
  row "$s" "smoke_emission.json $size" "emission from the density grid" "zeta sparse" em_sparse em_scalar em_scalar
  row "$s" "smoke_emission.json $size" "emission from the density grid" "zeta --simd off" em_scalar
  row "$s" "fire_emission.json $size" "emission from a temperature grid (product/sum)" "zeta sparse" fire_sparse fire_scalar fire_scalar
  row "$s" "fire_emission.json $size" "emission from a temperature grid (product/sum)" "zeta --simd off" fire_scalar
  row "$s" "smoke1.vdb $size" "absorption only (\`--emission 0,0,0\`)" "zeta sparse" ab_sparse ab_dense ab_dense
  row "$s" "smoke1.vdb $size" "absorption only (\`--emission 0,0,0\`)" "zeta --dense" ab_dense
  target "emission–absorption, trilinear, smoke1 $size: primary samples/s per core" rate ea_sparse "" ">=" 100 "M/s" ea_dense
  target "emission from a source grid (volume.emission = density), trilinear, smoke1 $size: primary samples/s per core" \
    rate em_sparse "" ">=" 100 "M/s" em_scalar

  section effects "\`assets/smoke1.vdb\` (the lit scene \`assets/scenes/smoke_lit.json\` renders it too) at $size, step 0.5 voxel, shadow step 1 voxel; medians of the runs above (the lit scene's shadow-cache error: see \"Lit smoke\")."
  printf '%s\t%s\n' "\`smoke1.vdb --emission 0,0,0\`" ab_sparse "\`smoke1.vdb\`" ea_sparse \
    "\`smoke_lit.json --shadows exact\`" lit_exact "\`smoke_lit.json --shadows cache\`" lit_cache \
    "\`smoke_lit.json --shadows map\`" lit_map >>"$work/effects.tsv"
  section "Lit smoke" "\`assets/scenes/smoke_lit.json\` (single scattering of one directional light, ambient light) at $size with exact shadows, the shadow cache and the shadow map, whose errors against exact shadows are reported: at the scene's steps (step 0.5, shadow step 1 voxel) and at the same steps (\`--shadow-step 0.5\`); the effects table below shows what each costs."
  row "Lit smoke" "smoke_lit.json $size" "single scattering, 1 light, ambient" "zeta, exact shadows" lit_exact
  row "Lit smoke" "smoke_lit.json $size" "single scattering, 1 light, ambient" "zeta, shadow cache" lit_cache lit_exact lit_cache
  row "Lit smoke" "smoke_lit.json $size" "single scattering, 1 light, ambient" "zeta, shadow map" lit_map lit_exact lit_map
  row "Lit smoke" "smoke_lit.json $size --shadow-step 0.5" "single scattering, 1 light, ambient" "zeta, exact shadows" lit_exact_same
  row "Lit smoke" "smoke_lit.json $size --shadow-step 0.5" "single scattering, 1 light, ambient" "zeta, shadow map" lit_map_same lit_exact_same lit_map_same
  target "lit smoke $size: --shadows map against --shadows exact, whole process" whole lit_map lit_exact ">=" 10 x lit_map
  target "lit smoke $size: --shadows map against --shadows exact, render phase" ratio lit_map lit_exact ">=" 10 x lit_map
  target "lit smoke $size, shadow step = step: the map's RMSE against exact shadows" rms lit_map_same "" "<" 0.0005 ""
}

bench_threads() {
  local size smoke=$assets/smoke1.vdb
  size=$(res 640 480)
  add_case threads1 zeta "$zeta" render "$smoke" -o "$work/img/threads1.exr" --res "$size" --threads 1 --stats
  add_case threads2 zeta "$zeta" render "$smoke" -o "$work/img/threads2.exr" --res "$size" --threads 2 --stats
  run_group "$runs" threads1 threads2
  check threads identical threads2 threads1
  local s="Thread scaling"
  section "$s" "smoke1.vdb, emission–absorption, $size; the image must be bit-identical for any thread count. Samples/s/core divides by the threads, so equal values mean perfect scaling."
  row "$s" "smoke1.vdb $size" "emission–absorption" "zeta --threads 1" threads1
  row "$s" "smoke1.vdb $size" "emission–absorption" "zeta --threads 2" threads2 threads1 threads
  target "thread scaling, smoke1 $size EA: 2 threads against 1" ratio threads2 threads1 ">=" 1.9 x threads
}

# sparse_dense KEY LABEL FILE: zeta EA sparse against --dense on one volume, alternated.
sparse_dense() {
  local key=$1 label=$2 file=$3 size
  size=$(res 640 480)
  add_case "sp_$key" zeta "$zeta" render "$file" -o "$work/img/sp_$key.exr" --res "$size" --stats
  add_case "dn_$key" zeta "$zeta" render "$file" -o "$work/img/dn_$key.exr" --res "$size" --dense --stats
  run_group "$runs" "sp_$key" "dn_$key"
  check "dense_$key" agree "sp_$key" "dn_$key"
  local s="Sparse against dense"
  row "$s" "$label $size" "emission–absorption" "zeta sparse" "sp_$key" "dn_$key" "dense_$key"
  row "$s" "$label $size" "emission–absorption" "zeta --dense" "dn_$key"
}

bench_sparse() {
  section "Sparse against dense" "zeta's emission–absorption model (\`zeta render FILE --res WxH\`, camera framed automatically) through the leaf spans against \`--dense\` on volumes whose active box is mostly empty and on a full one (the fog sphere: its interior is active tiles); the scenes table gives each box's empty part. The images must agree to $tolerance."
  local empty_key=usd
  sparse_dense usd "usd_density_heat.vdb" "$assets/usd_density_heat.vdb"
  if [ "$has_cloud" = 1 ]; then
    local small
    small=$(cached_cloud cloud-sparse "${sparse_cloud_args[@]}")
    scene_info "sparse cloud (\`zeta cloud ${sparse_cloud_args[*]}\`)" "$small"
    sparse_dense cloud "sparse cloud" "$small"
    empty_key=cloud
  fi
  target "sparse against dense, mostly empty volume ($([ $empty_key = cloud ] && echo "sparse cloud" || echo usd_density_heat.vdb))" \
    ratio "sp_$empty_key" "dn_$empty_key" ">=" 3 x "dense_$empty_key"
  if [ -n "$sphere" ]; then
    sparse_dense sphere "fog sphere" "$sphere"
    target "sparse against dense, full volume (fog sphere): never slower" ratio sp_sphere dn_sphere ">=" 1 x dense_sphere
  fi
}

bench_cloud() {
  local s="Large generated cloud"
  if [ "$has_cloud" != 1 ]; then
    add_case cloud_ea zeta "$zeta" cloud
    unavailable cloud_ea "zeta has no cloud subcommand"
    row "$s" "cloud" "emission–absorption" "zeta" cloud_ea
    target "large cloud, EA $(res 1920 1080): peak RSS" rss cloud_ea "" "<" 8 GiB
    return 0
  fi
  local file size
  file=$(cached_cloud cloud)
  size=$(res 1920 1080)
  scene_info "large cloud (\`zeta cloud\` defaults)" "$file"
  local info
  info=$(info_of "$file")
  # Reading the file: zeta info against vdb_print -l (both read every grid whole).
  add_case info_cloud tool "$zeta" info "$file"
  add_case print_cloud tool vdb_print -l "$file"
  run_group "$cloud_runs" print_cloud info_cloud
  row "Reading a file" "large cloud" "read and describe" "vdb_print -l" print_cloud
  row "Reading a file" "large cloud" "read and describe" "zeta info" info_cloud print_cloud
  target "large cloud: zeta info within 1.25x vdb_print -l (whole process)" whole info_cloud print_cloud ">=" 0.8 x
  add_case cloud_ea zeta "$zeta" render "$file" -o "$work/img/cloud_ea.exr" --res "$size" --stats
  local paragraph="\`zeta cloud\` with its defaults (cached in \`$cache/\`), emission–absorption at $size, camera framed automatically. Peak RSS against the grid's own memory (\`zeta info\`, scenes table)."
  if [ "${BENCH_CLOUD_VDB_RENDER:-1}" = 1 ]; then
    # The EA render runs in vdb_render's group, A B A B, so that their whole times pair up.
    GROUP_EXTRA=cloud_ea GROUP_RUNS=$cloud_vdb_runs vdb_render_scene cloud "large cloud ($cloud_vdb_runs run)" "$file" \
      "$size" -translate 0,0,5500 -lookat 0,0,0
    paragraph+=" vdb_render's model on it, and the EA render beside it: see the vdb_render section ($cloud_vdb_runs run(s) of each, to fit the 15 minutes)."
    target "large cloud $size: zeta EA in 1/3 of vdb_render's whole time" whole cloud_ea vr_cloud ">=" 3 x
    target "large cloud $size: zeta --model vdb_render 2x faster than vdb_render (whole)" whole zx_cloud vr_cloud ">=" 2 x exact_cloud
  else
    run_group "$cloud_runs" cloud_ea
    paragraph+=" vdb_render's model was not run on it (BENCH_CLOUD_VDB_RENDER=0)."
  fi
  row "$s" "large cloud $size" "emission–absorption" "zeta" cloud_ea
  # A sequence of 24 large caches (the cloud linked 24 times): the next frame's read overlaps
  # this one's render.
  mkdir -p "$work/seq"
  local f
  for f in $(seq -w 1 24); do ln -sf "$(realpath "$file")" "$work/seq/cloud.00$f.vdb"; done
  add_case cloud_seq zeta "$zeta" render "$work/seq/cloud.####.vdb" --frames 1-24 -o "$work/seq/out.####.exr" --res "$size" \
    --stats
  run_group 1 cloud_seq
  row "$s" "24 frames of the large cloud $size" "emission–absorption" "zeta --frames 1-24" cloud_seq
  target "24-frame sequence of the large cloud $size: a frame in no more than one frame's whole time" per_frame cloud_seq \
    cloud_ea ">=" 1 x "frames:24"
  paragraph+=" The sequence links the cached cloud 24 times and renders it once (\`--frames 1-24\`)."
  section "$s" "$paragraph"
  target "large cloud, EA $size: peak RSS" rss cloud_ea "" "<" 8 GiB "info:$info"
  local w=${size%x*} h=${size#*x}
  target "large cloud, EA $size: peak RSS within 1.25x the grid's memory plus the image" rss_grid cloud_ea "" "<" 1.25 x \
    "info:$info,image:$(python3 -c "print(round($w * $h * 16 / 2**20, 1))")"
}

bench_read() {
  # Reading a small file: zeta info against vdb_print -l on smoke1.vdb.
  add_case info_smoke tool "$zeta" info "$assets/smoke1.vdb"
  add_case print_smoke tool vdb_print -l "$assets/smoke1.vdb"
  run_group "$runs" print_smoke info_smoke
  section "Reading a file" "\`zeta info FILE\` (reads every grid, in its sandboxed reader, and describes each) against \`vdb_print -l FILE\` (reads every grid and lists its statistics), whole processes, A B A B."
  row "Reading a file" "smoke1.vdb" "read and describe" "vdb_print -l" print_smoke
  row "Reading a file" "smoke1.vdb" "read and describe" "zeta info" info_smoke print_smoke
  target "smoke1: zeta info within 1.25x vdb_print -l (whole process)" whole info_smoke print_smoke ">=" 0.8 x
}

bench_micro() {
  note "micro-benchmarks (Google Benchmark)"
  if ! cmake --build build -j"$(nproc)" --target zeta_micro_bench >"$work/micro_build.txt" 2>&1; then
    note "no micro-benchmarks: zeta_micro_bench did not build (libbenchmark-dev missing?), see $work/micro_build.txt"
    return 0
  fi
  build/bench/micro/zeta_micro_bench --benchmark_min_time=0.2 2>/dev/null | grep -v '^\*\*\*' >"$work/micro.txt"
}

# ----------------------------------------------------------------------------------------

write_meta() {
  meta command "tools/bench.sh $runs$([ "$quick" = 1 ] && echo " (BENCH_QUICK=1)")$([ "$only" != "read vdb_render ea threads sparse cloud micro" ] && echo " (BENCH_ONLY=\"$only\")")"
  meta runs "$runs"
  meta quick "$quick"
  meta cores "$(nproc)"
  meta cpu "$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
  meta date "$(date -u +%Y-%m-%d)"
  meta commit "$(git describe --always --dirty 2>/dev/null || echo unknown)"
  meta vdb_render "$(vdb_render -version 2>&1 | head -n 1)"
}

main() {
  check_usage
  require_tools
  build_zeta
  make_work
  write_meta
  probe_features
  if enabled vdb_render || enabled sparse; then prepare_sphere; fi
  scene_info "smoke1.vdb" "$assets/smoke1.vdb"
  scene_info "usd_density_heat.vdb" "$assets/usd_density_heat.vdb"
  [ -z "$sphere" ] || scene_info "fog sphere (\`zeta convert sphere_levelset.vdb --from-level-set\`)" "$sphere"
  if enabled read; then bench_read; fi
  if enabled vdb_render; then bench_vdb_render_model; fi
  if enabled ea; then bench_ea; fi
  if enabled threads; then bench_threads; fi
  if enabled sparse; then bench_sparse; fi
  if enabled cloud; then bench_cloud; fi
  if enabled micro; then bench_micro; fi
  if enabled vdb_render && enabled ea && enabled threads && enabled sparse && enabled cloud && [ "$quick" = 0 ]; then
    target "the whole bench on $(nproc) cores" total "" "" "<" 15 min
  fi
  meta total_s "$SECONDS"
  mkdir -p bench
  python3 tools/bench_report.py "$work" "$results"
}

main
