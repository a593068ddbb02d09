#!/usr/bin/env bash
# Renders one set of commands with two zeta builds and compares the images byte for byte (the
# EXR files carry every zeta:* attribute, so equal files are equal pixels and settings):
#
#   tools/image_parity.sh BEFORE_ZETA AFTER_ZETA [FOLDER]
#
# e.g. a build of main and this tree's build/zeta. The set: the bundled scenes, assets/smoke1.vdb
# and every ../shared/assets/real file (plain, dense, AOVs, shadow cache, each quadrature,
# vdb_render's model) and seven lit scenes on a generated grid with a colour and an emission grid,
# each with and without the dense path, nearest, the shadow cache and AOVs. Prints `differ: N of
# M commands` and each differing one; exits 1 if any image or refusal differs. FOLDER (default: a new
# temporary one) keeps the scenes, images and logs.
set -euo pipefail
before="${1:?usage: tools/image_parity.sh BEFORE_ZETA AFTER_ZETA [FOLDER]}"
after="${2:?usage: tools/image_parity.sh BEFORE_ZETA AFTER_ZETA [FOLDER]}"
work="${3:-$(mktemp -d)}"
repo="$(cd "$(dirname "$0")/.." && pwd)"
real="$repo/../shared/assets/real"
mkdir -p "$work"

# A density blob with a colour (Cd) and an emission (glow) grid, and the lit scenes on it.
/usr/bin/python3 - "$work" <<'PY'
import copy, json, sys
import numpy as np
import pyopenvdb as vdb
work = sys.argv[1]
n = 24
x, y, z = np.mgrid[0:n, 0:n, 0:n]
density = np.clip(1 - np.sqrt((x - 12) ** 2 + (y - 12) ** 2 + (z - 12) ** 2) / 11, 0, None).astype(np.float32)
d, cd, e = vdb.FloatGrid(), vdb.Vec3SGrid((0.25, 0.5, 1.0)), vdb.FloatGrid()
d.copyFromArray(density); d.name = 'density'
cd.copyFromArray(np.stack([x / n, y / n, 1 - z / n], -1).astype(np.float32)); cd.name = 'Cd'
e.copyFromArray(density * density); e.name = 'glow'
for g in (d, cd, e):
    g.transform = vdb.createLinearTransform(0.5)
vdb.write(work + '/blob.vdb', grids=[d, cd, e])
base = {"volume": {"file": work + "/blob.vdb", "density": "density"},
        "medium": {"absorption": 0.3, "scattering": 1.5, "anisotropy": 0.4},
        "lights": [{"type": "directional", "direction": [-1, 1, 1], "color": [1, 0.9, 0.8], "intensity": 5},
                   {"type": "point", "position": [2, 14, 3], "color": 1, "intensity": 40}],
        "ambient": 0.1, "render": {"resolution": [48, 36]}}
def scene(name, volume={}, medium={}, **top):
    s = copy.deepcopy(base)
    s["volume"].update(volume); s["medium"].update(medium); s.update(top)
    json.dump(s, open(f"{work}/{name}.json", "w"))
emission = {"emission": "glow"}
scene("lit")
scene("lit_tint", {"color": "Cd"})
scene("lit_emission", emission, {"emission_scale": 2.0, "emission_color": [1, 0.5, 0.2]})
scene("lit_rgb", medium={"scattering": [0.5, 1.5, 3.0]})
scene("lit_rgb_all", {"color": "Cd", **emission}, {"scattering": [0.5, 1.5, 3.0], "emission_scale": 2.0})
scene("lit_two_directional", {"color": "Cd"},
      lights=[base["lights"][0], {"type": "directional", "direction": [1, 1, 0], "intensity": 2}])
unlit = copy.deepcopy(base); unlit["volume"].update({"color": "Cd", **emission}); unlit["medium"]["scattering"] = 0
unlit["ambient"] = 0; del unlit["lights"]
json.dump(unlit, open(f"{work}/unlit_tint_emission.json", "w"))
PY

# Every command, rendered by both builds.
commands=()
for s in lit lit_tint lit_emission lit_rgb lit_rgb_all lit_two_directional unlit_tint_emission; do
  for extra in "" "--dense" "--sampler nearest" "--shadows cache" "--shadows cache --dense" \
               "--aov transmittance,emission,scatter,depth,samples" \
               "--aov transmittance,scatter,depth --shadows cache --sampler nearest" "--aov transmittance,scatter --dense"; do
    commands+=("$work/$s.json $extra")
  done
done
for s in "$repo"/assets/scenes/*.json; do
  for extra in "" "--dense" "--aov transmittance,scatter,emission,depth,samples" "--shadows cache"; do
    commands+=("$s --res 64x48 $extra")
  done
done
volumes=("$repo/assets/smoke1.vdb")
for f in "$real"/*.vdb; do
  [ -f "$f" ] || continue
  case "$f" in *levelset*) volumes+=("$f --from-level-set") ;; *) volumes+=("$f") ;; esac
done
for v in "${volumes[@]}"; do
  for extra in "" "--dense" "--aov transmittance,depth,samples" "--sampler nearest --quadrature exact" \
               "--quadrature linear" "--quadrature max --dense" "--model vdb_render"; do
    commands+=("$v --res 64x48 $extra")
  done
done

differ=0 images=0
for k in "${!commands[@]}"; do
  for side in before after; do
    zeta=$before; [ "$side" = after ] && zeta=$after
    mkdir -p "$work/$side"
    # shellcheck disable=SC2086  # each command is words on purpose
    if "$zeta" render ${commands[$k]} -o "$work/$side/$k.exr" --threads 2 > "$work/$side/$k.log" 2>&1; then
      echo ok > "$work/$side/$k.status"
    else
      # A refusal is compared by its message (the time and the path aside).
      sed -e "s|$work/$side|OUT|g" "$work/$side/$k.log" > "$work/$side/$k.status"
    fi
  done
  if ! cmp -s "$work/before/$k.status" "$work/after/$k.status"; then
    echo "differ (outcome): ${commands[$k]}"; differ=$((differ + 1)); continue
  fi
  [ -f "$work/before/$k.exr" ] || continue
  images=$((images + 1))
  cmp -s "$work/before/$k.exr" "$work/after/$k.exr" || { echo "differ: ${commands[$k]}"; differ=$((differ + 1)); }
done
echo "differ: $differ of ${#commands[@]} commands ($images images compared; $work)"
[ "$differ" -eq 0 ]
