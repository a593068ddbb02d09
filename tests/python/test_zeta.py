"""The `zeta` Python module: pyopenvdb grids in, NumPy arrays out, progress as a callable,
the GIL released while rendering, Ctrl-C as a cancel, errors as exceptions.

Run by ctest under Debian's /usr/bin/python3 (the one python3-openvdb installs into), with
PYTHONPATH holding the built module.
"""
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time

import numpy as np
import pyopenvdb as vdb
import pytest

import zeta

SMOKE = os.path.join(os.environ.get("ZETA_SHARED_ASSETS", ""), "smoke1.vdb")


def cube_grid(half=8, value=0.5, name="density"):
    """A cube of constant density, voxel by voxel."""
    grid = vdb.FloatGrid(0.0)
    grid.name = name
    acc = grid.getAccessor()
    for i in range(-half, half):
        for j in range(-half, half):
            for k in range(-half, half):
                acc.setValueOn((i, j, k), value)
    return grid


def test_a_pyopenvdb_grid_renders_bit_for_bit_as_its_file(tmp_path):
    grid = cube_grid()
    path = str(tmp_path / "cube.vdb")
    vdb.write(path, grids=[grid])
    from_file = zeta.render(path, res=(40, 30))
    from_memory = zeta.render(grid, res=(40, 30))
    assert from_memory["image"].shape == (30, 40, 4)
    assert from_memory["image"].dtype == np.float32
    assert np.array_equal(from_file["image"], from_memory["image"])
    assert from_memory["image"][..., 3].max() > 0.5


def test_aovs_stats_and_crop():
    grid = cube_grid()
    whole = zeta.render(grid, res=(40, 30), aovs=["transmittance", "depth"])
    assert sorted(whole["aovs"]) == ["depth.Z", "depth_mean.Z", "transmittance.B", "transmittance.G", "transmittance.R"]
    assert whole["aovs"]["depth.Z"].shape == (30, 40)
    assert whole["stats"]["samples"] > 0 and whole["stats"]["rays"] == 1200
    part = zeta.render(grid, res=(40, 30), aovs=["transmittance", "depth"], crop=(5, 7, 25, 19))
    assert part["window"] == (5, 7, 25, 19)
    assert np.array_equal(part["image"], whole["image"][7:19, 5:25])
    band = zeta.render(grid, res=(40, 30), tile=(1, 3))
    assert np.array_equal(band["image"], whole["image"][10:20])


def test_a_dict_binds_density_and_emission_grids():
    density = cube_grid()
    emission = cube_grid(value=2.0, name="heat")
    dark = zeta.render({"density": density}, res=(20, 15), emission=(0, 0, 0))
    lit = zeta.render({"density": density, "emission": emission}, res=(20, 15), emission=(0, 0, 0))
    assert dark["image"][..., :3].max() == 0.0
    assert lit["image"][..., :3].max() > 0.1


def test_the_vdb_render_model():
    result = zeta.render(cube_grid(), model="vdb_render", res=(32, 24), translate=(0, 0, 40))
    assert result["image"].shape == (24, 32, 4)
    assert result["stats"]["shadow_samples"] > 0
    # Its shadow packets and primary lanes render the scalar path's image.
    scalar = zeta.render(cube_grid(), model="vdb_render", res=(32, 24), translate=(0, 0, 40), simd="off")
    assert np.max(np.abs(scalar["image"] - result["image"])) <= 1e-6
    assert scalar["stats"]["shadow_samples"] == result["stats"]["shadow_samples"]
    with pytest.raises(zeta.InputError, match="simd: neon is not one of auto, off, avx2 or avx512"):
        zeta.render(cube_grid(), model="vdb_render", simd="neon")


def test_progress_is_called_and_reaches_one():
    seen = []
    zeta.render(cube_grid(), res=(64, 48), progress=seen.append)
    assert seen and seen[-1] == 1.0
    assert all(0.0 <= f <= 1.0 for f in seen)
    assert seen == sorted(seen)


def test_the_gil_is_released_while_rendering():
    """Another Python thread keeps running during a render of a second or so (640x480 at step 0.05: the telescoped kernel renders 320x240 in 0.15 s)."""
    ticks = []
    stop = threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.005)

    thread = threading.Thread(target=tick)
    thread.start()
    t0 = time.monotonic()
    zeta.render(cube_grid(half=24), res=(640, 480), step=0.05, threads=1)
    t1 = time.monotonic()
    stop.set()
    thread.join()
    during = [t for t in ticks if t0 < t < t1]
    assert t1 - t0 > 0.2, "the render is too quick to tell"
    assert len(during) > 10


