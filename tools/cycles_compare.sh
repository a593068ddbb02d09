#!/usr/bin/env bash
# Side by side with Blender Cycles 3.4 (Debian 12: apt-get install -y --no-install-recommends
# blender): the same smoke1 scene rendered by both, timed, each image's RMSE against its own
# renderer's converged reference per spp, and the two references compared against their noise.
#
# Scene: assets/smoke1.vdb, sigma_a 0.22 and sigma_s 1.98 per unit density per world unit,
# Henyey-Greenstein g, one sun (angle 0; zeta's directional intensity = Cycles' Sun strength,
# both the irradiance normal to the light), a uniform 0.1 grey world, a 320x240 camera of
# vertical fov 40 through pixel centres (Cycles' Blackman-Harris filter narrowed to 0.01 px).
#
# Blender 3.4 places VDB voxel values half a voxel off OpenVDB's convention (values at integer
# index points, as zeta reads them): the Blender object is moved by -voxel/2 on every axis to
# compensate (--shift overrides). Measured against zeta's march, 128 spp: RMS difference 0.0081
# unshifted, 0.0146 at +voxel/2, 0.0026 at -voxel/2 (noise 0.0018); moving zeta's volume a
# further +-0.1 voxel on any axis, or scaling it by +-half a voxel, only raises it.
#
# Cycles ray-marches heterogeneous volumes: bias of the mean at 64 spp against zeta, by
# --step-rate (voxels a step): 1: +0.6%, 0.5: +0.2%, 0.25: +0.08%, 0.125: +0.05%.
set -euo pipefail

usage() {
  cat <<'EOF'
usage: tools/cycles_compare.sh [--validate-single] [OPTIONS]

  (default)          full mode: zeta --integrator path against Cycles with --bounces; the
                     world lights the volume in both (needs zeta's path integrator)
  --validate-single  zeta's march integrator (single scattering, exact shadows, deterministic)
                     against Cycles with 0 bounces (direct light only) and a world seen only
                     by camera rays; zeta is rendered once, its image is its reference

  --cycles-spp LIST      Cycles sweep (default 16,64,256; full mode 4,16,64)
  --zeta-spp LIST        zeta sweep, full mode (default 4,16,64,256)
  --reference-spp C[,Z]  spp of the converged references, Cycles[,zeta]
                         (default 512; full mode 256,1024: Cycles takes ~1.4 s a
                         sample at 16 bounces here, 8 min for the default full mode)
  --bounces N            zeta --max-bounces N (default 16); Cycles gets --cycles-bounces
  --cycles-bounces M     Cycles' max/volume bounces (default N-1: Cycles counts bounces after
                         the first scattering event, 0 = single scattering)
  --g G                  Henyey-Greenstein anisotropy (default 0)
  --sun-strength S       zeta intensity = Cycles Sun strength (default 4)
  --step-rate R          Cycles volume_step_rate: steps of R voxels (default 0.25)
  --shift S              Blender object translation per axis (default: -voxel/2)
  --seed S               seed of the sweeps; references use S+1000 (default 0)
  --threads N            threads of both renderers (default 2)
  --out DIR              keep scenes, images, logs and results.csv there (default: a new
                         temporary folder)
  -h, --help
EOF
}

repo="$(cd "$(dirname "$0")/.." && pwd)"
zeta="${ZETA:-$repo/build/zeta}"
blender="${BLENDER:-blender}"
vdb="$repo/assets/smoke1.vdb"
mode=full cycles_spp="" zeta_spp=4,16,64,256 ref_spp="" bounces=16 cycles_bounces=""
g=0 sun=4 step_rate=0.25 shift="" seed=0 threads=2 out=""
while (($#)); do
  case "$1" in
    --validate-single) mode=single; shift ;;
    --cycles-spp) cycles_spp="$2"; shift 2 ;;
    --zeta-spp) zeta_spp="$2"; shift 2 ;;
    --reference-spp) ref_spp="$2"; shift 2 ;;
    --bounces) bounces="$2"; shift 2 ;;
    --cycles-bounces) cycles_bounces="$2"; shift 2 ;;
    --g) g="$2"; shift 2 ;;
    --sun-strength) sun="$2"; shift 2 ;;
    --step-rate) step_rate="$2"; shift 2 ;;
    --shift) shift="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "cycles_compare.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
