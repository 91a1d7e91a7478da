// The viewer's scripted mode, for tests and demos: one step a line, run in order, each when the
// previous is done:
//   orbit DEGREES        turn the camera about the up axis through the target
//   hide ID / show ID    a segment
//   select ID / select-add ID / clear-selection   the tree widget's selection (filters the image)
//   threshold FRACTION   re-simplify at this fraction of the value range
//   tree join|split|contour  compute that tree (in the background; later steps wait for it)
//   open PATH            open a scene (.json) or volume file (in the background; later steps wait)
//   function NAME        edit the transfer function of group NAME (made if new; `default`: the default)
//   assign ID            give a segment the edited transfer function
//   colormap NAME        the edited transfer function's colour map (grayscale, viridis, cool-warm)
//   opacity VALUE ALPHA  add an opacity point to the edited transfer function
//   boundary voxel|exact the segment boundary rule
//   opacity-axis TOP     the opacity at the top of the transfer-function editor (zoom)
// and, through the mouse (synthetic events that ImGui handles as real ones):
//   drag DX DY           drag over the image from its centre (orbits the camera)
//   tf-click VALUE ALPHA / tf-right-click VALUE ALPHA   click in the transfer-function editor
//   tf-drag V0 A0 V1 A1  drag in the editor from (V0, A0) to (V1, A1)
//   tree-click ID / tree-ctrl-click ID   click a segment's line in the tree widget
//   wait-passes N        refine to N passes (the scene's pass count) and wait for them
//   screenshot FILE      the whole window (panels and image), .png
//   save-image FILE      the rendered image alone, .png or .exr
//   save-scene FILE      the session as a scene file that `topovol render` reads
//   quit
// A step that cannot run (no scene open, a segment that does not exist) ends the script with exit
// status 2; so does a scene or volume that fails to open, after the remaining steps.
// Blank lines and lines starting with # are skipped; after the last step the window quits (an
// empty script opens the window and closes it). Segment ids are whole numbers ("2.5" is refused).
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
