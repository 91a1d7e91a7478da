#!/usr/bin/env python3
"""Command-line behaviour of topovol: help, exit statuses, error messages naming the file, atomic
outputs, determinism across thread counts, and the files analyze writes.

usage: test_cli.py TOPOVOL
"""
import csv, json, os, stat, subprocess, sys, unittest

import numpy as np

import cli_case
from cli_case import CliCase, run



def read(path, mode="r"):
    with open(path, mode) as f:
        return f.read()


class Cli(CliCase):
    def write(self, name, array):
        array.tofile(self.path(name))
        return self.path(name)

    def test_help_and_usage(self):
        self.assertIn("analyze", run("--help", check=0).stdout)
        for cmd in ("analyze", "generate"):
            self.assertIn("--", run(cmd, "--help", check=0).stdout)
        self.assertEqual(run().returncode, 2)
        self.assertEqual(run("analyze").returncode, 2)
        self.assertEqual(run("frobnicate").returncode, 2)
        self.assertEqual(run("analyze", "x.raw", "--no-such-option").returncode, 2)

    def test_bad_volumes_are_named_with_the_problem(self):
        self.assert_bad_input("analyze", self.path("gone_4x4x4_uint8.raw"), says=("gone_4x4x4_uint8.raw", "no such volume file"))
        short = self.write("short_4x4x4_uint16.raw", np.zeros(10, np.uint16))
        self.assert_bad_input("analyze", short, says=("short_4x4x4_uint16.raw", "20 bytes", "128 bytes"))
        zero = self.write("zero_0x4x4_uint8.raw", np.zeros(0, np.uint8))
        self.assert_bad_input("analyze", zero, says=("zero_0x4x4_uint8.raw", "below 1"))
        huge = self.write("huge_2000x2000x2000_uint8.raw", np.zeros(8, np.uint8))
        self.assert_bad_input("analyze", huge, says=("2^31-1",))
        plain = self.write("plain.raw", np.zeros(8, np.uint8))
        self.assert_bad_input("analyze", plain, says=("plain.raw", "--dims"))
        self.assert_bad_input("analyze", plain, "--dims", "2,2,2", "--type", "uint9", says=("uint9",))
        self.assert_bad_input("analyze", plain, "--dims", "2,2,2", says=("go together",))
        run("analyze", plain, "--dims", "2,2,2", "--type", "uint8", check=0)
        nan = np.zeros(27, np.float32)
        nan[5], nan[20] = np.nan, np.inf
        nanfile = self.write("nan_3x3x3_float32.raw", nan)
        self.assert_bad_input("analyze", nanfile, says=("nan_3x3x3_float32.raw", "2 voxel(s)", "(2,1,0)"))
        notvdb = self.write("fake.vdb", np.zeros(100, np.uint8))
        self.assert_bad_input("analyze", notvdb, says=("fake.vdb", "OpenVDB"))
        self.assert_bad_input("analyze", short, "--tree", "forest", says=("forest",))
        self.assert_bad_input("analyze", short, "--mesh", "tetrahedral", says=("tetrahedral",))
        ok = self.write("ok_2x2x2_uint8.raw", np.arange(8, dtype=np.uint8))
        self.assert_bad_input("analyze", ok, "--persistence", "-1", says=("--persistence",))
        self.assert_bad_input("analyze", ok, "--persistence", "2", "--relative", says=("--persistence",))
        for output in ("--pairs", "--curve", "--tree-json", "--segments", "--nodes", "--arcs"):
            self.assert_bad_input("analyze", ok, output, "", says=(output, "needs a file name"))  # was ignored

    def test_outputs_are_atomic(self):
        vol = self.write("v_5x4x3_float32.raw", np.random.default_rng(1).random(60, dtype=np.float32))
        # A missing output folder fails before any work, and writes nothing.
        self.assert_bad_input("analyze", vol, "--pairs", self.path("no/such/p.csv"), says=("no/such",))
        # A failed run leaves earlier outputs as they were.
        pairs = self.path("p.csv")
        with open(pairs, "w") as f:
            f.write("keep me")
        self.assert_bad_input("analyze", self.path("gone_2x2x2_uint8.raw"), "--pairs", pairs)
        self.assertEqual(read(pairs), "keep me")
        self.assertEqual(sorted(os.listdir(self.dir)), ["p.csv", "v_5x4x3_float32.raw"])

    def test_analyze_files(self):
        vol = self.path("g_24x20x16_float32.raw")
        run("generate", "gaussians", "--dims", "24,20,16", "--type", "float32", "--count", "6", "--noise", "0.02",
            "-o", vol, check=0)
        n = 24 * 20 * 16
        out = {k: self.path(k) for k in ("p.csv", "c.csv", "t.json", "s.raw", "n.csv", "a.csv")}
        p = run("analyze", vol, "--tree", "contour", "--persistence", "0.05", "--relative", "--pairs", out["p.csv"],
                "--curve", out["c.csv"],
                "--tree-json", out["t.json"], "--segments", out["s.raw"], "--nodes", out["n.csv"],
                "--arcs", out["a.csv"], check=0)
        for word in ("nodes", "pairs", "segments", "time"):
            self.assertIn(word, p.stdout)
        with open(out["p.csv"]) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(list(rows[0].keys()), ["birth_vertex", "death_vertex", "birth_value", "death_value", "pair_type"])
        self.assertEqual(sum(r["pair_type"] == "global" for r in rows), 1)
        for r in rows:
            self.assertGreaterEqual(float(r["death_value"]), float(r["birth_value"]))
        # The curve counts the pairs at or above each threshold.
        with open(out["c.csv"]) as f:
            curve = [(float(r["threshold"]), int(r["pairs"])) for r in csv.DictReader(f)]
        persistence = [float(r["death_value"]) - float(r["birth_value"]) for r in rows]
        self.assertEqual(curve[0][1], len(rows))
        for t, count in curve:
            self.assertEqual(count, sum(q >= t for q in persistence))
        tree = json.loads(read(out["t.json"]))
        segments = np.fromfile(out["s.raw"], dtype="<u4")
        self.assertEqual(len(segments), n)
        self.assertEqual(sorted(a["segment"] for a in tree["arcs"]), list(range(len(tree["arcs"]))))
        self.assertEqual(np.bincount(segments, minlength=len(tree["arcs"])).tolist(), [a["voxels"] for a in tree["arcs"]])
        self.assertLess(len(tree["arcs"]), len(read(out["a.csv"]).splitlines()) - 1)  # simplified
        for a in tree["arcs"]:
            self.assertEqual(sum(a["histogram"]), a["voxels"])
        node_ids = {nd["id"] for nd in tree["nodes"]}
        self.assertTrue(all(a["lower"] in node_ids and a["upper"] in node_ids for a in tree["arcs"]))

    def test_trilinear_mesh_nodes(self):
        """Saddle nodes of the trilinear mesh: ids past the voxels, positions between them, and
        values between the voxels' values around them."""
        vol = self.path("g_12x10x8_float32.raw")
        run("generate", "noise", "--dims", "12,10,8", "--type", "float32", "--levels", "50", "-o", vol, check=0)
        nodes_csv, pairs_csv = self.path("tn.csv"), self.path("tp.csv")
        p = run("analyze", vol, "--mesh", "trilinear", "--nodes", nodes_csv, "--pairs", pairs_csv, check=0)
        self.assertIn("face and body saddles", p.stdout)
        values = np.fromfile(vol, dtype="<f4").reshape(8, 10, 12)
        with open(nodes_csv) as f:
            nodes = list(csv.DictReader(f))
        saddles = [r for r in nodes if int(r["vertex_id"]) >= values.size]
        self.assertGreater(len(saddles), 0)
        for r in saddles:
            x, y, z = (float(r[k]) for k in "xyz")
            self.assertTrue(any(c != int(c) for c in (x, y, z)), r)  # not at a voxel
            x0, y0, z0 = (min(int(c), d - 2) if d > 1 else 0 for c, d in ((x, 12), (y, 10), (z, 8)))
            cell = values[z0:z0 + 2, y0:y0 + 2, x0:x0 + 2]
            self.assertTrue(cell.min() <= float(r["value"]) <= cell.max(), r)
        with open(pairs_csv) as f:
            ids = {int(r[k]) for r in csv.DictReader(f) for k in ("birth_vertex", "death_vertex")}
        self.assertTrue(any(i >= values.size for i in ids))  # saddles die in pairs

    def test_same_bytes_for_any_thread_count(self):
        vol = self.path("p_40x36x32_uint8.raw")
        run("generate", "phantom", "--dims", "40,36,32", "--noise", "0.05", "-o", vol, check=0)
        outputs = []
        for threads in (1, 2, 5):
            prefix = self.path(f"t{threads}")
            run("analyze", vol, "--threads", threads, "--persistence", "8", "--pairs", prefix + ".csv",
                "--tree-json", prefix + ".json", "--segments", prefix + ".raw", check=0)
            outputs.append([read(prefix + ext, "rb") for ext in (".csv", ".json", ".raw")])
        self.assertEqual(outputs[0], outputs[1])
        self.assertEqual(outputs[0], outputs[2])

    def test_generate(self):
        for name in ("gaussians", "phantom", "noise"):
            vol = self.path(f"{name}_9x8x7_uint16.raw")
            run("generate", name, "--dims", "9,8,7", "--type", "uint16", "-o", vol, check=0)
            self.assertEqual(os.path.getsize(vol), 9 * 8 * 7 * 2)
            run("analyze", vol, check=0)
        p = run("generate", "phantom", "--size", "8", "-o", self.path("unnamed.raw"), check=0)
        self.assertIn("--dims 8,8,8", p.stdout)
        self.assert_bad_input("generate", "unicorn", "-o", self.path("u.raw"), says=("unicorn",))
        self.assert_bad_input("generate", "noise", "--size", "0", "-o", self.path("u.raw"), says=("--size", "from 1 to"))

    def test_outputs_never_replace_inputs_links_or_devices(self):
        vol = self.path("phantom_8x8x8_uint8.raw")
        run("generate", "phantom", "--size", "8", "-o", vol, check=0)
        before = read(vol, "rb")
        self.assert_bad_input("analyze", vol, "--segments", vol, says=("is an input of this command",))
        self.assertEqual(read(vol, "rb"), before)  # it was overwritten with exit 0
        a = self.path("a.csv")
        self.assert_bad_input("analyze", vol, "--pairs", a, "--curve", os.path.join(self.dir, ".", "a.csv"),
                              says=("named for two outputs",))
        self.assertFalse(os.path.exists(a))
        fifo = self.path("fifo.csv")
        os.mkfifo(fifo)
        self.assert_bad_input("analyze", vol, "--pairs", fifo, says=("is not a regular file",))
        self.assertTrue(stat.S_ISFIFO(os.lstat(fifo).st_mode))  # was replaced by a regular file
        target = self.path("target.csv")
        with open(target, "w") as f:
            f.write("kept\n")
        os.symlink(target, self.path("link.csv"))
        self.assert_bad_input("analyze", vol, "--pairs", self.path("link.csv"), says=("is a symbolic link",))
        self.assertTrue(os.path.islink(self.path("link.csv")))
        self.assertEqual(read(target), "kept\n")
        self.assert_bad_input("export", "default", "-o", self.path("x.png"), says=("name it .vdb",))  # wrote a VDB
        self.assertFalse(os.path.exists(self.path("x.png")))

    def test_temporary_files_of_killed_runs_are_cleaned(self):
        vol = self.path("phantom_8x8x8_uint8.raw")
        run("generate", "phantom", "--size", "8", "-o", vol, check=0)
        gone = subprocess.Popen(["true"])
        gone.wait()  # its PID is free now: as a run killed with -9
        stale, live = self.path(f".p.csv.tmp{gone.pid}"), self.path(f".p.csv.tmp{os.getpid()}")
        other = self.path(f".q.csv.tmp{gone.pid}")  # another output's: left for its own next run
        for name in (stale, live, other):
            with open(name, "w") as f:
                f.write("partial")
        run("analyze", vol, "--pairs", self.path("p.csv"), check=0)
        self.assertFalse(os.path.exists(stale))
        self.assertTrue(os.path.exists(live))  # its process (this test) still runs
        self.assertTrue(os.path.exists(other))

    def test_numbers_are_parsed_strictly(self):
        u = self.path("u.raw")
        self.assert_bad_input("generate", "phantom", "--size", "-5", "-o", u, says=("--size", "from 1 to"))  # was 64^3
        self.assert_bad_input("generate", "gaussians", "--count", "2000000000", "-o", u,
                              says=("--count must be between 1 and 100000",))  # was 5.2 GB, then exit 1
        self.assert_bad_input("generate", "phantom", "--seed", "-1", "-o", u, says=("--seed: must be a whole number",))
        self.assert_bad_input("generate", "phantom", "--noise", "nan", "-o", u, says=("--noise",))
        self.assertFalse(os.path.exists(u))
        p = self.assert_bad_input("--threads", "-1", "analyze", u, says=("--threads: must be a whole number >= 0",))
        self.assertLess(len(p.stderr), 200)  # no 309-digit bound
        vol = self.path("phantom_8x8x8_uint8.raw")
        run("generate", "phantom", "--size", "8", "-o", vol, check=0)
        self.assert_bad_input("analyze", vol, "--persistence", "nan", says=("--persistence",))  # was exit 0
        self.assert_bad_input("analyze", vol, "--persistence", "inf", says=("--persistence",))

    def test_messages_name_the_input_as_given(self):
        """One line, exit 2, the value as written (cut past 200 characters), never an internal error."""
        def says(args, *texts):
            p = self.assert_bad_input(*args, says=texts)
            self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
            self.assertLess(len(p.stderr), 600, p.stderr[:300])
        says(("frobnicate",), "unknown command 'frobnicate'", "analyze, generate, render, export, view")
        says(("analyze", "--frob"), "see topovol analyze --help")
        big = self.write("x_9999999999999999999x2x2_uint8.raw", np.zeros(8, np.uint8))
        says(("analyze", big), "x_9999999999999999999x2x2_uint8.raw", "dimension of 9999999999999999999")
        plain = self.write("p.raw", np.zeros(8, np.uint8))
        says(("analyze", plain, "--dims", "9999999999999999999,2,2", "--type", "uint8"), "--dims",
             "(got 9999999999999999999)")
        says(("generate", "phantom", "--size", "-5", "-o", self.path("g.raw")), "--size", "(got -5)")
        os.symlink(self.path("loop2"), self.path("loop1"))
        os.symlink(self.path("loop1"), self.path("loop2"))
        says(("analyze", self.path("loop1")), "loop1", "Too many levels of symbolic links")
        says(("analyze", self.path("a/" * 3000 + "v_2x2x2_uint8.raw")), "characters)...")
        says(("render", "default", "-o", self.path("c" * 300 + ".png")), "the file name is too long")
        tf = '"transfer_function": {"opacity": [[0, 0], [1, 1]], "color": "viridis"}'
        for text, message in (
                ('{"volume": {"generate": {"name": "phantom", "dims": [8, 8, 8]}}, %s, "image": {"width": 9223372036854775808}}',
                 "image.width must be between 1 and 16384 (got 9223372036854775808)"),
                ('{"volume": {"path": "a.raw", "type": 8}, %s}', "volume.type must be a string"),
                ('{"volume": {"path": ""}, %s}', "volume.path is empty"),
                ('{"volume": {"generate": {"name": "frob"}}, %s}', "volume.generate.name: unknown volume 'frob'"),
                ('{"volume": {"path": "%s"}, %%s}' % ("v" * 5000), "characters)...")):
            scene = self.path("s.json")
            with open(scene, "w") as f:
                f.write(text % tf)
            says(("render", scene, "-o", self.path("s.png")), "s.json", message)
        spaced = self.write("sp_2x2x2_uint8.raw", np.arange(8, dtype=np.uint8))
        scene = self.path("fine.json")
        with open(scene, "w") as f:
            f.write('{"volume": {"path": "%s", "spacing": [1e-6, 1e-6, 1e-6]}, %s}' % (spaced, tf))
        run("render", scene, "-o", self.path("fine.png"), "--width", "8", "--height", "8", check=0)  # index space
        says(("export", scene, "-o", self.path("fine.vdb")), "sp_2x2x2_uint8.raw", "too fine for OpenVDB")

    def test_extreme_volumes(self):
        cases = {
            "one_1x1x1_float32.raw": np.array([1.5], np.float32),
            "two_2x1x1_uint8.raw": np.array([3, 3], np.uint8),
            "flat_6x5x4_int16.raw": np.full(120, -7, np.int16),
            "slab_1x7x9_float64.raw": np.random.default_rng(2).random(63),
            "big_4x3x2_float32.raw": np.array([3.4e38, -3.4e38, 0.0, -0.0, 1e-45, -1e-45] * 4, np.float32),
            "ints_3x2x2_int32.raw": np.array([-2**31, 2**31 - 1, 0] * 4, np.int32),
            "uints_3x2x2_uint32.raw": np.array([0, 2**32 - 1, 7] * 4, np.uint32),
        }
        for name, values in cases.items():
            vol = self.write(name, values)
            for tree in ("join", "split", "contour"):
                seg = self.path(name + ".seg")
                run("analyze", vol, "--tree", tree, "--persistence", "0.5", "--relative", "--segments", seg, check=0)
                self.assertEqual(os.path.getsize(seg), 4 * values.size)

    def test_values_at_double_limits(self):
        dmax = np.finfo(np.float64).max
        values = np.array([-dmax, dmax, 0.0, 1e300, -1e300, 5.0] * 4)
        vol = self.write("huge_4x3x2_float64.raw", values)
        tree = self.path("huge.json")
        p = run("analyze", vol, "--persistence", "0.25", "--relative", "--tree-json", tree, check=0)
        self.assertNotIn("inf", p.stdout)
        doc = json.loads(read(tree))
        self.assertTrue(np.isfinite(doc["threshold"]), doc["threshold"])
        # The maxima fall in the last histogram bin, not the first (the range once overflowed).
        bins = [a["histogram"] for a in doc["arcs"]]
        self.assertEqual(sum(b[-1] for b in bins), 4)
        self.assertEqual(sum(b[0] for b in bins), 4)
        # The renderer stores float: such values are refused with a message, not rendered black.
        scene = self.path("huge_scene.json")
        with open(scene, "w") as f:
            json.dump({"volume": {"path": vol}, "transfer_function": {"opacity": [[-1, 0], [1, 1]], "color": "viridis"}}, f)
        self.assert_bad_input("render", scene, "-o", self.path("huge.png"), says=(vol, "beyond float's range"))
        self.assert_bad_input("export", scene, "-o", self.path("huge.vdb"), says=(vol, "beyond float's range"))

    def test_vdb_input_matches_raw(self):
        try:
            import pyopenvdb as vdb
        except ImportError:
            self.skipTest("python3-openvdb is not installed")
        values = np.random.default_rng(3).random((6, 7, 8)).astype(np.float32)  # z, y, x
        grid = vdb.FloatGrid(background=0.0)
        grid.copyFromArray(values.transpose(2, 1, 0).copy())  # OpenVDB arrays are indexed [x][y][z]
        grid.name = "density"
        vdbfile = self.path("v.vdb")
        vdb.write(vdbfile, grids=[grid])
        raw = self.write("v_8x7x6_float32.raw", values.ravel())
        pairs = []
        for src in (vdbfile, raw):
            run("analyze", src, "--pairs", src + ".csv", check=0)
            pairs.append(read(src + ".csv"))
        self.assertEqual(pairs[0], pairs[1])
        self.assert_bad_input("analyze", vdbfile, "--grid", "smoke", says=("smoke",))


if __name__ == "__main__":
    cli_case.TOPOVOL = os.path.abspath(sys.argv.pop(1))
    unittest.main(verbosity=2)
