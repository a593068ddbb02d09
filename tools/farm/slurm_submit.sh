#!/usr/bin/env bash
# Submit a tiled sequence to Slurm: an array job of (frame, tile) renders, then a merge job
# that runs once every task has succeeded (--dependency=afterok).
#
#   tools/farm/slurm_submit.sh IN.####.vdb OUT.####.exr FIRST LAST TILES [ZETA_RENDER_OPTIONS...]
set -euo pipefail
[ $# -ge 5 ] || { sed -n '2,5p' "$0" >&2; exit 2; }
input="$1" output="$2" first="$3" last="$4" tiles="$5"
here="$(cd "$(dirname "$0")" && pwd)"
zeta="${ZETA:-zeta}"
tasks=$(((last - first + 1) * tiles - 1))
array=$(sbatch --parsable --array="0-$tasks" --export=ALL "$here/slurm_render.sbatch" "$@")
parts="$(dirname "$output")/parts"
stem="$(basename "$output" .exr)"
all=()
for ((t = 0; t < tiles; ++t)); do all+=("$parts/$stem.tile${t}of${tiles}.exr"); done
sbatch --parsable --dependency="afterok:$array" --job-name=zeta-merge --export=ALL \
  --wrap="$(printf '%q ' "$zeta" merge -o "$output" --frames "$first-$last" "${all[@]}")"
