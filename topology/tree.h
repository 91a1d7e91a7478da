// A join, split or contour tree at node level, augmented: every vertex belongs to exactly one arc.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "topology/input/input.h"
#include "topology/interpolant_saddles.h"
#include "topology/tree_types.h"
#include "topology/vertex_order.h"

namespace topovol {

struct TreeNode {
  int32_t vertex = -1;  // a voxel, or in the trilinear mesh n + j for Topology::saddles[j]
  int32_t rank = -1;    // position in the vertex order: breaks ties between equal values
  double value = 0;
  NodeType type = NodeType::Minimum;
  uint8_t downDegree = 0;  // arcs towards lower values
  uint8_t upDegree = 0;    // arcs towards higher values
  int32_t arc = -1;        // the node's arc, by Tree::vertexArc's rule
};
static_assert(sizeof(TreeNode) == 24, "a tree of a noisy field holds a node for every few voxels");

// What the vertices of one arc hold; node vertices count with the arc they belong to.
struct RegionStats {
  int64_t voxelCount = 0;
  double valueMin = 0, valueMax = 0;
  std::array<int32_t, 3> bboxMin{0, 0, 0}, bboxMax{0, 0, 0};  // inclusive voxel coordinates
  void add(const RegionStats& other) {                        // inline: re-thresholding calls it once per tree arc
    if (other.voxelCount == 0) return;
    if (voxelCount == 0) {
      *this = other;
      return;
    }
    voxelCount += other.voxelCount;
    valueMin = std::min(valueMin, other.valueMin);
    valueMax = std::max(valueMax, other.valueMax);
    for (int a = 0; a < 3; ++a) {
      bboxMin[a] = std::min(bboxMin[a], other.bboxMin[a]);
      bboxMax[a] = std::max(bboxMax[a], other.bboxMax[a]);
    }
  }
};

struct TreeArc {
  int32_t lowerNode = -1;  // index into Tree::nodes
  int32_t upperNode = -1;
  RegionStats stats;
};

struct Tree {
  TreeType type = TreeType::Contour;
  std::vector<TreeNode> nodes;     // in vertex order, lowest first
  std::vector<TreeArc> arcs;       // sorted by (lowerNode, upperNode)
  LargeVector<int32_t> vertexArc;  // per vertex. A node belongs to its one arc below, else its one
                                   // arc above, else its lowest-numbered arc above.
};

// Per arc, the vertices strictly inside it (TTK's n_regular_vertices): its voxels but its nodes
// (elements from `voxels` on are the trilinear mesh's saddles, no voxels).
std::vector<int64_t> regularCounts(const Tree& tree, int64_t voxels);

// Builds the node-level tree from each element's arc and each arc's lower and upper element, as
// the sweeps and the contour-tree merge give them (in any arc order), and the nodes as
// nodesInOrder gives them (so that the order can be freed first). Elements are the voxels, then
// (trilinear mesh) `saddles`; the tree keeps the voxels' arcs. A one-vertex volume gives one node
// and one arc from it to itself.
Tree buildTree(TreeType type, LargeVector<int32_t> vertexArc, const std::vector<std::array<int32_t, 2>>& arcEnds,
               const std::vector<std::pair<int32_t, int32_t>>& nodes, const Volume& volume,
               std::span<const InterpolantSaddle> saddles = {});

}  // namespace topovol
