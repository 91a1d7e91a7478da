#!/usr/bin/env python3
"""topovol render and export from the command line: images written (PNG 8-bit sRGB, EXR float) and
readable by OpenImageIO's own iinfo, the same bytes at any thread count, and bad input named with
a non-zero exit status and no partial or damaged output (the export's grids are checked by
tests/tools/check_export.py).

usage: test_render_cli.py TOPOVOL SCENES_DIR DATA_DIR
"""
import json, os, re, subprocess, sys, unittest

import cli_case
from cli_case import CliCase, run

SCENES = DATA = None

SMALL = ["--width", "48", "--height", "40", "--passes", "2"]


def iinfo(path):
    return subprocess.run(["iinfo", "-v", path], capture_output=True, text=True, check=True).stdout


def default_scene():
    return os.path.join(SCENES, "default.json")


class RenderCli(CliCase):
    def scene(self, name, **changes):
        with open(os.path.join(SCENES, "default.json")) as f:
            s = json.load(f)
        s.update(changes)
        with open(self.path(name), "w") as f:
            json.dump(s, f)
        return self.path(name)

    def test_png_and_exr(self):
        default = os.path.join(SCENES, "default.json")
        p = run("render", default, "-o", self.path("a.png"), *SMALL, check=0)
        self.assertIn("ms/pass", p.stdout)
        self.assertIn("segment grids", p.stdout)
        self.assertNotIn("passes,", p.stderr)  # no progress bar when stderr is not a terminal
        info = iinfo(self.path("a.png"))
        self.assertIn("48 x   40, 3 channel, uint8 png", info)
        run("render", default, "-o", self.path("a.exr"), *SMALL, check=0)
        self.assertIn("3 channel, float openexr", iinfo(self.path("a.exr")))
        self.assertEqual([f for f in os.listdir(self.dir) if f.startswith(".")], [])  # no temporary left

    def test_same_pixels_for_any_thread_count(self):
        default = os.path.join(SCENES, "default.json")
        pngs = []
        for threads in (1, 2, 5):
            run("render", default, "-o", self.path(f"t{threads}.png"), *SMALL, "--threads", threads, check=0)
            with open(self.path(f"t{threads}.png"), "rb") as f:
                pngs.append(f.read())
            run("render", default, "-o", self.path(f"t{threads}.exr"), *SMALL, "--threads", threads, check=0)
        self.assertEqual(pngs[0], pngs[1])
        self.assertEqual(pngs[0], pngs[2])
        # EXR files carry their writing time; their floats must be equal bit for bit.
        for threads in (2, 5):
            subprocess.run(["idiff", "-fail", "0", "-hardfail", "0", self.path("t1.exr"), self.path(f"t{threads}.exr")],
                           check=True, capture_output=True)

    def test_bad_output_and_scene(self):
        default = os.path.join(SCENES, "default.json")
        self.assert_bad_input("render", default, "-o", self.path("a.jpg"), says=("a.jpg", ".png or .exr"))
        self.assert_bad_input("render", default, "-o", self.path("no/such/dir/a.png"), says=("a.png",))
        self.assert_bad_input("render", self.path("none.json"), "-o", self.path("a.png"), says=("none.json",))
        bad = self.scene("bad.json", hidden=[99])
        self.assert_bad_input("render", bad, "-o", self.path("a.png"), says=("bad.json", "segment 99", "does not exist"))
        missing = self.scene("missing.json", volume={"path": "nowhere_8x8x8_uint8.raw"})
        self.assert_bad_input("render", missing, "-o", self.path("a.png"), "--data", self.dir,
                              says=("missing.json", "nowhere_8x8x8_uint8.raw"))
        self.assertEqual(run("render", default, "-o", self.path("a.png"), "--step", "0").returncode, 2)
        self.assertEqual(run("render", default, "-o", self.path("a.png"), "--passes", "0").returncode, 2)

    def test_failure_keeps_an_existing_image(self):
        out = self.path("keep.png")
        with open(out, "wb") as f:
            f.write(b"old")
        self.assert_bad_input("render", self.scene("bad.json", hidden=[99]), "-o", out)
        with open(out, "rb") as f:
            self.assertEqual(f.read(), b"old")

    def test_skipping_changes_no_pixel_on_real_data(self):
        with open(os.path.join(SCENES, "tooth.json")) as f:
            scene = json.load(f)
        images = []
        for skipping in (True, False):
            scene["render"]["skipping"] = skipping
            path = self.path(f"tooth_{skipping}.json")
            with open(path, "w") as f:
                json.dump(scene, f)
            out = self.path(f"tooth_{skipping}.png")
            run("render", path, "-o", out, "--data", DATA, "--width", "96", "--height", "96", "--passes", "2", check=0)
            with open(out, "rb") as f:
                images.append(f.read())
        self.assertEqual(images[0], images[1])

    def test_export_is_atomic_and_names_bad_input(self):
        default = os.path.join(SCENES, "default.json")
        out = self.path("a.vdb")
        p = run("export", default, "-o", out, check=0)
        self.assertIn("grid      density: ", p.stdout)
        self.assertTrue(os.path.getsize(out) > 0)
        self.assertEqual([f for f in os.listdir(self.dir) if f.startswith(".")], [])
        with open(out, "rb") as f:
            before = f.read()
        self.assert_bad_input("export", self.scene("bad.json", hidden=[99]), "-o", out, says=("bad.json", "segment 99"))
        with open(out, "rb") as f:
            self.assertEqual(f.read(), before)
        self.assert_bad_input("export", default, "-o", self.path("no/such/dir/a.vdb"), says=("a.vdb",))
        self.assertEqual([f for f in os.listdir(self.dir) if f.startswith(".")], [])

    def test_view_names_a_bad_script_and_a_missing_display(self):
        default = os.path.join(SCENES, "default.json")
        script = self.path("bad.txt")
        with open(script, "w") as f:
            f.write("wait-passes 2\nfrobnicate 3\n")
        self.assert_bad_input("view", default, "--script", script, says=("bad.txt:2", "unknown step 'frobnicate'"))
        with open(script, "w") as f:
            f.write("orbit\n")
        self.assert_bad_input("view", default, "--script", script, says=("bad.txt:1", "orbit needs a number"))
        for text, says in (("hide 2.5\n", "hide needs a segment id"), ("hide 3e30\n", "hide needs a segment id"),
                           ("hide 99999999999999999999\n", "hide needs a segment id"),
                           ("threshold -1\n", "threshold needs a fraction"), ("orbit 1e308\n", "orbit needs degrees"),
                           ("wait-passes 0\n", "wait-passes needs a whole number")):
            with open(script, "w") as f:
                f.write(text)
            self.assert_bad_input("view", default, "--script", script, says=("bad.txt:1", says))
        self.assert_bad_input("view", default, "--script", self.dir, says=("is a folder, not a script",))
        env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
        p = subprocess.run([cli_case.TOPOVOL, "view", default], capture_output=True, text=True, env=env)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("no display", p.stderr)

    def test_bundled_scenes_find_the_shared_data(self):
        for name in ("nucleon", "neghip", "tooth"):
            out = self.path(name + ".png")
            p = run("render", os.path.join(SCENES, name + ".json"), "-o", out, "--data", DATA,
                    "--width", "32", "--height", "32", "--passes", "1", check=0)
            self.assertIn("segments", p.stdout)
            self.assertTrue(os.path.getsize(out) > 0)

    def test_scene_files_that_are_not_scenes(self):
        out = self.path("x.png")
        big = self.path("big.json")
        with open(big, "w") as f:
            f.write('{"volume": {"generate": {"name": "phantom"}}, "transfer_function": {"opacity": [[0, 1e999]]}}')
        self.assert_bad_input("render", big, "-o", out, says=("big.json: not valid JSON", "1e999"))  # was exit 1
        os.mkdir(self.path("folder.json"))
        self.assert_bad_input("render", self.path("folder.json"), "-o", out, says=("is a folder, not a scene file",))
        fifo = self.path("fifo.json")
        os.mkfifo(fifo)
        p = subprocess.run([cli_case.TOPOVOL, "render", fifo, "-o", out], capture_output=True, text=True, timeout=20)
        self.assertEqual(p.returncode, 2, p.stderr)  # it blocked forever
        self.assertIn("not a regular file", p.stderr)
        self.assert_bad_input("render", default_scene(), "-o", out, "--step", "nan", says=("--step",))  # was ignored
        self.assertFalse(os.path.exists(out))

    def test_huge_steps_with_exact_boundaries(self):
        # A skipped sample past the volume's end was read from outside its block (segfault at 1e6).
        for step in ("32", "100", "1e6"):
            out = self.path(f"step{step}.png")
            run("render", os.path.join(SCENES, "neghip.json"), "-o", out, "--data", DATA, "--step", step,
                "--width", "48", "--height", "48", "--passes", "2", check=0)
            self.assertTrue(os.path.getsize(out) > 0)

    def test_cameras_at_the_extremes(self):
        target = [47.5, 47.5, 47.5]
        far = self.scene("far.json", camera={"eye": [1e308, 1e308, 1e308], "target": target, "up": [0, 0, 1]})
        self.assert_bad_input("render", far, "-o", self.path("x.png"), says=("camera.eye: 1e+308 is too far out",))
        tiny = self.scene("tiny.json", camera={"eye": [150, -110, 120], "target": target, "up": [1e-320, 0, 0]})
        self.assert_bad_input("render", tiny, "-o", self.path("x.png"), says=("camera.up must not be zero",))
        for name, camera in (("ok_up", {"eye": [150, -110, 120], "target": target, "up": [1e-300, 0, 1]}),
                             ("ok_far", {"eye": [1e9, -1e9, 1e9], "target": target, "up": [0, 0, 1]})):
            out = self.path(name + ".png")
            run("render", self.scene(name + ".json", camera=camera), "-o", out, "--width", "32", "--height", "32",
                "--passes", "1", check=0)
            self.assertTrue(os.path.getsize(out) > 0)

    def test_a_bad_sky_map_is_named_and_nothing_is_written(self):
        def sky(name, **settings):
            return self.scene(name, render={"mode": "path", "path": {"sky": settings}})
        out = self.path("x.png")
        with open(out, "wb") as f:
            f.write(b"old")
        self.assert_bad_input("render", sky("missing.json", map="none.exr"), "-o", out,
                              says=("missing.json: render.path.sky.map: ", "none.exr: no such sky map"))
        os.mkfifo(self.path("fifo.exr"))
        self.assert_bad_input("render", sky("fifo.json", map="fifo.exr"), "-o", out,
                              says=("fifo.exr: is not a regular file",))
        with open(self.path("text.exr"), "w") as f:
            f.write("not an image")
        for name in ("render", "export"):
            p = self.assert_bad_input(name, sky("text.json", map="text.exr"), "-o", out if name == "render" else
                                      self.path("x.vdb"), says=("text.json: render.path.sky.map: ", "text.exr: cannot read"))
            self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
        with open(out, "rb") as f:
            self.assertEqual(f.read(), b"old")
        self.assertFalse(os.path.exists(self.path("x.vdb")))
        subprocess.run(["oiiotool", "--pattern", "constant:color=0.2,0.4,0.8", "32x16", "3", "-d", "half",
                        "-o", self.path("blue.exr")], check=True)
        blue = sky("blue.json", map="blue.exr", visible=True)
        self.assert_bad_input("render", blue, "-o", self.path("blue.exr"), says=("blue.exr: is an input",))
        run("render", blue, "-o", self.path("blue.exr.png"), *SMALL, check=0)
        # The corner sees the sky: the map's radiance (linear), rendered at 2 passes without noise.
        corner = subprocess.run(["oiiotool", self.path("blue.exr.png"), "--crop", "1x1+0+0", "--printstats"],
                                capture_output=True, text=True, check=True).stdout
        average = [float(x) for x in re.search(r"Stats Avg: ([\d.]+) ([\d.]+) ([\d.]+)", corner).groups()]
        srgb = [0.2 ** (1 / 2.4) * 1.055 - 0.055, 0.4 ** (1 / 2.4) * 1.055 - 0.055, 0.8 ** (1 / 2.4) * 1.055 - 0.055]
        for got, want in zip(average, srgb):
            self.assertAlmostEqual(got, want, delta=1.5 / 255)


if __name__ == "__main__":
    cli_case.TOPOVOL, SCENES, DATA = (os.path.abspath(a) for a in sys.argv[1:4])
    del sys.argv[1:4]
    unittest.main(verbosity=2)
