// Where the files TopoVol ships beside its binary are: the bundled scenes and the Blender script,
// under share/topovol/ next to the binary's bin/ folder (installed tree, .deb, and the build tree,
// which copies them to build/share/topovol/). Found from the running binary's own path, so an
// installed or moved tree needs no source tree and no compiled-in path.
#pragma once

#include <string>

namespace topovol {

// The share/topovol folder beside the running binary ("" if it has none).
std::string resourceDir();

// A scene argument as given, or, when no such file exists and it is a bare name such as
// "tooth", the bundled scenes/NAME.json.
std::string sceneArgument(const std::string& argument);

// The path of the bundled Blender script that renders an export.
std::string blenderScript();

}  // namespace topovol
