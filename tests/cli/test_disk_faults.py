#!/usr/bin/env python3
"""Outputs on a full or read-only disk: every command that writes (analyze, generate, render,
export) exits 2 with one line naming the output, leaves the file it would have replaced byte for
byte as it was, and leaves no temporary file; on a read-only disk it says so before the work. The
disk is a 160 KiB tmpfs (mounting needs root; skipped otherwise).

usage: test_disk_faults.py TOPOVOL SCENES_DIR DATA_DIR
"""
import os, subprocess, sys, tempfile, time, unittest

import cli_case
from cli_case import CliCase, run

SCENES = DATA = None


class DiskFaults(CliCase):
    def setUp(self):
        super().setUp()
        self.disk = tempfile.mkdtemp(prefix="topovol_full_")
        mounted = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=160k", "tmpfs", self.disk], capture_output=True)
        if mounted.returncode != 0:
            os.rmdir(self.disk)
            self.skipTest("cannot mount a tmpfs here (not root?): " + mounted.stderr.decode().strip())

    def tearDown(self):
        subprocess.run(["umount", self.disk])
        os.rmdir(self.disk)
        super().tearDown()

    def assert_nothing_lost(self, name, *args, says=()):
        old = os.path.join(self.disk, name)
        with open(old, "wb") as f:
            f.write(b"old contents " * 100)
        before = open(old, "rb").read()
        p = run(*args, old)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn(old, p.stderr)
        for text in says:
            self.assertIn(text, p.stderr)
        self.assertNotIn("internal error", p.stderr)
        self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
        self.assertEqual(open(old, "rb").read(), before)
        self.assertEqual(sorted(os.listdir(self.disk)), [name], "a temporary file was left")
        if os.access(self.disk, os.W_OK):
            os.remove(old)

    def test_no_output_is_lost_on_a_full_disk(self):
        tooth = os.path.join(DATA, "tooth_103x94x161_uint8.raw")
        default = os.path.join(SCENES, "default.json")
        self.assert_nothing_lost("old.vdb", "export", "-q", default, "-o")
        self.assert_nothing_lost("old.png", "render", "-q", default, "--passes", "1", "--width", "1024", "--height",
                                 "1024", "-o")
        self.assert_nothing_lost("old.exr", "render", "-q", default, "--passes", "1", "-o")
        self.assert_nothing_lost("old.raw", "analyze", "-q", tooth, "--segments")
        self.assert_nothing_lost("old.csv", "analyze", "-q", tooth, "--pairs")
        self.assert_nothing_lost("old_64x64x64_uint8.raw", "generate", "-q", "phantom", "--size", "64", "-o")


    def test_a_read_only_disk_is_refused_before_the_work(self):
        default = os.path.join(SCENES, "default.json")
        tooth = os.path.join(DATA, "tooth_103x94x161_uint8.raw")
        with open(os.path.join(self.disk, "old.png"), "wb") as f:
            f.write(b"old")
        subprocess.run(["mount", "-o", "remount,ro", self.disk], check=True)
        for name, args in (("old.png", ("render", "-q", default, "-o")), ("new.vdb", ("export", "-q", default, "-o")),
                           ("new.csv", ("analyze", "-q", tooth, "--pairs"))):
            path = os.path.join(self.disk, name)
            start = time.monotonic()
            p = run(*args, path)
            self.assertEqual(p.returncode, 2, p.stderr)
            self.assertIn(path + ": cannot write in folder", p.stderr)
            self.assertIn("Read-only file system", p.stderr)
            self.assertLess(time.monotonic() - start, 5, "refused only after the work")
        self.assertEqual(sorted(os.listdir(self.disk)), ["old.png"])


if __name__ == "__main__":
    cli_case.TOPOVOL = os.path.abspath(sys.argv.pop(1))
    SCENES, DATA = sys.argv.pop(1), sys.argv.pop(1)
    unittest.main(verbosity=2)
