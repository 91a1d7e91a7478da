#!/usr/bin/env python3
"""Input bounded before allocation: OpenVDB files checked (header, lengths, grid positions, the
dense box against the active voxels) before OpenVDB or TopoVol allocates for them; FIFOs refused
without being opened; volumes, trees and images refused when they need more memory than there is.

usage: test_input_limits.py TOPOVOL SCENES_DIR DATA_DIR
"""
import os, resource, struct, subprocess, sys, time, unittest

import numpy as np
import pyopenvdb as vdb

import cli_case
from cli_case import CliCase, run

SCENES = DATA = None
GIB = 1 << 30
MIB = 1 << 20


def limited(*args, memory=2 * GIB, timeout=60, env=None):
    """topovol under an address-space limit: a huge allocation fails instead of swapping. Not under
    AddressSanitizer (.ci/sanitize.sh), whose shadow memory alone is terabytes of address space."""
    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (memory, memory))
    sanitized = os.environ.get("TOPOVOL_SANITIZED")
    return subprocess.run([cli_case.TOPOVOL, *map(str, args)], capture_output=True, text=True, timeout=timeout,
                          preexec_fn=None if sanitized else limit, env=env)


def freudenthal_extrema(values):
    """The local minima and maxima of values[z, y, x] on TTK's 14-neighbour grid mesh, ties broken
    by vertex id (x fastest)."""
    offsets = [(1, 0, 0), (0, 1, 0), (0, 0, 1), (1, -1, 0), (1, 0, -1), (0, 1, 1), (1, -1, -1)]
    offsets += [tuple(-o for o in offset) for offset in offsets]
    z, y, x = values.shape
    index = np.arange(values.size).reshape(values.shape)
    padded = np.pad(values.astype(np.float64), 1, constant_values=np.nan)
    padded_index = np.pad(index, 1, constant_values=-1)
    lowest = np.ones(values.shape, bool)
    highest = np.ones(values.shape, bool)
    for ox, oy, oz in offsets:
        near = (slice(1 + oz, 1 + oz + z), slice(1 + oy, 1 + oy + y), slice(1 + ox, 1 + ox + x))
        there, at = padded[near], padded_index[near] >= 0
        below = (there < values) | ((there == values) & (padded_index[near] < index))
        lowest &= ~(at & below)
        highest &= ~(at & ~below)
    return int(lowest.sum() + highest.sum())


def grid_of(values, name="density", cls=vdb.FloatGrid):
    grid = cls(background=0.0)
    grid.copyFromArray(values)
    grid.name = name
    return grid


