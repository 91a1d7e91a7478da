#!/usr/bin/env python3
"""Checks the trilinear mesh convention against GUDHI on a refined sampling of the interpolant.

usage: check_trilinear.py TOPOVOL WORK_DIR [DATA_DIR]

The trilinear interpolant of a small volume is sampled r times finer (exactly: it is linear along
each axis) and GUDHI computes the 0-dimensional persistence of the fine grid's 6-neighbour edges
(lower star), of f for the join tree and of -f for the split tree. The fine grid has the same
minima and maxima as the interpolant, and its merge values tend to the interpolant's saddle
values as r grows. TopoVol's `--mesh trilinear` pairs must match them: the same births, and
merge values within TOLERANCE (a fraction of the value range) at r = 16, with the error
shrinking from r = 8 to r = 16. The Freudenthal mesh (TTK's) must miss on the cases built to
tell them apart: an ambiguous face, a cell whose two low corners meet through a body saddle.
Pairs of zero persistence are left out on both sides: they depend on how ties are broken.
With DATA_DIR, crops of real 8-bit volumes (many ties) are checked too. Exits 1 on a mismatch.
"""
import csv, os, subprocess, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gudhi
import numpy as np

TOLERANCE = 0.01


def refine(values, r):
    """Samples the trilinear interpolant of values (z, y, x) at spacing 1/r."""
    fine = values
    for axis in range(3):
        n = fine.shape[axis]
        if n == 1:
            continue
        t = np.arange((n - 1) * r + 1) / r
        i = np.minimum(t.astype(int), n - 2)
        w = (t - i).reshape([-1 if a == axis else 1 for a in range(3)])
        fine = np.take(fine, i, axis=axis) * (1 - w) + np.take(fine, i + 1, axis=axis) * w
    return fine


def gudhi_pairs(field):
    """0-dimensional (birth, death) values of the lower-star filtration of the 6-neighbour grid."""
    ids = np.arange(field.size).reshape(field.shape)
    edges = []
    for axis in range(3):
        if field.shape[axis] > 1:
            lo = [slice(None)] * 3
            hi = [slice(None)] * 3
            lo[axis], hi[axis] = slice(0, -1), slice(1, None)
            edges.append(np.stack([ids[tuple(lo)].ravel(), ids[tuple(hi)].ravel()]))
    edges = np.concatenate(edges, axis=1)
    flat = field.ravel()
    st = gudhi.SimplexTree()
    st.insert_batch(ids.ravel()[None, :], flat)
    st.insert_batch(edges, np.maximum(flat[edges[0]], flat[edges[1]]))
    st.compute_persistence(min_persistence=-1)
    return [(b, d) for b, d in st.persistence_intervals_in_dimension(0) if np.isfinite(d) and d > b]


def crop(data_dir, name, corner, size):
    """A size^3 block of a shared volume, as float32 (z, y, x)."""
    from compare_gudhi import load
    path = next(os.path.join(data_dir, f) for f in os.listdir(data_dir) if f.startswith(name + "_"))
    values, (X, Y, Z) = load(path)
    x, y, z = corner
    return values.reshape(Z, Y, X)[z:z + size, y:y + size, x:x + size].astype(np.float32)


def reference(values, r):
    """(minima, join merge values, maxima, split merge values) of the interpolant sampled at 1/r."""
    fine = refine(values, r)
    join = gudhi_pairs(fine)
    split = [(-d, -b) for b, d in gudhi_pairs(-fine)]  # (saddle, max)
    return (sorted(b for b, _ in join), sorted(d for _, d in join),
            sorted(m for _, m in split), sorted(s for s, _ in split))


def topovol_pairs(topovol, values, name, mesh, work):
    Z, Y, X = values.shape
    path = os.path.join(work, f"{name}_{X}x{Y}x{Z}_float32.raw")
    values.astype("<f4").tofile(path)
    result = []
    for tree, kind in (("join", "min-saddle"), ("split", "saddle-max")):
        out = os.path.join(work, f"{name}.{mesh}.{tree}.csv")
        subprocess.run([topovol, "analyze", path, "--tree", tree, "--mesh", mesh, "--pairs", out], check=True,
                       stdout=subprocess.DEVNULL)
        with open(out) as f:
            rows = [r for r in csv.DictReader(f)
                    if r["pair_type"] == kind and float(r["death_value"]) > float(r["birth_value"])]
        b = [float(r["birth_value"]) for r in rows]
        d = [float(r["death_value"]) for r in rows]
        result += [sorted(b), sorted(d)] if tree == "join" else [sorted(d), sorted(b)]
    return result  # minima, join saddles, maxima, split saddles


def error(ours, ref, scale):
    """Largest difference of matching sorted lists, in units of the value range; inf if the counts differ."""
    worst = 0.0
    for a, b in zip(ours, ref):
        if len(a) != len(b):
            return float("inf")
        if a:
            worst = max(worst, float(np.max(np.abs(np.array(a) - np.array(b)))) / scale)
    return worst


def cases(data_dir):
    rng = np.random.default_rng(7)
    cell = np.zeros((2, 2, 2), dtype=np.float32)  # [z][y][x]; the two low corners meet in the cell
    for (x, y, z), v in {(0, 0, 0): 0.0, (1, 1, 1): 0.1, (1, 0, 0): 1.0, (0, 1, 0): 0.9, (0, 0, 1): 0.8,
                         (1, 1, 0): 0.7, (1, 0, 1): 0.75, (0, 1, 1): 0.95}.items():
        cell[z, y, x] = v
    face = np.array([[[0.0, 1.0], [0.9, 0.2]]], dtype=np.float32)  # one ambiguous face
    yield "body_saddle_cell", cell, True
    yield "ambiguous_face", face, True
    yield "noise_2d", rng.random((1, 9, 9), dtype=np.float32), True
    for k in range(3):
        yield f"noise_{k}", rng.random((5, 5, 5), dtype=np.float32), False
    if data_dir:
        yield "nucleon_crop", crop(data_dir, "nucleon", (16, 16, 16), 6), False
        yield "tooth_crop", crop(data_dir, "tooth", (40, 40, 80), 6), False


def main():
    topovol, work = sys.argv[1:3]
    data_dir = sys.argv[3] if len(sys.argv) > 3 else None
    os.makedirs(work, exist_ok=True)
    failures = []
    for name, values, must_differ in cases(data_dir):
        scale = float(values.max() - values.min())
        coarse, fine = reference(values, 8), reference(values, 16)
        trilinear = topovol_pairs(topovol, values, name, "trilinear", work)
        freudenthal = topovol_pairs(topovol, values, name, "freudenthal", work)
        e8, e16, ef = error(trilinear, coarse, scale), error(trilinear, fine, scale), error(freudenthal, fine, scale)
        print(f"{name:18s} {len(trilinear[0]):3d} min-saddle {len(trilinear[2]):3d} saddle-max pairs; error vs r=8 "
              f"{e8:.5f}, r=16 {e16:.5f}; freudenthal vs r=16 {ef:.5f}")
        if not e16 <= TOLERANCE:
            failures.append(f"{name}: trilinear pairs differ from the refined interpolant's by {e16}")
        if e16 > 1e-9 and not e16 < e8:
            failures.append(f"{name}: the error does not shrink with refinement ({e8} -> {e16})")
        if must_differ and not ef > 5 * max(e16, TOLERANCE):
            failures.append(f"{name}: the Freudenthal mesh is not told apart ({ef})")
    for f in failures:
        print("FAIL", f)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
