"""Renders a glTF scene in Blender's Cycles as pbgi's path-traced reference sees it: every material
a pure Lambertian diffuse of its base colour plus its emission, the glTF camera, linear EXR.

Run by bench/cycles_compare.sh; by hand:
  blender --background --factory-startup --python bench/cycles_render.py -- \
      SCENE.gltf OUT.exr --size 256 --spp 1024 --seed 1 --threads 2

Why each setting (see docs/validation.md):
- Diffuse BSDF with roughness 0 is Lambert's law. The glTF importer's Principled BSDF is not: its
  diffuse is Burley's, about 15 % brighter than Lambert's in the Cornell box.
- Emission comes from the glTF material itself (emissiveFactor times
  KHR_materials_emissive_strength), read from the file rather than from what the importer made of
  it, and only from the front face: glTF's single-sided emitter. Cycles' mesh lights emit from
  both faces unless told otherwise.
- No clamping (Cycles clamps indirect light at 10 by default, a bias), no adaptive sampling, no
  denoising, no light tree, a black world; bounces up to 64, with Cycles' Russian roulette
  (unbiased).
- A Gaussian filter 0.01 pixel wide (Cycles' narrowest): every ray within 0.005 pixel of the
  pixel's centre, where pbgi's rasterizer and path tracer sample it. A pixel-wide filter would
  anti-alias the edges, and an edge pixel's average differs from its centre's value by far more
  than the noise. (Cycles' box filter ignores its width: it always spans one pixel.)
- The camera's vertical field of view is set from the glTF yfov (the importer fits the sensor
  to the larger side; a square image makes the two agree, but this states it).
"""
import json
import math
import os
import sys

import bpy


def parse_arguments():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    if len(argv) < 2:
        sys.exit("cycles_render.py: usage: -- SCENE.gltf OUT.exr [--size N] [--spp N] [--seed N] [--threads N] [--bounces N] [--filter_width PIXELS]")
    options = {"scene": argv[0], "output": argv[1], "size": 256, "spp": 1024, "seed": 1, "threads": 2, "bounces": 64, "filter_width": 0.01}
    rest = argv[2:]
    for i in range(0, len(rest), 2):
        key = rest[i].lstrip("-")
        if key not in options or i + 1 >= len(rest):
            sys.exit(f"cycles_render.py: {rest[i]}: unknown option or missing value")
        options[key] = float(rest[i + 1]) if key == "filter_width" else int(rest[i + 1])
    return options


def gltf_materials(path):
    """name -> (base colour rgb, emitted radiance rgb) from the glTF JSON."""
    with open(path) as f:
        gltf = json.load(f)
    materials = {}
    for m in gltf.get("materials", []):
        base = m.get("pbrMetallicRoughness", {}).get("baseColorFactor", [1.0, 1.0, 1.0, 1.0])[:3]
        strength = m.get("extensions", {}).get("KHR_materials_emissive_strength", {}).get("emissiveStrength", 1.0)
        emission = [e * strength for e in m.get("emissiveFactor", [0.0, 0.0, 0.0])]
        materials[m["name"]] = (base, emission)
    return materials, gltf


def lambertian_material(name, base, emission):
    material = bpy.data.materials.new(name + "_lambert")
    material.use_nodes = True
    nodes, links = material.node_tree.nodes, material.node_tree.links
    nodes.clear()
    output = nodes.new("ShaderNodeOutputMaterial")
    diffuse = nodes.new("ShaderNodeBsdfDiffuse")
    diffuse.inputs["Color"].default_value = (*base, 1.0)
    diffuse.inputs["Roughness"].default_value = 0.0  # Lambert (Oren-Nayar above 0)
    surface = diffuse.outputs["BSDF"]
    if max(emission) > 0.0:
        # Front-face emission only: mix the emission with nothing where the face is seen from behind.
        emit = nodes.new("ShaderNodeEmission")
        emit.inputs["Color"].default_value = (*emission, 1.0)
        emit.inputs["Strength"].default_value = 1.0
        geometry = nodes.new("ShaderNodeNewGeometry")
        black = nodes.new("ShaderNodeEmission")
        black.inputs["Strength"].default_value = 0.0
        front_only = nodes.new("ShaderNodeMixShader")
        links.new(geometry.outputs["Backfacing"], front_only.inputs["Fac"])
        links.new(emit.outputs["Emission"], front_only.inputs[1])
        links.new(black.outputs["Emission"], front_only.inputs[2])
        add = nodes.new("ShaderNodeAddShader")
        links.new(diffuse.outputs["BSDF"], add.inputs[0])
        links.new(front_only.outputs["Shader"], add.inputs[1])
        surface = add.outputs["Shader"]
    links.new(surface, output.inputs["Surface"])
    return material


