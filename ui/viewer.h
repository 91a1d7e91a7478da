// `topovol view`: a GLFW window with the progressive CPU image and TopoVol's panels. It drives the
// same library API (Scene, Renderer) as `topovol render`.
#pragma once

#include <string>

#include "topology/input/input.h"

namespace topovol {

struct ViewerOptions {
  std::string path;              // a scene file (.json) or a volume file; empty: open one from the window
  VolumeFileOptions volumeFile;  // of an unnamed raw file or a .vdb grid
  std::string dataDir;
  std::string scriptPath;  // steps to run, then quit (scriptReference); empty: interactive
  int width = 1280, height = 720;
  bool stats = false;  // print frame rates and the latency of the first image after each change
};

// Runs the window until it is closed (or the script quits). Returns the process exit status.
int runViewer(const ViewerOptions& options);

// The steps a script can take, with their arguments and what they do, a line each.
std::string scriptReference();

}  // namespace topovol
