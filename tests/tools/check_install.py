"""The installed tree and the Debian package run the main job without the source tree.

1. `cmake --install BUILD --prefix P`, then P moved elsewhere (no compiled-in path may matter):
   generate, analyze, render the bundled default scene by name, export (which names the installed
   Blender script); the image is the build tree's, pixel for pixel; the binary holds neither the
   source nor the build folder's path.
2. `cpack -G DEB`: the package's dependencies are runtime libraries (no -dev package), it holds the
   binary, the scenes and the Blender script, and, unpacked into a folder, runs the main job.

usage: check_install.py BUILD_DIR SOURCE_DIR
"""
import os, shutil, subprocess, sys, tempfile


def run(*args, cwd=None):
    p = subprocess.run([str(a) for a in args], capture_output=True, text=True, cwd=cwd)
    if p.returncode != 0:
        raise SystemExit(f"{' '.join(map(str, args))}: exit {p.returncode}\n{p.stdout}\n{p.stderr}")
    return p.stdout


def main_job(topovol, work):
    """The README's main job with the tool alone; returns the rendered image's bytes."""
    run(topovol, "generate", "phantom", "--size", 48, "-o", "phantom_48x48x48_uint8.raw", cwd=work)
    run(topovol, "analyze", "phantom_48x48x48_uint8.raw", "--persistence", 0.1, "--relative",
        "--segments", "s.raw", "--tree-json", "t.json", cwd=work)
    run(topovol, "render", "default", "-o", "default.png", "--width", 96, "--height", 96, "--passes", 2, cwd=work)
    out = run(topovol, "export", "default", "-o", "default.vdb", cwd=work)
    prefix = os.path.dirname(os.path.dirname(os.path.realpath(topovol)))
    script = os.path.join(prefix, "share", "topovol", "blender", "render_vdb.py")
    if script not in out or not os.path.isfile(script):
        raise SystemExit(f"export does not name the installed Blender script {script}:\n{out}")
    for name in ("s.raw", "t.json", "default.vdb"):
        if os.path.getsize(os.path.join(work, name)) == 0:
            raise SystemExit(f"{name} is empty")
    return open(os.path.join(work, "default.png"), "rb").read()


def main():
    build, source = map(os.path.realpath, sys.argv[1:3])
    with tempfile.TemporaryDirectory(prefix="topovol_install_") as tmp:
        expected = main_job(os.path.join(build, "src", "topovol"), tempfile.mkdtemp(dir=tmp))

        # 1. cmake --install, moved.
        first, moved = os.path.join(tmp, "first"), os.path.join(tmp, "moved")
        run("cmake", "--install", build, "--prefix", first)
        shutil.move(first, moved)
        binary = os.path.join(moved, "bin", "topovol")
        for want in ("share/topovol/scenes/default.json", "share/topovol/scenes/tooth.json",
                     "share/topovol/blender/render_vdb.py", "share/doc/topovol/README.md"):
            if not os.path.isfile(os.path.join(moved, want)):
                raise SystemExit(f"the installed tree lacks {want}")
        data = open(binary, "rb").read()
        # A sanitizer build (.ci/sanitize.sh) names its sources for its reports.
        for path in () if os.environ.get("TOPOVOL_SANITIZED") else (source, build):
            if path.encode() in data:
                raise SystemExit(f"the installed binary holds the path {path}")
        if main_job(binary, tempfile.mkdtemp(dir=tmp)) != expected:
            raise SystemExit("the installed tree renders another image than the build tree")
        # The Python module from the moved tree, out of the build's reach (only if it was built).
        if os.path.isdir(os.path.join(build, "python", "topovol")):
            site = os.path.join(moved, "lib", "python3", "dist-packages")
            code = ("import numpy, topovol; t = topovol.analyze(numpy.arange(24, dtype=numpy.uint8).reshape(2, 3, 4));"
                    "print(topovol.__file__, len(t.pairs))")
            out = subprocess.run(["/usr/bin/python3", "-c", code], cwd=tmp, env={"PYTHONPATH": site},
                                 capture_output=True, text=True)
            if out.returncode != 0 or not out.stdout.startswith(site):
                raise SystemExit(f"the installed Python module does not import from {site}:\n{out.stderr}")
        print("installed tree: main job ran, image identical to the build tree's")

        # 2. The Debian package.
        debs = os.path.join(tmp, "deb")
        run("cpack", "-G", "DEB", "--config", os.path.join(build, "CPackConfig.cmake"), "-B", debs)
        deb = next(os.path.join(debs, f) for f in os.listdir(debs) if f.endswith(".deb"))
        depends = run("dpkg-deb", "-f", deb, "Depends").strip()
        names = [d.strip().split(" ")[0] for d in depends.split(",") if d.strip()]
        if not names or any(n.endswith("-dev") for n in names):
            raise SystemExit(f"the package depends on {depends!r}")
        for want in ("libembree3-3", "libtbb12", "libglfw3"):
            if want not in names:
                raise SystemExit(f"the package's dependencies lack {want}: {depends}")
        listing = run("dpkg-deb", "-c", deb)
        for want in ("./usr/bin/topovol", "./usr/share/topovol/scenes/default.json",
                     "./usr/share/topovol/blender/render_vdb.py",
                     *(["./usr/lib/python3/dist-packages/topovol/__init__.py"]
                       if os.path.isdir(os.path.join(build, "python", "topovol")) else [])):
            if want not in listing:
                raise SystemExit(f"the package lacks {want}")
        root = os.path.join(tmp, "root")
        run("dpkg-deb", "-x", deb, root)
        if main_job(os.path.join(root, "usr", "bin", "topovol"), tempfile.mkdtemp(dir=tmp)) != expected:
            raise SystemExit("the packaged binary renders another image than the build tree")
        print(f"package {os.path.basename(deb)}: depends on {depends}; main job ran, image identical")


if __name__ == "__main__":
    main()