def test_an_exception_in_progress_stops_the_render():
    def fail(fraction):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        zeta.render(cube_grid(half=24), res=(320, 240), step=0.05, progress=fail)


def test_ctrl_c_cancels_with_keyboard_interrupt(tmp_path):
    script = tmp_path / "render.py"
    script.write_text(textwrap.dedent("""
        import sys, time, pyopenvdb as vdb, zeta
        grid = vdb.FloatGrid(0.0)
        acc = grid.getAccessor()
        for i in range(-24, 24):
            for j in range(-24, 24):
                for k in range(-24, 24):
                    acc.setValueOn((i, j, k), 0.5)
        print("rendering", flush=True)
        t0 = time.monotonic()
        try:
            zeta.render(grid, res=(1280, 960), step=0.01)
            print("finished")
        except KeyboardInterrupt:
            print("interrupted", time.monotonic(), flush=True)
    """))
    env = dict(os.environ)
    proc = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, text=True, env=env)
    assert proc.stdout.readline().strip() == "rendering"
    time.sleep(0.5)
    sent = time.monotonic()
    proc.send_signal(signal.SIGINT)
    out, _ = proc.communicate(timeout=30)
    words = out.split()
    assert words[0] == "interrupted", out
    assert float(words[1]) - sent < 0.5, "Ctrl-C took too long to stop the render"


def test_bad_input_raises_errors_naming_it():
    grid = cube_grid()
    with pytest.raises(zeta.InputError, match="--step"):
        zeta.render(grid, step=-1.0)
    with pytest.raises(zeta.InputError, match="missing.vdb"):
        zeta.render("/nonexistent/missing.vdb")
    with pytest.raises(TypeError, match="bogus"):
        zeta.render(grid, bogus=1)
    with pytest.raises(TypeError, match="pyopenvdb"):
        zeta.render(42)
    assert issubclass(zeta.InputError, ValueError)


def test_a_setting_of_the_wrong_type_raises_input_error_naming_it_and_its_type():
    grid = cube_grid()
    with pytest.raises(zeta.InputError, match=r"res: expected a pair of integers \(width, height\), got '64x48'"):
        zeta.render(grid, res="64x48")
    with pytest.raises(zeta.InputError, match="step: expected a number, got 'fast'"):
        zeta.render(grid, step="fast")
    with pytest.raises(zeta.InputError, match="jitter: expected True or False"):
        zeta.render(grid, jitter="yes")
    with pytest.raises(zeta.InputError, match="background: expected 3 numbers"):
        zeta.render(grid, background="black")


def test_a_choice_is_read_from_the_one_option_table():
    grid = cube_grid()
    with pytest.raises(zeta.InputError, match="sampler: cubic is not one of trilinear or nearest"):
        zeta.render(grid, sampler="cubic")
    with pytest.raises(zeta.InputError, match="quadrature: simpson is not one of riemann, max, linear or exact"):
        zeta.render(grid, quadrature="simpson")
    zeta.render(grid, res=(8, 6), quadrature="linear", zeta="exact")
    with pytest.raises(zeta.InputError, match="shadows: maps is not one of exact, cache or map"):
        zeta.render(grid, shadows="maps")
    with pytest.raises(zeta.InputError, match="shadows: map is not a mode of model='vdb_render'"):
        zeta.render(grid, model="vdb_render", shadows="map")
    with pytest.raises(zeta.InputError, match="simd: neon is not one of auto, off, avx2 or avx512"):
        zeta.render(grid, simd="neon")
    # The scalar path and the widest SIMD form render the same image (to 1e-6; identical here).
    scalar = zeta.render(grid, res=(16, 12), simd="off")["image"]
    widest = zeta.render(grid, res=(16, 12), simd="auto")["image"]
    assert np.max(np.abs(scalar - widest)) <= 1e-6 and np.max(scalar[..., 3]) > 0.1


def test_fov_with_ortho_is_refused_as_on_the_command_line():
    with pytest.raises(zeta.InputError, match="--fov and --ortho"):
        zeta.render(cube_grid(), res=(8, 6), fov=30.0, ortho=10.0)


def test_an_empty_image_says_why():
    empty = vdb.FloatGrid(0.0)
    empty.name = "density"
    result = zeta.render(empty, res=(8, 6))
    assert any("no active voxels" in w for w in result["stats"]["warnings"]), result["stats"]["warnings"]


