#!/usr/bin/env bash
# One Slurm array task per (frame, tile) of a sequence; submit with slurm_submit.sh, which
# adds the merge job that waits for the whole array:
#
#   tools/farm/slurm_submit.sh IN.####.vdb OUT.####.exr FIRST LAST TILES [ZETA_RENDER_OPTIONS...]
#
# Task K renders frame FIRST + K / TILES, tile K % TILES, into OUT's folder under parts/;
# a task rerun after a failure skips a part that exists (--skip-existing).
#SBATCH --job-name=zeta-render
#SBATCH --cpus-per-task=2
#SBATCH --output=zeta-%A_%a.log
set -euo pipefail

input="$1" output="$2" first="$3" tiles="$5"
shift 5
zeta="${ZETA:-zeta}"
task="${SLURM_ARRAY_TASK_ID:?run as a Slurm array task (sbatch --array)}"
frame=$((first + task / tiles))
tile=$((task % tiles))
parts="$(dirname "$output")/parts"
mkdir -p "$parts"
exec "$zeta" render "$input" -o "$parts/$(basename "$output" .exr).tile${tile}of${tiles}.exr" \
  --frames "$frame" --framing-frame "$first" --tile "$tile/$tiles" --threads "${SLURM_CPUS_PER_TASK:-0}" --skip-existing "$@"
