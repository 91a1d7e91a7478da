// Simplification by persistence: the whole pruning sequence is computed once, so that any
// threshold gives its segmentation without recomputing the tree (the window's slider).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "topology/tree.h"

namespace topovol {

// Arc `absorbed` joins arc `into` once the threshold is above `key`.
struct PruningEvent {
  int32_t absorbed = -1;
  int32_t into = -1;
  double key = 0;
};

// Arcs are the tree's arcs, then the arcs made when a node left regular by pruning merges its two
// arcs into one.
struct PruningSequence {
  int32_t treeArcCount = 0;
  std::vector<std::array<int32_t, 2>> arcEnds;  // lower and upper node of every arc
  std::vector<PruningEvent> events;             // keys never decrease
};

// Prunes leaf arcs, lowest persistence (value difference along the arc) first: lower leaves
// (minima) for join trees, upper leaves (maxima) for split trees, both for contour trees. A leaf is
// pruned only where its inner node keeps another arc on the leaf's side, and never at the global
// minimum or maximum; a node left with one arc below and one above is merged away. Equal
// persistence is ordered by the vertex order (simulation of simplicity). The key of each event is the largest
// persistence pruned so far, so a threshold t keeps exactly the events with key < t. Cost: O(a log a) for a arcs.
PruningSequence pruningSequence(const Tree& tree);

struct Segment {
  int32_t lowerNode = -1, upperNode = -1;                                 // indices into Tree::nodes
  NodeType lowerType = NodeType::Minimum, upperType = NodeType::Maximum;  // in the simplified tree
  RegionStats stats;
  int32_t lowerRank = -1, upperRank = -1;  // the nodes' places in the vertex order
  double lowerValue = 0, upperValue = 0;   // the nodes' values
};

struct Segmentation {
  double threshold = 0;
  // Large arrays reuse the blocks of the previous segmentation: moving a threshold slider faults in
  // no fresh memory.
  LargeVector<Segment> segments;       // dense ids, in the order of each segment's first tree arc
  LargeVector<int32_t> arcSegment;     // tree arc -> segment
  LargeVector<int32_t> voxelSegment;  // per voxel, when asked for
};

// The segments at persistence threshold t: the arcs of the simplified tree; a pruned leaf's voxels
// join the arc it hung from. The same threshold gives the same ids. Cost: O(a) plus, with
// `perVoxel`, a parallel pass over the voxels.
Segmentation segmentAtThreshold(const Tree& tree, const PruningSequence& pruning, double threshold,
                                bool perVoxel = true);

// segmentAtThreshold with per-voxel ids, written over tree.vertexArc, which it takes (the tree is
// left without it): 4 bytes a voxel less at the peak, for a caller that segments the tree once.
Segmentation segmentOnce(Tree& tree, const PruningSequence& pruning, double threshold);

// How many segments threshold t leaves: segmentAtThreshold(...).segments.size(), in O(a) time and
// 8 bytes an arc.
int32_t segmentCount(const PruningSequence& pruning, double threshold);

// Histograms of the voxel values per segment: `bins` bins over [lo, hi], segment-major.
std::vector<int64_t> segmentHistograms(const Volume& volume, const Segmentation& segmentation, int bins, double lo,
                                       double hi);

}  // namespace topovol
