// Where the tree widget puts its nodes and labels, in pixels of a widget of a given size, apart from
// ImGui so that a test can check it: nodes by value (y, highest at the top) and by a depth-first
// order of the leaves (x); each arc's label (its segment id) and each node's (type and value) at
// the first of a few places beside it that stays in the widget and overlaps no label placed before
// and no arc but its own, largest segments first; a label with no such place is left out.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "topology/topology.h"

namespace topovol {

// The text's size in pixels: ImGui's default font (ProggyClean, 13 px) unless the window says.
struct TextMetrics {
  float charWidth = 7, lineHeight = 13;
};

struct LabelBox {
  std::array<float, 2> lo, hi;  // pixels from the widget's top-left corner
  std::string text;
  bool ofArc = false;  // a segment id (else a node's type and value)
  int32_t owner = -1;  // the segment, or the tree node
};

struct TreeLayout {
  std::vector<std::array<float, 2>> nodeAt;  // by tree node, pixels; {-1, -1}: not drawn
  std::vector<LabelBox> labels;
  int64_t labelsLeftOut = 0;
};

// The layout of the simplified tree's segments in a widget of `size` pixels; nothing is drawn past
// `mostDrawn` segments.
TreeLayout layoutTree(const Tree& tree, const Segmentation& segmentation, std::array<double, 2> valueRange,
                      std::array<float, 2> size, TextMetrics text = {}, size_t mostDrawn = 3000);

// Whether two label boxes overlap.
bool overlap(const LabelBox& a, const LabelBox& b);

}  // namespace topovol