@pytest.mark.skipif(not os.path.exists(SMOKE), reason="needs ../shared/assets/real/smoke1.vdb")
def test_a_real_file_by_path():
    result = zeta.render(SMOKE, res=(32, 24))
    assert 0.01 < result["image"][..., 3].mean() < 0.99
    assert "smoke1.vdb" in result["stats"]["grid"]


def test_a_cancel_token_stops_a_render_from_another_thread():
    token = zeta.CancelToken()
    threading.Timer(0.2, token.cancel).start()
    t0 = time.monotonic()
    with pytest.raises(zeta.Cancelled):
        zeta.render(cube_grid(half=24), res=(1280, 960), step=0.01, cancel=token)
    assert time.monotonic() - t0 < 0.2 + 0.5
    assert token.cancelled


def test_the_pipeline_example_renders_with_progress_and_a_cancel():
    example = os.path.join(os.path.dirname(__file__), "..", "..", "examples", "python_pipeline.py")
    out = subprocess.run([sys.executable, example], capture_output=True, text=True, timeout=120, check=True).stdout
    assert "progress 100%" in out, out
    assert "rendered 320x240" in out, out
    assert out.strip().endswith("cancelled"), out


def test_motion_blur_and_clip_from_grids_in_memory():
    density = vdb.FloatGrid()
    density.fill((0, 0, 0), (15, 15, 15), 1.0)
    velocity = vdb.Vec3SGrid((12.0, 0.0, 0.0))
    still = zeta.render(density, res=(40, 30), extinction=0.2)
    blurred = zeta.render({"density": density, "velocity": velocity}, res=(40, 30), extinction=0.2,
                          motion_blur=True, fps=1.0, shutter=(-0.5, 0.5), motion_samples=8)
    assert blurred["stats"]["rays"] == 8 * still["stats"]["rays"]
    assert np.abs(blurred["image"] - still["image"]).max() > 0.05
    clipped = zeta.render(density, res=(40, 30), extinction=0.2, clip=(0.0, 1e-3))
    assert clipped["image"].max() == 0.0
    with pytest.raises(zeta.InputError, match="shutter: expected a pair of numbers"):
        zeta.render(density, motion_blur=True, shutter="0,1")


def test_a_deep_image_comes_back_as_arrays_that_flatten_to_the_image():
    density = vdb.FloatGrid()
    density.fill((0, 0, 0), (15, 15, 15), 0.5)
    r = zeta.render(density, res=(24, 18), extinction=0.3, deep=True, deep_samples=4, aovs=["emission"])
    deep = r["deep"]
    assert deep["counts"].shape == (18, 24) and deep["counts"].max() <= 4
    assert deep["samples"].shape == (int(deep["counts"].sum()), 6)
    assert deep["layers"] == ["emission.R", "emission.G", "emission.B"]
    flat = np.zeros((18 * 24, 4))
    first = np.concatenate(([0], np.cumsum(deep["counts"].ravel()))).astype(np.int64)
    for p in range(18 * 24):
        for s in deep["samples"][first[p]:first[p + 1]]:
            flat[p] += (1.0 - flat[p, 3]) * s[:4]
    assert np.abs(flat.reshape(18, 24, 4) - r["image"]).max() < 1e-5


def test_path_tracing_returns_its_variance_and_is_lit_by_its_sky():
    density = vdb.FloatGrid()
    density.fill((0, 0, 0), (15, 15, 15), 1.0)
    common = dict(res=(24, 18), extinction=0.1, emission=(0.0, 0.0, 0.0), background=(1.0, 1.0, 1.0))
    march = zeta.render(density, **common)
    path = zeta.render(density, integrator="path", spp=8, max_bounces=4, seed=2, aovs=["variance"], **common)
    assert path["stats"]["rays"] == 8 * march["stats"]["rays"]
    assert path["stats"]["majorant_violations"] == 0
    assert set(path["aovs"]) == {"variance.R", "variance.G", "variance.B"}
    # No scattering: the path's image is the march's (a sky seen through the box) in expectation.
    sigma = np.sqrt(path["aovs"]["variance.R"]).mean()
    assert abs(path["image"][..., 0].mean() - march["image"][..., 0].mean()) < 4 * sigma + 1e-3
    with pytest.raises(zeta.InputError, match="integrator: mc is not one of march or path"):
        zeta.render(density, integrator="mc")
    with pytest.raises(zeta.InputError, match="--spp 0: must be 1 to"):
        zeta.render(density, integrator="path", spp=0)
