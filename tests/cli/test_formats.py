#!/usr/bin/env python3
"""NRRD, NIfTI and DICOM input from the command line, on real files that the formats' own tools
make from a shared volume (teem's `unu`, the NIfTI library's `nifti_tool`, GDCM's `gdcmimg` and
`gdcmanon`): analyze gives the same bytes as on the raw file, the files' spacing reaches the render (the same image as the raw file with that
spacing in the scene) and the export's transform (read back by OpenVDB), and cut or corrupt files
exit with status 2, naming the file, writing nothing.

usage: test_formats.py TOPOVOL SHARED_DATA
"""
import json, os, random, shutil, subprocess, sys, unittest

import numpy as np

import cli_case
from cli_case import CliCase, run

DATA = None
TOOTH = "tooth_103x94x161_uint8.raw"
SIZES = ["103", "94", "161"]
NUCLEON = "nucleon_41x41x41_uint8.raw"
CT_STORAGE = "1.2.840.10008.5.1.4.1.1.2"


def tool(*args):
    subprocess.run(list(args), check=True, capture_output=True)


def read_bytes(path):
    with open(path, "rb") as f:
        return f.read()


def unu():
    return shutil.which("teem-unu") or shutil.which("unu")


class Formats(CliCase):
    def raw(self):
        return os.path.join(DATA, TOOTH)

    def nrrd(self, name, *save, convert=None):
        """The tooth through `unu make` (and `unu convert`), saved by `unu save` with `save` options."""
        out = self.path(name)
        chain = f"'{unu()}' make -i '{self.raw()}' -t uchar -s {' '.join(SIZES)}"
        if convert:
            chain += f" | '{unu()}' convert -t {convert}"
        chain += f" | '{unu()}' save -f nrrd {' '.join(save)} -o '{out}'"
        subprocess.run(chain, shell=True, check=True, capture_output=True)
        return out

    def detached(self, name, *options):
        """A detached header by `unu make -h` beside a copy of the tooth's bytes (unu writes a data
        file given by an absolute path as ".//path", which teem itself then cannot find)."""
        shutil.copyfile(self.raw(), self.path("tooth.raw"))
        subprocess.run([unu(), "make", "-h", "-i", "tooth.raw", "-t", "uchar", "-s", *SIZES, *options, "-o", name],
                       cwd=self.dir, check=True, capture_output=True)
        return self.path(name)

    def nifti_pair(self, stem, pixdim="1 1 1 1 1 1 1 1"):
        """A .hdr/.img pair: the header made by `nifti_tool -make_im`, the image the tooth's bytes."""
        header = self.path(stem + ".hdr")
        tool("nifti_tool", "-make_im", "-prefix", header, "-new_dim", "3", *SIZES, "0", "0", "0", "0", "-new_datatype", "2")
        shutil.copyfile(self.raw(), self.path(stem + ".img"))
        tool("nifti_tool", "-mod_hdr", "-overwrite", "-mod_field", "pixdim", pixdim, "-mod_field", "qform_code", "0",
             "-infiles", header)
        return header

    def analyze(self, volume):
        out = self.path(os.path.basename(volume) + "_out")
        os.makedirs(out, exist_ok=True)
        run("analyze", volume, "--persistence", "0.05", "--relative", "--segments", f"{out}/s.raw",
            "--pairs", f"{out}/p.csv", "--tree-json", f"{out}/t.json", check=0)
        return [read_bytes(f"{out}/{n}") for n in ("s.raw", "p.csv", "t.json")]

    def test_files_made_by_the_formats_tools_analyze_as_the_raw_file(self):
        if not unu() or not shutil.which("nifti_tool"):
            self.skipTest("teem-apps or nifti-bin is not installed")
        expected = self.analyze(self.raw())
        header = self.nifti_pair("pair")
        files = [self.nrrd("raw.nrrd"), self.nrrd("gzip.nrrd", "-e", "gzip"), self.nrrd("bzip2.nrrd", "-e", "bzip2"),
                 self.nrrd("big.nrrd", "-en", "big", convert="ushort"), self.nrrd("float.nrrd", "-e", "ascii", convert="float"),
                 header, self.path("pair.img")]
        for prefix in ("one.nii", "one.nii.gz"):
            tool("nifti_tool", "-copy_im", "-prefix", self.path(prefix), "-infiles", header)
            files.append(self.path(prefix))
        files.append(self.detached("detached.nhdr"))
        for volume in files:
            with self.subTest(volume=os.path.basename(volume)):
                self.assertEqual(self.analyze(volume), expected)
        # The library's scaling (2x - 10): the same segments, values mapped.
        tool("nifti_tool", "-mod_hdr", "-mod_field", "scl_slope", "2", "-mod_field", "scl_inter", "-10", "-prefix",
             self.path("scaled.nii"), "-infiles", self.path("one.nii"))
        scaled = self.analyze(self.path("scaled.nii"))
        self.assertEqual(scaled[0], expected[0])
        first = expected[1].decode().splitlines()[1].split(","), scaled[1].decode().splitlines()[1].split(",")
        self.assertEqual(float(first[1][2]), 2 * float(first[0][2]) - 10)

    def scene(self, name, volume, spacing=None):
        scene = {"volume": {"path": volume}, "topology": {"tree": "contour", "persistence": 0.05, "relative": True},
                 "transfer_function": {"opacity": [[60, 0.0], [200, 0.3]], "color": "grayscale"},
                 "camera": {"eye": [250, -160, 260], "target": [25, 23, 160], "up": [0, 0, 1], "fov": 30},
                 "image": {"width": 96, "height": 80}, "render": {"step": 0.5, "passes": 1, "shading": True}}
        if spacing:
            scene["volume"]["spacing"] = spacing
        path = self.path(name)
        with open(path, "w") as f:
            json.dump(scene, f)
        return path

    def test_the_files_spacing_reaches_the_render_and_the_export(self):
        if not unu() or not shutil.which("nifti_tool"):
            self.skipTest("teem-apps or nifti-bin is not installed")
        self.detached("aniso.nhdr", "-spc", "RAS", "-orig", "(0,0,0)", "-dirs", "(0.5,0,0) (0,0.5,0) (0,0,2)")
        header = self.nifti_pair("aniso", pixdim="1 0.5 0.5 2 1 1 1 1")
        images = {}
        for name, scene in (("raw", self.scene("raw.json", self.raw(), spacing=[0.5, 0.5, 2])),
                            ("nrrd", self.scene("nrrd.json", self.path("aniso.nhdr"))),
                            ("nifti", self.scene("nifti.json", header)),
                            ("unit", self.scene("unit.json", self.raw()))):
            run("render", scene, "-o", self.path(name + ".png"), check=0)  # (EXR headers carry the time)
            images[name] = read_bytes(self.path(name + ".png"))
        self.assertEqual(images["nrrd"], images["raw"])
        self.assertEqual(images["nifti"], images["raw"])
        self.assertNotEqual(images["unit"], images["raw"])
        try:
            import pyopenvdb as vdb
        except ImportError:
            self.skipTest("python3-openvdb is not installed")
        run("export", self.path("nrrd.json"), "-o", self.path("aniso.vdb"), check=0)
        grid = vdb.readAllGridMetadata(self.path("aniso.vdb"))[0]
        grid = vdb.read(self.path("aniso.vdb"), grid.name)
        self.assertEqual(tuple(grid.transform.voxelSize()), (0.5, 0.5, 2.0))

    def test_cut_and_corrupt_files_exit_2_and_write_nothing(self):
        if not unu() or not shutil.which("nifti_tool"):
            self.skipTest("teem-apps or nifti-bin is not installed")
        whole = [self.nrrd("gzip.nrrd", "-e", "gzip"), self.nrrd("plain.nrrd")]
        header = self.nifti_pair("pair")
        for prefix in ("one.nii", "one.nii.gz"):
            tool("nifti_tool", "-copy_im", "-prefix", self.path(prefix), "-infiles", header)
            whole.append(self.path(prefix))
        for path in whole:
            data = read_bytes(path)
            bad_files = [("cut", data[: len(data) // 2]), ("header", bytes(b ^ 0x5A for b in data[:40]) + data[40:])]
            if path.endswith("gz") or "gzip" in path:  # a compressed stream's bytes changed
                bad_files.append(("stream", data[:400] + bytes(b ^ 0x5A for b in data[400:])))
            for kind, bad in bad_files:
                name = self.path(kind + "_" + os.path.basename(path))
                with open(name, "wb") as f:
                    f.write(bad)
                with self.subTest(file=os.path.basename(name)):
                    out = self.path("never.raw")
                    self.assert_bad_input("analyze", name, "--segments", out, says=(name,))
                    self.assertFalse(os.path.exists(out))
        os.mkfifo(self.path("pair.img.fifo"))
        os.replace(self.path("pair.img"), self.path("pair.img.saved"))
        os.replace(self.path("pair.img.fifo"), self.path("pair.img"))
        self.assert_bad_input("analyze", header, says=("pair.hdr", "not a regular file"))


    def test_long_header_fields_are_refused_before_teem_reads_them(self):
        """teem overflows its message buffer (a fortified abort) on a field of about 950 bytes it
        cannot parse (libFuzzer found it on "endian:"): TopoVol refuses field lines over 512 bytes,
        and reads long comments and key/value pairs, which teem never echoes. A pair's first colon
        begins ":=": a field line holding ":=" further on is a field (libFuzzer again)."""
        if not unu():
            self.skipTest("teem-apps is not installed")
        header, data = read_bytes(self.nrrd("plain.nrrd")).split(b"\n\n", 1)
        lines = header.split(b"\n")
        for field in (b"endian: " + b"D" * 1400, b"spacings: " + b"1 " * 600, b"X" * 60 + b": " + b"1" * 900,
                      b"spacings: " + b"1 " * 200 + b":=" + b"y" * 900):
            name = self.path("long.nrrd")
            with open(name, "wb") as f:
                f.write(b"\n".join(lines[:1] + [field] + lines[1:]) + b"\n\n" + data)
            with self.subTest(field=field[:12]):
                out = self.path("never.raw")
                p = self.assert_bad_input("analyze", name, "--segments", out, says=(name, "line 2", "at most 512 bytes"))
                self.assertIn(field.split(b":")[0].decode(), p.stderr)
                self.assertFalse(os.path.exists(out))
        # A file with no end of line is refused at 513 bytes, not read to its end.
        name = self.path("one_line.nrrd")
        with open(name, "wb") as f:
            f.write(b"NRRD0004" + bytes(64 << 20))
        self.assert_bad_input("analyze", name, says=(name, "a header line (line 1) is over 512 bytes"))
        name = self.path("commented.nrrd")
        with open(name, "wb") as f:
            f.write(b"\n".join(lines[:1] + [b"# " + b"c" * 100000, b"note:=" + b"v" * 100000,
                                             b"spacings:=" + b"v: " * 30000] + lines[1:]) +
                    b"\n\n" + data)
        self.assertEqual(self.analyze(name), self.analyze(self.raw()))

    def dicom_series(self, folder, intercept=0):
        """The nucleon as a CT series: each slice made by `gdcmimg` (12 of 16 bits stored), its
        position, spacing and rescale set by `gdcmanon`, files named in a shuffled order."""
        volume = np.fromfile(os.path.join(DATA, NUCLEON), np.uint8).reshape(41, 41, 41)
        os.makedirs(self.path(folder))
        order = list(range(41))
        random.Random(7).shuffle(order)
        for name, z in enumerate(order):
            raw, slice_ = self.path("slice.raw"), self.path(f"{folder}/IM{name:03d}")
            volume[z].astype("<u2").tofile(raw)
            tool("gdcmimg", "-i", raw, "-o", slice_ + ".tmp", "--size", "41,41", "--depth", "16", "--pf", "16,12,11",
                 "-S", f"1.2.826.0.1.3680043.2.1125.9.{abs(intercept) + 1}", "-C", CT_STORAGE)
            tool("gdcmanon", "--dumb", "--replace", f"0020,0032=0\\0\\{2 * z}", "--replace", "0028,0030=0.5\\0.5",
                 "--replace", "0020,0037=1\\0\\0\\0\\1\\0", "--replace", f"0028,1052={intercept}",
                 "--replace", "0028,1053=1", "-i", slice_ + ".tmp", "-o", slice_)
            os.remove(slice_ + ".tmp")
        return self.path(folder)

    def test_dicom_series_made_by_gdcm_analyze_and_render_as_the_raw_file(self):
        if not shutil.which("gdcmimg") or not shutil.which("gdcmanon"):
            self.skipTest("libgdcm-tools is not installed")
        raw = os.path.join(DATA, NUCLEON)
        expected = self.analyze(raw)
        self.assertEqual(self.analyze(self.dicom_series("plain")), expected)
        shifted = self.analyze(self.dicom_series("hounsfield", intercept=-1024))
        self.assertEqual(shifted[0], expected[0])
        first = [l.split(",") for l in (expected[1].decode().splitlines()[1], shifted[1].decode().splitlines()[1])]
        self.assertEqual(float(first[1][2]), float(first[0][2]) - 1024)
        multi = self.path("frames.dcm")  # one multi-frame file by gdcmimg
        tool("gdcmimg", "-i", raw, "-o", multi, "--size", "41,41,41", "--depth", "8")
        self.assertEqual(self.analyze(multi), expected)
        images = {}
        for name, scene in (("raw", self.scene("raw.json", raw, spacing=[0.5, 0.5, 2])),
                            ("dicom", self.scene("dicom.json", self.path("plain")))):
            run("render", scene, "-o", self.path(name + ".png"), check=0)
            images[name] = read_bytes(self.path(name + ".png"))
        self.assertEqual(images["dicom"], images["raw"])
        # The folder alone, as `render` and `view` take a volume file: the series at its suggested threshold.
        run("render", self.path("plain"), "-o", self.path("alone.png"), "--width", "64", "--height", "48", check=0)
        self.assertGreater(os.path.getsize(self.path("alone.png")), 0)
        # A slice missing: refused naming the slice after the gap, nothing written.
        slices = sorted(os.listdir(self.path("plain")))
        positions = {}
        for s in slices:
            dump = subprocess.run(["gdcmdump", self.path("plain/" + s)], capture_output=True, text=True).stdout
            line = next(l for l in dump.splitlines() if "(0020,0032)" in l)
            positions[float(line.split("[")[1].split("]")[0].split("\\")[2])] = s
        os.remove(self.path("plain/" + positions[20.0]))
        out = self.path("never.raw")
        self.assert_bad_input("analyze", self.path("plain"), "--segments", out,
                              says=(positions[22.0], "4 from " + positions[18.0], "a gap"))
        self.assertFalse(os.path.exists(out))


if __name__ == "__main__":
    cli_case.TOPOVOL = os.path.abspath(sys.argv.pop(1))
    DATA = os.path.abspath(sys.argv.pop(1))
    unittest.main(verbosity=2)
