#!/usr/bin/env python3
"""One's own data in one step: `topovol render VOLUME`, `export VOLUME` and a scene holding only
`volume` take the window's defaults (the suggested threshold, a transfer function fitted to the
histogram, a camera on what it shows); an unnamed raw file with --dims/--type; the suggested
threshold gives a few to a few dozen segments on every shared volume.

usage: test_own_data.py TOPOVOL DATA_DIR
"""
import json, os, re, shutil, sys, unittest

import numpy as np

import cli_case
from cli_case import CliCase, run

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools"))
from png_pixels import png_pixels  # noqa: E402

DATA = None
SMALL = ["--width", "96", "--height", "96", "--passes", "1"]


def lit(pixels):
    """Pixels that differ from the corner's (the background)."""
    return np.abs(pixels - pixels[0, 0]).sum(axis=2) > 30


class OwnData(CliCase):
    def test_suggested_threshold_on_every_shared_volume(self):
        for name in sorted(os.listdir(DATA)):
            if not name.endswith(".raw"):
                continue
            p = run("analyze", os.path.join(DATA, name), "-q", check=0)
            found = re.search(r"suggested persistence \S+ \((\S+) of the range\): (\d+) segments", p.stdout)
            self.assertIsNotNone(found, p.stdout)
            with self.subTest(volume=name):
                self.assertGreaterEqual(int(found.group(2)), 2)
                self.assertLessEqual(int(found.group(2)), 40)

    def test_a_volume_renders_with_the_window_defaults(self):
        for name in ("fuel_64x64x64_uint8.raw", "hydrogen_atom_128x128x128_uint8.raw"):
            image = self.path(name + ".png")
            run("render", os.path.join(DATA, name), "-o", image, *SMALL, check=0)
            shown = lit(png_pixels(image, self.dir))
            with self.subTest(volume=name):
                self.assertTrue(0.03 < shown.mean() < 0.97, f"{shown.mean():.1%} of the image lit")
                # Framed on what is shown: it spans most of the image one way or the other.
                rows, cols = np.nonzero(shown)
                extent = max(rows.max() - rows.min(), cols.max() - cols.min()) + 1
                self.assertGreater(extent, 0.6 * 96, f"what is shown spans {extent} of 96 pixels")

    def test_a_scene_with_only_a_volume_is_the_volume_alone(self):
        fuel = os.path.join(DATA, "fuel_64x64x64_uint8.raw")
        scene = self.path("only.json")
        with open(scene, "w") as f:
            json.dump({"volume": {"path": fuel}}, f)
        run("render", scene, "-o", self.path("scene.png"), *SMALL, check=0)
        run("render", fuel, "-o", self.path("volume.png"), *SMALL, check=0)
        # An unnamed raw file with its layout on the command line: the same image.
        unnamed = self.path("fuel.raw")
        shutil.copy(fuel, unnamed)
        run("render", unnamed, "--dims", "64,64,64", "--type", "uint8", "-o", self.path("unnamed.png"), *SMALL, check=0)
        with open(self.path("scene.png"), "rb") as a, open(self.path("volume.png"), "rb") as b, \
                open(self.path("unnamed.png"), "rb") as c:
            first = a.read()
            self.assertEqual(first, b.read())
            self.assertEqual(first, c.read())
        run("export", fuel, "-o", self.path("fuel.vdb"), check=0)
        self.assertGreater(os.path.getsize(self.path("fuel.vdb")), 1000)

    def test_layout_options_are_for_volume_files_only(self):
        scene = self.path("s.json")
        with open(scene, "w") as f:
            json.dump({"volume": {"path": os.path.join(DATA, "fuel_64x64x64_uint8.raw")}}, f)
        self.assert_bad_input("render", scene, "--dims", "64,64,64", "--type", "uint8", "-o", self.path("x.png"),
                              says=("s.json", "--dims"))
        self.assertFalse(os.path.exists(self.path("x.png")))
        unnamed = self.path("v.raw")
        with open(unnamed, "wb") as f:
            f.write(bytes(64))
        self.assert_bad_input("render", unnamed, "-o", self.path("x.png"), says=("v.raw", "--dims"))


if __name__ == "__main__":
    cli_case.TOPOVOL, DATA = (os.path.abspath(a) for a in sys.argv[1:3])
    unittest.main(argv=sys.argv[:1], verbosity=2)
