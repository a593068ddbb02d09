"""Render zeta's comparison scene in Blender Cycles (run by tools/cycles_compare.sh):

  blender -b --factory-startup --python tools/cycles/render_cycles.py -- --vdb F --out F.exr [...]

Builds the scene from nothing (factory settings), so every setting that matters is set here.
Vectors are "x,y,z" in zeta's world coordinates; Blender sees the same coordinates (its Z-up
convention does not matter: the camera and the sun are placed by their own matrices).
Give vectors as --eye=-1,2,3: argparse takes a bare "-1,2,3" for an option.
Prints `cycles_render_seconds S` (scene sync + render + save, Blender start-up excluded).
"""
import argparse
import math
import sys
import time

import bpy
from mathutils import Matrix, Vector


def vec(s):
    v = [float(x) for x in s.split(",")]
    if len(v) != 3:
        raise argparse.ArgumentTypeError(f"expected x,y,z, got {s!r}")
    return Vector(v)


def parse():
    p = argparse.ArgumentParser(prog="render_cycles.py")
    a = p.add_argument
    a("--vdb", required=True); a("--grid", default="density"); a("--out", required=True)
    a("--sigma-a", type=float, default=0.22); a("--sigma-s", type=float, default=1.98)
    a("--density-scale", type=float, default=1.0); a("--g", type=float, default=0.0)
    a("--sun-dir", type=vec, default=vec("-1,1,1"), help="toward the light")
    a("--sun-strength", type=float, default=4.0); a("--sun-color", type=vec, default=vec("1,1,1"))
    a("--background", type=vec, default=vec("0,0,0"))
    a("--background-camera-only", action="store_true",
      help="the world is seen by camera rays but lights nothing (zeta's march integrator)")
    a("--eye", type=vec, required=True); a("--lookat", type=vec, required=True)
    a("--up", type=vec, default=vec("0,1,0")); a("--fov", type=float, default=40.0)
    a("--res", default="320x240"); a("--spp", type=int, default=64); a("--seed", type=int, default=0)
    a("--bounces", type=int, default=0, help="Cycles' count: 0 = direct light only (single scattering)")
    a("--threads", type=int, default=2)
    a("--step-rate", type=float, default=0.25); a("--max-steps", type=int, default=8192)
    a("--shift", type=vec, default=vec("0,0,0"), help="translation of the volume object")
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    return p.parse_args(argv)


def look_at(eye, target, up):
    """Camera matrix: Blender cameras look down local -Z with local +Y up."""
    f = (target - eye).normalized()
    r = f.cross(up).normalized()
    u = r.cross(f)
    m = Matrix((r, u, -f)).transposed()  # columns: right, up, back
    return Matrix.Translation(eye) @ m.to_4x4()


def volume_material(args):
    """Volume Scatter + Volume Absorption fed by the density attribute, each scaled exactly:
    sigma_s = Scatter.Density * Color (white), sigma_a = Absorption.Density * (1 - Color) (black).
    Chosen over Principled Volume, whose absorption colour goes through a sqrt and 1 - colour
    terms: two plain nodes make sigma_a and sigma_s readable off the graph."""
    mat = bpy.data.materials.new("medium")
    mat.use_nodes = True
    mat.cycles.volume_interpolation = "LINEAR"  # trilinear, as zeta
    mat.cycles.homogeneous_volume = False
    nt = mat.node_tree
    nt.nodes.clear()
    attr = nt.nodes.new("ShaderNodeAttribute")
    attr.attribute_name = args.grid

    def scaled(sigma):
        m = nt.nodes.new("ShaderNodeMath")
        m.operation = "MULTIPLY"
        m.inputs[1].default_value = sigma * args.density_scale
        nt.links.new(attr.outputs["Fac"], m.inputs[0])
        return m.outputs[0]

    scatter = nt.nodes.new("ShaderNodeVolumeScatter")
    scatter.inputs["Color"].default_value = (1, 1, 1, 1)
    scatter.inputs["Anisotropy"].default_value = args.g
    nt.links.new(scaled(args.sigma_s), scatter.inputs["Density"])
    absorb = nt.nodes.new("ShaderNodeVolumeAbsorption")
    absorb.inputs["Color"].default_value = (0, 0, 0, 1)
    nt.links.new(scaled(args.sigma_a), absorb.inputs["Density"])
    add = nt.nodes.new("ShaderNodeAddShader")
    nt.links.new(scatter.outputs[0], add.inputs[0])
    nt.links.new(absorb.outputs[0], add.inputs[1])
    out = nt.nodes.new("ShaderNodeOutputMaterial")
    nt.links.new(add.outputs[0], out.inputs["Volume"])
    return mat


def world(args):
    w = bpy.data.worlds.new("world")
    w.use_nodes = True
    nt = w.node_tree
    bg = nt.nodes["Background"]
    bg.inputs["Color"].default_value = (*args.background, 1)
    bg.inputs["Strength"].default_value = 1.0
    if args.background_camera_only:
        # Camera rays see the colour; shadow and bounce rays see black, and the world is not
        # sampled as a light: what zeta's march integrator does with its background.
        black = nt.nodes.new("ShaderNodeBackground")
        black.inputs["Color"].default_value = (0, 0, 0, 1)
        path = nt.nodes.new("ShaderNodeLightPath")
        mix = nt.nodes.new("ShaderNodeMixShader")
        nt.links.new(path.outputs["Is Camera Ray"], mix.inputs["Fac"])
        nt.links.new(black.outputs[0], mix.inputs[1])
        nt.links.new(bg.outputs[0], mix.inputs[2])
        nt.links.new(mix.outputs[0], nt.nodes["World Output"].inputs["Surface"])
        w.cycles.sampling_method = "NONE"
    return w