def main():
    o = parse_arguments()
    # Debian's Blender 3.4.1 glTF importer calls numpy.bool, which NumPy 1.24 (Debian 12's)
    # removed; it was an alias of bool.
    import numpy
    if "bool" not in numpy.__dict__:
        numpy.bool = bool
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_scene.gltf(filepath=os.path.abspath(o["scene"]))
    materials, gltf = gltf_materials(o["scene"])

    # Every material: Lambertian diffuse + front-face emission, from the glTF file's own numbers.
    replaced = {}
    for obj in bpy.context.scene.objects:
        if obj.type != "MESH":
            continue
        for slot in obj.material_slots:
            name = slot.material.name if slot.material else None
            if name not in materials:
                sys.exit(f"cycles_render.py: {o['scene']}: object {obj.name} has material {name!r}, not one of the file's {sorted(materials)}")
            if name not in replaced:
                replaced[name] = lambertian_material(name, *materials[name])
            slot.material = replaced[name]
    print(f"cycles_render.py: {len(replaced)} materials made Lambertian: {sorted(replaced)}")

    # The glTF camera, with its vertical field of view stated.
    scene = bpy.context.scene
    cameras = [obj for obj in scene.objects if obj.type == "CAMERA"]
    if not cameras:
        sys.exit(f"cycles_render.py: {o['scene']}: the file has no camera")
    camera = cameras[0]
    scene.camera = camera
    yfov = gltf["cameras"][0]["perspective"]["yfov"]
    camera.data.sensor_fit = "VERTICAL"
    camera.data.angle_y = yfov
    camera.data.clip_start = gltf["cameras"][0]["perspective"].get("znear", 0.01)
    camera.data.clip_end = 1e4

    # A black world: light comes only from the emissive materials.
    world = bpy.data.worlds.new("black")
    world.use_nodes = True
    world.node_tree.nodes["Background"].inputs["Strength"].default_value = 0.0
    scene.world = world

    render = scene.render
    render.engine = "CYCLES"
    render.resolution_x = render.resolution_y = o["size"]
    render.resolution_percentage = 100
    render.threads_mode = "FIXED"
    render.threads = o["threads"]
    render.use_persistent_data = False
    render.image_settings.file_format = "OPEN_EXR"
    render.image_settings.color_depth = "32"
    render.image_settings.color_mode = "RGB"
    render.image_settings.exr_codec = "ZIP"
    render.filepath = os.path.abspath(o["output"])
    render.film_transparent = False

    cycles = scene.cycles
    cycles.device = "CPU"
    cycles.samples = o["spp"]
    cycles.seed = o["seed"]
    cycles.use_animated_seed = False
    cycles.use_adaptive_sampling = False
    cycles.use_denoising = False
    cycles.sample_clamp_direct = 0.0
    cycles.sample_clamp_indirect = 0.0
    cycles.max_bounces = o["bounces"]
    cycles.diffuse_bounces = o["bounces"]
    cycles.glossy_bounces = 0
    cycles.transmission_bounces = 0
    cycles.volume_bounces = 0
    cycles.transparent_max_bounces = 0
    cycles.caustics_reflective = False
    cycles.caustics_refractive = False
    cycles.blur_glossy = 0.0
    cycles.pixel_filter_type = "GAUSSIAN"
    cycles.filter_width = o["filter_width"]
    if hasattr(cycles, "use_light_tree"):
        cycles.use_light_tree = False
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.exposure = 0.0
    scene.view_settings.gamma = 1.0

    print(f"cycles_render.py: {o['scene']} -> {o['output']} {o['size']}x{o['size']} spp={o['spp']} seed={o['seed']} "
          f"bounces={o['bounces']} filter={o['filter_width']} px yfov={yfov:.4f} rad ({math.degrees(yfov):.2f} deg)")
    bpy.ops.render.render(write_still=True)


main()
