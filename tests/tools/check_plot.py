#!/usr/bin/env python3
"""The render benchmark's speed/accuracy plot, made at a tiny size: a PNG of the plot's size with
every series' colour drawn and dark ink for the axes and labels (the font found).

usage: check_plot.py RENDER_BENCH WORK_DIR
"""
import os, subprocess, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import numpy as np
from png_pixels import png_pixels

COLORS = [(214, 38, 41), (43, 161, 43), (31, 120, 181), (148, 102, 189)]  # the bench's, in 8 bits


def main():
    bench, work = sys.argv[1], sys.argv[2]
    os.makedirs(work, exist_ok=True)
    png = os.path.join(work, "speed_accuracy.png")
    if os.path.exists(png):
        os.remove(png)
    run = subprocess.run([bench, "--accuracy", "--only", "tooth", "--accuracy-size", "24", "--reference-passes", "2",
                          "--plot", png], capture_output=True, text=True)
    print(run.stdout[-2000:], run.stderr[-2000:])
    assert run.returncode == 0, run.returncode
    assert run.stdout.count("exact") >= 16 and run.stdout.count("voxel") >= 16, "a row per rule, step and passes"
    pixels = png_pixels(png, work)
    assert pixels.shape == (600, 960, 3), pixels.shape
    for color in COLORS:
        count = int(np.all(np.abs(pixels - np.array(color)) <= 2, axis=2).sum())
        assert count > 100, f"colour {color}: {count} pixels"
    ink = int(np.all(pixels < 60, axis=2).sum())
    assert ink > 2000, f"{ink} dark pixels: axes and labels missing"
    print("plot ok")


if __name__ == "__main__":
    main()
