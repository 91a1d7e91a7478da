"""The `topovol` Python module against the command line (the same bytes from the same volumes),
against GUDHI (the same persistence pairs from the same array), and at the edges (1x1x1,
non-contiguous and Fortran-ordered arrays, bad dtypes, errors with the command line's messages,
Ctrl-C). Run by ctest as `python3 -m pytest tests/python` with PYTHONPATH at build/python and
TOPOVOL_CLI and TOPOVOL_SHARED set.
"""
import json, os, re, signal, subprocess, sys, threading, time

import numpy as np
import pytest

import topovol

CLI = os.environ.get("TOPOVOL_CLI", "topovol")
DATA = os.path.join(os.environ.get("TOPOVOL_SHARED", "../shared"), "data")
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tests", "tools"))
import compare_gudhi  # noqa: E402  (its mesh edges and GUDHI's 0-dimensional pairs)

SMALL = ["nucleon_41x41x41_uint8.raw", "marschner_lobb_41x41x41_uint8.raw", "silicium_98x34x34_uint8.raw",
         "fuel_64x64x64_uint8.raw", "neghip_64x64x64_uint8.raw", "tooth_103x94x161_uint8.raw"]


def cli_outputs(volume, tmp_path, tree="contour"):
    out = {k: str(tmp_path / f"{os.path.basename(volume)}.{tree}.{k}") for k in
           ("pairs", "curve", "nodes", "arcs", "tree", "segments")}
    subprocess.run([CLI, "analyze", volume, "--tree", tree, "--persistence", "0.05", "--relative",
                    "--pairs", out["pairs"], "--curve", out["curve"], "--nodes", out["nodes"], "--arcs", out["arcs"],
                    "--tree-json", out["tree"], "--segments", out["segments"]], check=True, capture_output=True)
    return out


def read(path, mode="r"):
    with open(path, mode) as f:
        return f.read()


@pytest.mark.parametrize("name", SMALL)
@pytest.mark.parametrize("tree", ["contour", "join", "split"])
def test_the_module_gives_the_command_lines_bytes(name, tree, tmp_path):
    volume = os.path.join(DATA, name)
    cli = cli_outputs(volume, tmp_path, tree)
    t = topovol.analyze(topovol.load(volume), tree=tree)
    s = t.simplify(0.05, relative=True)
    assert s.segments.tobytes() == read(cli["segments"], "rb")
    assert s.tree == json.loads(read(cli["tree"]))
    for table, key in ((t.pairs, "pairs"), (t.curve, "curve"), (t.nodes, "nodes"), (t.arcs, "arcs")):
        header, *rows = read(cli[key]).splitlines()
        assert list(table.dtype.names) == header.split(",")
        assert len(table) == len(rows)
        for row, line in zip(table, rows):  # each field reads back as the CSV's text does
            assert all((float(v) == float(c)) if isinstance(v, (float, np.floating)) else str(v) == c
                       for v, c in zip(row.tolist(), line.split(",")))


@pytest.mark.parametrize("name", SMALL[:4])
def test_join_and_split_pairs_are_gudhis(name):
    values = topovol.load(os.path.join(DATA, name))
    z, y, x = values.shape
    flat = values.ravel().astype(np.float64)
    rank = np.empty(len(flat), dtype=np.int64)
    rank[np.lexsort((np.arange(len(flat)), flat))] = np.arange(len(flat))  # simulation of simplicity
    edges = compare_gudhi.edges((x, y, z))
    join = compare_gudhi.zero_dim_pairs(rank, edges)
    split = {(d, b) for b, d in compare_gudhi.zero_dim_pairs(len(flat) - 1 - rank, edges)}
    for tree, theirs in (("join", join), ("split", split)):
        pairs = topovol.analyze(values, tree=tree).pairs
        assert {(int(b), int(d)) for b, d in zip(pairs["birth_vertex"], pairs["death_vertex"])} == theirs


