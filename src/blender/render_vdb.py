"""Renders a `topovol export` file with Blender's Cycles on the CPU: the density and color grids
wired into a Principled Volume, seen through the scene's camera (its eye, target, up and vertical
field of view) at the scene's image size over the scene's background, lit by a sun and a dim sky.
The view comes from the file's `topovol:view` metadata, read with python3-openvdb; without it (an
older export, or no python3-openvdb) a three-quarter view frames the volume over a dark grey.

A scene made for the path tracer (`render.mode` "path") is lit as TopoVol lights it: its sun
(direction, irradiance, angular radius), its sky (the gradient along z, or its EXR map through an
Environment Texture turned about z; times its strength; seen by camera rays only if `visible`), its bounces, and its medium exactly: extinction density_scale * -ln(1 - opacity)
per voxel, scattering with the colour as albedo and absorbing the rest, emission times colour
per unit of optical depth, and each voxel's Henyey-Greenstein g and emission from the export's `g`
and `emission` grids where groups differ (else the default transfer function's).

usage: blender -b --factory-startup --python render_vdb.py -- OUT.vdb IMAGE.png|IMAGE.exr [SAMPLES [PERCENT [SEED]]]

SAMPLES: Cycles samples a pixel (default 64); PERCENT: of the scene's image size (default 100);
SEED: Cycles' seed (default 0). An .exr image holds linear radiance.
Prints the grids Blender sees ("grids: color density value ...") and writes IMAGE.png. Our
density is an opacity per voxel; Cycles wants an extinction per world unit, so the density is
scaled by 1 / voxel size (exact for small opacities).
"""
import json
import math
import sys

import bpy
from mathutils import Matrix, Vector


def exported_view(vdb):
    """The file's topovol:view (camera, image size, background), or None."""
    try:
        import pyopenvdb
        return json.loads(pyopenvdb.readMetadata(vdb)["topovol:view"])
    except (ImportError, KeyError, ValueError) as e:
        print(f"no topovol:view in {vdb} ({e!r}): a default view")
        return None


def srgb_to_linear(c):
    return c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4


def scene_camera(view):
    """A Blender camera placed as TopoVol's pinhole camera: looking from eye to target, up towards up."""
    c = view["camera"]
    eye, target, up = (Vector(c[k]) for k in ("eye", "target", "up"))
    forward = (target - eye).normalized()
    right = forward.cross(up).normalized()
    true_up = right.cross(forward)
    data = bpy.data.cameras.new("camera")
    data.sensor_fit = "VERTICAL"  # TopoVol's field of view is the vertical one
    data.angle_y = math.radians(c["fov"])
    camera = bpy.data.objects.new("camera", data)
    camera.location = eye
    # Blender's camera looks along its -Z with +Y up.
    camera.rotation_euler = Matrix((right, true_up, -forward)).transposed().to_euler()
    data.clip_end = 1e3 * max(1.0, (target - eye).length)
    return camera


def framing_camera(obj):
    """Without a view: the volume's bounding sphere from above, three-quarter view."""
    corners = [obj.matrix_world @ Vector(c) for c in obj.bound_box]
    centre = sum(corners, Vector()) / 8
    radius = max((c - centre).length for c in corners)
    data = bpy.data.cameras.new("camera")
    data.angle = math.radians(30)
    camera = bpy.data.objects.new("camera", data)
    direction = Vector((1.0, -1.6, 0.9)).normalized()
    camera.location = centre + direction * (1.05 * radius / math.sin(data.angle / 2))
    camera.rotation_euler = (centre - camera.location).to_track_quat("-Z", "Y").to_euler()
    data.clip_end = 10 * radius + (camera.location - centre).length
    return camera


def world(background):
    """Camera rays see the scene's background; the volume is lit by a dim sky."""
    w = bpy.data.worlds.new("world")
    w.use_nodes = True
    nodes, links = w.node_tree.nodes, w.node_tree.links
    nodes.clear()
    seen = nodes.new("ShaderNodeBackground")
    seen.inputs["Color"].default_value = (*[srgb_to_linear(c) for c in background], 1)
    sky = nodes.new("ShaderNodeBackground")
    sky.inputs["Color"].default_value = (0.02, 0.02, 0.03, 1)
    path = nodes.new("ShaderNodeLightPath")
    mix = nodes.new("ShaderNodeMixShader")
    out = nodes.new("ShaderNodeOutputWorld")
    links.new(path.outputs["Is Camera Ray"], mix.inputs["Fac"])
    links.new(sky.outputs["Background"], mix.inputs[1])
    links.new(seen.outputs["Background"], mix.inputs[2])
    links.new(mix.outputs["Shader"], out.inputs["Surface"])
    return w


