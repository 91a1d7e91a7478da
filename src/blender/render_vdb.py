"""Renders a `topovol export` file with Blender's Cycles on the CPU: the density and color grids
wired into a Principled Volume, a camera framing the volume, a sun and a dim sky.

usage: blender -b --factory-startup --python render_vdb.py -- OUT.vdb IMAGE.png [SIZE] [SAMPLES]

Prints the grids Blender sees ("grids: color density value ...") and writes IMAGE.png. Our
density is an opacity per voxel; Cycles wants an extinction per world unit, so the density is
scaled by 1 / voxel size (exact for small opacities).
"""
import math
import sys

import bpy
from mathutils import Vector


def main():
    args = sys.argv[sys.argv.index("--") + 1:]
    vdb, image = args[0], args[1]
    size = int(args[2]) if len(args) > 2 else 512
    samples = int(args[3]) if len(args) > 3 else 64

    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    volume = bpy.data.volumes.new("topovol")
    volume.filepath = vdb
    volume.grids.load()
    if not volume.grids.is_loaded:
        sys.exit(f"Blender could not load {vdb}: {volume.grids.error_message}")
    names = sorted(g.name for g in volume.grids)
    print("grids:", " ".join(names))
    for needed in ("density", "color"):
        if needed not in names:
            sys.exit(f"{vdb} has no '{needed}' grid")
    obj = bpy.data.objects.new("topovol", volume)
    scene.collection.objects.link(obj)

    material = bpy.data.materials.new("topovol")
    material.use_nodes = True
    nodes = material.node_tree.nodes
    nodes.clear()
    shader = nodes.new("ShaderNodeVolumePrincipled")
    output = nodes.new("ShaderNodeOutputMaterial")
    material.node_tree.links.new(shader.outputs["Volume"], output.inputs["Volume"])
    shader.inputs["Density Attribute"].default_value = "density"
    shader.inputs["Color Attribute"].default_value = "color"
    voxel = min(volume.grids["density"].matrix_object.to_scale())
    shader.inputs["Density"].default_value = 1.0 / voxel
    volume.materials.append(material)

    # Frame the volume's bounding sphere from above, three-quarter view (as topovol's default).
    corners = [obj.matrix_world @ Vector(c) for c in obj.bound_box]
    centre = sum(corners, Vector()) / 8
    radius = max((c - centre).length for c in corners)
    camera_data = bpy.data.cameras.new("camera")
    camera_data.angle = math.radians(30)
    camera = bpy.data.objects.new("camera", camera_data)
    scene.collection.objects.link(camera)
    direction = Vector((1.0, -1.6, 0.9)).normalized()
    camera.location = centre + direction * (1.05 * radius / math.sin(camera_data.angle / 2))
    camera.rotation_euler = (centre - camera.location).to_track_quat("-Z", "Y").to_euler()
    camera_data.clip_end = 10 * radius + (camera.location - centre).length
    scene.camera = camera

    sun = bpy.data.objects.new("sun", bpy.data.lights.new("sun", type="SUN"))
    sun.data.energy = 6.0
    sun.rotation_euler = (math.radians(40), 0, math.radians(30))
    scene.collection.objects.link(sun)
    scene.world = bpy.data.worlds.new("world")
    scene.world.color = (0.02, 0.02, 0.03)
    scene.view_settings.view_transform = "Standard"  # colours as TopoVol shows them, not Filmic's

    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = samples
    scene.cycles.use_denoising = False  # Debian's Blender has no OpenImageDenoise
    scene.render.resolution_x = scene.render.resolution_y = size
    scene.render.resolution_percentage = 100
    scene.render.image_settings.file_format = "PNG"
    scene.render.filepath = image
    bpy.ops.render.render(write_still=True)


main()
