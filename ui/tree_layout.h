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
  enum class Of { Arc, Node, Bundle } of = Of::Arc;  // a segment id, a node's type and value, a bundle's count
  int32_t owner = -1;                                 // the segment, the tree node or the bundle
};

// A subtree drawn at one place, as a stack of arcs under one count: its leaves would not fit apart.
struct LeafBundle {
  int32_t root = -1;               // the node it hangs from (drawn, labelled as any other)
  int64_t leaves = 0;              // below it
  std::vector<uint32_t> segments;  // its arcs, from the root's down (not labelled one by one)
};

// Leaves drawn closer than this (pixels) are bundled.
constexpr float kLeafSpacing = 6;

struct TreeLayout {
  std::vector<std::array<float, 2>> nodeAt;  // by tree node, pixels; {-1, -1}: not drawn
  std::vector<LabelBox> labels;
  int64_t labelsLeftOut = 0;
  std::vector<LeafBundle> bundles;
};

// The layout of the simplified tree's segments in a widget of `size` pixels (zoomed, the size of
// the whole diagram, of which the widget shows a part); nothing is drawn past `mostDrawn` segments.
// Where leaves would come closer than kLeafSpacing, the subtrees with the fewest voxels are bundled
// (the least bundling that makes them fit).
TreeLayout layoutTree(const Tree& tree, const Segmentation& segmentation, std::array<double, 2> valueRange,
                      std::array<float, 2> size, TextMetrics text = {}, size_t mostDrawn = 3000);

// Whether two label boxes overlap.
bool overlap(const LabelBox& a, const LabelBox& b);

}  // namespace topovol
