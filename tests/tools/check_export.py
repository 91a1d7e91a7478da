#!/usr/bin/env python3
"""`topovol export` checked with independent tools: OpenVDB's own vdb_print lists the grids with the
expected active voxel counts, python3-openvdb reads back values equal to the ones we expect from
the raw volume, its segments and the scene's transfer functions, Blender 3.4 imports the file
as a volume object, sees the grids by name and renders it with Cycles on the CPU (not empty; a
hidden segment's pixels gone; through the scene's camera, at its image size, over its background:
the volume's box where our camera model puts it; a path-traced scene lit by its sun and sky, with
emission and scattering, as our path tracer renders it: the lit pixels' mean radiance within 10 %
a channel, each voxel with its group's g and emission; an environment map seen as ours shows it), and topovol analyzes its own export again.

usage: check_export.py TOPOVOL SOURCE_DIR [--no-blender]
"""
import json, os, re, shutil, subprocess, sys, tempfile

import numpy as np
import pyopenvdb as vdb

from png_pixels import png_pixels

TOPOVOL, SOURCE = (os.path.abspath(a) for a in sys.argv[1:3])
BLENDER = "--no-blender" not in sys.argv
SCENE = os.path.join(SOURCE, "scenes", "default.json")
DIMS = (96, 96, 96)


def run(*args):
    p = subprocess.run([*map(str, args)], capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"{' '.join(map(str, args))}: exit {p.returncode}\n{p.stdout}\n{p.stderr}")
    return p.stdout


def srgb_to_linear(c):
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def expected_segments(work):
    """The default scene's volume and per-voxel segments, from the command line (x fastest)."""
    raw = os.path.join(work, "phantom_96x96x96_uint8.raw")
    run(TOPOVOL, "generate", "phantom", "--dims", "96,96,96", "--seed", 1, "--noise", 0.04, "-o", raw)
    seg = os.path.join(work, "segments.raw")
    run(TOPOVOL, "analyze", raw, "--persistence", 0.1, "--relative", "--segments", seg)
    shape = DIMS[::-1]  # z, y, x
    return np.fromfile(raw, np.uint8).reshape(shape), np.fromfile(seg, np.uint32).reshape(shape)


def dense(grid):
    """A grid as a z, y, x array over the volume, and the mask of its active voxels."""
    values = np.zeros(DIMS + ((3,) if grid.valueTypeName == "vec3s" else ()), np.float32)
    grid.copyToArray(values, ijk=(0, 0, 0))
    active = np.zeros(DIMS, bool)
    for item in grid.iterOnValues():
        (x0, y0, z0), (x1, y1, z1) = item["min"], item["max"]
        active[x0:x1 + 1, y0:y1 + 1, z0:z1 + 1] = True
    return np.moveaxis(values, [0, 1, 2], [2, 1, 0]), active.transpose(2, 1, 0)  # x, y, z -> z, y, x


def check_vdb_print(path, counts):
    out = run("vdb_print", "-l", path)
    found = dict(re.findall(r"Name: (\S+)\n(?:.*\n)*?\s+Number of active voxels:\s+([\d,]+)", out))
    found = {k: int(v.replace(",", "")) for k, v in found.items()}
    assert found == counts, f"vdb_print: {found}, expected {counts}"


def check_values(path, values, segments, scene):
    grids, meta = vdb.readAll(path)
    grids = {g.name: g for g in grids}
    shown = segments != 0  # the default scene hides segment 0
    value, active = dense(grids["value"])
    assert (active == shown).all(), "value grid: active voxels differ from the shown segments"
    assert np.array_equal(value[shown], values[shown].astype(np.float32)), "value grid: values differ"
    assert meta["topovol:tree"] == "contour" and meta["topovol:relative"] is True
    tfs = {s["id"]: s["transfer_function"] for s in json.loads(meta["topovol:transfer_functions"])["segments"]}
    assert sorted(tfs) == [1, 2], tfs
    density, active = dense(grids["density"])
    color, _ = dense(grids["color"])
    assert (active == shown).all(), "density grid: active voxels differ from the shown segments"
    for group in scene["groups"]:
        (s,) = group["segments"]
        tf = group["transfer_function"]
        at = segments == s
        points = np.array(tf["opacity"], float)
        want = np.interp(values[at].astype(float), points[:, 0], points[:, 1])
        assert np.allclose(density[at], want, atol=1e-6), f"segment {s}: density differs"
        if isinstance(tf["color"], list):  # explicit points (named maps are tables in the C++)
            c = np.array(tf["color"], float)
            for k in range(3):
                want = srgb_to_linear(np.interp(values[at].astype(float), c[:, 0], c[:, 1 + k]))
                assert np.allclose(color[at][:, k], want, atol=1e-5), f"segment {s}: colour {k} differs"
        assert color[at].min() >= 0 and color[at].max() <= 1
    return {name: int(g.activeVoxelCount()) for name, g in grids.items()}