def main():
    args = parse()
    scene = bpy.context.scene
    for obj in list(bpy.data.objects):  # the factory cube, camera and light
        bpy.data.objects.remove(obj)

    vol = bpy.data.volumes.new("volume")
    vol.filepath = args.vdb
    vol.grids.load()
    vol.render.precision = "FULL"  # default HALF
    vol.render.clipping = 0.0  # default 0.001 drops voxels below it from the bounds
    vol.render.space = "OBJECT"
    vol.render.step_size = 0.0  # automatic: the voxel size, times volume_step_rate
    if args.grid not in [g.name for g in vol.grids]:
        sys.exit(f"render_cycles.py: no grid {args.grid!r} in {args.vdb}")
    obj = bpy.data.objects.new("volume", vol)
    obj.location = args.shift  # the half-voxel compensation (see cycles_compare.sh)
    obj.data.materials.append(volume_material(args))
    scene.collection.objects.link(obj)

    cam_data = bpy.data.cameras.new("camera")
    cam_data.sensor_fit = "VERTICAL"
    cam_data.sensor_height = 24.0
    cam_data.lens = cam_data.sensor_height / (2 * math.tan(math.radians(args.fov) / 2))
    cam_data.clip_start, cam_data.clip_end = 1e-3, 1e6  # default clip_end 100 would cut the volume
    cam = bpy.data.objects.new("camera", cam_data)
    cam.matrix_world = look_at(args.eye, args.lookat, args.up)
    scene.collection.objects.link(cam)
    scene.camera = cam

    sun_data = bpy.data.lights.new("sun", "SUN")
    sun_data.energy = args.sun_strength  # W/m^2: irradiance normal to the light, as zeta's intensity
    sun_data.color = args.sun_color
    sun_data.angle = 0.0  # a delta light, as zeta's directional light
    sun = bpy.data.objects.new("sun", sun_data)
    # A sun shines down its local -Z: local +Z points toward the light.
    sun.matrix_world = look_at(Vector((0, 0, 0)), -args.sun_dir,
                               Vector((0, 0, 1)) if abs(args.sun_dir.normalized().z) < 0.9 else Vector((1, 0, 0)))
    scene.collection.objects.link(sun)
    scene.world = world(args)

    r, c = scene.render, scene.cycles
    r.engine = "CYCLES"
    c.device = "CPU"
    r.threads_mode, r.threads = "FIXED", args.threads
    w, h = (int(x) for x in args.res.split("x"))
    r.resolution_x, r.resolution_y, r.resolution_percentage = w, h, 100
    r.pixel_aspect_x = r.pixel_aspect_y = 1.0
    r.film_transparent = False
    r.use_compositing = r.use_sequencer = False
    c.samples, c.seed, c.use_animated_seed = args.spp, args.seed, False
    c.use_denoising = c.use_preview_denoising = False
    c.use_adaptive_sampling = False
    c.sample_clamp_direct = c.sample_clamp_indirect = 0.0  # default indirect clamp is 10
    if hasattr(c, "use_light_tree"):  # Blender 3.5+
        c.use_light_tree = False
    # Cycles' default pixel filter is Blackman-Harris 1.5 px wide; 0.01 (the minimum) puts every
    # sample at the pixel centre, as zeta's camera rays. Not "BOX": Cycles 3.4 ignores its width
    # (measured: Box 0.01 and Box 1 give identical images, the pixel's whole area, visibly softer).
    c.pixel_filter_type, c.filter_width = "BLACKMAN_HARRIS", 0.01
    # Bounces: Cycles counts indirect bounces, 0 = direct light at the first scattering event.
    c.max_bounces = c.volume_bounces = args.bounces
    c.diffuse_bounces = c.glossy_bounces = c.transmission_bounces = args.bounces
    # The volume's boundary mesh is crossed as a transparent surface, counted by these.
    c.transparent_max_bounces = 1024
    c.min_light_bounces = c.min_transparent_bounces = 0
    c.caustics_reflective = c.caustics_refractive = True
    # Cycles ray-marches heterogeneous volumes at voxel size * step rate; max steps is raised so
    # long rays are not marched coarser.
    c.volume_step_rate = args.step_rate
    c.volume_max_steps = args.max_steps

    vs = scene.view_settings
    vs.view_transform, vs.look, vs.exposure, vs.gamma = "Standard", "None", 0.0, 1.0
    im = r.image_settings
    im.file_format, im.color_depth, im.color_mode, im.exr_codec = "OPEN_EXR", "32", "RGBA", "ZIP"
    r.use_file_extension = False
    r.filepath = args.out

    t0 = time.perf_counter()
    bpy.ops.render.render(write_still=True)
    print(f"cycles_render_seconds {time.perf_counter() - t0:.3f}", flush=True)


main()
