#!/usr/bin/env python3
"""Golden images of the bundled scenes, rendered small (128 x 128, 4 passes) and compared with
OpenImageIO's idiff. Tolerance: every channel of every pixel within 3/255, and at most 1 % of the
pixels more than 1/255 off (the images are deterministic, so on one machine they match exactly;
the slack is for other compilers and libm versions).

usage: golden.py check|update TOPOVOL SCENES_DIR DATA_DIR GOLDEN_DIR OUT_DIR SCENE...
       golden.py differ IMAGE IMAGE   (succeeds only if the tolerance tells the two apart)
'update' rewrites the golden images; only the explicit build target `update_golden` runs it.
"""
import os, shutil, subprocess, sys

SIZE = ["--width", "128", "--height", "128", "--passes", "4"]
IDIFF = ["idiff", "-fail", str(1.5 / 255), "-failpercent", "1", "-hardfail", str(3.5 / 255)]


def main():
    if sys.argv[1] == "differ":
        p = subprocess.run([*IDIFF, *sys.argv[2:4]], capture_output=True, text=True)
        sys.exit(0 if p.returncode >= 2 else f"the tolerance does not tell {sys.argv[2]} from {sys.argv[3]}")
    mode, topovol, scenes, data, golden, out = sys.argv[1:7]
    os.makedirs(out, exist_ok=True)
    failed = []
    for name in sys.argv[7:]:
        image = os.path.join(out, name + ".png")
        subprocess.run([topovol, "render", os.path.join(scenes, name + ".json"), "-o", image, "--data", data, *SIZE],
                       check=True, stdout=subprocess.DEVNULL)
        reference = os.path.join(golden, name + ".png")
        if mode == "update":
            shutil.copyfile(image, reference)
            print("updated", reference)
            continue
        if not os.path.exists(reference):
            failed.append(f"{name}: no golden image {reference} (build the target update_golden)")
            continue
        p = subprocess.run([*IDIFF, reference, image], capture_output=True, text=True)
        print(p.stdout)
        if p.returncode not in (0, 1):  # 1 is idiff's "warning": within the failure tolerance
            failed.append(f"{name}: differs from {reference} beyond the tolerance")
    if failed:
        sys.exit("\n".join(failed))


if __name__ == "__main__":
    main()