def test_array_orders_and_types():
    base = topovol.load(os.path.join(DATA, "silicium_98x34x34_uint8.raw"))  # (z, y, x), not a cube
    expected = topovol.analyze(base).simplify(0.1, relative=True).segments
    fortran = np.asfortranarray(base.T)  # (x, y, z), the same memory order
    s = topovol.analyze(fortran).simplify(0.1, relative=True)
    assert s.segments.shape == fortran.shape and np.array_equal(s.segments, expected.T)
    strided = np.zeros((base.shape[0], base.shape[1], 2 * base.shape[2]), np.uint8)[:, :, ::2]
    strided[...] = base
    assert not strided.flags.c_contiguous and not strided.flags.f_contiguous
    assert np.array_equal(topovol.analyze(strided).simplify(0.1, relative=True).segments, expected)
    for dtype in (np.int8, np.uint16, np.int16, np.uint32, np.int32, np.float32, np.float64, ">u2", ">f8"):
        converted = (base.astype(np.int16) - 128).astype(dtype) if dtype == np.int8 else base.astype(dtype)
        assert np.array_equal(topovol.analyze(converted).simplify(0.1, relative=True).segments, expected), dtype
    one = topovol.analyze(np.full((1, 1, 1), 7, np.float32))
    assert one.simplify(0).segments.tolist() == [[[0]]]
    assert one.pairs.tolist() == [(0, 0, 7.0, 7.0, "global")]  # as `analyze` writes for a 1x1x1 file


def test_arrays_are_used_in_place_when_they_can_be(tmp_path):
    path = os.path.join(DATA, "fuel_64x64x64_uint8.raw")
    expected = topovol.analyze(topovol.load(path)).simplify(0.05, relative=True)
    # A read-only map of the file: analyzed in place, and kept (one more reference) while the
    # analysis lives, dropped after.
    mapped = np.memmap(path, np.uint8, mode="r", shape=(64, 64, 64))
    before = sys.getrefcount(mapped)
    t = topovol.analyze(mapped)
    assert sys.getrefcount(mapped) == before + 1
    assert np.array_equal(t.simplify(0.05, relative=True).segments, expected.segments)
    del t
    assert sys.getrefcount(mapped) == before
    fortran = np.array(np.asarray(mapped).T, order="F")  # its own memory, viewed as its (z, y, x) transpose
    before = sys.getrefcount(fortran)
    t = topovol.analyze(fortran)
    assert np.array_equal(t.simplify(0.05, relative=True).segments, expected.segments.T)
    assert sys.getrefcount(fortran) == before + 1  # the transposed view, which keeps the array
    # Misaligned uint16 values (an odd offset in a buffer) are copied, then analyzed alike.
    raw = np.zeros(2 * 64 ** 3 + 1, np.uint8)
    misaligned = np.frombuffer(raw.data, np.uint16, 64 ** 3, offset=1).reshape(64, 64, 64)
    misaligned[...] = np.asarray(mapped)
    assert not misaligned.flags.aligned
    before = sys.getrefcount(misaligned)
    t = topovol.analyze(misaligned)
    assert sys.getrefcount(misaligned) == before  # the copy is kept, not the array
    assert np.array_equal(t.simplify(0.05, relative=True).segments, expected.segments)


def test_bad_input_raises_the_command_lines_messages(tmp_path):
    for bad, says in ((np.zeros((2, 2, 2), np.int64), "int64"), (np.zeros((2, 2), np.uint8), "3 are needed"),
                      (np.zeros((2, 2, 2), np.complex64), "complex64"), (np.zeros((2, 2, 2), bool), "bool")):
        with pytest.raises(topovol.Error, match=says):
            topovol.analyze(bad)
    nan = np.zeros((3, 3, 3), np.float32)
    nan[0, 1, 2] = np.nan
    with pytest.raises(topovol.Error, match=re.escape("1 voxel(s) are NaN or infinite")):
        topovol.analyze(nan)
    with pytest.raises(topovol.Error, match="forest"):
        topovol.analyze(np.zeros((2, 2, 2), np.uint8), tree="forest")
    missing = str(tmp_path / "gone_4x4x4_uint8.raw")
    cli = subprocess.run([CLI, "analyze", missing], capture_output=True, text=True)
    with pytest.raises(topovol.Error) as error:
        topovol.load(missing)
    assert cli.returncode == 2 and cli.stderr.strip() == "topovol: error: " + str(error.value)
    assert issubclass(topovol.Error, ValueError)
    with pytest.raises(topovol.Error, match="threshold"):
        topovol.analyze(np.zeros((2, 2, 2), np.uint8)).simplify(2, relative=True)