def blender_image(path, png, work):
    out = run("blender", "-b", "--factory-startup", "--python", os.path.join(SOURCE, "src", "blender", "render_vdb.py"),
              "--", path, png, 16, 20)  # 20 % of the scene's 512x512
    names = re.search(r"grids: (.*)", out).group(1).split()
    assert {"density", "color", "value"} <= set(names), names
    return png_pixels(png, work)


def projected_box(camera, width, height):
    """The pixel box the volume's box (voxel centres 0..95, each owning a unit cube) projects to
    through TopoVol's pinhole camera (render/scene/camera.cpp), computed here: (x0, y0, x1, y1)."""
    eye, target, up = (np.array(camera[k], float) for k in ("eye", "target", "up"))
    forward = (target - eye) / np.linalg.norm(target - eye)
    right = np.cross(forward, up)
    right /= np.linalg.norm(right)
    true_up = np.cross(right, forward)
    sy = np.tan(np.radians(camera["fov"]) / 2)
    sx = sy * width / height
    xs, ys = [], []
    for corner in np.array(np.meshgrid(*[[-0.5, d - 0.5] for d in DIMS])).reshape(3, -1).T:
        d = corner - eye
        xs.append((d @ right / (d @ forward) / sx + 1) / 2 * width)
        ys.append((1 - d @ true_up / (d @ forward) / sy) / 2 * height)
    return min(xs), min(ys), max(xs), max(ys)


def lit_box(image, background):
    """The pixel box of the rows and columns with at least two pixels off the background."""
    lit = np.abs(image.astype(int) - background).sum(axis=2) > 12
    rows, cols = np.nonzero(lit.sum(axis=1) >= 2)[0], np.nonzero(lit.sum(axis=0) >= 2)[0]
    return cols[0], rows[0], cols[-1] + 1, rows[-1] + 1


def check_framing(work, scene):
    """Blender renders the export through the scene's camera, at its image size, over its
    background: with every voxel a little opaque the volume's box lands on the pixels our camera
    model projects it to, and on those of our own render, within 3 pixels at 128x96."""
    scene = dict(scene, groups=[], hidden=[], image={"width": 256, "height": 192},
                 transfer_function={"opacity": [[0, 0.2], [255, 0.2]], "color": "grayscale"})
    scene["render"] = dict(scene["render"], background=[0.3, 0.5, 0.2])
    # Twice as far (the whole box in view), looking past the box's centre so that it lies off the
    # image's centre (a mirrored or flipped image would show).
    target = np.array(scene["camera"]["target"], float)
    eye = target + 2 * (np.array(scene["camera"]["eye"], float) - target)
    scene["camera"] = dict(scene["camera"], eye=eye.tolist(), target=(target + [30, 0, -20]).tolist())
    path = os.path.join(work, "box.json")
    with open(path, "w") as f:
        json.dump(scene, f)
    run(TOPOVOL, "export", path, "-o", os.path.join(work, "box.vdb"))
    run(TOPOVOL, "render", path, "-o", os.path.join(work, "ours_box.png"), "--width", 128, "--height", 96,
        "--passes", 2)
    run("blender", "-b", "--factory-startup", "--python", os.path.join(SOURCE, "src", "blender", "render_vdb.py"),
        "--", os.path.join(work, "box.vdb"), os.path.join(work, "blender_box.png"), 8, 50)
    blender = png_pixels(os.path.join(work, "blender_box.png"), work)
    ours = png_pixels(os.path.join(work, "ours_box.png"), work)
    assert blender.shape == ours.shape == (96, 128, 3), (blender.shape, ours.shape)
    background = np.round(255 * np.array([0.3, 0.5, 0.2]))
    for name, image in (("Blender's", blender), ("ours", ours)):
        assert np.abs(image[0, 0].astype(int) - background).max() <= 2, f"{name} background is {image[0, 0]}"
    expected = projected_box(scene["camera"], 128, 96)
    for name, image in (("Blender's", blender), ("ours", ours)):
        got = lit_box(image, background)
        assert max(abs(g - e) for g, e in zip(got, expected)) <= 3, f"{name} box {got}, the camera's {expected}"
    print(f"framing: the box at {tuple(round(e, 1) for e in expected)}; Blender's {lit_box(blender, background)}, "
          f"ours {lit_box(ours, background)}")


