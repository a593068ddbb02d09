#!/usr/bin/env bash
# Render a frame sequence as tiles with GNU parallel (Debian's `parallel`), then merge each
# frame's tiles into the whole image, bit-identical to a full render.
#
#   tools/farm/parallel_render.sh -i IN.####.vdb -o OUT.####.exr -f FIRST-LAST[:STEP] -t TILES \
#       [-j JOBS] [-- ZETA_RENDER_OPTIONS...]
#
# Parts go to OUT's folder under parts/ and are kept: a rerun renders only the parts that
# are missing (--skip-existing). ZETA names the zeta executable (default: zeta on the PATH).
# Each zeta run is one frame's tile; a failure stops the rest (--halt now,fail=1).
set -euo pipefail

usage() { sed -n '2,10p' "$0" >&2; exit 2; }
input="" output="" frames="" tiles="" jobs="$(nproc)"
while getopts "i:o:f:t:j:" opt; do
  case "$opt" in
    i) input="$OPTARG" ;; o) output="$OPTARG" ;; f) frames="$OPTARG" ;;
    t) tiles="$OPTARG" ;; j) jobs="$OPTARG" ;; *) usage ;;
  esac
done
shift $((OPTIND - 1))
[ "${1:-}" = "--" ] && shift
[ -n "$input" ] && [ -n "$output" ] && [ -n "$frames" ] && [ -n "$tiles" ] || usage
zeta="${ZETA:-zeta}"

# FIRST-LAST[:STEP] (or one frame) as seq's arguments.
range="${frames%%:*}" step=1
[ "$range" != "$frames" ] && step="${frames#*:}"
if [[ "$range" =~ ^(-?[0-9]+)-(-?[0-9]+)$ ]]; then
  first="${BASH_REMATCH[1]}" last="${BASH_REMATCH[2]}"
elif [[ "$range" =~ ^-?[0-9]+$ ]]; then
  first="$range" last="$range"
else
  echo "parallel_render.sh: -f $frames: must be FIRST-LAST[:STEP] or N" >&2; exit 2
fi

parts="$(dirname "$output")/parts"
mkdir -p "$parts"
stem="$(basename "$output" .exr)"
# The part of tile T: the frame pattern stays in the name, for zeta to fill per frame.
part() { printf '%s/%s.tile%sof%s.exr' "$parts" "$stem" "$1" "$tiles"; }

parallel --halt now,fail=1 -j "$jobs" \
  "$zeta" render "$input" -o "$(part '{2}')" --frames {1} --framing-frame "$first" --tile {2}/"$tiles" \
  --skip-existing "$@" \
  ::: $(seq "$first" "$step" "$last") ::: $(seq 0 $((tiles - 1)))

all=()
for ((t = 0; t < tiles; ++t)); do all+=("$(part "$t")"); done
"$zeta" merge -o "$output" --frames "$frames" "${all[@]}"
