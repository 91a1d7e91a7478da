#!/usr/bin/env python3
"""Checks TopoVol's join- and split-tree pairs against GUDHI's 0-dimensional persistence.

usage: compare_gudhi.py TOPOVOL VOLUME.raw WORK_DIR
GUDHI gets the lower-star filtration of the grid's 14-neighbour edges (TTK's triangulation),
with each vertex's filtration value its rank in the (value, vertex id) order: the same
simulation of simplicity, so no two vertices tie. Its 0-dimensional pairs must equal our
min-saddle pairs (join tree) and, on the reversed order, our saddle-max pairs (split tree).
Exits 1 on a mismatch.
"""
import csv, os, re, subprocess, sys

import gudhi
import numpy as np

TYPES = {"uint8": np.uint8, "int8": np.int8, "uint16": np.uint16, "int16": np.int16, "uint32": np.uint32,
         "int32": np.int32, "float32": np.float32, "float64": np.float64}
# One of each pair of opposite neighbour offsets (dx, dy, dz) of TTK's implicit triangulation.
OFFSETS = [(1, 0, 0), (0, 1, 0), (0, 0, 1), (1, -1, 0), (1, 0, -1), (0, 1, 1), (1, -1, -1)]


def load(path):
    m = re.match(r".*_(\d+)x(\d+)x(\d+)_(\w+)\.raw$", os.path.basename(path))
    X, Y, Z = map(int, m.group(1, 2, 3))
    values = np.fromfile(path, dtype=np.dtype(TYPES[m.group(4)]).newbyteorder("<"))
    return values.astype(np.float64), (X, Y, Z)


def edges(dims):
    """Every mesh edge once, as a 2 x m array of vertex ids."""
    X, Y, Z = dims
    ids = np.arange(X * Y * Z, dtype=np.int64).reshape(Z, Y, X)

    def spans(d, n):  # indices i and i + d that both lie in [0, n)
        return slice(max(0, -d), n - max(0, d)), slice(max(0, d), n + min(0, d))

    parts = []
    for dx, dy, dz in OFFSETS:
        (z0, z1), (y0, y1), (x0, x1) = spans(dz, Z), spans(dy, Y), spans(dx, X)
        parts.append(np.stack([ids[z0, y0, x0].ravel(), ids[z1, y1, x1].ravel()]))
    return np.concatenate(parts, axis=1)


def zero_dim_pairs(filtration, edge_list):
    st = gudhi.SimplexTree()
    st.insert_batch(np.arange(len(filtration))[None, :], filtration.astype(np.float64))
    st.insert_batch(edge_list, np.maximum(filtration[edge_list[0]], filtration[edge_list[1]]).astype(np.float64))
    st.compute_persistence(min_persistence=-1)
    regular, _ = st.lower_star_persistence_generators()
    pairs = regular[0] if regular else np.zeros((0, 2), dtype=int)
    return {(int(b), int(d)) for b, d in pairs if b != d}


def our_pairs(topovol, volume, tree, work):
    out = os.path.join(work, os.path.basename(volume) + f".{tree}.pairs.csv")
    subprocess.run([topovol, "analyze", volume, "--tree", tree, "--pairs", out], check=True, stdout=subprocess.DEVNULL)
    with open(out) as f:
        return {(int(r["birth_vertex"]), int(r["death_vertex"])) for r in csv.DictReader(f)}


def main():
    topovol, volume, work = sys.argv[1:4]
    values, dims = load(volume)
    order = np.lexsort((np.arange(len(values)), values))
    rank = np.empty(len(values), dtype=np.int64)
    rank[order] = np.arange(len(values))
    edge_list = edges(dims)
    join = zero_dim_pairs(rank, edge_list)
    split = {(d, b) for b, d in zero_dim_pairs(len(values) - 1 - rank, edge_list)}  # as (saddle, max)
    failed = False
    for tree, theirs in (("join", join), ("split", split)):
        ours = our_pairs(topovol, volume, tree, work)
        ok = ours == theirs
        failed |= not ok
        print(f"{os.path.basename(volume)} {tree}: {len(ours)} pairs ours, {len(theirs)} GUDHI's: "
              + ("identical" if ok else f"MISMATCH, e.g. {sorted(ours - theirs)[:3]} / {sorted(theirs - ours)[:3]}"))
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
