// The transfer-function panel: choose the default transfer function or a group's, edit its
// opacity points over a histogram of the values in view, choose its colour map, add groups and
// assign segments to them. Edits go through render/scene_edit.h, as the viewer's script's do.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "render/scene/scene.h"

namespace topovol {

struct TransferFunctionPanel {
  int dragging = -1;  // the opacity point under the mouse button, or -1
  float axisTop = 1;  // the opacity at the top of the editor's plot

  // What the panel shows beside the scene.
  struct View {
    std::array<double, 2> valueRange{0, 1};
    std::vector<float> histogram;                      // bins over valueRange, scaled to [0, 1]
    std::string histogramOf;                           // whose values they are, e.g. "3 selected segments"
    const std::vector<uint32_t>* selection = nullptr;  // the tree widget's
    size_t segmentCount = 0;
  };

  // Draws the panel for the transfer function of `editing` (which the panel may change: the
  // list of groups picks another); true if it changed the scene.
  bool draw(Scene& scene, GroupId& editing, const View& view);

  // Where (value, opacity) was on the screen in the last frame drawn, for scripted clicks.
  std::array<float, 2> screenAt(double value, double opacity) const;

 private:
  bool editor(TransferFunction& tf, const View& view);

  // The editor's plot in the last frame: its corner, width and plot height; the value range.
  std::array<float, 2> plotCorner_{0, 0};
  float plotWidth_ = 1, plotHeight_ = 1;
  double valueLo_ = 0, valueSpan_ = 1;
  bool groupList(Scene& scene, GroupId& editing, const View& view);
  bool lightTransport(TransferFunction& tf);  // g and emission, in path mode
  std::string nameBuffer_;  // the group-name field while it is edited
  GroupId nameOf_;
  bool nameActive_ = false;
};

}  // namespace topovol