def check_path_lighting(work, scene):
    """A scene for the path tracer renders in Cycles as in ours: the same medium (extinction from
    the opacity, the colour as albedo, emission; the shell's group scattering backwards and not
    emitting, the rest forwards and emitting), sun, sky and bounces. Every segment is shown:
    Cycles interpolates the exported densities across a hidden segment's border, where our exact
    boundaries cut."""
    medium = {"opacity": [[54, 0.0], [240, 0.3]], "color": [[54, 0.9, 0.5, 0.2], [240, 0.3, 0.6, 0.9]]}
    scene = dict(scene, hidden=[], image={"width": 128, "height": 96},
                 transfer_function=dict(medium, g=0.6, emission=0.5),
                 groups=[{"name": "shell", "segments": [2], "transfer_function": dict(medium, g=-0.6, emission=0)}])
    target = np.array(scene["camera"]["target"], float)
    scene["camera"] = dict(scene["camera"], eye=(target + 1.6 * (np.array(scene["camera"]["eye"], float) - target)).tolist())
    scene["render"] = {"mode": "path", "passes": 64, "background": [0.2, 0.3, 0.4], "light": {"direction": [-1, 0.5, -1.5]},
                       "path": {"max_bounces": 2, "sun": {"irradiance": [3, 2.5, 2], "angular_radius": 1},
                                "sky": {"top": [0.4, 0.5, 0.6], "bottom": [0.1, 0.1, 0.1]}}}
    path = os.path.join(work, "lit.json")
    with open(path, "w") as f:
        json.dump(scene, f)
    run(TOPOVOL, "export", path, "-o", os.path.join(work, "lit.vdb"))
    # The groups' g and emission differ: each voxel carries its own, for Cycles.
    for name, values in (("g", {-0.6, 0.6}), ("emission", {0.0, 0.5})):
        grid = vdb.read(os.path.join(work, "lit.vdb"), name)
        found = {round(float(item["value"]), 6) for item in grid.iterOnValues()}
        assert found == values, f"the {name} grid holds {sorted(found)}, expected {sorted(values)}"
    run(TOPOVOL, "render", path, "-o", os.path.join(work, "ours_lit.png"))
    run("blender", "-b", "--factory-startup", "--python", os.path.join(SOURCE, "src", "blender", "render_vdb.py"),
        "--", os.path.join(work, "lit.vdb"), os.path.join(work, "blender_lit.png"), 64, 100)
    ours = srgb_to_linear(png_pixels(os.path.join(work, "ours_lit.png"), work) / 255)
    blender = srgb_to_linear(png_pixels(os.path.join(work, "blender_lit.png"), work) / 255)
    background = srgb_to_linear(np.array(scene["render"]["background"]))
    lit = np.abs(ours - background).sum(axis=2) > 0.05
    assert lit.mean() > 0.2, f"our path-traced image is nearly empty ({lit.mean():.1%} lit)"
    ratio = blender[lit].mean(axis=0) / ours[lit].mean(axis=0)
    print(f"path lighting: {lit.mean():.0%} of the pixels lit; Blender's mean over ours {np.round(ratio, 3)}")
    assert np.all(np.abs(ratio - 1) < 0.1), f"Cycles lights the path-traced scene otherwise: {ratio}"


