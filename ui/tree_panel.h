// The tree widget: the simplified tree as a node-link diagram laid out by layoutTree (nodes by
// value and a depth-first order, labels where they overlap nothing, small subtrees bundled where
// leaves would crowd), one line per arc (segment) in its group's colour; hovering an arc tells
// its segment, clicking selects it; the wheel zooms about the mouse (laid out afresh at the zoomed
// size, so labels and bundles open up), a drag pans, a double-click shows the whole tree again.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "topology/topology.h"
#include "ui/tree_layout.h"

struct ImGuiIO;

namespace topovol {

struct TreeClick {
  uint32_t segment = 0;
  bool add = false;  // ctrl-click: add to (or take from) the selection
};

struct TreePanel {
  // Takes a new tree or segmentation: the next draw lays it out afresh.
  void layout(std::array<double, 2> valueRange);
  // Draws the widget (in the current ImGui window) with each segment's line in `colours` (linear
  // RGB and an alpha, by segment id); returns the arc clicked, if any.
  std::optional<TreeClick> draw(const Tree& tree, const Segmentation& segmentation,
                                const std::vector<uint32_t>& selection, const std::vector<std::array<float, 4>>& colours);

  // The middle of a segment's line in the last frame drawn, for scripted clicks; nothing if it
  // was not drawn or lies outside the widget (zoomed in elsewhere).
  std::optional<std::array<float, 2>> arcMiddle(const Segment& segment) const;
  // The middle of the widget in the last frame, for scripted wheel turns.
  std::array<float, 2> middle() const { return {widget_[0] + size_[0] / 2, widget_[1] + size_[1] / 2}; }
  float zoom() const { return zoom_; }

  static constexpr size_t kMostDrawn = 3000;
  static constexpr float kMostZoom = 16;

 private:
  std::array<double, 2> valueRange_{0, 1};
  bool stale_ = true;                        // laid out for another tree or size
  TreeLayout layout_;                        // for the last frame's size and zoom
  std::array<float, 2> widget_{0, 0};        // the widget's top-left corner on the screen
  std::array<float, 2> size_{0, 0};          // the widget's size
  float zoom_ = 1, laidOutZoom_ = 0;         // the diagram is zoom_ times the widget's size
  std::array<float, 2> pan_{0, 0};           // the diagram's corner from the widget's, <= 0
  std::array<float, 2> screenAt(int32_t node) const;
  void moveView(const ImGuiIO& io, bool hovered, bool dragging);
};

}  // namespace topovol
