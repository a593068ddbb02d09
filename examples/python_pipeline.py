#!/usr/bin/python3
"""A pipeline script in Python: render a grid made in memory with progress, then cancel a
second, heavier render from another thread. Debian's python3 (pyopenvdb lives there), with
the zeta module on PYTHONPATH (build/python, or an installed PREFIX/lib/python3/dist-packages).

Usage: examples/python_pipeline.py
"""
import threading

import pyopenvdb as vdb
import zeta

# A fog cube built in memory, as a DCC would hand it over: no file round trip.
grid = vdb.FloatGrid(0.0)
grid.name = "density"
acc = grid.getAccessor()
for i in range(-16, 16):
    for j in range(-16, 16):
        for k in range(-16, 16):
            acc.setValueOn((i, j, k), 0.2)

shown = set()


def progress(fraction):
    quarter = int(fraction * 4)
    if quarter not in shown:
        shown.add(quarter)
        print(f"progress {quarter * 25}%", flush=True)


result = zeta.render(grid, res=(320, 240), aovs=["transmittance"], progress=progress)
rgba = result["image"]
print(f"rendered {rgba.shape[1]}x{rgba.shape[0]}, {result['stats']['samples']} samples, "
      f"alpha at the centre {rgba[120, 160, 3]:.4f}")

# A heavier render, cancelled from another thread a moment after it starts.
token = zeta.CancelToken()
threading.Timer(0.3, token.cancel).start()
try:
    zeta.render(grid, res=(1280, 960), step=0.02, cancel=token)
    print("not cancelled")
except zeta.Cancelled:
    print("cancelled")
