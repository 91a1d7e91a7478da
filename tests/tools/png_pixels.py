"""A PNG as a numpy array, through OpenImageIO's oiiotool and a binary PPM (no imaging module
needed); shared by the export and viewer checks."""
import os, subprocess

import numpy as np


def png_pixels(png, work):
    """The image as a height x width x 3 int array (RGB, 8-bit values)."""
    ppm = os.path.join(work, os.path.basename(png) + ".ppm")
    subprocess.run(["oiiotool", png, "--ch", "R,G,B", "-d", "uint8", "-o", ppm], check=True, capture_output=True)
    with open(ppm, "rb") as f:
        header = f.read().split(b"\n", 3)  # P6, width height, max, pixels
    width, height = map(int, header[1].split())
    return np.frombuffer(header[3], np.uint8).reshape(height, width, 3).astype(int)
