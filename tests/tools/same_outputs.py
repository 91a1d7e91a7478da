"""Checks that two builds of topovol give the same outputs bit for bit: for a refactor, the build
before it against the build after it.

Renders every bundled scene × boundary rule (voxel, exact) × step (the scene's, 0.37) to EXR with
both and compares them with `idiff -fail 0 -failpercent 0`; runs `analyze` with every output file
on three shared volumes (both meshes for one) and compares the files byte for byte.

usage: same_outputs.py OLD_TOPOVOL NEW_TOPOVOL SCENES_DIR DATA_DIR
"""
import json, os, subprocess, sys, tempfile

SCENES = ["default", "nucleon", "tooth", "neghip", "bonsai", "aneurism"]
VOLUMES = [("nucleon_41x41x41_uint8.raw", "freudenthal"), ("nucleon_41x41x41_uint8.raw", "trilinear"),
           ("tooth_103x94x161_uint8.raw", "freudenthal"), ("fuel_64x64x64_uint8.raw", "freudenthal")]


def run(*args):
    p = subprocess.run([str(a) for a in args], capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"{' '.join(map(str, args))}: exit {p.returncode}\n{p.stderr}")
    return p.stdout


def main():
    old, new, scenes, data = sys.argv[1:5]
    failed, compared = [], 0
    with tempfile.TemporaryDirectory(prefix="topovol_same_") as tmp:
        for name in SCENES:
            scene = json.load(open(os.path.join(scenes, name + ".json")))
            for boundary in ("voxel", "exact"):
                for step in (None, 0.37):
                    s = json.loads(json.dumps(scene))
                    s.setdefault("render", {})["boundary"] = boundary
                    if step:
                        s["render"]["step"] = step
                    if "path" in s.get("volume", {}):  # the copy lives elsewhere: find the volume by name
                        s["volume"]["path"] = os.path.basename(s["volume"]["path"])
                    path = os.path.join(tmp, f"{name}_{boundary}_{step}.json")
                    json.dump(s, open(path, "w"))
                    images = []
                    for label, binary in (("old", old), ("new", new)):
                        image = path[:-5] + f"_{label}.exr"
                        run(binary, "render", path, "-o", image, "--width", 160, "--height", 144, "--passes", 2,
                            "--data", data, "--quiet")
                        images.append(image)
                    if subprocess.run(["idiff", "-fail", "0", "-failpercent", "0", *images],
                                      capture_output=True).returncode != 0:
                        failed.append(f"{name}, {boundary}, step {step or 'as scene'}: images differ")
                    compared += 1
        for volume, mesh in VOLUMES:
            outputs = {}
            for label, binary in (("old", old), ("new", new)):
                base = os.path.join(tmp, f"{volume}_{mesh}_{label}")
                files = {k: f"{base}.{k}" for k in ("pairs", "curve", "tree-json", "segments", "nodes", "arcs")}
                run(binary, "analyze", os.path.join(data, volume), "--mesh", mesh, "--persistence", 0.02,
                    "--relative", "--quiet", *[a for k, f in files.items() for a in (f"--{k}", f)])
                outputs[label] = files
            for k in outputs["old"]:
                if open(outputs["old"][k], "rb").read() != open(outputs["new"][k], "rb").read():
                    failed.append(f"analyze {volume} --mesh {mesh}: --{k} differs")
                compared += 1
    for f in failed:
        print(f)
    print(f"same_outputs: {compared - len(failed)} of {compared} the same bit for bit")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
