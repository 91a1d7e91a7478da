// The tree widget: the simplified tree as a node-link diagram, nodes placed by value (y) and by a
// depth-first layout (x), one line per arc (segment); hovering an arc tells its segment, clicking
// selects it.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "topology/topology.h"

namespace topovol {

struct TreeClick {
  uint32_t segment = 0;
  bool add = false;  // ctrl-click: add to (or take from) the selection
};

struct TreePanel {
  // Places the nodes; call for each new tree or segmentation.
  void layout(const Tree& tree, const Segmentation& segmentation, std::array<double, 2> valueRange);
  // Draws the widget (in the current ImGui window); returns the arc clicked, if any.
  std::optional<TreeClick> draw(const Tree& tree, const Segmentation& segmentation,
                                const std::vector<uint32_t>& selection) const;

  // The middle of a segment's line in the last frame drawn, for scripted clicks; nothing if it
  // was not drawn.
  std::optional<std::array<float, 2>> arcMiddle(const Segment& segment) const;

  static constexpr size_t kMostDrawn = 3000, kMostLabelled = 40;

 private:
  std::vector<std::array<float, 2>> nodeAt_;                // by tree node (x, y in [0, 1]); -1: not drawn
  mutable std::array<float, 2> corner_{0, 0}, size_{0, 0};  // of the diagram in the last frame
  std::array<float, 2> screenAt(int32_t node) const;
};

}  // namespace topovol
