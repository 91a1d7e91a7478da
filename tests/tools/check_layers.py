"""The one-way dependency rule between TopoVol's rooms, checked on every #include.

Each room (a folder and its CMake library) may include only rooms below it, as its CMake library
links only those: base <- input <- topology <- scene <- grids <- render <- output <- ui <- src.
(grids sits beside scene, neither includes the other.) From outside, a room is reached through its
one public header (FACE), which includes what it offers; the rest are its own. Headers of a room keep the heavy libraries
(OpenVDB, Embree, CLI11, nlohmann-json, OpenImageIO, GLFW, ImGui) out, so that they stay in the few
.cpp files that use them; the exceptions: render/grids/segment_volume_grids.h, the grids' OpenVDB
face for the export, and render/scene/object_reader.h, the scene files' JSON reader that only
scene_file.cpp and render_file.cpp include.

usage: check_layers.py SOURCE_DIR     exit 0 when every include goes down, 1 otherwise
"""
import os, re, sys

# room -> the rooms it may include (besides itself)
BELOW = {
    "topology/base": set(),
    "topology/input": {"topology/base"},
    "topology": {"topology/input", "topology/base"},
    "render/scene": {"topology", "topology/input", "topology/base"},
    "render/grids": {"topology", "topology/input", "topology/base"},
    "render": {"render/scene", "render/grids", "topology", "topology/input", "topology/base"},
    "render/output": {"render", "render/scene", "render/grids", "topology", "topology/input", "topology/base"},
    "ui": {"render/output", "render", "render/scene", "render/grids", "topology", "topology/input", "topology/base"},
    "src": {"ui", "render/output", "render", "render/scene", "render/grids", "topology", "topology/input",
            "topology/base"},
}
FACE = {
    "topology/base": "topology/base/base.h",
    "topology/input": "topology/input/input.h",
    "topology": "topology/topology.h",
    "render/scene": "render/scene/scene.h",
    "render/grids": "render/grids/segment_volume.h",
    "render": "render/renderer.h",
    "render/output": "render/output/output.h",
    "ui": "ui/viewer.h",
}
OTHER_FACES = {"render/grids/segment_volume_grids.h"}  # the grids' OpenVDB face, for the export
HEAVY = re.compile(r"#include <(openvdb|nanovdb|embree3|CLI|nlohmann|OpenImageIO|GLFW|imgui|backends)/?")
HEAVY_HEADERS_ALLOWED = {"render/grids/segment_volume_grids.h", "render/scene/object_reader.h"}


def room_of(path):
    folder = os.path.dirname(path)
    return folder if folder in BELOW else None


def main():
    source = sys.argv[1]
    problems, checked = [], 0
    for room in BELOW:
        folder = os.path.join(source, room)
        for name in sorted(os.listdir(folder)):
            if not name.endswith((".h", ".cpp")):
                continue
            path = f"{room}/{name}"
            for number, line in enumerate(open(os.path.join(folder, name)), 1):
                m = re.match(r'#include "([^"]+)"', line)
                if m:
                    checked += 1
                    target = room_of(m.group(1))
                    if target is None:
                        problems.append(f"{path}:{number}: includes {m.group(1)}, which is in no room")
                    elif target != room and target not in BELOW[room]:
                        problems.append(f"{path}:{number}: {room} includes {m.group(1)} from {target}, above it")
                    elif target != room and m.group(1) != FACE[target] and m.group(1) not in OTHER_FACES:
                        problems.append(f"{path}:{number}: includes {m.group(1)}, inside {target}: use {FACE[target]}")
                if name.endswith(".h") and HEAVY.match(line) and path not in HEAVY_HEADERS_ALLOWED:
                    problems.append(f"{path}:{number}: a header includes a heavy library: {line.strip()}")
    for p in problems:
        print(p)
    print(f"check_layers: {checked} includes in {len(BELOW)} rooms, {len(problems)} going the wrong way")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