def path_world(view):
    """Path mode: camera rays see the background (or the sky if it is visible), others the sky."""
    p = view["path"]
    w = bpy.data.worlds.new("world")
    w.use_nodes = True
    nodes, links = w.node_tree.nodes, w.node_tree.links
    nodes.clear()
    # The world's generated coordinates are the direction d.
    coords = nodes.new("ShaderNodeTexCoord")
    if "map" in p["sky"]:
        # The map turned about +z as TopoVol turns it: looked up along Rz(rotation) d.
        turn = nodes.new("ShaderNodeMapping")
        turn.inputs["Rotation"].default_value = (0, 0, math.radians(p["sky"]["rotation"]))
        links.new(coords.outputs["Generated"], turn.inputs["Vector"])
        texture = nodes.new("ShaderNodeTexEnvironment")
        texture.image = bpy.data.images.load(p["sky"]["map"])
        texture.interpolation = "Linear"
        links.new(turn.outputs["Vector"], texture.inputs["Vector"])
        colour = texture.outputs["Color"]
    else:
        # Bottom to top, linear in d's z.
        xyz = nodes.new("ShaderNodeSeparateXYZ")
        links.new(coords.outputs["Generated"], xyz.inputs["Vector"])
        height = nodes.new("ShaderNodeMath")
        height.operation = "MULTIPLY_ADD"
        height.use_clamp = True
        links.new(xyz.outputs["Z"], height.inputs[0])
        height.inputs[1].default_value = 0.5
        height.inputs[2].default_value = 0.5
        gradient = nodes.new("ShaderNodeMixRGB")
        links.new(height.outputs["Value"], gradient.inputs["Fac"])
        gradient.inputs["Color1"].default_value = (*p["sky"]["bottom"], 1)
        gradient.inputs["Color2"].default_value = (*p["sky"]["top"], 1)
        colour = gradient.outputs["Color"]
    sky = nodes.new("ShaderNodeBackground")
    links.new(colour, sky.inputs["Color"])
    sky.inputs["Strength"].default_value = p["sky"].get("strength", 1)
    out = nodes.new("ShaderNodeOutputWorld")
    if p["sky"]["visible"]:
        links.new(sky.outputs["Background"], out.inputs["Surface"])
        return w
    seen = nodes.new("ShaderNodeBackground")
    seen.inputs["Color"].default_value = (*[srgb_to_linear(c) for c in view["background"]], 1)
    path = nodes.new("ShaderNodeLightPath")
    mix = nodes.new("ShaderNodeMixShader")
    links.new(path.outputs["Is Camera Ray"], mix.inputs["Fac"])
    links.new(sky.outputs["Background"], mix.inputs[1])
    links.new(seen.outputs["Background"], mix.inputs[2])
    links.new(mix.outputs["Shader"], out.inputs["Surface"])
    return w


def path_material(material, p, voxel, grids):
    """TopoVol's medium: extinction sigma = density_scale * -ln(1 - opacity) per voxel, scattering
    sigma * colour, absorbing sigma * (1 - colour), emitting sigma * emission * colour. Its g and
    emission: the voxels' own where the export has `g` and `emission` grids (groups that differ),
    else the default transfer function's."""
    nodes, links = material.node_tree.nodes, material.node_tree.links

    def per_voxel(name):
        """The grid `name` as a shader value, or None without one."""
        if name not in grids:
            return None
        node = nodes.new("ShaderNodeAttribute")
        node.attribute_name = name
        return node.outputs["Fac"]

    def op(operation, a, b):
        node = nodes.new("ShaderNodeMath")
        node.operation = operation
        for i, x in enumerate((a, b)):
            if isinstance(x, (int, float)):
                node.inputs[i].default_value = x
            else:
                links.new(x, node.inputs[i])
        return node.outputs["Value"]

    density = nodes.new("ShaderNodeAttribute")
    density.attribute_name = "density"
    color = nodes.new("ShaderNodeAttribute")
    color.attribute_name = "color"
    opacity = op("MINIMUM", density.outputs["Fac"], 1 - 1e-6)  # as TopoVol: finite at opacity 1
    sigma = op("MULTIPLY", op("LOGARITHM", op("SUBTRACT", 1.0, opacity), 2.718281828459045),
              -p["density_scale"] / voxel)
    scatter = nodes.new("ShaderNodeVolumeScatter")
    links.new(color.outputs["Color"], scatter.inputs["Color"])
    links.new(sigma, scatter.inputs["Density"])
    g = per_voxel("g")
    if g is None:
        scatter.inputs["Anisotropy"].default_value = p["g"]
    else:
        links.new(g, scatter.inputs["Anisotropy"])
    absorb = nodes.new("ShaderNodeVolumeAbsorption")
    links.new(color.outputs["Color"], absorb.inputs["Color"])
    links.new(sigma, absorb.inputs["Density"])
    medium = nodes.new("ShaderNodeAddShader")
    links.new(scatter.outputs["Volume"], medium.inputs[0])
    links.new(absorb.outputs["Volume"], medium.inputs[1])
    shader = medium.outputs["Shader"]
    emission = per_voxel("emission")
    if emission is not None or p["emission"] > 0:
        emit = nodes.new("ShaderNodeEmission")
        links.new(color.outputs["Color"], emit.inputs["Color"])
        links.new(op("MULTIPLY", sigma, p["emission"] if emission is None else emission), emit.inputs["Strength"])
        both = nodes.new("ShaderNodeAddShader")
        links.new(shader, both.inputs[0])
        links.new(emit.outputs["Emission"], both.inputs[1])
        shader = both.outputs["Shader"]
    return shader