class InputLimits(CliCase):
    def vdb_file(self, name, *grids):
        path = self.path(name)
        vdb.write(path, grids=list(grids))
        return path

    def assert_refused(self, path_or_args, says, **kw):
        args = path_or_args if isinstance(path_or_args, list) else ["analyze", path_or_args]
        start = time.monotonic()
        p = limited(*args, **kw)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertNotIn("internal error", p.stderr)
        for text in says:
            self.assertIn(text, p.stderr)
        self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
        self.assertLess(time.monotonic() - start, 30)
        return p

    def test_a_good_file_reads_under_the_same_limit(self):
        good = self.vdb_file("good.vdb", grid_of(np.random.default_rng(1).random((9, 8, 7)).astype(np.float32)))
        p = limited("analyze", good, "--pairs", good + ".csv")
        self.assertEqual(p.returncode, 0, p.stderr)

    def test_truncated_files_are_refused(self):
        good = self.vdb_file("t.vdb", grid_of(np.arange(10 * 9 * 8, dtype=np.float32).reshape(10, 9, 8)),
                             grid_of(np.ones((4, 4, 4), np.float32), "second"))
        data = open(good, "rb").read()
        for cut in (1, 100, len(data) // 2, len(data) - 40):
            short = self.path(f"cut{cut}.vdb")
            open(short, "wb").write(data[: len(data) - cut])
            self.assert_refused(short, says=(short, "truncated"))
        prefix = self.path("prefix.vdb")
        open(prefix, "wb").write(data[:100])
        self.assert_refused(prefix, says=(prefix, "truncated"))

    def test_corrupt_headers_are_refused_without_allocating(self):
        data = bytearray(open(self.vdb_file("c.vdb", grid_of(np.ones((5, 5, 5), np.float32))), "rb").read())
        def corrupt(name, change):
            bad = bytearray(data)
            change(bad)
            path = self.path(name)
            open(path, "wb").write(bytes(bad))
            return path
        def invert(start):
            def change(b):
                for i in range(start, start + 64):
                    b[i] ^= 0xFF
            return change
        self.assert_refused(corrupt("magic.vdb", invert(0)), says=("no VDB magic number",))
        self.assert_refused(corrupt("version.vdb", invert(8)), says=("format version",))
        name_at = data.index(b"density") - 4  # the grid name's length
        self.assert_refused(corrupt("name.vdb", lambda b: b.__setitem__(slice(name_at, name_at + 4),
                                                                        struct.pack("<I", 0x7FFFFFFF))),
                            says=("grid name of 2147483647 bytes",))
        count_at = name_at - 4  # the grid count
        self.assert_refused(corrupt("count.vdb", lambda b: b.__setitem__(slice(count_at, count_at + 4),
                                                                         struct.pack("<i", 1 << 30))),
                            says=("1073741824 grids",))
        positions = name_at + 4 + 7 + 4 + len("Tree_float_5_4_3") + 4
        self.assert_refused(corrupt("position.vdb", lambda b: b.__setitem__(slice(positions + 16, positions + 24),
                                                                            struct.pack("<q", 1 << 40))),
                            says=("truncated", "ends at byte 1099511627776"))

    def test_a_sparse_grid_is_not_densified_beyond_the_cap(self):
        grid = vdb.FloatGrid(background=0.0)
        acc = grid.getAccessor()
        acc.setValueOn((0, 0, 0), 1.0)
        acc.setValueOn((799, 799, 799), 2.0)
        far = vdb.FloatGrid(background=0.0)
        acc = far.getAccessor()
        acc.setValueOn((-(1 << 30), 0, 0), 1.0)
        acc.setValueOn(((1 << 30), 5, 5), 2.0)
        self.assert_refused(self.vdb_file("sparse.vdb", grid), says=("2 active voxels in a box of 512000000",))
        self.assert_refused(self.vdb_file("far.vdb", far), says=("2^31-1 voxels",))

    def test_what_fuzzing_found_is_refused_or_read(self):
        """Files libFuzzer made (tests/fuzz/regressions/): OpenVDB once hung on them for hours,
        allocated gigabytes for a string, asked for exabytes, or (`overflow`) wrote a corrupt
        chunk past its buffer (OpenVDB 10.0's own bug; the sanitizer suite reads them all under
        AddressSanitizer), or (`negation`) gave a chunk length of -2^63, whose negation our chunk
        reader overflowed (UndefinedBehaviorSanitizer); a `readable` one once ended in an invalid
        free in the fuzz build and must read; `descriptor` has a corrupt grid whose data ends
        early, where OpenVDB, reading grid after grid, took a 787 MB name length for the next
        grid's descriptor; `metadata_size` gives a mat4d metadata value 8 bytes, where
        OpenVDB reads 128 and takes bytes beyond for the next entry's name length; `delayed_load`
        gives a "__delayedload" value whose content (read by OpenVDB by its content, not its
        stated size) asks for 10^9 entries or runs past its size; `dense_box`, a well-formed 20 KB
        file of one constant grid in a box of 128x512x3968 voxels, whose tree could not fit beside
        it, is refused before it is made dense; `far_coordinates`, well-formed grids at y = 1.96e9 or
        -1.49e9, where OpenVDB's parallel copy to a dense array overflowed halving the box (a
        segfault, or a loop without end), must read. The refused ones are read in 768 MiB of address
        space (topovol itself maps about 140 MiB) with 512 MiB said to be available, so that any
        large allocation on the way fails the message."""
        folder = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "fuzz", "regressions")
        for name in sorted(os.listdir(folder)):
            path = os.path.join(folder, name)
            if not name.endswith(".vdb"):  # NRRD and DICOM files (GDCM aborts on these in a child)
                p = self.assert_refused(path, says=(path,), memory=768 * MIB,
                                        env=dict(os.environ, TOPOVOL_MEMORY_LIMIT=str(512 * MIB)))
            elif "readable" in name:
                p = limited("analyze", path)
                self.assertEqual(p.returncode, 0, p.stderr)
                self.assertIn("5x4x3 float32", p.stdout)
            elif "far_coordinates" in name:
                p = limited("analyze", path)
                self.assertEqual(p.returncode, 0, p.stderr)
                self.assertRegex(p.stdout, r"(88x120x112|128x128x128) float32")
            else:
                # an overflow: refused by TopoVol's chunk reader before reading the chunk
                chunk = ("uncompressed blosc chunk",) if "overflow" in name else ()
                says = ("needs about", "for the volume and its tree") if "dense_box" in name else (
                    "not a readable OpenVDB file", *chunk)
                p = self.assert_refused(path, says=says, memory=768 * MIB,
                                        env=dict(os.environ, TOPOVOL_MEMORY_LIMIT=str(512 * MIB)))
                self.assertNotIn("absurd allocation", p.stderr)

    def test_fifos_are_refused_without_opening(self):
        for name, args in (("v.vdb", ["analyze"]), ("v_4x4x4_uint8.raw", ["analyze"])):
            fifo = self.path(name)
            os.mkfifo(fifo)
            self.assert_refused(args + [fifo], says=(fifo, "not a regular file"), timeout=20)

    def test_work_needing_more_memory_than_there_is_is_refused_first(self):
        env = dict(os.environ, TOPOVOL_MEMORY_LIMIT=str(16 << 20))
        tooth = os.path.join(DATA, "tooth_103x94x161_uint8.raw")
        self.assert_refused(["analyze", tooth], says=(tooth, "needs about", "for the volume and its tree",
                                                      "16 MiB are available"),
                            env=env)
        self.assert_refused(["generate", "phantom", "--size", "1000", "-o", self.path("big_1000x1000x1000_float32.raw"),
                             "--type", "float32"], says=("needs about 3.7 GiB for the volume",), env=env)
        self.assertFalse(os.path.exists(self.path("big_1000x1000x1000_float32.raw")))
        # White noise passes the check by voxels but makes an arc every few voxels. Before the
        # sort, the sweeps' check by the arcs its extrema allow (two an extremum; the extrema
        # counted here by NumPy) refuses it in 3 MiB; in 5 MiB the sweeps run, and the check by
        # arcs once they have counted them refuses the later stages.
        noise = self.path("noise_48x48x48_float32.raw")
        run("generate", "noise", "--size", "48", "--type", "float32", "--levels", "1000000", "-o", noise, check=0)
        extrema = freudenthal_extrema(np.fromfile(noise, np.float32).reshape(48, 48, 48))
        for mib, says in ((3, f"for the sweeps and up to {2 * extrema} arcs ({extrema} extrema)"),
                          (5, "for the tree's 29776 arcs")):
            self.assert_refused(["analyze", noise, "--segments", self.path("s.raw")],
                                says=(noise, "needs about", says, f"{mib} MiB are available"),
                                env=dict(os.environ, TOPOVOL_MEMORY_LIMIT=str(mib << 20)))
            self.assertFalse(os.path.exists(self.path("s.raw")))
        env = dict(os.environ, TOPOVOL_MEMORY_LIMIT=str(4 << 30))
        self.assert_refused(["render", os.path.join(SCENES, "default.json"), "-o", self.path("huge.png"), "--width",
                             "16384", "--height", "16384"], says=("default.json", "a 16384x16384 image"), env=env,
                            memory=8 * GIB)
        self.assertFalse(os.path.exists(self.path("huge.png")))


if __name__ == "__main__":
    cli_case.TOPOVOL = os.path.abspath(sys.argv.pop(1))
    SCENES, DATA = sys.argv.pop(1), sys.argv.pop(1)
    unittest.main(verbosity=2)
