#!/usr/bin/env bash
# How well a deep image holds out, against --deep-samples: renders INPUT's deep image at each N,
# flattens it held out behind depths across the volume (zeta flatten --holdout Z) and compares
# that with the flat render clipped at Z (zeta render --clip 0,Z), and the plain flattening with
# the flat render. Prints a markdown table: the worst |diff| over every pixel and channel and
# the RMS, over the depths 30%, 50% and 70% of the way through the volume's Z range.
#
#   tools/deep_holdout.sh [INPUT] [N...]      (default assets/smoke1.vdb, N = 1 2 4 8 16 32 64 128 4096)
#
# Extra render options (the same for every render) go in ZETA_ARGS, e.g. ZETA_ARGS="--res 320x240".
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
zeta="${ZETA:-$repo/build/zeta}"
input="${1:-$repo/assets/smoke1.vdb}"
shift || true
counts=("$@")
[ ${#counts[@]} -gt 0 ] || counts=(1 2 4 8 16 32 64 128 4096)
read -r -a extra <<< "${ZETA_ARGS:---res 320x240}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# The worst |diff| of `zeta diff A B`, and its RMS.
worst() { "$zeta" diff "$1" "$2" | awk '/^max/ {m = $4; for (i = 6; i <= 10; i += 2) if ($i > m) m = $i} /^rms/ {r = $2} END {print m, r}'; }

"$zeta" render "$input" "${extra[@]}" -o "$work/flat.exr" --deep "$work/probe.exr" --deep-samples 4096 > /dev/null
read -r zmin zmax < <("$zeta" diff "$work/flat.exr" "$work/probe.exr" | sed -n 's/.*, Z \([0-9.e+-]*\) to \([0-9.e+-]*\),.*/\1 \2/p')
depths=()
for f in 0.3 0.5 0.7; do depths+=("$(awk -v a="$zmin" -v b="$zmax" -v f="$f" 'BEGIN {printf "%.6g", a + f * (b - a)}')"); done
for z in "${depths[@]}"; do "$zeta" render "$input" "${extra[@]}" -o "$work/clip_$z.exr" --clip "0,$z" > /dev/null; done

echo "input $(basename "$input") ${extra[*]}; Z $zmin to $zmax; holdouts at ${depths[*]}"
echo
echo "| --deep-samples | samples (most a pixel) | deep file | flattened vs flat: max | holdout vs clip: max | RMS |"
echo "|---:|---:|---:|---:|---:|---:|"
for n in "${counts[@]}"; do
    "$zeta" render "$input" "${extra[@]}" --deep "$work/deep.exr" --deep-samples "$n" > /dev/null
    summary="$("$zeta" diff "$work/flat.exr" "$work/deep.exr" | head -1)"
    samples="$(sed -n 's/.*, \([0-9]*\) samples in.*(at most \([0-9]*\),.*/\1 (\2)/p' <<< "$summary")"
    read -r flatMax _ < <(worst "$work/flat.exr" "$work/deep.exr")
    hmax=0 hsum=0
    for z in "${depths[@]}"; do
        "$zeta" flatten "$work/deep.exr" -o "$work/held.exr" --holdout "$z" > /dev/null
        read -r m r < <(worst "$work/held.exr" "$work/clip_$z.exr")
        hmax="$(awk -v a="$hmax" -v b="$m" 'BEGIN {print (b > a ? b : a)}')"
        hsum="$(awk -v a="$hsum" -v b="$r" 'BEGIN {print a + b * b}')"
    done
    rms="$(awk -v s="$hsum" -v n="${#depths[@]}" 'BEGIN {printf "%.3g", sqrt(s / n)}')"
    size="$(du -k "$work/deep.exr" | cut -f1)"
    echo "| $n | $samples | $size KiB | $flatMax | $hmax | $rms |"
done
