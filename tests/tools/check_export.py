#!/usr/bin/env python3
"""`topovol export` checked with independent tools: OpenVDB's own vdb_print lists the grids with the
expected active voxel counts, python3-openvdb reads back values equal to the ones we expect from
the raw volume, its segments and the scene's transfer functions, Blender 3.4 imports the file
as a volume object, sees the grids by name and renders it with Cycles on the CPU (not empty; a
hidden segment's pixels gone), and topovol analyzes its own export again.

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
              "--", path, png, 96, 16)
    names = re.search(r"grids: (.*)", out).group(1).split()
    assert {"density", "color", "value"} <= set(names), names
    return png_pixels(png, work)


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
        print("export checks passed:", counts)
    finally:
        shutil.rmtree(work)


main()
