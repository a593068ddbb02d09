"""The numbers of tools/cycles_compare.sh, in Blender's Python (it bundles NumPy and reads EXR):

  blender -b --factory-startup --python tools/cycles/exr_stats.py -- [--csv F] \
      --ref NAME=SPP:IMAGE ... --row NAME:SPP:SECONDS:RENDER_SECONDS:IMAGE ... [--mask IMAGE]

Per row: the RGB RMSE against its renderer's reference. Then reference against reference:
the RMS and mean of their difference over the volume's pixels (alpha of --mask above 0.01),
beside the noise the two references carry. A reference's noise is extrapolated from its
renderer's two best rows (RMSE over the same pixels): noise(n) = c n^-a, a fitted to them
within [0.5, 1] (Cycles' QMC beats 1/sqrt(n) here), and RMSE(n)^2 = noise(n)^2 + noise(N)^2
for independent renders of n and N samples. SPP 0 marks a deterministic image (zeta's
march): no noise.
"""
import argparse
import math
import sys

import bpy
import numpy as np


def load(path):
    img = bpy.data.images.load(path, check_existing=False)
    img.colorspace_settings.name = "Non-Color"  # the EXR's numbers, untouched
    w, h = img.size
    px = np.empty(w * h * 4, np.float32)
    img.pixels.foreach_get(px)
    bpy.data.images.remove(img)
    return px.reshape(h, w, 4)[::-1].astype(np.float64)  # Blender stores rows bottom-up


def rms(x):
    return float(np.sqrt(np.mean(np.square(x))))


def main():
    p = argparse.ArgumentParser(prog="exr_stats.py")
    p.add_argument("--ref", action="append", default=[])
    p.add_argument("--row", action="append", default=[])
    p.add_argument("--mask"); p.add_argument("--csv"); p.add_argument("--diff-png")
    args = p.parse_args(sys.argv[sys.argv.index("--") + 1:])

    mask = load(args.mask)[..., 3] > 0.01 if args.mask else None
    refs = {}
    for r in args.ref:
        name, rest = r.split("=", 1)
        spp, path = rest.split(":", 1)
        refs[name] = (int(spp), load(path)[..., :3])

    lines = [("renderer", "spp", "seconds", "render_s", "rmse", "rmse*sqrt(spp)")]
    noise = {name: 0.0 for name, (n, _) in refs.items()}
    errs = {}  # name: [(spp, RMSE over the mask)]
    for r in args.row:
        name, spp, sec, rsec, path = r.split(":", 4)
        n = int(spp)
        if n == 0:  # deterministic, its own reference
            lines.append((name, "march", sec, rsec, "-", "-"))
            continue
        d = load(path)[..., :3] - refs[name][1]
        e = rms(d)
        lines.append((name, spp, sec, rsec, f"{e:.6f}", f"{e * math.sqrt(n):.4f}"))
        errs.setdefault(name, []).append((n, rms(d[mask]) if mask is not None else e))
    slopes = {}
    for name, ne in errs.items():
        ne.sort()
        (n1, e1), (n, e) = ne[-2] if len(ne) > 1 else ne[-1], ne[-1]
        a = math.log(e1 / e) / math.log(n / n1) if n > n1 and e1 > e > 0 else 0.5
        slopes[name] = a = min(max(a, 0.5), 1.0)
        N = refs[name][0]
        noise[name] = e / math.sqrt(1 + (N / n) ** (2 * a))
    for name, (N, _) in refs.items():
        lines.append((name, f"ref {N}" if N else "ref", "", "", "0", ""))

    widths = [max(len(l[i]) for l in lines) for i in range(6)]
    for l in lines:
        print("  ".join(c.rjust(wd) for c, wd in zip(l, widths)))
    if args.csv:
        with open(args.csv, "w") as f:
            f.write("\n".join(",".join(l) for l in lines) + "\n")

    if len(refs) == 2 and mask is not None:
        (a, (_, A)), (b, (_, B)) = refs.items()
        m = mask
        d = (A - B)[m]
        comb = math.hypot(noise[a], noise[b])
        print(f"\n{a} ref - {b} ref over the volume's {int(m.sum())} pixels (alpha > 0.01), RGB:")
        print(f"  rms diff {rms(d):.6f}   combined reference noise {comb:.6f}"
              f"   ({a} {noise[a]:.6f}, {b} {noise[b]:.6f}: extrapolated as n^-"
              + ", n^-".join(f"{slopes[k]:.2f} ({k})" for k in slopes) + ")")
        mean_a, mean_b = float(A[m].mean()), float(B[m].mean())
        # Pixel noise is independent (channels are not): the mean's noise is the pixels' / sqrt(count).
        mean_noise = comb / math.sqrt(m.sum())
        print(f"  mean diff {d.mean():+.6f} (noise of the mean ~{mean_noise:.6f})"
              f"   mean {a} {mean_a:.6f}, {b} {mean_b:.6f}, ratio {mean_a / mean_b:.5f}")
        print(f"  rms diff / mean {b} {rms(d) / mean_b:.4f}")
        if args.diff_png:
            write_diff(args.diff_png, (A - B).mean(axis=2), 4 * max(rms(d), 1e-12))
            print(f"  {args.diff_png}: {a} - {b}, red > 0, blue < 0, full at 4x the rms diff")


def write_diff(path, d, full):
    """The signed difference as a PNG: its structure tells a mapping error from noise."""
    h, w = d.shape
    x = np.clip(d / full, -1, 1)
    rgba = np.stack([np.maximum(x, 0), np.zeros_like(x), np.maximum(-x, 0), np.ones_like(x)], -1)
    img = bpy.data.images.new("diff", w, h, alpha=True, float_buffer=False)
    img.pixels.foreach_set(rgba[::-1].astype(np.float32).ravel())
    img.filepath_raw, img.file_format = path, "PNG"
    img.save()


main()
