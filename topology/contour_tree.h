// The contour tree from the join and split trees (Carr, Snoeyink and Axen 2003), merged at node
// level and then augmented with every vertex in one parallel pass.
#pragma once

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "topology/merge_tree.h"

namespace topovol {

struct ContourTreeArcs {
  LargeVector<int32_t> vertexArc;            // per vertex, Tree::vertexArc's rule for nodes
  std::vector<std::array<int32_t, 2>> arcs;  // lower and upper vertex of each arc
  // The arcs' end elements, in vertex order, as nodesInOrder gives them.
  std::vector<std::pair<int32_t, int32_t>> nodes;
};

// The nodes are the join tree's and the split tree's. Each join-tree arc is cut at the split-tree
// nodes on it and vice versa, so both trees hold every node; their leaves are then peeled: a node
// with no join-tree child and one split-tree child is a lower leaf whose contour-tree arc goes to
// its join-tree parent, an upper leaf likewise. A peeled arc claims the sub-arcs it runs along in
// the tree it came from, unless an earlier arc claimed them; a regular vertex lies on one join and
// one split sub-arc and belongs to whichever of their claims came first. Consumes both trees.
// Cost: O(n) for the vertices, in parallel, plus O(m log m) for m nodes. `nodes`: the two trees'
// arcs' ends as nodesInOrder gives them, so that the order can be freed before the merge.
ContourTreeArcs mergeContourTree(MergeTree&& join, MergeTree&& split,
                                 const std::vector<std::pair<int32_t, int32_t>>& nodes, const Volume& volume);
// The same over the trilinear interpolant's mesh (voxels and saddles).
ContourTreeArcs mergeContourTree(MergeTree&& join, MergeTree&& split, const InterpolantMesh& mesh);

}  // namespace topovol
