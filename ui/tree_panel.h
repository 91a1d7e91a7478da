// The tree widget: the simplified tree as a node-link diagram laid out by layoutTree (nodes by
// value and a depth-first order, labels where they overlap nothing), one line per arc (segment)
// in its group's colour; hovering an arc tells its segment, clicking selects it.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "topology/topology.h"
#include "ui/tree_layout.h"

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
                                const std::vector<uint32_t>& selection,
                                const std::vector<std::array<float, 4>>& colours) const;

  // The middle of a segment's line in the last frame drawn, for scripted clicks; nothing if it
  // was not drawn.
  std::optional<std::array<float, 2>> arcMiddle(const Segment& segment) const;

  static constexpr size_t kMostDrawn = 3000;

 private:
  std::array<double, 2> valueRange_{0, 1};
  mutable bool stale_ = true;                               // laid out for another tree or size
  mutable TreeLayout layout_;                               // for the last frame's size
  mutable std::array<float, 2> corner_{0, 0}, size_{0, 0};  // of the diagram in the last frame
  std::array<float, 2> screenAt(int32_t node) const;
};

}  // namespace topovol
