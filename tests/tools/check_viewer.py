#!/usr/bin/env python3
"""The window under Xvfb, driven by a script: its screenshots show the panels and the volume, a
hidden segment's pixels are gone from the image, moving the persistence threshold re-simplifies
(and coming back restores the image), transfer-function edits recolour what they are applied to, a
saved session renders the same with `topovol render`, and the same script gives the same image
twice. The panels through synthetic mouse events: a click, a drag and a right-click in the
transfer-function editor, clicks in the tree widget, a drag over the image. Then opening: a volume file alone, a window opened empty, and a bad file (the error is
shown, the exit status says so, and the window opens the next file).

Groups carried across trees (nucleon: contour -> split -> contour gives back the image bit for bit)
and undo/redo as script steps. Picking: a click on the image selects the segment seen there. The wheel over the tree zooms it.

usage: check_viewer.py TOPOVOL SOURCE_DIR DATA_DIR
"""
import json, os, shutil, subprocess, sys, tempfile

import numpy as np

from png_pixels import png_pixels

TOPOVOL, SOURCE, DATA = (os.path.abspath(a) for a in sys.argv[1:4])
SCENE = os.path.join(SOURCE, "scenes", "default.json")


# Under the sanitizers (.ci/sanitize.sh) leaks are not looked for in the window: Mesa's driver,
# unloaded at exit, leaves allocations LeakSanitizer can name no module for.
WINDOW_ENV = dict(os.environ)
if WINDOW_ENV.get("TOPOVOL_SANITIZED"):
    WINDOW_ENV["ASAN_OPTIONS"] = WINDOW_ENV.get("ASAN_OPTIONS", "") + ":detect_leaks=0"
# How long one run of the window may take before it counts as hung: the whole check takes about
# 6 minutes on a quiet 2-core host and 24 under the sanitizers, and on a CI run at load 6 its first
# script alone passed 300 s.
TIMEOUT = 1200 if WINDOW_ENV.get("TOPOVOL_SANITIZED") else 300