if [[ $mode == single ]]; then
  cycles_spp="${cycles_spp:-16,64,256}" ref_spp="${ref_spp:-512}" cycles_bounces=0
else
  cycles_spp="${cycles_spp:-4,16,64}" ref_spp="${ref_spp:-256,1024}"
  cycles_bounces="${cycles_bounces:-$((bounces - 1))}"
fi
cycles_ref="${ref_spp%%,*}" zeta_ref="${ref_spp#*,}"

# Debian's blender, installed here rather than by tools/setup.sh: only this tool needs it, and
# it is several hundred MB that CI's fresh clones would fetch for nothing.
if [[ -z ${BLENDER:-} ]] && ! command -v blender >/dev/null; then
  echo "cycles_compare.sh: installing Debian's blender"
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends blender >/dev/null
fi
command -v "$blender" >/dev/null || { echo "cycles_compare.sh: no blender (apt-get install -y --no-install-recommends blender)" >&2; exit 1; }
[[ -x $zeta ]] || { echo "cycles_compare.sh: no zeta at $zeta (build it, or set ZETA)" >&2; exit 1; }
# (Not `| grep -q`: it stops reading, and pipefail counts the writer's SIGPIPE as a failure.)
if [[ $mode == full && $("$zeta" render --help) != *--integrator* ]]; then
  echo "cycles_compare.sh: $zeta has no --integrator option (the path integrator); the full mode" >&2
  echo "needs it. Run tools/cycles_compare.sh --validate-single for the single-scattering check." >&2
  exit 1
fi
out="${out:-$(mktemp -d /tmp/cycles_compare.XXXXXX)}"
mkdir -p "$out"
out="$(cd "$out" && pwd)"

# The half-voxel compensation, from the grid's own voxel size.
voxel="$("$zeta" info "$vdb" | sed -n 's/^ *voxel size *(\([0-9.e+-]*\),.*/\1/p' | head -1)"
shift="${shift:-$(awk -v v="$voxel" 'BEGIN { printf "%.6f", -v / 2 }')}"

eye=30,45,150 lookat=-7.4,40.5,0.5 fov=40 res=320x240 sun_dir=-1,1,1 bg=0.1
cat >"$out/scene.json" <<EOF
{"volume": {"file": "$vdb", "density": "density"},
 "medium": {"absorption": 0.22, "scattering": 1.98, "anisotropy": $g},
 "lights": [{"type": "directional", "direction": [$sun_dir], "color": [1, 1, 1], "intensity": $sun}],
 "camera": {"eye": [$eye], "lookat": [$lookat], "up": [0, 1, 0], "fov": $fov},
 "render": {"resolution": [${res/x/, }], "background": $bg, "threads": $threads},
 "outputs": [{"path": "unused.exr"}]}
EOF

# Timings are whole-machine: another job on these cores (a build) slows both renderers.
echo "mode $mode; out $out; load average $(cut -d' ' -f1-3 /proc/loadavg)"
echo "scene: smoke1.vdb sigma_a 0.22 sigma_s 1.98 g $g; sun toward [$sun_dir] strength $sun; world $bg;" \
     "eye [$eye] lookat [$lookat] fov $fov $res"
echo "Cycles: CPU $threads threads, filter 0.01 px, bounces $cycles_bounces, step rate $step_rate," \
     "object shifted by $shift per axis (half a voxel of $voxel: Blender's VDB voxel offset)"
[[ $mode == full ]] && echo "zeta: --integrator path --max-bounces $bounces"

now() { echo "$EPOCHREALTIME"; }
rows=()   # NAME:SPP:SECONDS:RENDER_SECONDS:IMAGE for exr_stats.py

