// The viewer's scripted mode, for tests and demos: one step a line, run in order, each when the
// previous is done:
//   orbit DEGREES        turn the camera about the up axis through the target
//   hide ID / show ID    a segment
//   select ID / select-add ID / clear-selection   the tree widget's selection (filters the image)
//   threshold FRACTION   re-simplify at this fraction of the value range
//   tree join|split|contour  compute that tree (in the background; later steps wait for it)
//   wait-passes N        refine to N passes (the scene's pass count) and wait for them
//   screenshot FILE      the whole window (panels and image), .png
//   save-image FILE      the rendered image alone, .png or .exr
//   save-scene FILE      the session as a scene file that `topovol render` reads
//   quit
// Blank lines and lines starting with # are skipped.
#pragma once

#include <string>
#include <vector>

namespace topovol {

struct ScriptStep {
  std::string verb;
  std::string argument;
};

// Reads a script; throws InputError naming the file and line for an unknown verb or a missing or
// malformed argument.
std::vector<ScriptStep> readViewerScript(const std::string& path);

}  // namespace topovol