def start_display():
    """One Xvfb server, on a free display it names itself, for every window of the check: xvfb-run
    around each window sometimes failed its own clean-up (exit 5) after the window had exited."""
    read_end, write_end = os.pipe()
    server = subprocess.Popen(["Xvfb", "-displayfd", str(write_end), "-screen", "0", "1280x720x24", "-nolisten", "tcp"],
                              pass_fds=(write_end,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(write_end)
    with os.fdopen(read_end) as f:
        number = f.readline().strip()
    if not number.isdigit():
        server.kill()
        sys.exit(f"Xvfb did not start (exit {server.wait()})")
    WINDOW_ENV["DISPLAY"] = ":" + number
    return server


def run(*args):
    p = subprocess.run([*map(str, args)], capture_output=True, text=True, timeout=TIMEOUT, env=WINDOW_ENV)
    if p.returncode != 0:
        sys.exit(f"{' '.join(map(str, args))}: exit {p.returncode}\n{p.stdout}\n{p.stderr}")
    return p


def view(work, name):
    script = os.path.join(work, name + ".txt")
    with open(script, "w") as f:
        f.write(f"""# shown; the shell (segment 2) hidden; a finer threshold and back; turned
wait-passes 3
screenshot {work}/{name}_window.png
save-image {work}/{name}_all.png
hide 2
wait-passes 3
save-image {work}/{name}_no_shell.png
show 2
threshold 0.002
wait-passes 3
save-image {work}/{name}_fine.png
threshold 0.1
wait-passes 3
save-image {work}/{name}_back.png
select 1
wait-passes 3
save-image {work}/{name}_selected.png
clear-selection
wait-passes 3
save-image {work}/{name}_cleared.png
orbit 45
wait-passes 2
save-image {work}/{name}_turned.png
function shell
colormap viridis
opacity 200 0.9
assign 1
wait-passes 2
save-image {work}/{name}_recoloured.png
save-scene {work}/{name}_session.json
boundary voxel
wait-passes 2
save-image {work}/{name}_voxel.png
boundary exact
wait-passes 2
save-image {work}/{name}_exact.png
classification preintegrated
wait-passes 2
save-image {work}/{name}_preintegrated.png
save-scene {work}/{name}_preintegrated.json
classification point
mode path
wait-passes 4
save-image {work}/{name}_path.png
screenshot {work}/{name}_path_window.png
save-scene {work}/{name}_path.json
mode march
tree join
wait-passes 2
save-image {work}/{name}_join.png
save-scene {work}/{name}_join.json
mesh trilinear
wait-passes 2
save-image {work}/{name}_trilinear.png
save-scene {work}/{name}_trilinear.json
quit
""")
    return view_script(work, name, [SCENE], "")


def view_script(work, name, arguments, steps, status=0):
    script = os.path.join(work, name + ".txt")
    if steps:
        with open(script, "w") as f:
            f.write(steps)
    p = subprocess.run([TOPOVOL, "view", *map(str, arguments), "--script", script, "--width", "640", "--height", "400"],
                       capture_output=True, text=True, timeout=TIMEOUT, env=WINDOW_ENV)
    if p.returncode != status:
        sys.exit(f"view {arguments} {name}: exit {p.returncode}, expected {status}\n{p.stdout}\n{p.stderr}")
    return p


def view_full(work, name, steps):
    """The default scene at the window's full default size (1280x720, as a user sees it) through `steps`."""
    with open(f"{work}/{name}.txt", "w") as f:
        f.write(steps + "quit\n")
    run(TOPOVOL, "view", SCENE, "--script", f"{work}/{name}.txt")


def check_mouse(work):
    """The panels driven through ImGui by synthetic mouse events, at the full window size."""
    steps = "function fresh\n"
    for i, step in enumerate(["tf-click 100 0.5", "tf-drag 100 0.5 120 0.8", "tf-right-click 120 0.8",
                              "tree-click 1", "tree-ctrl-click 2", "drag 80 0",
                              # (a selection turns the editor to its segments' group: back to fresh)
                              "clear-selection\nfunction fresh\nopacity-axis 0.1\ntf-click 90 0.05"]):
        steps += f"{step}\nsave-scene {work}/mouse{i}.json\n"
    view_full(work, "mouse", steps)
    scenes = []
    for i in range(7):
        with open(f"{work}/mouse{i}.json") as f:
            scenes.append(json.load(f))
    def fresh(scene):
        return [g for g in scene["groups"] if g["name"] == "fresh"][0]["transfer_function"]["opacity"]
    before = len(fresh(scenes[0])) - 1
    near = lambda points, v, a: [p for p in points if abs(p[0] - v) < 1.5 and abs(p[1] - a) < 0.02]
    assert near(fresh(scenes[0]), 100, 0.5), f"a click in the editor added no point: {fresh(scenes[0])}"
    assert near(fresh(scenes[1]), 120, 0.8) and not near(fresh(scenes[1]), 100, 0.5), \
        f"dragging did not move the point: {fresh(scenes[1])}"
    assert len(fresh(scenes[2])) == before and not near(fresh(scenes[2]), 120, 0.8), \
        f"a right-click did not delete the point: {fresh(scenes[2])}"
    hidden = set(scenes[4]["hidden"])
    assert 1 not in hidden and 2 not in hidden and set(scenes[3]["hidden"]) >= {2}, \
        f"click and ctrl-click in the tree did not select 1 and 2: {scenes[3]['hidden']}, {scenes[4]['hidden']}"
    assert scenes[5]["camera"]["eye"] != scenes[4]["camera"]["eye"], "dragging over the image did not orbit"
    zoomed = [p for p in fresh(scenes[6]) if abs(p[0] - 90) < 1.5 and abs(p[1] - 0.05) < 0.002]
    assert zoomed, f"a click on the zoomed opacity axis did not add (90, 0.05): {fresh(scenes[6])}"


def check_picking(work):
    """A click on the image selects the segment seen there (the image then shows it alone), a
    ctrl-click where nothing is seen keeps the selection, a click there clears it. The pixels are
    chosen from a first run's image and screenshot: one lit, one dark, neither under a panel."""
    view_full(work, "pick0", f"wait-passes 1\nsave-image {work}/pick0.png\nscreenshot {work}/pick0_window.png\n")
    image, window = png_pixels(f"{work}/pick0.png", work), png_pixels(f"{work}/pick0_window.png", work)
    same = (image == window).all(axis=2)
    free = same.copy()  # and 4 pixels clear of any panel
    for dy in range(-4, 5):
        for dx in range(-4, 5):
            free &= np.roll(np.roll(same, dy, axis=0), dx, axis=1)
    dark = (image == image[-1, -1]).all(axis=2) & free
    lit = (np.abs(image.astype(int) - image[-1, -1]).sum(axis=2) > 60) & free
    assert lit.any() and dark[-6, -6], "no free lit pixel, or the bottom-right corner is covered"
    ys, xs = np.nonzero(lit)
    centre = np.argmin((ys - ys.mean()) ** 2 + (xs - xs.mean()) ** 2)
    x, y = xs[centre] + 0.5, ys[centre] + 0.5
    corner = (image.shape[1] - 5.5, image.shape[0] - 5.5)
    steps = f"wait-passes 1\nsave-scene {work}/pick_none.json\n"
    for i, step in enumerate([f"image-click {x} {y}", f"image-ctrl-click {corner[0]} {corner[1]}",
                              f"image-click {corner[0]} {corner[1]}"]):
        steps += f"{step}\nwait-passes 1\nsave-scene {work}/pick{i + 1}.json\nsave-image {work}/pick{i + 1}.png\n"
    view_full(work, "pick", steps)
    scenes = []
    for i in range(4):
        with open(f"{work}/pick{i}.json" if i else f"{work}/pick_none.json") as f:
            scenes.append(set(json.load(f)["hidden"]))
    shown = {0, 1, 2} - scenes[1]  # the default scene's three segments
    assert len(shown) == 1, f"a click at ({x}, {y}) did not select one segment: {shown} shown"
    picked = png_pixels(f"{work}/pick1.png", work)
    assert (np.abs(picked[int(y), int(x)].astype(int) - image[-1, -1]).sum() > 30), \
        "the picked segment alone does not light the clicked pixel"
    assert scenes[2] == scenes[1], "a ctrl-click on nothing changed the selection"
    assert scenes[3] == scenes[0], "a click on nothing did not clear the selection"
    return shown


def check_tree_zoom(work):
    """The wheel over the tree widget zooms the tree (its panel changes), not the camera (the image
    between the panels stays the same pixels, the saved camera the same)."""
    view_full(work, "zoom", f"wait-passes 1\nsave-scene {work}/zoom0.json\nscreenshot {work}/zoom0.png\n"
                            f"tree-wheel 3\nwait-passes 1\nsave-scene {work}/zoom1.json\nscreenshot {work}/zoom1.png\n")
    before, after = png_pixels(f"{work}/zoom0.png", work), png_pixels(f"{work}/zoom1.png", work)
    with open(f"{work}/zoom0.json") as f, open(f"{work}/zoom1.json") as g:
        assert json.load(f)["camera"] == json.load(g)["camera"], "the wheel over the tree moved the camera"
    tree, image = (slice(30, 250), slice(920, 1260)), (slice(100, 600), slice(420, 860))
    assert np.abs(after[tree].astype(int) - before[tree]).max() > 50, "the wheel over the tree did not zoom it"
    assert (after[image] == before[image]).all(), "the wheel over the tree changed the image"


def check_opening(work):
    """A volume file alone; an empty window that opens a scene; a truncated file, then a good one."""
    volume = f"{work}/phantom_32x32x32_uint8.raw"
    run(TOPOVOL, "generate", "phantom", "--size", 32, "-o", volume)
    view_script(work, "volume", [volume], f"wait-passes 1\nsave-image {work}/volume.png\nquit\n")
    alone = png_pixels(f"{work}/volume.png", work)
    lit = np.abs(alone - alone[0, 0]).sum(axis=2) > 30
    assert lit.mean() > 0.05, f"a volume opened alone shows nothing ({lit.mean():.1%} lit)"

    view_script(work, "empty", [], f"screenshot {work}/empty.png\nopen {SCENE}\nwait-passes 1\n"
                                   f"save-image {work}/opened.png\nquit\n")
    opened = png_pixels(f"{work}/opened.png", work)
    assert (np.abs(opened - opened[0, 0]).sum(axis=2) > 30).mean() > 0.05, "the scene opened from the window shows nothing"

    truncated = f"{work}/tooth_256x256x161_uint8.raw"
    with open(truncated, "wb") as f:
        f.write(bytes(1000))
    p = view_script(work, "bad", [truncated], f"screenshot {work}/bad.png\nopen {SCENE}\nwait-passes 1\n"
                                              f"save-image {work}/recovered.png\nquit\n", status=2)
    assert truncated in p.stderr and "bytes" in p.stderr, f"the error does not name the file and the fault:\n{p.stderr}"
    bad = png_pixels(f"{work}/bad.png", work)
    red = (bad[..., 0] > 150) & (bad[..., 1] < 130) & (bad[..., 2] < 130)  # the error's colour
    assert red[:200, :370].sum() > 50, "the load error is not shown in the window"
    with open(f"{work}/recovered.png", "rb") as f, open(f"{work}/opened.png", "rb") as g:
        assert f.read() == g.read(), "after a failed load the next scene renders otherwise"

    p = view_script(work, "unknown", [SCENE], "frobnicate 3\n", status=2)
    assert "frobnicate" in p.stderr and ":1:" in p.stderr, p.stderr


def same_file(a, b):
    with open(a, "rb") as f, open(b, "rb") as g:
        return f.read() == g.read()


def check_carried(work):
    """Nucleon's groups survive a look at the split tree (they were all lost, the image black), and
    undo/redo step back and forth through edits."""
    nucleon = os.path.join(SOURCE, "scenes", "nucleon.json")
    steps = f"""wait-passes 2
save-image {work}/n_contour.png
tree split
wait-passes 2
save-image {work}/n_split.png
tree contour
wait-passes 2
save-image {work}/n_back.png
save-scene {work}/n_back.json
function inner shell
name mantle
hide 4
wait-passes 2
save-image {work}/n_hidden.png
undo
undo
wait-passes 2
save-image {work}/n_undone.png
save-scene {work}/n_undone.json
redo
redo
wait-passes 2
save-image {work}/n_redone.png
save-scene {work}/n_redone.json
quit
"""
    view_script(work, "carried", [nucleon, "--data", DATA], steps)
    assert same_file(f"{work}/n_contour.png", f"{work}/n_back.png"), "contour -> split -> contour changed the image"
    with open(nucleon) as f, open(f"{work}/n_back.json") as g:
        original, back = json.load(f), json.load(g)
    assert [x["segments"] for x in back["groups"]] == [x["segments"] for x in original["groups"]], back["groups"]
    assert not same_file(f"{work}/n_hidden.png", f"{work}/n_contour.png"), "hiding the outer shell changed nothing"
    assert same_file(f"{work}/n_undone.png", f"{work}/n_contour.png"), "two undos do not give back the image"
    with open(f"{work}/n_undone.json") as f, open(f"{work}/n_redone.json") as g:
        undone, redone = json.load(f), json.load(g)
    assert [x["name"] for x in undone["groups"]] == [x["name"] for x in original["groups"]], undone["groups"]
    assert "mantle" in [x["name"] for x in redone["groups"]] and 4 in redone["hidden"], redone
    assert same_file(f"{work}/n_redone.png", f"{work}/n_hidden.png"), "redo does not give back the edit"


def main():
    work = tempfile.mkdtemp(prefix="topovol_view_")
    server = start_display()
    try:
        # A script that is empty, or lacks quit, runs its steps and closes the window (it hung).
        view_script(work, "empty", [SCENE], "# nothing\n")
        view_script(work, "no_quit", [SCENE], f"wait-passes 2\nsave-image {work}/no_quit.png\n")
        assert os.path.getsize(f"{work}/no_quit.png") > 0
        view(work, "a")
        view(work, "b")
        window = png_pixels(f"{work}/a_window.png", work)
        assert window.shape == (400, 640, 3), window.shape
        background = window[-1, -1]
        panel = window[10:100, 10:340]   # the Render panel's corner (ImGui's dark grey and title bar)
        assert (np.abs(panel - background).sum(axis=2) > 20).mean() > 0.3, "no panel in the screenshot"
        image = png_pixels(f"{work}/a_all.png", work)
        lit = np.abs(image - image[0, 0]).sum(axis=2) > 30
        assert lit.mean() > 0.1, f"the volume is not visible ({lit.mean():.1%} of the image lit)"
        no_shell = png_pixels(f"{work}/a_no_shell.png", work)
        lit_without = np.abs(no_shell - no_shell[0, 0]).sum(axis=2) > 30
        assert lit_without.mean() < 0.5 * lit.mean(), f"the hidden shell still shows ({lit_without.mean():.1%})"
        assert (lit_without <= lit).mean() > 0.99, "hiding lit pixels that were dark"
        turned = png_pixels(f"{work}/a_turned.png", work)
        assert np.abs(turned - image).max() > 0, "orbiting changed nothing"
        # A new threshold re-simplifies and changes the image; back at the scene's, the ids and the
        # image are the original ones.
        with open(f"{work}/a_all.png", "rb") as f, open(f"{work}/a_back.png", "rb") as g:
            assert f.read() == g.read(), "back at the first threshold, the image differs"
        assert np.abs(png_pixels(f"{work}/a_fine.png", work) - image).max() > 0, "a new threshold changed nothing"
        # Selecting the cavity in the tree widget shows it alone (as hiding the shell does, the
        # background being hidden by the scene); clearing the selection restores the image.
        with open(f"{work}/a_selected.png", "rb") as f, open(f"{work}/a_no_shell.png", "rb") as g:
            assert f.read() == g.read(), "selecting the cavity does not show it alone"
        with open(f"{work}/a_cleared.png", "rb") as f, open(f"{work}/a_all.png", "rb") as g:
            assert f.read() == g.read(), "clearing the selection does not restore the image"
        # The cavity given the shell's edited transfer function: recoloured, and saved so.
        recoloured = png_pixels(f"{work}/a_recoloured.png", work)
        assert np.abs(recoloured - turned).max() > 30, "editing the transfer function changed nothing"
        with open(f"{work}/a_session.json") as f:
            groups = {g["name"]: g for g in json.load(f)["groups"]}
        assert groups["shell"]["segments"] == [1, 2], groups["shell"]["segments"]
        assert groups["cavity"]["segments"] == [], groups["cavity"]["segments"]
        assert groups["shell"]["transfer_function"]["color"] == "viridis"
        assert [200, 0.9] in groups["shell"]["transfer_function"]["opacity"]
        # Voxel boundaries change the image; back to exact ones (the default), it is the same again.
        assert np.abs(png_pixels(f"{work}/a_voxel.png", work) - recoloured).max() > 10, "voxel boundaries changed nothing"
        with open(f"{work}/a_exact.png", "rb") as f, open(f"{work}/a_recoloured.png", "rb") as g:
            assert f.read() == g.read(), "back at exact boundaries the image differs"
        # Pre-integrated steps change the image a little (the default scene's steps are half a
        # voxel), and the session saved with them renders so on the command line too.
        preintegrated = png_pixels(f"{work}/a_preintegrated.png", work)
        assert np.abs(preintegrated - recoloured).max() > 1, "pre-integration changed nothing"
        with open(f"{work}/a_preintegrated.json") as f:
            assert json.load(f)["render"]["classification"] == "preintegrated"
        run(TOPOVOL, "render", f"{work}/a_preintegrated.json", "-o", f"{work}/cli_preintegrated.png", "--width", 640,
            "--height", 400, "--passes", 2)
        p = subprocess.run(["idiff", "-fail", str(1.5 / 255), "-failpercent", "1", "-hardfail", str(3.5 / 255),
                            f"{work}/a_preintegrated.png", f"{work}/cli_preintegrated.png"], capture_output=True,
                           text=True)
        assert p.returncode in (0, 1), f"the pre-integrated session renders otherwise on the command line:\n{p.stdout}"
        # Path tracing changes the image, and the session saved with it renders alike on the command
        # line (the same scene and passes; the paths' noise differs where the window keeps more
        # bricks, so the images' means are compared).
        traced = png_pixels(f"{work}/a_path.png", work)
        assert np.abs(traced - recoloured).mean() > 2, "path tracing changed nothing"
        with open(f"{work}/a_path.json") as f:
            assert json.load(f)["render"]["mode"] == "path"
        run(TOPOVOL, "render", f"{work}/a_path.json", "-o", f"{work}/cli_path.png", "--width", 640, "--height", 400,
            "--passes", 4)
        cli_traced = png_pixels(f"{work}/cli_path.png", work)
        assert abs(cli_traced.mean() - traced.mean()) < 0.02 * traced.mean() + 0.5, \
            f"the path-traced session renders otherwise on the command line: {cli_traced.mean()} against {traced.mean()}"
        # The saved session renders on the command line as in the window (the same scene, the same
        # passes; within the golden images' tolerance, as the window keeps gradients for shading).
        # (A saved scene keeps the scene's image size and passes: the window's are given here.)
        with open(f"{work}/a_session.json") as f:
            saved = json.load(f)
        assert saved["image"] == {"width": 512, "height": 512} and saved["render"]["passes"] == 16, saved
        window_size = ["--width", 640, "--height", 400, "--passes", 2]
        run(TOPOVOL, "render", f"{work}/a_session.json", "-o", f"{work}/cli.png", *window_size)
        p = subprocess.run(["idiff", "-fail", str(1.5 / 255), "-failpercent", "1", "-hardfail", str(3.5 / 255),
                            f"{work}/a_recoloured.png", f"{work}/cli.png"], capture_output=True, text=True)
        assert p.returncode in (0, 1), f"the saved session renders otherwise on the command line:\n{p.stdout}"
        # Another tree type, computed in the background: the session follows, its groups carried to
        # the new segments (where they cover the same voxels the image stays the same).
        with open(f"{work}/a_join.json") as f:
            joined = json.load(f)
        assert joined["topology"]["tree"] == "join", joined["topology"]
        assert {g["name"]: g for g in joined["groups"]}["shell"]["segments"], "the shell group was not carried"
        # The interpolant's tree (the trilinear mesh): computed in the background, saved with the
        # session, and the saved session renders the same on the command line.
        with open(f"{work}/a_trilinear.json") as f:
            topology = json.load(f)["topology"]
        assert topology["mesh"] == "trilinear" and topology["tree"] == "join", topology
        run(TOPOVOL, "render", f"{work}/a_trilinear.json", "-o", f"{work}/cli_trilinear.png", *window_size)
        p = subprocess.run(["idiff", "-fail", str(1.5 / 255), "-failpercent", "1", "-hardfail", str(3.5 / 255),
                            f"{work}/a_trilinear.png", f"{work}/cli_trilinear.png"], capture_output=True, text=True)
        assert p.returncode in (0, 1), f"the trilinear session renders otherwise on the command line:\n{p.stdout}"
        for name in ("all", "no_shell", "turned", "recoloured", "voxel", "fine", "back", "selected", "cleared", "join",
                     "trilinear"):
            with open(f"{work}/a_{name}.png", "rb") as f, open(f"{work}/b_{name}.png", "rb") as g:
                assert f.read() == g.read(), f"the same script gave another {name} image"
        check_opening(work)
        check_mouse(work)
        check_carried(work)
        check_tree_zoom(work)
        picked = check_picking(work)
        print(f"viewer checks passed: {lit.mean():.1%} lit, {lit_without.mean():.1%} with the shell hidden; "
              f"a click picked segment {picked}")
    finally:
        server.terminate()
        server.wait()
        shutil.rmtree(work)


main()