# cycles SPP SEED IMAGE: renders; sets $sec (the whole process) and $render_s (Cycles' own).
cycles() {
  local t0 t1 log="$out/${3%.exr}.log"
  local extra=(--bounces="$cycles_bounces")
  [[ $mode == single ]] && extra+=(--background-camera-only)
  t0=$(now)
  "$blender" -b --factory-startup --python-exit-code 1 --python "$repo/tools/cycles/render_cycles.py" -- \
    --vdb="$vdb" --out="$out/$3" --eye="$eye" --lookat="$lookat" --fov="$fov" --res="$res" \
    --sun-dir="$sun_dir" --sun-strength="$sun" --background="$bg,$bg,$bg" --g="$g" \
    --spp="$1" --seed="$2" --threads="$threads" --step-rate="$step_rate" --shift="$shift,$shift,$shift" \
    "${extra[@]}" >"$log" 2>&1 || { echo "cycles_compare.sh: Blender failed, see $log" >&2; tail -5 "$log" >&2; exit 1; }
  t1=$(now)
  # Blender's own ' Time: 00:01.98 (Saving: ...)' line: sync, render and save.
  render_s=$(awk '/^ Time: /{ split($2, a, ":"); print a[1] * 60 + a[2] }' "$log")
  sec=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }')
}

# zeta_render SPP SEED IMAGE: the same for zeta (its march integrator when SPP is 0).
zeta_render() {
  local t0 t1 log="$out/${3%.exr}.log"
  # March: steps of a quarter voxel bring its quadrature bias (~0.2% of the mean, 0.001 RMS at the
  # defaults 0.5 and 1) down to that of --reference (16 min here) for 6 s.
  local extra=(--step 0.25 --shadow-step 0.25)
  (($1)) && extra=(--integrator path --spp "$1" --max-bounces "$bounces" --seed "$2")
  t0=$(now)
  "$zeta" render "$out/scene.json" -o "$out/$3" "${extra[@]}" >"$log" 2>&1 ||
    { echo "cycles_compare.sh: zeta failed, see $log" >&2; tail -5 "$log" >&2; exit 1; }
  t1=$(now)
  render_s=$(sed -n 's/.*wrote .*, \([0-9.]*\) s)$/\1/p' "$log")
  sec=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }')
}

echo "rendering (a line per image)..."
# References use other seeds than the sweeps: Cycles' first n samples of a render of N are its
# render of n with the same seed, and RMSE against the reference assumes independent noise.
cycles "$cycles_ref" $((seed + 1000)) cycles_ref.exr; echo "  cycles ref $cycles_ref spp: ${sec} s"
if [[ $mode == single ]]; then
  zeta_render 0 0 zeta_ref.exr; echo "  zeta march: ${sec} s"
  zeta_ref=0
  rows+=("zeta:0:$sec:$render_s:$out/zeta_ref.exr")
  mask=zeta_ref.exr
else
  # The volume's pixels from a march render: its alpha is 1 - transmittance, whatever the path
  # integrator writes there.
  zeta_render 0 0 zeta_mask.exr; mask=zeta_mask.exr
  zeta_render "$zeta_ref" $((seed + 1000)) zeta_ref.exr; echo "  zeta ref $zeta_ref spp: ${sec} s"
  for n in ${zeta_spp//,/ }; do
    zeta_render "$n" "$seed" "zeta_$n.exr"; echo "  zeta $n spp: ${sec} s"
    rows+=("zeta:$n:$sec:$render_s:$out/zeta_$n.exr")
  done
fi
for n in ${cycles_spp//,/ }; do
  cycles "$n" "$seed" "cycles_$n.exr"; echo "  cycles $n spp: ${sec} s"
  rows+=("cycles:$n:$sec:$render_s:$out/cycles_$n.exr")
done

echo
args=(--csv "$out/results.csv" --mask "$out/$mask"
      --ref "cycles=$cycles_ref:$out/cycles_ref.exr" --ref "zeta=$zeta_ref:$out/zeta_ref.exr")
for r in "${rows[@]}"; do args+=(--row "$r"); done
"$blender" -b --factory-startup --python-exit-code 1 --python "$repo/tools/cycles/exr_stats.py" -- "${args[@]}" \
  --diff-png "$out/diff.png" 2>&1 |
  grep -v '^Blender \|^Blender quit\|^$'
echo "(seconds: the whole process, Blender start-up included; render_s: Cycles' log 'Time:'" \
     "(sync, render, save) or zeta's 'wrote' time; rmse: RGB, all pixels, against the same" \
     "renderer's reference; results.csv in $out)"