def path_sun(view):
    """The scene's sun: shining along render.light.direction (a Blender sun shines along its -Z)."""
    p = view["path"]["sun"]
    strength = max(p["irradiance"])
    data = bpy.data.lights.new("sun", type="SUN")
    data.energy = strength
    data.color = [c / strength for c in p["irradiance"]] if strength > 0 else (1, 1, 1)
    data.angle = 2 * math.radians(p["angular_radius"])
    sun = bpy.data.objects.new("sun", data)
    sun.rotation_euler = Vector(view["light"]["direction"]).to_track_quat("-Z", "Y").to_euler()
    return sun


def main():
    args = sys.argv[sys.argv.index("--") + 1:]
    vdb, image = args[0], args[1]
    samples = int(args[2]) if len(args) > 2 else 64
    percent = int(args[3]) if len(args) > 3 else 100
    seed = int(args[4]) if len(args) > 4 else 0
    view = exported_view(vdb)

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
    output = nodes.new("ShaderNodeOutputMaterial")
    voxel = min(volume.grids["density"].matrix_object.to_scale())
    lit_as_topovol = view is not None and view.get("mode") == "path"
    if lit_as_topovol:
        material.node_tree.links.new(path_material(material, view["path"], voxel, names), output.inputs["Volume"])
    else:
        shader = nodes.new("ShaderNodeVolumePrincipled")
        material.node_tree.links.new(shader.outputs["Volume"], output.inputs["Volume"])
        shader.inputs["Density Attribute"].default_value = "density"
        shader.inputs["Color Attribute"].default_value = "color"
        shader.inputs["Density"].default_value = 1.0 / voxel
    volume.materials.append(material)

    camera = scene_camera(view) if view and "camera" in view else framing_camera(obj)
    scene.collection.objects.link(camera)
    scene.camera = camera

    if lit_as_topovol:
        scene.collection.objects.link(path_sun(view))
        scene.world = path_world(view)
        # Light reaches the eye after at most max_bounces + 1 scatterings in both: Cycles counts the
        # bounces after the first.
        scene.cycles.max_bounces = scene.cycles.volume_bounces = view["path"]["max_bounces"]
    else:
        sun = bpy.data.objects.new("sun", bpy.data.lights.new("sun", type="SUN"))
        sun.data.energy = 6.0
        sun.rotation_euler = (math.radians(40), 0, math.radians(30))
        scene.collection.objects.link(sun)
        scene.world = world(view["background"] if view else (0.15, 0.15, 0.17))
    scene.view_settings.view_transform = "Standard"  # colours as TopoVol shows them, not Filmic's

    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = samples
    scene.cycles.seed = seed
    scene.cycles.use_denoising = False  # Debian's Blender has no OpenImageDenoise
    scene.render.resolution_x = view["image"]["width"] if view else 512
    scene.render.resolution_y = view["image"]["height"] if view else 512
    scene.render.resolution_percentage = percent
    if image.endswith(".exr"):  # linear float, for comparing images by their radiance
        scene.render.image_settings.file_format = "OPEN_EXR"
        scene.render.image_settings.color_depth = "32"
    else:
        scene.render.image_settings.file_format = "PNG"
    scene.render.filepath = image
    bpy.ops.render.render(write_still=True)


main()