def check_sky_map(work, scene):
    """An EXR environment map, turned about z, is the sky Cycles shows as ours shows it: the camera
    looks away from the volume at the map (four corners' colours, bilinear between, so a flipped or
    shifted lookup shows), pixel by pixel within 0.02 of linear radiance on average."""
    sky_map = os.path.join(work, "corners.exr")
    run("oiiotool", "--pattern", "fill:topleft=1,0,0:topright=0,1,0:bottomleft=0,0,1:bottomright=1,1,0", "128x64", 3,
        "-d", "float", "-o", sky_map)
    target = np.array(scene["camera"]["target"], float)
    eye = target + [400, 0, 0]
    scene = dict(scene, groups=[], hidden=[], image={"width": 96, "height": 64},
                 camera={"eye": eye.tolist(), "target": (eye + [1, 0.4, 0.3]).tolist(), "up": [0, 0, 1], "fov": 70})
    scene["render"] = {"mode": "path", "passes": 16,
                       "path": {"sun": {"irradiance": [0, 0, 0]},
                                "sky": {"map": sky_map, "strength": 0.8, "rotation": 40, "visible": True}}}
    path = os.path.join(work, "sky.json")
    with open(path, "w") as f:
        json.dump(scene, f)
    run(TOPOVOL, "export", path, "-o", os.path.join(work, "sky.vdb"))
    run(TOPOVOL, "render", path, "-o", os.path.join(work, "ours_sky.png"))
    run("blender", "-b", "--factory-startup", "--python", os.path.join(SOURCE, "src", "blender", "render_vdb.py"),
        "--", os.path.join(work, "sky.vdb"), os.path.join(work, "blender_sky.png"), 16, 100)
    ours = srgb_to_linear(png_pixels(os.path.join(work, "ours_sky.png"), work) / 255)
    blender = srgb_to_linear(png_pixels(os.path.join(work, "blender_sky.png"), work) / 255)
    assert ours.std(axis=(0, 1)).min() > 0.02, "the map should vary across the view"
    difference = np.abs(blender - ours).mean()
    print(f"sky map: Blender's pixels differ from ours by {difference:.4f} on average")
    assert difference < 0.02, f"Cycles shows the environment map otherwise ({difference:.4f})"


def main():
    work = tempfile.mkdtemp(prefix="topovol_export_")
    try:
        with open(SCENE) as f:
            scene = json.load(f)
        values, segments = expected_segments(work)
        path = os.path.join(work, "default.vdb")
        run(TOPOVOL, "export", SCENE, "-o", path, "--per-segment")
        counts = check_values(path, values, segments, scene)
        expected = {"value": int((segments != 0).sum()), "density": int((segments != 0).sum()),
                    "color": int((segments != 0).sum()),
                    "segment_1": int((segments == 1).sum()), "segment_2": int((segments == 2).sum())}
        assert counts == expected, f"python3-openvdb: {counts}, expected {expected}"
        check_vdb_print(path, expected)
        run(TOPOVOL, "analyze", path)  # our own export reads back
        run(TOPOVOL, "analyze", path, "--grid", "density")
        if BLENDER:
            shown = blender_image(path, os.path.join(work, "shown.png"), work)
            background = shown[0, 0]
            lit = (np.abs(shown - background).sum(axis=2) > 12)
            assert lit.mean() > 0.05, f"Blender's image is nearly empty ({lit.mean():.1%} lit)"
            scene["hidden"] = [0, 2]  # the shell too
            hidden_scene = os.path.join(work, "no_shell.json")
            with open(hidden_scene, "w") as f:
                json.dump(scene, f)
            no_shell = os.path.join(work, "no_shell.vdb")
            run(TOPOVOL, "export", hidden_scene, "-o", no_shell)
            without = blender_image(no_shell, os.path.join(work, "no_shell.png"), work)
            lit_without = (np.abs(without - background).sum(axis=2) > 12)
            assert lit_without.mean() < 0.6 * lit.mean(), f"the hidden shell still shows ({lit_without.mean():.1%} vs {lit.mean():.1%})"
            print(f"Blender: {lit.mean():.1%} of the pixels lit with the shell, {lit_without.mean():.1%} without")
            check_framing(work, scene)
            check_path_lighting(work, scene)
            check_sky_map(work, scene)
        print("export checks passed:", counts)
    finally:
        shutil.rmtree(work)


main()
