"""TopoVol from Python: volumes as NumPy arrays, their join, split or contour trees and persistence
pairs, segments at a persistence threshold, and scenes rendered to arrays or exported to OpenVDB.

    import topovol
    volume = topovol.load("tooth_103x94x161_uint8.raw")      # (z, y, x) array
    t = topovol.analyze(volume)                               # contour tree
    s = t.simplify(0.05, relative=True)
    s.segments                                                # uint32, volume's shape

Errors are topovol.Error (a ValueError) with the command line's messages; Ctrl-C stops the work.
"""
import json
import os

import numpy as np

from . import _native
from ._native import Error

__all__ = ["Error", "load", "analyze", "render", "export", "Analysis", "Simplified"]

# The value types TopoVol keeps, by NumPy dtype (native byte order).
_TYPES = {np.dtype(t): name for t, name in ((np.uint8, "uint8"), (np.int8, "int8"), (np.uint16, "uint16"),
                                            (np.int16, "int16"), (np.uint32, "uint32"), (np.int32, "int32"),
                                            (np.float32, "float32"), (np.float64, "float64"))}


def load(path):
    """The volume in `path` (any file `topovol analyze` reads) as a C-ordered (z, y, x) array."""
    info = _native.load(os.fspath(path))
    x, y, z = info["dims"]
    return info["bytes"].view(np.dtype(info["type"])).reshape(z, y, x)


# Columns holding values or positions (float64 in every table); the others are ids and counts
# (int64) or names (str).
_FLOAT_COLUMNS = {"birth_value", "death_value", "value", "lower_value", "upper_value", "threshold", "x", "y", "z"}


def _table(csv_text):
    """A structured array with the CSV's columns (the command line's file, from the same writer)."""
    header, *rows = csv_text.splitlines()
    names = header.split(",")
    columns = list(zip(*(r.split(",") for r in rows))) if rows else [()] * len(names)
    kinds = []
    for name, column in zip(names, columns):
        if name in _FLOAT_COLUMNS:
            kinds.append((name, np.float64))
        elif all(c.lstrip("-").isdigit() for c in column):
            kinds.append((name, np.int64))
        else:
            kinds.append((name, "U" + str(max([len(c) for c in column] + [1]))))
    table = np.empty(len(rows), dtype=kinds)
    for (name, _), column in zip(kinds, columns):
        table[name] = column
    return table


class Simplified:
    """Segments at one threshold: `segments` (uint32, the analyzed array's shape and order), `tree`
    (the simplified tree as `analyze --tree-json` writes it) and `threshold` (absolute)."""

    def __init__(self, native, fortran):
        self.segments = native.segments.T if fortran else native.segments
        self.tree = json.loads(native.tree_json)
        self.threshold = native.threshold


class Analysis:
    """A volume's tree: `pairs`, `curve`, `nodes` and `arcs` as structured arrays with the columns
    of `analyze --pairs/--curve/--nodes/--arcs`; simplify() gives the segments at a threshold."""

    def __init__(self, native, fortran):
        self._native, self._fortran = native, fortran

    @property
    def pairs(self):
        return _table(self._native.pairs_csv())

    @property
    def curve(self):
        return _table(self._native.curve_csv())

    @property
    def nodes(self):
        return _table(self._native.nodes_csv())

    @property
    def arcs(self):
        return _table(self._native.arcs_csv())

    def simplify(self, threshold, relative=False):
        """Segments at persistence `threshold` (value units; a fraction of the range if relative)."""
        return Simplified(self._native.simplify(float(threshold), bool(relative)), self._fortran)


def analyze(array, tree="contour", mesh="freudenthal", threads=None):
    """The join, split or contour tree of a 3D array of one of the eight value types. A C-ordered
    array is indexed (z, y, x), a Fortran-ordered one (x, y, z). Either, aligned and in the host's
    byte order, is used in place (the analysis keeps it: change it and simplify() sees the change);
    any other array is copied to C order first."""
    a = np.asarray(array)
    if a.ndim != 3:
        raise Error(f"array: {a.ndim} dimensions where 3 are needed")
    native_dtype = a.dtype.newbyteorder("=")
    if native_dtype not in _TYPES:
        raise Error(f"array: dtype {a.dtype} is not one TopoVol keeps ({', '.join(_TYPES.values())})")
    fortran = a.flags.f_contiguous and not a.flags.c_contiguous
    if fortran:
        a = a.T  # a C-ordered (z, y, x) view of the same memory
    a = np.require(a, native_dtype, ["C_CONTIGUOUS", "ALIGNED"])  # a copy only if it is not so
    z, y, x = a.shape
    return Analysis(_native.analyze(a, [x, y, z], _TYPES[native_dtype], tree, mesh, threads), fortran)


def _scene_args(scene, data):
    dirs = [os.fspath(d) for d in ([data] if isinstance(data, (str, os.PathLike)) else (data or []))]
    dirs += [d for d in os.environ.get("TOPOVOL_DATA", "").split(":") if d]
    if isinstance(scene, dict):
        return json.dumps(scene), "", dirs
    return "", os.fspath(scene), dirs


def render(scene, width=None, height=None, passes=None, data=None, threads=None):
    """The scene (a dict as in a scene file, or the path of one, or of a volume) rendered to a
    float32 (height, width, 4) array: linear RGB composited over the scene's background, and the
    opacity each pixel's rays gathered (0 where only the background shows; with a black
    background the RGB is premultiplied by it)."""
    return _native.render(*_scene_args(scene, data), width, height, passes, threads)


def export(scene, path, per_segment=False, data=None):
    """The scene's classification written to the OpenVDB file `path`, as `topovol export` does."""
    _native.export(*_scene_args(scene, data), os.fspath(path), per_segment)
