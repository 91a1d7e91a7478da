#!/usr/bin/env python3
"""Compares TopoVol's trees and pairs with TTK's reference outputs for one volume.

usage: compare_ttk.py TOPOVOL VOLUME.raw REFERENCE_DIR WORK_DIR
For each of join, split and contour: node vertices with types, arcs as (lower vertex, upper
vertex, regular vertex count), and the persistence pairs must be identical. Exits 1 on a mismatch.
"""
import csv, gzip, os, subprocess, sys
from collections import Counter

TTK_PREFIX = {"join": "jt", "split": "st", "contour": "ct"}
PAIR_TYPES = {"join": {"min-saddle"}, "split": {"saddle-max"}, "contour": {"min-saddle", "saddle-max", "global"}}


def rows(path):
    opener = gzip.open if path.endswith(".gz") else open
    with opener(path, "rt") as f:
        return list(csv.DictReader(f))


def main():
    topovol, volume, ref_dir, work = sys.argv[1:5]
    name = os.path.basename(volume).split("_")[0]
    failures = []
    ref_pairs = rows(os.path.join(ref_dir, f"{name}.pd_ftm.csv.gz"))
    for tree, prefix in TTK_PREFIX.items():
        out = os.path.join(work, f"{name}.{tree}")
        subprocess.run([topovol, "analyze", volume, "--tree", tree, "--nodes", out + ".nodes.csv",
                        "--arcs", out + ".arcs.csv", "--pairs", out + ".pairs.csv"],
                       check=True, stdout=subprocess.DEVNULL)
        ours = {(r["vertex_id"], r["type"]) for r in rows(out + ".nodes.csv")}
        theirs = {(r["vertex_id"], r["type"]) for r in rows(os.path.join(ref_dir, f"{name}.{prefix}_nodes.csv.gz"))}
        if ours != theirs:
            failures.append(f"{tree} nodes: {len(ours - theirs)} only ours, {len(theirs - ours)} only TTK's, "
                            f"e.g. {sorted(ours - theirs)[:3]} / {sorted(theirs - ours)[:3]}")
        key = lambda r: (r["lower_vertex"], r["upper_vertex"], r["n_regular_vertices"])
        ours = Counter(key(r) for r in rows(out + ".arcs.csv"))
        theirs = Counter(key(r) for r in rows(os.path.join(ref_dir, f"{name}.{prefix}_arcs.csv.gz")))
        if ours != theirs:
            failures.append(f"{tree} arcs: {sum((ours - theirs).values())} only ours, "
                            f"{sum((theirs - ours).values())} only TTK's, e.g. {list((ours - theirs))[:3]} / "
                            f"{list((theirs - ours))[:3]}")
        pkey = lambda r: (r["birth_vertex"], r["death_vertex"], r["pair_type"])
        ours = Counter(pkey(r) for r in rows(out + ".pairs.csv"))
        theirs = Counter(pkey(r) for r in ref_pairs if r["pair_type"] in PAIR_TYPES[tree])
        if ours != theirs:
            failures.append(f"{tree} pairs: {sum((ours - theirs).values())} only ours, "
                            f"{sum((theirs - ours).values())} only TTK's, e.g. {list(ours - theirs)[:3]} / "
                            f"{list(theirs - ours)[:3]}")
        print(f"{name} {tree}: {len(rows(out + '.nodes.csv'))} nodes, {sum(ours.values())} pairs checked")
    for f in failures:
        print("MISMATCH", name, f)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