def test_render_and_export_match_the_command_line(tmp_path):
    scene_file = os.path.join(ROOT, "scenes", "nucleon.json")
    scene = json.loads(read(scene_file))
    image = topovol.render(scene, width=48, height=40, passes=2, data=DATA)
    assert image.shape == (40, 48, 4) and image.dtype == np.float32
    exr = str(tmp_path / "n.exr")
    subprocess.run([CLI, "render", scene_file, "-o", exr, "--width", "48", "--height", "40", "--passes", "2",
                    "--data", DATA], check=True, capture_output=True)
    dump = subprocess.run(["oiiotool", "--dumpdata:empty=1", exr], check=True, capture_output=True, text=True).stdout
    pixels = [list(map(float, m.group(1).split())) for m in re.finditer(r"\): (.*)", dump)]
    theirs = np.array(pixels, np.float32).reshape(40, 48, -1)[:, :, :3]
    # The same renderer: equal to the 6 digits oiiotool prints (the 1-thread image below bit for bit).
    assert np.allclose(image[:, :, :3], theirs, rtol=1e-5, atol=1e-8)
    assert np.array_equal(topovol.render(scene_file, width=48, height=40, passes=2, data=DATA, threads=1), image)
    # Alpha is the opacity the colour is composited with: over black and white backgrounds the
    # colours differ by exactly 1 - alpha.
    over = {}
    for grey in (0, 1):
        scene["render"]["background"] = [grey] * 3
        over[grey] = topovol.render(scene, width=48, height=40, passes=2, data=DATA)
    alpha = over[0][:, :, 3]
    assert np.array_equal(alpha, over[1][:, :, 3]) and np.array_equal(alpha, image[:, :, 3])
    assert np.allclose(over[1][:, :, :3] - over[0][:, :, :3], (1 - alpha)[:, :, None], atol=1e-6)
    assert alpha.min() == 0 and 0.5 < alpha.max() <= 1 and ((alpha > 0) & (alpha < 1)).any()
    out = tmp_path / "n.vdb"
    topovol.export(scene, out, data=DATA)
    cli_vdb = tmp_path / "cli.vdb"
    subprocess.run([CLI, "export", scene_file, "-o", str(cli_vdb), "--data", DATA], check=True, capture_output=True)
    import pyopenvdb as vdb
    ours, theirs = vdb.readAll(str(out))[0], vdb.readAll(str(cli_vdb))[0]
    assert [g.name for g in ours] == [g.name for g in theirs]
    assert [g.activeVoxelCount() for g in ours] == [g.activeVoxelCount() for g in theirs]
    with pytest.raises(topovol.Error, match="name it .vdb"):
        topovol.export(scene, tmp_path / "n.png", data=DATA)


def test_ctrl_c_stops_a_long_analysis():
    field = np.random.default_rng(1).random((160, 160, 160), dtype=np.float32)  # seconds of work
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    started = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        topovol.analyze(field)
    assert time.monotonic() - started < 5


def test_the_readme_example_runs_as_written(tmp_path, monkeypatch):
    readme = read(os.path.join(ROOT, "README.md"))
    example = re.search(r"<!-- python example -->\n```python\n(.*?)```", readme, re.S).group(1)
    # Run from a folder beside a link to ../shared, as a checkout sits, so that its image stays there.
    (tmp_path / "checkout").mkdir()
    (tmp_path / "shared").symlink_to(os.path.abspath(os.path.dirname(DATA)))
    monkeypatch.chdir(tmp_path / "checkout")
    monkeypatch.setenv("MPLBACKEND", "Agg")
    exec(compile(example, "README.md", "exec"), {})
